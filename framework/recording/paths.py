"""Entity path scheme and time conversion of the Rerun recording.

One scheme, used by the recorder, the blueprint and the tests, so a path is spelled once:

    agents/<root>/<child>/...     one entity subtree per agent, nested like the hierarchy
        .../sensors/<name>        the agent's aggregated sensors (vector: one series each)
        .../actuators/<name>      the agent's actuators after arbitration
        .../activation            every behavior's activation after inhibition
        .../activation_raw        every behavior's activation before inhibition (clamped)
    hierarchy                     GraphNodes/GraphEdges: agents and behaviors
    log                           TextLog: activation changes, falls, kicks, errors
    cost/<layer>                  wall time of one tick of the layer's agents, ms
    world/...                     the 3D world (see sim/rerun_world.py)

Why agents nest: the viewer's entity tree then reads like the agent hierarchy, and a series view
with origin ``agents/robot/left_leg`` shows exactly that leg. Why activations are one entity per
agent with one series per behavior: the behaviors of one agent compete, so they belong in one plot.

Time: everything is on one timeline, ``sim_time`` (a duration). The scheduler's times are exact
``Fraction`` seconds; Rerun stores integer nanoseconds, so a time is rounded once, here, to the
nearest nanosecond (1/180 s -> 5_555_556 ns). Tests compare against the same conversion.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import rerun as rr

TIMELINE = "sim_time"
AGENTS = "agents"
HIERARCHY = "hierarchy"
LOG = "log"
COST = "cost"
WORLD = "world"


def t_ns(t_s: Fraction | float | int) -> int:
    """Simulated seconds -> integer nanoseconds on the ``sim_time`` timeline (round half up)."""
    if isinstance(t_s, Fraction):
        return int((t_s * 1_000_000_000 + Fraction(1, 2)) // 1)
    return round(float(t_s) * 1e9)


def part(name: str) -> str:
    """One path component, escaped (agent and behavior names may contain any character)."""
    return rr.escape_entity_path_part(str(name))


def agent_path(chain: Sequence[str]) -> str:
    """Entity path of an agent from its names root-first, e.g. ``agents/robot/left_leg``."""
    return "/".join([AGENTS, *(part(n) for n in chain)])


def sensor_path(agent: str, name: str) -> str:
    return f"{agent}/sensors/{part(name)}"


def actuator_path(agent: str, name: str) -> str:
    return f"{agent}/actuators/{part(name)}"


def activation_path(agent: str, *, raw: bool = False) -> str:
    return f"{agent}/activation_raw" if raw else f"{agent}/activation"


def cost_path(layer: str) -> str:
    return f"{COST}/{part(layer)}"
