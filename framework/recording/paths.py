"""Entity path scheme and time conversion of the Rerun recording.

One scheme, used by the recorder, the blueprint and the tests, so a path is spelled once:

    agents/<root>/<child>/...     one entity subtree per agent, nested like the hierarchy
                                  (several robots: ``agents/<robot>/<root>/...``, and their
                                  ``hierarchy``, ``log`` and ``cost`` get a ``/<robot>`` level
                                  too, see :func:`robot_path`)
        .../sensors/<family>      the agent's sensor components of one quantity family
                                  (``angle``, ``distance``, ``flag``: families.py), one series each
        .../actuators/<family>    the agent's actuators after arbitration, likewise
        .../actuators_per_child/<family>  per-child actuators (a leg's joint targets)
        .../<kind>s/<value>       for a batched group (the joints): one value of the members
                                  under this parent, one series per member (``joints/pos_rad``)
        .../activation            every behavior's activation after inhibition
        .../activation_raw        every behavior's activation before inhibition (clamped)
    hierarchy                     GraphNodes/GraphEdges: agents and behaviors
    log                           TextLog: activation changes, falls, kicks, errors
    cost/<layer>                  wall time of one tick of the layer's agents, ms
    world/...                     the 3D world (see sim/rerun_world.py)

Why agents nest: the viewer's entity tree then reads like the agent hierarchy, and a series view
with origin ``agents/robot/left_leg`` shows exactly that leg. Why one entity per agent and kind
(not one per sensor): every logged row costs a 16-byte row id, a time and list offsets besides
its values, and every entity adds a chunk per flush, so one entity per sensor made the file
several times larger for the same values (measured: 30 MB per simulated minute at default detail
against about 5 with this scheme); the legend still names every series (``pos_rad``,
``accel_mps2[0]``), and the behaviors of one agent compete, so they belong in one plot anyway.
Series names: a scalar value keeps its name (with `` [unit]`` if the spec has a unit the name
does not carry), a value with fields gets ``name/field [unit]`` (``walk/forward [m/s]``), other
arrays ``name[i]``, per-child actuators ``name[child]``. Splitting an agent's values by family
adds a few entities per agent; the row layout and the tick path are unchanged (the families are
gathered from the block at flush time).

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


def agent_path(chain: Sequence[str], robot: str | None = None) -> str:
    """Entity path of an agent from its names root-first, e.g. ``agents/robot/left_leg``;
    of a robot of several, under its name (``agents/jupp_b/team/jupp``)."""
    return "/".join([AGENTS, *(part(n) for n in (chain if robot is None else (robot, *chain)))])


def robot_path(base: str, robot: str | None) -> str:
    """``log/jupp_b``: a per-robot part (hierarchy, log, cost) when several robots share one
    recording, so that two robots with the same agent names never write one entity; ``base``
    itself for a recording of one robot (the paths every single-robot tool knows)."""
    return base if robot is None else f"{base}/{part(robot)}"


def sensor_path(agent: str) -> str:
    return f"{agent}/sensors"


def actuator_path(agent: str) -> str:
    return f"{agent}/actuators"


def per_child_path(agent: str) -> str:
    """Per-child actuators apart, so a leg's plot shows its leg interface values alone."""
    return f"{agent}/actuators_per_child"


def family_path(base: str, family: str) -> str:
    """``agents/jupp/sensors/angle``: one entity per quantity family (``families.py``)."""
    return f"{base}/{part(family)}"


def group_value_path(parent: str, kind: str, value: str) -> str:
    """``agents/jupp/trunk/left_leg/joints/pos_rad``: one value of a batched group's members
    under one parent, a series per member (the joint tab compares joints, not values)."""
    return f"{parent}/{part(kind + 's')}/{part(value)}"


def activation_path(agent: str, *, raw: bool = False) -> str:
    return f"{agent}/activation_raw" if raw else f"{agent}/activation"


def cost_path(layer: str, robot: str | None = None) -> str:
    """``cost/body_part``: layer names with spaces become underscores (no escaping needed)."""
    return f"{robot_path(COST, robot)}/{part(layer.replace(' ', '_'))}"
