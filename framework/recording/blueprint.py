"""The default Rerun blueprint: the recording opens ready to read.

Layout (built from the ``AgentInfo`` list, so any agent tree gets it without robot code):

    Tabs
      overview   | 3D world + text log | hierarchy graph + per-layer tick cost         |
      robot      | 3D world + text log | one column of series per robot-layer agent     |
      body part  | 3D world + text log | one column per body-part agent (per leg: gait  |
                 |                     | phase and leg interface values side by side)   |
      joint      | 3D world + text log | a grid, one cell per joint agent               |

Every layer tab has its own 3D view beside its series, as the issue asks ("each with its series
beside the 3D view"): a Rerun view lives in one container, so each tab gets its own instance of
the same world view. An agent's column stacks three plots: its sensors, its actuators, and its
behaviors' activations (after inhibition, with the raw activation before inhibition in a second
plot when the agent has more than one behavior, since only then can inhibition change anything).
Per-behavior values a behavior publishes (for the gait: its phase) are the agent's sensors or
actuators, so they land in the same leg column as the leg interface values.

Layers with many agents (19 joints) get a grid of one compact plot per agent (sensors and
actuators together) instead of columns, so the tab stays legible.
"""

from __future__ import annotations

import rerun.blueprint as rrb

from framework.recording.layout import AgentInfo, layers
from framework.recording.paths import COST, HIERARCHY, LOG, WORLD

# Above this many agents a layer is drawn as a compact grid (chosen: five body parts fit as
# columns on a laptop screen; 19 joints do not).
_MAX_COLUMNS = 6


def _world(name: str = "3D world") -> rrb.Spatial3DView:
    return rrb.Spatial3DView(origin=WORLD, name=name)


def _left(name: str) -> rrb.Vertical:
    return rrb.Vertical(_world(), rrb.TextLogView(origin=LOG, name="log"), row_shares=[3, 1],
                        name=name)


def _agent_column(a: AgentInfo) -> rrb.Vertical:
    views: list[rrb.View] = []
    if a.sensors:
        views.append(rrb.TimeSeriesView(origin=f"{a.path}/sensors", name=f"{a.name}: sensors"))
    if a.actuators:
        views.append(
            rrb.TimeSeriesView(origin=f"{a.path}/actuators", name=f"{a.name}: actuators")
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
        contents=["$origin/sensors/**", "$origin/actuators/**", "$origin/activation"],
        name=a.name,
    )


def _layer_tab(name: str, agents: list[AgentInfo]) -> rrb.Horizontal:
    if len(agents) > _MAX_COLUMNS:
        series: rrb.Container = rrb.Grid(*[_agent_cell(a) for a in agents], name="agents")
    else:
        series = rrb.Horizontal(*[_agent_column(a) for a in agents], name="agents")
    return rrb.Horizontal(_left(name), series, column_shares=[2, 3], name=name)


def overview_tab() -> rrb.Horizontal:
    right = rrb.Vertical(
        rrb.GraphView(origin=HIERARCHY, name="agent hierarchy (active behaviors lit)"),
        rrb.TimeSeriesView(origin=COST, name="tick cost per layer (wall ms)"),
        row_shares=[2, 1],
    )
    return rrb.Horizontal(_left("overview"), right, column_shares=[1, 1], name="overview")


def build_blueprint(agents: list[AgentInfo]) -> rrb.Blueprint:
    """The blueprint for a recording of ``agents``: overview tab, then one tab per layer."""
    tabs = [overview_tab()]
    tabs += [_layer_tab(name, members) for name, members in layers(agents).items()]
    return rrb.Blueprint(
        rrb.Tabs(*tabs, active_tab=0),
        rrb.TimePanel(state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )


def tab_names(agents: list[AgentInfo]) -> list[str]:
    """The tab titles ``build_blueprint`` produces (tests and docs use it)."""
    return ["overview", *layers(agents)]
