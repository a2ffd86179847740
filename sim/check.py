"""Build-time validation of a simulated composition, without MuJoCo: what ``jupp run`` rejects,
``jupp check`` reports too.

The section schemas (:mod:`sim.schema`, :mod:`sim.world_schema`) check each section on its own.
What needs several sections at once is checked here, on the loaded composition:

- the robot instances of ``world.robots``: unique names, robot files that exist and have a
  ``robot:`` section;
- the physics rate against every servo's control rate (the servo loop runs in whole physics
  steps) and against every sensor rate and agent rate (the simulation produces no new values
  faster than it steps, and a 1 GHz agent would only stall the run);
- sensor periods in whole physics steps too (a rate that does not divide the physics rate is
  refused with the nearest one that does, not rounded in silence), and one common cycle of all
  servo and sensor periods short enough for the world to tabulate;
- the ``joint:`` of every joint agent against the joints of the robot it drives, with the
  closest name as a suggestion, and no joint driven by two joint agents;
- one root under ``agents:`` (a robot has one hierarchy; world agents and other robots have
  their own places);
- the robots of a team score in the goal their team attacks (``world.teams``,
  :func:`sim.world_teams.attack_side_problems`).

(``run.seed`` >= 0, which numpy's generators need, is the framework's ``run`` schema; a
negative ``--seed`` is refused by :func:`sim.loader.load_sim`.)

:func:`check_composition` returns the issues (file, line, key path from the composition's
source map) and is registered as a composition check (``framework.register_check``) by
:mod:`sim`: ``jupp check`` runs it after its robot-less build, and :func:`sim.loader.load_sim`
runs every registered check before building anything, so both commands report the same
problems the same way. It imports no MuJoCo: ``jupp check`` stays fast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from framework.composition import Composition, load_composition
from framework.errors import ConfigError, Issue, KeyPath, closest, describe
from framework.yamlio import file_problem
from sim.schema import RobotSection, joint_order
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection
from sim.world_teams import attack_side_problems

#: the longest cycle of servo and sensor periods (physics steps) the MuJoCo world tabulates
#: (sim.physics.MujocoWorld refuses a longer one)
MAX_EVENT_CYCLE = 1 << 16


@dataclass
class Instance:
    """One robot of the world: its robot section, its instance entry and the composition the
    section came from (for file and line of problems in that file)."""

    section: RobotSection
    inst: RobotInstance
    source: Composition


def sim_sections_present(comp: Composition) -> bool:
    """True when the composition describes a simulated world (a robot, world or physics)."""
    return any(comp.section(n) is not None for n in ("robot", "world", "run.physics"))


def instances(comp: Composition, issues: list[Issue]) -> list[Instance]:
    """The robot instances of a composition's world; problems are appended to ``issues``."""
    world: WorldSection = comp.section("world") or WorldSection()
    own: RobotSection | None = comp.section("robot")
    entries = world.robots or ([RobotInstance(name=own.name)] if own is not None else [])
    out: list[Instance] = []
    cache: dict[Path, Composition | None] = {}
    first_of: dict[str, int] = {}
    for i, inst in enumerate(entries):
        if world.robots:
            if inst.name in first_of:
                issues.append(comp.source.issue(
                    ("world", "robots", i, "name"),
                    f"a robot name no other robot has (world.robots[{first_of[inst.name]}] is "
                    f"already {inst.name!r})", repr(inst.name)))
            first_of.setdefault(inst.name, i)
        if inst.file is None:
            if own is None:
                issues.append(comp.source.issue(
                    ("world", "robots", i, "file"),
                    "a robot file (this composition has no robot: section)", "nothing"))
                continue
            out.append(Instance(own, inst, comp))
            continue
        raw_path = Path(comp.path).parent / inst.file
        problem = file_problem(raw_path)  # before resolve(): a NUL byte cannot be resolved
        if problem is not None:
            issues.append(comp.source.issue(
                ("world", "robots", i, "file"), "an existing robot file"
                if problem[1] == "no such file" else problem[0].replace("YAML", "robot"),
                f"{raw_path!s}".encode("unicode_escape").decode("ascii")
                + ("" if problem[1] == "no such file" else f": {problem[1]}")))
            continue
        path = raw_path.resolve()
        if path not in cache:
            cache[path] = None
            if not path.is_file():
                issues.append(comp.source.issue(
                    ("world", "robots", i, "file"), "an existing robot file", str(path)))
            else:
                try:
                    other = load_composition(path)
                except ConfigError as exc:
                    issues.extend(exc.issues)
                else:
                    if other.section("robot") is None:
                        issues.append(comp.source.issue(
                            ("world", "robots", i, "file"), "a file with a robot: section",
                            str(path)))
                    else:
                        cache[path] = other
        other = cache[path]
        if other is not None:
            out.append(Instance(other.section("robot"), inst, other))
    return out


def check_composition(comp: Composition) -> list[Issue]:
    """Every cross-section problem of a simulated composition; empty when it is valid (or when
    it has no robot/world at all: a framework-only composition is not sim's to judge)."""
    if not sim_sections_present(comp):
        return []
    issues: list[Issue] = []
    robots = instances(comp, issues)
    physics: PhysicsSection = comp.section("run.physics") or PhysicsSection()
    _check_rates(comp, robots, physics, issues)
    _check_agents(comp, robots, physics, issues)
    _check_push_targets(comp, robots, issues)
    _check_faults(comp, robots, issues)
    world = comp.section("world")
    if world is not None and world.teams:
        issues += [comp.source.issue(("world", *loc), expected, found)
                   for loc, expected, found in attack_side_problems(world.teams, robots)]
    return issues


def _check_faults(comp: Composition, robots: list[Instance], issues: list[Issue]) -> None:
    """A fault (``faults:``, sim/fault_schema.py) names a robot of the world and one of its
    joints: the simulator would otherwise fail when it arms the fault."""
    faults = comp.section("faults")
    if faults is None or not robots:
        return
    names = [r.inst.name for r in robots]
    for fname, sp in faults.root.items():
        r = robots[0]
        if sp.robot is not None:
            if sp.robot not in names:
                issues.append(comp.source.issue(
                    ("faults", fname, "robot"), "a robot of the world (" + ", ".join(names)
                    + ")", repr(sp.robot), suggestion=closest(sp.robot, names)))
                continue
            r = robots[names.index(sp.robot)]
        joints = joint_order(r.section)
        for key in ("servo", "joint"):
            j = getattr(sp, key)
            if j is not None and j not in joints:
                issues.append(comp.source.issue(
                    ("faults", fname, key), f"a joint of robot {r.inst.name!r}", repr(j),
                    suggestion=closest(j, joints)))


def _check_push_targets(comp: Composition, robots: list[Instance], issues: list[Issue]) -> None:
    """A world agent's push (``params.pushes`` rows ``[t, fx, fy, fz, duration, robot]``, the
    format of behaviors/world/scenario.py) names a robot of this world: the world backend addresses
    robots by instance name, and a typo would otherwise fail only when the push is due."""
    names = [r.inst.name for r in robots]
    for _name, decl, path in _agent_nodes(comp.world_agents, ("world_agents",)):
        pushes = decl.params.get("pushes")
        if not isinstance(pushes, list):
            continue
        for i, row in enumerate(pushes):
            if isinstance(row, list | tuple) and len(row) == 6 and isinstance(row[5], str) \
                    and row[5] not in names:
                issues.append(comp.source.issue(
                    (*path, "params", "pushes", i, 5), "a robot of world.robots ("
                    + ", ".join(names) + ")", repr(row[5]), suggestion=closest(row[5], names)))


def raw_value(comp: Composition, path: KeyPath) -> Any:
    """The value at ``path`` as written in the (merged) YAML, or None."""
    node: Any = comp.data
    for key in path:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return None
    return node


def _written(comp: Composition, path: KeyPath, si: float, unit: str) -> str:
    raw = raw_value(comp, path)
    return raw if isinstance(raw, str) else f"{si:g} {unit}"


def _check_rates(comp: Composition, robots: list[Instance], physics: PhysicsSection,
                 issues: list[Issue]) -> None:
    """Servo control periods and sensor periods are whole physics steps (a sensor samples at
    most once per step), and their common cycle is one the world can tabulate."""
    rate_path = ("run", "physics", "rate")
    rate_mark = comp.source.mark(rate_path)
    rate_text = _written(comp, rate_path, physics.rate, "Hz")
    seen: set[int] = set()
    for r in robots:
        if id(r.section) in seen:
            continue
        seen.add(id(r.section))
        src, sec = r.source, r.section
        off: list[str] = []  # servo types, sensors whose period is not whole physics steps
        for name, st in sec.servo_types.items():
            steps = physics.rate / st.control_rate
            if abs(steps - round(steps)) < 1e-9 and steps >= 1:
                continue
            servo_path = ("robot", "servo_types", name, "control_rate")
            servo_text = _written(src, servo_path, st.control_rate, "Hz")
            servo_mark = src.source.mark(servo_path)
            # blame the value the user's own file wrote: that is the one they just changed
            if (rate_mark is not None and rate_mark.file == comp.source.default_file
                    and (servo_mark is None or servo_mark.file != rate_mark.file)):
                off.append(f"{name} {servo_text}")
            else:
                issues.append(src.source.issue(
                    servo_path, f"a control rate that divides run.physics.rate ({rate_text}) "
                    "into whole physics steps", servo_text))
        periods = [round(physics.rate / st.control_rate) or 1
                   for st in sec.servo_types.values()]
        for key in ("joints", "accelerometer", "gyro", "compass", "camera"):
            rate = getattr(sec.sensors, key).rate
            path = ("robot", "sensors", key, "rate")
            if rate > physics.rate * (1 + 1e-12):
                issues.append(src.source.issue(
                    path, f"a sample rate at most run.physics.rate ({rate_text}): the "
                    "simulation makes no new sensor values faster",
                    _written(src, path, rate, "Hz")))
                continue
            steps = physics.rate / rate
            if abs(steps - round(steps)) > 1e-6 * steps:
                # sampled in whole physics steps: say what it would become, not round it quietly
                text = _written(src, path, rate, "Hz")
                mark = src.source.mark(path)
                if (rate_mark is not None and rate_mark.file == comp.source.default_file
                        and (mark is None or mark.file != rate_mark.file)):
                    off.append(f"sensors.{key} {text}")
                    continue
                near = physics.rate / max(1, round(steps))
                issues.append(src.source.issue(
                    path, f"a sample rate that divides run.physics.rate ({rate_text}) into "
                    f"whole physics steps (the nearest is {near:.6g} Hz, every "
                    f"{max(1, round(steps))} steps)", text))
                continue
            periods.append(round(steps))
        if off:
            issues.append(comp.source.issue(
                rate_path, "a physics rate that is a whole multiple of every servo's control "
                f"rate and every sensor's sample rate ({', '.join(off)})", rate_text))
        cycle = math.lcm(*periods) if periods else 1
        if cycle > MAX_EVENT_CYCLE:
            issues.append(src.source.issue(
                ("robot", "sensors"), f"servo and sensor periods whose common cycle is at most "
                f"{MAX_EVENT_CYCLE} physics steps (the simulation tabulates one cycle)",
                f"periods {sorted(set(periods))} steps, repeating every {cycle} steps"))


def _agent_nodes(agents: dict[str, Any], path: KeyPath = ("agents",)):
    """(name, declaration, key path) of every enabled agent, depth first in YAML order."""
    for name, decl in agents.items():
        if not decl.enabled:
            continue
        p = (*path, name)
        yield name, decl, p
        yield from _agent_nodes(decl.children, (*p, "children"))


def agent_paths(comp: Composition) -> dict[str, KeyPath]:
    """Agent name -> key path of its declaration (names are unique in the whole tree)."""
    return {name: p for name, _d, p in _agent_nodes(comp.agents)}


def _check_agents(comp: Composition, robots: list[Instance], physics: PhysicsSection,
                  issues: list[Issue]) -> None:
    """Agent rates at most the physics rate; joint agents name joints of their robot."""
    own = next((r.section for r in robots if r.source is comp), None)
    joints = joint_order(own) if own is not None else None
    rate_text = _written(comp, ("run", "physics", "rate"), physics.rate, "Hz")
    limit = Fraction(physics.rate).limit_denominator(10**6)
    nodes = [*_agent_nodes(comp.agents),
             *_agent_nodes(comp.world_agents, ("world_agents",))]  # stepped with the physics too
    roots = [n for n, d in comp.agents.items() if d.enabled]
    if own is not None and len(roots) > 1:
        issues.append(comp.source.issue(
            ("agents", roots[1]), f"one root agent under agents: (the robot {own.name!r}; "
            f"{roots[0]!r} is it)", f"another root {roots[1]!r}",
            note="a robot has one hierarchy; agents of the world (a referee) go under "
            "world_agents:, other robots are world.robots entries with their own files"))
    driven: dict[str, KeyPath] = {}
    for _name, decl, path in nodes:
        if decl.kind == "joint" and joints is not None and path[0] == "agents":
            joint = decl.params.get("joint")
            if isinstance(joint, str) and joint in joints:
                if joint in driven:
                    issues.append(comp.source.issue(
                        (*path, "params", "joint"), "a joint no other joint agent drives "
                        f"({'.'.join(map(str, driven[joint]))} drives {joint!r})",
                        repr(joint)))
                driven.setdefault(joint, path)
        rate = (Fraction(str(decl.rate_hz)) if decl.rate_hz is not None
                else 1 / Fraction(str(decl.period_s)))
        if rate > limit:
            key = "rate_hz" if decl.rate_hz is not None else "period_s"
            raw = raw_value(comp, (*path, key))
            issues.append(comp.source.issue(
                (*path, key), f"a tick rate at most run.physics.rate ({rate_text}): the "
                "simulation steps no faster", describe(raw) if raw is not None else f"{rate} Hz"))
        if decl.kind == "joint" and joints is not None:
            joint = decl.params.get("joint")
            if isinstance(joint, str) and joint not in joints:
                best = closest(joint, joints)
                listing = "" if best else f" ({', '.join(joints)})"
                issues.append(comp.source.issue(
                    (*path, "params", "joint"),
                    f"a joint of robot {own.name!r}{listing}",  # type: ignore[union-attr]
                    repr(joint), suggestion=best))
