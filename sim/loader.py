"""From a composition file to a running simulated world: ``load_sim(path, seed)``.

The composition's ``robot:`` section is the robot of the default instance; ``world.robots``
lists the instances in the world (each may name another robot ``file:``, relative to the
composition; that file's ``robot:`` section is used). With no ``world.robots`` the world holds
one robot, named after ``robot.name``, at the centre spot. ``run.physics`` sets the physics step.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from framework.composition import Composition, load_composition
from framework.errors import ConfigError
from sim.backend import MujocoBackend, MujocoWorld
from sim.model import BuiltWorld, ModelError, build_world
from sim.schema import RobotSection
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection


@dataclass
class Sim:
    """A loaded simulation: the composition, the shared world and one backend per robot."""

    composition: Composition
    built: BuiltWorld
    world: MujocoWorld
    backends: list[MujocoBackend]

    def backend(self, name: str | int = 0) -> MujocoBackend:
        if isinstance(name, int):
            return self.backends[name]
        for b in self.backends:
            if b.layout.instance == name:
                return b
        raise KeyError(f"no robot {name!r}; robots: {[b.layout.instance for b in self.backends]}")


def robot_instances(comp: Composition) -> list[tuple[RobotSection, RobotInstance]]:
    """The (robot section, instance) pairs of a composition's world."""
    world: WorldSection = comp.section("world") or WorldSection()
    own: RobotSection | None = comp.section("robot")
    instances = world.robots or (
        [RobotInstance(name=own.name)] if own is not None else []
    )
    out = []
    cache: dict[Path, RobotSection] = {}
    for i, inst in enumerate(instances):
        if inst.file is None:
            if own is None:
                raise ConfigError([comp.source.issue(
                    ("world", "robots", i, "file"),
                    "a robot file (this composition has no robot: section)", "nothing")])
            out.append((own, inst))
            continue
        path = (Path(comp.path).parent / inst.file).resolve()
        if path not in cache:
            if not path.exists():
                raise ConfigError([comp.source.issue(
                    ("world", "robots", i, "file"), "an existing robot file", str(path))])
            other = load_composition(path)
            sec = other.section("robot")
            if sec is None:
                raise ConfigError([comp.source.issue(
                    ("world", "robots", i, "file"), "a file with a robot: section", str(path))])
            cache[path] = sec
        out.append((cache[path], inst))
    return out


def _check_rates(comp: Composition, robots, physics: PhysicsSection) -> None:
    """Every servo's control period must be whole physics steps (the servo loop is discrete)."""
    issues = []
    seen = set()
    for section, _inst in robots:
        for name, st in section.servo_types.items():
            steps = physics.rate / st.control_rate
            if (id(section), name) in seen or (abs(steps - round(steps)) < 1e-9 and steps >= 1):
                continue
            seen.add((id(section), name))
            issues.append(comp.source.issue(
                ("robot", "servo_types", name, "control_rate"),
                f"a control rate that divides run.physics.rate ({physics.rate:g} Hz) into whole "
                "physics steps", f"{st.control_rate:g} Hz"))
    if issues:
        raise ConfigError(issues)


def build_from_composition(comp: Composition) -> BuiltWorld:
    world: WorldSection = comp.section("world") or WorldSection()
    physics: PhysicsSection = comp.section("run.physics") or PhysicsSection()
    robots = robot_instances(comp)
    _check_rates(comp, robots, physics)
    try:
        return build_world(robots, world, physics)
    except ModelError as exc:
        raise ConfigError([comp.source.issue(exc.path, "a model consistent with the robot file",
                                             str(exc))]) from exc


def load_sim(path: str | Path, seed: int | None = None, truth_contacts: bool = True) -> Sim:
    """Load, validate and build: the world at t = 0 and a backend per robot."""
    comp = load_composition(path)
    built = build_from_composition(comp)
    world = MujocoWorld(built, seed=comp.run.seed if seed is None else seed)
    backends = [MujocoBackend(world, i, truth_contacts=truth_contacts)
                for i in range(len(built.robots))]
    for b in backends:
        b.read()
    return Sim(composition=comp, built=built, world=world, backends=backends)
