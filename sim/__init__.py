"""The simulated robot and world: MuJoCo model from robot files, servo and sensor models, field.

Importing ``sim`` (the framework does, through the ``jupp.plugins`` entry point) only registers
the schemas of the sections this package owns, ``robot``, ``world`` and ``run.physics``, and
the cross-section check :func:`sim.check.check_composition` (no MuJoCo) and the full build
:func:`sim.loader.full_build`, which ``jupp check`` runs once the checks pass, so that it
accepts only what ``jupp run`` builds. The simulator itself is imported
on first use: :func:`sim.loader.load_sim` builds a :class:`sim.physics.MujocoWorld` and one
:class:`sim.backend.MujocoBackend` per robot from a composition file.
"""

from __future__ import annotations

from typing import Any

from framework.registry import SECTIONS, register_build, register_check, register_section
from sim.check import check_composition
from sim.fault_schema import FaultsSection
from sim.schema import RobotSection
from sim.world_schema import PhysicsSection, WorldSection

_SECTIONS = (("robot", RobotSection), ("world", WorldSection), ("run.physics", PhysicsSection),
             ("faults", FaultsSection))
for _name, _model in _SECTIONS:
    if _name not in SECTIONS:
        register_section(_name, _model)
# cross-section validation (robot instances, rates, joint names): `jupp check` = `jupp run`
register_check(check_composition)


def build_composition(comp: Any) -> None:
    """`jupp check`'s full build (:func:`framework.registry.register_build`): everything
    `jupp run` builds, MuJoCo model and runtimes included (imported here, on use)."""
    from sim.loader import full_build

    full_build(comp)


register_build(build_composition)

__all__ = ["MujocoBackend", "MujocoWorld", "load_sim"]


def __getattr__(name: str) -> Any:  # lazy: keep `import sim` free of mujoco
    if name == "MujocoBackend":
        from sim.backend import MujocoBackend

        return MujocoBackend
    if name == "MujocoWorld":
        from sim.physics import MujocoWorld

        return MujocoWorld
    if name == "load_sim":
        from sim.loader import load_sim

        return load_sim
    raise AttributeError(name)
