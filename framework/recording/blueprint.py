"""The default Rerun blueprint: the recording opens ready to read.

Built from the ``AgentInfo`` list, so any agent tree gets it without robot code. Tabs:

    overview       3D world + text log | hierarchy graph + per-layer tick cost
    robot          3D world + text log | a grid of the robot layer's plots, one per family (split
                   into ``robot sensors`` and ``robot behaviors`` when one grid would hold more
                   than four rows of plots: a plot that low has no room for its legend)
    <body parts>   one tab per body-part kind (``trunk``, ``legs``, ``arms``): one column per
                   agent of that kind, side by side (left and right leg compare at a glance)
    joints         one column per parent (a limb), one row per joint quantity (position,
                   target, error, velocity, duty), a series per joint
    <other leaves> the leaves outside batched groups (``imu · compass · camera``)

A recording of several robots (a match, :func:`team_blueprint`) opens on a ``team view``: the
whole field in 3D, the log of every robot and of the game, one plot per robot of its top agent's
intention (the team layer's role and mode) and the game state; then one tab per robot, named
like it, holding that robot's tabs as above (its 3D views follow it, its log and graph are its
own). Tabs nest rather than repeat per robot (4 robots x 8 tabs would not fit a tab bar).

Why this shape (it answers what a reader of the viewer saw, in headless Chromium):

- One plot shows one quantity family (``families.py``): a plot of 25 series in bool, m, rad
  and counts has no readable scale, and a counter that climbs to 1000 flattens everything else.
- Tabs per kind instead of one tab per layer: five body parts in one tab made 5x5 tiny plots with
  titles cut to a few letters; per kind, a leg tab has two wide columns.
- Joints are compared across a limb, not shown one agent at a time: 19 cells each mixing
  position, velocity, target, error, duty and saturation read as noise.
- Titles carry the agent and the quantity (``left_leg leg_command · angle [rad]``), since a
  container's name is not shown. A legend never covers the data: it sits top left in a band the
  y range leaves free (``axes.py``), a plot of one series has none (its title names it), and a
  joint column has one, on its taller first row (every row of a column shows the same joints).
- The 3D views follow the robot from behind-left: their origin is a frame that moves with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import rerun.blueprint as rrb

from framework.recording import axes
from framework.recording.axes import Ranges
from framework.recording.families import title
from framework.recording.layout import LAYER_NAMES, AgentInfo, layers
from framework.recording.paths import COST, HIERARCHY, LOG, WORLD, robot_path

# Where the 3D eye sits relative to the ground under the followed robot (chosen: 1.6 m behind,
# 1.3 m to the left, 1.1 m up: a 60 cm robot fills about a third of the view's height, with
# the ball and a goal often in sight), looking at its hips.
_FOCUS_EYE_M = (-1.6, 1.3, 1.1)
_FOCUS_AT_M = 0.3
# Joint quantities drawn in the joints tab, in this order (the others, flags and ages, stay in
# the recording and its entity tree: they are flat for a healthy run).
_JOINT_ROWS = ("pos_rad", "target_rad", "error_rad", "vel_rad_s", "duty")
# Plots per row of a grid of one agent's plots (chosen: three 400 px wide plots fit beside the
# 3D view on a 1600 px screen).
_GRID_COLUMNS = 3
# Rows of plots a tab's grid holds at most before the tab is split in two (chosen: at 1600 x
# 1000 px a fifth row leaves a plot about 100 px of data, less than a legend of five rows).
_MAX_GRID_ROWS = 4
# Rows of plots of a tab of leaves (sensor agents), which are packed into tabs accordingly.
_LEAF_ROWS = 3
# The joints tab's first row (the positions, with the legend) is this much taller than the rest.
_JOINT_LEGEND_SHARE = 2.0
_LEGEND = rrb.PlotLegend(corner=rrb.Corner2D.LeftTop)
_NO_LEGEND = rrb.PlotLegend(visible=False)


@dataclass(frozen=True)
class Plot:
    """A time-series plot before it is placed: its entity (or entities: ``prefix``), title,
    number of series (the legend's rows) and quantity family (its known range, ``axes.KNOWN``)."""

    path: str
    name: str
    series: int
    family: str
    legend: bool = True
    prefix: bool = False  # the plot shows every entity under ``path`` (``contents`` $origin/**)

    def view(self, rows: float, ranges: Ranges | None) -> rrb.TimeSeriesView:
        """The view in a column of ``rows`` plots (its height sets the legend's band)."""
        if self.prefix and ranges is not None:
            inside = [r for p, r in ranges.items() if p.startswith(self.path + "/")]
            ranges = ({self.path: (min(r[0] for r in inside), max(r[1] for r in inside))}
                      if inside else None)
        shown = self.legend and self.series > 1
        span = axes.data_range(self.path, self.family, ranges)
        axis = (None if span is None
                else axes.axis(span[0], span[1], self.series if shown else 1, axes.plot_px(rows),
                            self.family))
        return rrb.TimeSeriesView(origin=self.path, contents="$origin/**" if self.prefix
                                  else "$origin", name=self.name, axis_y=axis,
                                  plot_legend=_LEGEND if shown else _NO_LEGEND)


def _world(focus: str | None, name: str = "3D world") -> rrb.Spatial3DView:
    if focus is None:
        return rrb.Spatial3DView(origin=WORLD, name=name)
    # the view's origin moves with the robot (the world logger's follow frame under it), so an
    # eye placed relative to it keeps the robot in the middle wherever it walks
    eye = rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=list(_FOCUS_EYE_M),
                            look_target=[0.0, 0.0, _FOCUS_AT_M], eye_up=[0.0, 0.0, 1.0])
    return rrb.Spatial3DView(origin=focus, contents=f"/{WORLD}/**", name=name, eye_controls=eye)


def _left(focus: str | None, log: str = LOG) -> rrb.Vertical:
    return rrb.Vertical(_world(focus), rrb.TextLogView(origin=log, name="log"),
                        row_shares=[3, 1], name="3D world and log")


def _what(values: tuple[str, ...], fallback: str) -> str:
    """What an entity shows: its value's name if it shows one (``leg_command``), else the
    section's name (the legend names the values; a title of several is cut in a narrow plot)."""
    return values[0] if len(values) == 1 else fallback


def agent_plots(a: AgentInfo, *, per_child: bool = True, sensors: bool = True,
                behaviors: bool = True) -> list[Plot]:
    """One plot per entity of ``a`` (families, see ``layout.AgentInfo.entities``), then its
    activations (if it has a choice); ``sensors``/``behaviors``: which half (the sensors, or
    the actuators and activations).

    An actuator that the agent also senses under its name (the trunk's ``phi_trunk`` and
    ``gait_velocity``: its sensors are its actuators as the last act phase left them) is
    plotted once, as the sensor; the recording holds both."""
    plots = []
    sections = [("sensors", "sensors", a.sensor_series())] if sensors else []
    if behaviors:
        sections.append(("actuators", "actuators", a.actuator_series()))
        if per_child:
            sections.append(("per_child", "to its children", a.per_child_series()))
    sensed = {v.name for v in a.sensors}
    for which, label, names in sections:
        for e in a.entities(which):
            if which == "actuators" and set(e.values) <= sensed:
                continue
            # one series: the title names it (and the plot shows no legend)
            what = (_unitless(names[e.cols[0]]) if len(e.cols) == 1
                    else _what(e.values, label))
            plots.append(Plot(e.path, f"{a.name} {what} · {title(e.family)}", len(e.cols),
                              e.family))
    if behaviors and len(a.behaviors) > 1:  # one behavior: its activation is the node colour
        k = len(a.behaviors)
        plots.append(Plot(a.activation_path(), f"{a.name} activation (after inhibition)", k,
                          "activation"))
        plots.append(Plot(a.activation_path(raw=True), f"{a.name} activation before "
                          "inhibition", k, "activation"))
    return plots


def _unitless(series: str) -> str:
    """A series name without its ``[unit]``, which the family's title states."""
    return series.rsplit(" [", 1)[0] if series.endswith("]") and " [" in series else series


def _grid(plots: list[Plot], name: str, ranges: Ranges | None) -> rrb.Container:
    if len(plots) <= 3:
        return rrb.Vertical(*[p.view(len(plots), ranges) for p in plots], name=name)
    rows = math.ceil(len(plots) / _GRID_COLUMNS)
    return rrb.Grid(*[p.view(rows, ranges) for p in plots], grid_columns=_GRID_COLUMNS,
                    name=name)


def _tab(name: str, right: rrb.Container, focus: str | None,
         share: tuple[float, float] = (1, 2), log: str = LOG) -> rrb.Horizontal:
    return rrb.Horizontal(_left(focus, log), right, column_shares=list(share), name=name)


def _columns(agents: list[AgentInfo], per_child: bool, name: str,
             ranges: Ranges | None) -> rrb.Container:
    if len(agents) == 1:  # the tab may be named like its agent: the grid gets its own name
        return _grid(agent_plots(agents[0], per_child=per_child), f"{agents[0].name} plots",
                     ranges)
    columns = []
    for a in agents:
        plots = agent_plots(a, per_child=per_child)
        columns.append(rrb.Vertical(*[p.view(len(plots), ranges) for p in plots], name=a.name))
    return rrb.Horizontal(*columns, name=name)


def _joint_columns(members: list[AgentInfo], by_path: dict[str, AgentInfo],
                   ranges: Ranges | None) -> rrb.Horizontal:
    parents: dict[str, list[AgentInfo]] = {}
    for m in members:
        parents.setdefault(m.parent_path or "", []).append(m)
    specs = {v.name: v for v in members[0].sensors}
    rows = [r for r in _JOINT_ROWS if r in specs] or list(specs)
    shares = [_JOINT_LEGEND_SHARE] + [1.0] * (len(rows) - 1)
    columns = []
    for parent, kids in parents.items():
        label = by_path[parent].name if parent in by_path else parent
        # short titles (five columns are narrow): the value's name carries its unit
        views = [Plot(kids[0].group_value_path(r), f"{label} {r}",
                      len(kids) * specs[r].width, r, legend=i == 0)
                 .view(sum(shares) / shares[i], ranges) for i, r in enumerate(rows)]
        columns.append(rrb.Vertical(*views, row_shares=shares,
                                    name=f"{label} {members[0].group_kind}s"))
    return rrb.Horizontal(*columns, name=f"{members[0].group_kind}s")


def _plural(kind: str, n: int) -> str:
    return f"{kind}s" if n > 1 else kind


def tabs_of(agents: list[AgentInfo]) -> list[tuple[str, str, list[AgentInfo]]]:
    """``(tab name, what, agents)`` after the overview, in order: the robot layer, body-part
    kinds, batched groups, the other leaves (what: ``robot``, ``kind``, ``group``, ``leaves``)."""
    out: list[tuple[str, str, list[AgentInfo]]] = []
    by_layer = layers(agents)
    if LAYER_NAMES[0] in by_layer:
        out.append(("robot", "robot", by_layer[LAYER_NAMES[0]]))
    kinds: dict[str, list[AgentInfo]] = {}
    for a in by_layer.get(LAYER_NAMES[1], []):
        kinds.setdefault(a.kind, []).append(a)
    out += [(_plural(k, len(v)), "kind", v) for k, v in kinds.items()]
    groups: dict[str, list[AgentInfo]] = {}
    leaves: list[AgentInfo] = []
    for a in by_layer.get(LAYER_NAMES[2], []):
        if a.group_kind is not None:
            groups.setdefault(a.group_kind, []).append(a)
        else:
            leaves.append(a)
    out += [(_plural(k, len(v)), "group", v) for k, v in groups.items()]
    packs: list[list[AgentInfo]] = []
    count = 0
    for a in leaves:  # in tree order, as many per tab as one grid of readable plots holds
        n = len(agent_plots(a))
        if not packs or count + n > _GRID_COLUMNS * _LEAF_ROWS:
            packs.append([])
            count = 0
        packs[-1].append(a)
        count += n
    out += [(" · ".join(dict.fromkeys(a.name for a in p)), "leaves", p) for p in packs]
    return out


def overview_tab(focus: str | None = None, robot: str | None = None,
                 ranges: Ranges | None = None) -> rrb.Horizontal:
    cost = robot_path(COST, robot)
    n_cost = len(LAYER_NAMES) + 1  # the layers' ms per tick and the recording's per instant
    right = rrb.Vertical(
        rrb.GraphView(origin=robot_path(HIERARCHY, robot), name="agent hierarchy (active "
                      "behaviors green; red -| marks an inhibition)"),
        Plot(cost, "tick cost per layer [wall ms]", n_cost, "time", prefix=True)
        .view(4, ranges),  # a quarter of the tab's height
        row_shares=[3, 1], name="hierarchy and cost",
    )
    return _tab("overview", right, focus, share=(1, 1), log=robot_path(LOG, robot))


def _split(name: str, a: AgentInfo, per_child: bool) -> list[tuple[str, list[Plot]]]:
    """A single agent's tab, or its two halves when one grid would be too low to read."""
    plots = agent_plots(a, per_child=per_child)
    if math.ceil(len(plots) / _GRID_COLUMNS) <= _MAX_GRID_ROWS:
        return [(name, plots)]
    return [(f"{name} sensors", agent_plots(a, per_child=per_child, behaviors=False)),
            (f"{name} behaviors", agent_plots(a, per_child=per_child, sensors=False))]


def robot_tabs(agents: list[AgentInfo], focus: str | None = None,
               ranges: Ranges | None = None) -> list[rrb.Container]:
    """The overview, then the tabs of ``tabs_of``, of one robot's ``agents`` (its log, graph
    and cost under ``/<robot>`` if the agents name one, ``AgentInfo.robot``); ``ranges``: each
    entity's recorded (min, max), for the plots' y axes (``axes.py``)."""
    robot = agents[0].robot if agents else None
    log = robot_path(LOG, robot)
    by_path = {a.path: a for a in agents}
    tabs: list[rrb.Container] = [overview_tab(focus, robot, ranges)]
    for name, what, members in tabs_of(agents):
        if what == "group":
            right: rrb.Container = _joint_columns(members, by_path, ranges)
            tabs.append(_tab(name, right, focus, share=(1, 4), log=log))
            continue
        # a body part's per-child actuators are its children's own values when the children
        # are body parts too (the trunk's leg commands are the legs' tab); joint targets are not
        per_child = what != "kind" or not _children_in_layer(members, agents)
        if what == "leaves":  # one grid of every leaf's plots (titles name the agent)
            plots = [p for a in members for p in agent_plots(a, per_child=per_child)]
            tabs.append(_tab(name, _grid(plots, f"{name} plots", ranges), focus, log=log))
            continue
        if len(members) == 1:
            for tab, plots in _split(name, members[0], per_child):
                tabs.append(_tab(tab, _grid(plots, f"{tab} plots", ranges), focus, log=log))
            continue
        tabs.append(_tab(name, _columns(members, per_child, name, ranges), focus, log=log))
    return tabs


def _blueprint(tabs: list[rrb.Container], active_tab: int | str) -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Tabs(*tabs, active_tab=active_tab),
        rrb.TimePanel(state="collapsed"),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )


def build_blueprint(
    agents: list[AgentInfo], *, focus: str | None = None, active_tab: int | str = 0,
    ranges: Ranges | None = None,
) -> rrb.Blueprint:
    """The blueprint for a recording of ``agents``: the overview, then the tabs of ``tabs_of``.

    ``focus``: a frame under ``world`` that moves with the robot (the world logger's
    ``focus_path``, ``world/follow/<robot>``); the 3D views use it as their origin.
    ``ranges``: entity path -> the recorded (min, max) (``Recorder.ranges``; at the end of a
    run), which give every plot's legend a band of its own; without, only the quantities of a
    known range have one.
    """
    return _blueprint(robot_tabs(agents, focus, ranges), active_tab)


def team_blueprint(robots: list[tuple[list[AgentInfo], str | None]],
                   shared: list[tuple[str, str, int]] = (),
                   ranges: Ranges | None = None) -> rrb.Blueprint:
    """The blueprint of a recording of several robots: first the team view -- the whole field
    in 3D (not following anyone), every robot's log and game events, one plot per robot of
    its top agent's intention (its ``role`` where it has one, else all its top actuators) and
    the ``shared`` plots (``(path, title, series)``: the game state and score) -- then one tab
    per robot, named like it, holding that robot's own tabs (:func:`robot_tabs`, 3D following
    it).
    """
    plots = [Plot(path, name, n, "value") for path, name, n in shared]
    for agents, _ in robots:
        top = next((a for a in agents if a.depth == 0), None)
        if top is None:
            continue
        ents = top.entities("actuators")
        chosen = [e for e in ents if "role" in e.values] or ents
        plots += [Plot(e.path, f"{top.robot} {top.name} {' · '.join(e.values)}", len(e.cols),
                       e.family) for e in chosen]
    team = rrb.Horizontal(
        rrb.Vertical(_world(None, "field"), rrb.TextLogView(origin=LOG, name="log (all)"),
                     row_shares=[3, 1], name="field and log"),
        _grid(plots, "roles and game", ranges), column_shares=[1, 1], name="team view")
    tabs: list[rrb.Container] = [team]
    for agents, focus in robots:
        if agents:
            tabs.append(rrb.Tabs(*robot_tabs(agents, focus, ranges), name=str(agents[0].robot)))
    return _blueprint(tabs, 0)


def _children_in_layer(members: list[AgentInfo], agents: list[AgentInfo]) -> bool:
    paths = {m.path for m in members}
    return any(a.parent_path in paths and a.layer == members[0].layer for a in agents)


def tab_names(agents: list[AgentInfo]) -> list[str]:
    """The tab titles ``build_blueprint`` produces (tests, docs, the screenshot script)."""
    return [str(t.name) for t in robot_tabs(agents)]
