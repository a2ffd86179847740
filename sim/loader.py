"""From a composition file to a running simulated world: ``load_sim(path, seed)``.

The composition's ``robot:`` section is the robot of the default instance; ``world.robots``
lists the instances in the world (each may name another robot ``file:``, relative to the
composition; that file's ``robot:`` section is used). With no ``world.robots`` the world holds
one robot, named after ``robot.name``, at the centre spot. ``run.physics`` sets the physics step.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from framework.build import run_checks
from framework.composition import Composition, load_composition
from framework.errors import ConfigError, Issue
from sim.backend import MujocoBackend
from sim.check import instances
from sim.model import BuiltWorld, ModelError, build_world
from sim.physics import MujocoWorld
from sim.schema import RobotSection
from sim.team_network import GameChannel, attach_team_networks
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection


@dataclass
class Sim:
    """A loaded simulation: the composition, the shared world and one backend per robot."""

    composition: Composition
    built: BuiltWorld
    world: MujocoWorld
    backends: list[MujocoBackend]
    game: GameChannel | None = None  # the game controller's broadcast to the team robots

    def backend(self, name: str | int = 0) -> MujocoBackend:
        if isinstance(name, int):
            return self.backends[name]
        for b in self.backends:
            if b.layout.instance == name:
                return b
        raise KeyError(f"no robot {name!r}; robots: {[b.layout.instance for b in self.backends]}")


def robot_instances(comp: Composition) -> list[tuple[RobotSection, RobotInstance]]:
    """The (robot section, instance) pairs of a composition's world (ConfigError if invalid)."""
    issues: list[Issue] = []
    out = instances(comp, issues)
    if issues:
        raise ConfigError(issues)
    return [(r.section, r.inst) for r in out]


def build_from_composition(comp: Composition) -> BuiltWorld:
    """Validate across sections (:mod:`sim.check`) and compile the world; ConfigError if the
    composition is invalid or has no robot."""
    run_checks(comp)  # every registered composition check, sim.check's among them
    issues: list[Issue] = []
    if not instances(comp, issues):
        issues.append(comp.source.issue(
            (), "a robot: section (a robot file, or a composition extending one, e.g. "
            "`extends: ../robots/jupp.yaml`) or world.robots entries with robot files",
            "no robot" if comp.data else "an empty file"))
    if issues:
        raise ConfigError(issues)
    world: WorldSection = comp.section("world") or WorldSection()
    physics: PhysicsSection = comp.section("run.physics") or PhysicsSection()
    robots = robot_instances(comp)
    try:
        return build_world(robots, world, physics)
    except ModelError as exc:
        raise ConfigError([comp.source.issue(exc.path, "a model consistent with the robot file",
                                             str(exc))]) from exc


def load_sim(path: str | Path, seed: int | None = None, truth_contacts: bool = True,
             composition: Composition | None = None) -> Sim:
    """Load, validate and build: the world at t = 0 and a backend per robot.

    ``seed`` (None: ``run.seed``) must be >= 0; a negative one is reported as a command-line
    problem, since the composition's own seed is checked with the file. ``composition``: the
    already loaded composition of ``path`` (it is not loaded again)."""
    if seed is not None and seed < 0:
        raise ConfigError([Issue(("--seed",), "a non-negative integer (numpy seeds take no "
                                 "sign)", str(seed), file="command line")])
    comp = load_composition(path) if composition is None else composition
    built = build_from_composition(comp)
    world = MujocoWorld(built, seed=comp.run.seed if seed is None else seed)
    faults = comp.section("faults")
    if faults is not None and faults.root:
        world.set_faults(faults.root)
    backends = [MujocoBackend(world, i, truth_contacts=truth_contacts)
                for i in range(len(built.robots))]
    game = attach_team_networks(comp.section("world") or WorldSection(), backends)
    for b in backends:
        b.read()
    return Sim(composition=comp, built=built, world=world, backends=backends, game=game)


def full_build(comp: Composition) -> None:
    """Build what ``jupp run`` builds for ``comp`` (world, backends, every runtime with its
    ``setup()``) and discard it; ConfigError for what fails, "no robot" included, for every
    composition ``jupp run`` is meant for (:func:`runs_in_sim`)."""
    from sim.session import Session

    if runs_in_sim(comp):
        Session(comp.path, composition=comp)


#: packages whose agent kinds drive the simulated robot and world (the project's own plugins)
ROBOT_PACKAGES = ("agents", "behaviors", "sim")


def runs_in_sim(comp: Composition) -> bool:
    """True for a composition that only the simulator runs: it has a robot, world or physics
    section, or no agents at all (nothing but ``jupp run`` could take it), or an agent of a
    kind from :data:`ROBOT_PACKAGES`. A framework-only composition (agents of other kinds, on a
    backend of its own) is not the simulator's to build."""
    from framework import registry
    from sim.check import sim_sections_present

    if sim_sections_present(comp) or not (comp.agents or comp.world_agents):
        return True
    stack = [*comp.agents.values(), *comp.world_agents.values()]
    while stack:
        decl = stack.pop()
        if decl.kind in registry.AGENT_KINDS:
            module = getattr(registry.AGENT_KINDS.get(decl.kind), "__module__", "")
            if module.split(".")[0] in ROBOT_PACKAGES:
                return True
        stack += decl.children.values()
    return False
