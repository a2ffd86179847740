"""The default Rerun blueprint: the recording opens ready to read.

Layout (built from the ``AgentInfo`` list, so any agent tree gets it without robot code):

    Tabs
      overview   | 3D world + text log | hierarchy graph + per-layer tick cost         |
      robot      | 3D world + text log | one column of series per robot-layer agent,    |
                 |                     | the hierarchy graph below them                 |
      body part  | 3D world + text log | one column per body-part agent (per leg: gait  |
                 |                     | phase and leg interface values side by side)   |
      joint      | 3D world + text log | a grid, one cell per joint agent               |

Every layer tab has its own 3D view beside its series, as the issue asks ("each with its series
beside the 3D view"): a Rerun view lives in one container, so each tab gets its own instance of
the same world view. An agent's column stacks its plots: its sensors, its actuators (per-child
actuators apart), and its behaviors' activations (after inhibition, with the raw activation
before inhibition in a second plot when the agent has more than one behavior, since only then can
inhibition change anything). When an agent's parent is in the same layer (Jupp's legs and arms
under the trunk), the parent's sensors head the column: the state the body part is configured
from. So each leg's column shows the gait phase (the trunk's central clock ``phi_trunk``, and the
leg's own phase if the leg kind exposes one as a sensor) beside that leg's interface values
(``leg_command``): grouped per leg, without robot-specific code.

Layers with many agents (19 joints) get a grid of one compact plot per agent (sensors and
actuators together) instead of columns, so the tab stays legible.
"""

from __future__ import annotations

import rerun.blueprint as rrb

from framework.recording.layout import LAYER_NAMES, AgentInfo, layers
from framework.recording.paths import COST, HIERARCHY, LOG, WORLD

# Above this many agents a layer is drawn as a compact grid (chosen: five body parts fit as
# columns on a laptop screen; 19 joints do not).
_MAX_COLUMNS = 6
# Where the 3D eye starts when it follows a robot (chosen: 1.5 m behind-left, 1 m up, so a
# 60 cm robot fills about a third of the view).
_FOCUS_EYE_M = [-1.2, 1.2, 1.0]


def _world(focus: str | None, name: str = "3D world") -> rrb.Spatial3DView:
    if focus is None:
        return rrb.Spatial3DView(origin=WORLD, name=name)
    # follow the robot: a small robot on a whole field is a few pixels from the default eye
    eye = rrb.EyeControls3D(
        kind=rrb.Eye3DKind.Orbital, tracking_entity=focus,
        position=_FOCUS_EYE_M, look_target=[0.0, 0.0, 0.0], eye_up=[0.0, 0.0, 1.0],
    )
    return rrb.Spatial3DView(origin=WORLD, name=name, eye_controls=eye)


def _left(name: str, focus: str | None) -> rrb.Vertical:
    return rrb.Vertical(_world(focus), rrb.TextLogView(origin=LOG, name="log"),
                        row_shares=[3, 1], name=name)


def _agent_column(a: AgentInfo, context: AgentInfo | None = None) -> rrb.Vertical:
    views: list[rrb.View] = []
    if context is not None:
        # the parent body part's sensors on top: the state this body part is configured from
        # (for a leg under Jupp's trunk: the gait's central clock and velocity)
        views.append(
            rrb.TimeSeriesView(origin=context.sensor_path, name=f"{a.name}: {context.name} sensors")
        )
    if a.sensors:
        views.append(rrb.TimeSeriesView(origin=a.sensor_path, name=f"{a.name}: sensors"))
    if a.own_actuators():
        views.append(
            rrb.TimeSeriesView(origin=a.actuator_path, name=f"{a.name}: actuators")
        )
    if a.per_child_actuators():
        views.append(
            rrb.TimeSeriesView(origin=a.per_child_path, name=f"{a.name}: to its children")
        )
    if a.behaviors:
        views.append(
            rrb.TimeSeriesView(
                origin=a.activation_path(), contents="$origin",
                name=f"{a.name}: activation (after inhibition)",
            )
        )
        if len(a.behaviors) > 1:
            views.append(
                rrb.TimeSeriesView(
                    origin=a.activation_path(raw=True), contents="$origin",
                    name=f"{a.name}: activation before inhibition",
                )
            )
    return rrb.Vertical(*views, name=a.name)


def _agent_cell(a: AgentInfo) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(
        origin=a.path,
        contents=["$origin/sensors", "$origin/actuators", "$origin/activation"],
        name=a.name,
        # a legend would cover a grid cell; the series names show on hover
        plot_legend=rrb.PlotLegend(visible=False),
    )


def _layer_tab(name: str, agents: list[AgentInfo], focus: str | None) -> rrb.Horizontal:
    if len(agents) > _MAX_COLUMNS:
        series: rrb.Container = rrb.Grid(*[_agent_cell(a) for a in agents], name="agents")
    else:
        by_path = {a.path: a for a in agents}
        columns = []
        for a in agents:
            parent = by_path.get(a.parent_path or "")
            context = parent if parent is not None and parent.sensors else None
            columns.append(_agent_column(a, context))
        series = rrb.Horizontal(*columns, name="agents")
    if name == LAYER_NAMES[0]:
        # the robot layer decides: its behaviors are easiest to follow with the graph beside
        series = rrb.Vertical(
            series, rrb.GraphView(origin=HIERARCHY, name="agent hierarchy"), row_shares=[2, 1]
        )
    return rrb.Horizontal(_left(name, focus), series, column_shares=[2, 3], name=name)


def overview_tab(focus: str | None = None) -> rrb.Horizontal:
    right = rrb.Vertical(
        rrb.GraphView(origin=HIERARCHY, name="agent hierarchy (active behaviors lit)"),
        rrb.TimeSeriesView(origin=COST, name="tick cost per layer (wall ms)"),
        row_shares=[2, 1],
    )
    return rrb.Horizontal(_left("overview", focus), right, column_shares=[1, 1],
                          name="overview")


def build_blueprint(
    agents: list[AgentInfo], *, focus: str | None = None, active_tab: int | str = 0
) -> rrb.Blueprint:
    """The blueprint for a recording of ``agents``: overview tab, then one tab per layer.

    ``focus``: an entity the 3D views follow (the world logger's robot root body), if any.
    """
    tabs = [overview_tab(focus)]
    tabs += [_layer_tab(name, members, focus) for name, members in layers(agents).items()]
    return rrb.Blueprint(
        rrb.Tabs(*tabs, active_tab=active_tab),
        rrb.TimePanel(state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )


def tab_names(agents: list[AgentInfo]) -> list[str]:
    """The tab titles ``build_blueprint`` produces (tests and docs use it)."""
    return ["overview", *layers(agents)]
