"""Helpers for the simulator tests: robot sections and worlds built from the robot files.

Tests change a parsed copy of a robot file (``raw_robot_file``) and build from it directly with
the pydantic models, so each test states its variation in a few lines; the YAML loader itself
is covered by the malformed-file tests and the CLI tests.
"""

from __future__ import annotations

import copy
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from sim.backend import MujocoBackend, MujocoWorld
from sim.model import build_world
from sim.schema import RobotSection
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection

ROOT = Path(__file__).resolve().parents[2]


@lru_cache(maxsize=4)
def _raw(name: str) -> dict[str, Any]:
    from framework.yamlio import load_yaml

    data, _ = load_yaml(ROOT / "robots" / name)  # resolves `extends:` (max.yaml)
    return data


def raw_robot_file(name: str = "jupp.yaml") -> dict[str, Any]:
    """A deep copy of a robot file's merged YAML (tests mutate it)."""
    return copy.deepcopy(_raw(name))


def robot_section(name: str = "jupp.yaml", raw: dict[str, Any] | None = None) -> RobotSection:
    raw = raw if raw is not None else raw_robot_file(name)
    return RobotSection.model_validate(raw["robot"])


def make_world(
    instances: list[dict[str, Any]] | None = None,
    robot: RobotSection | None = None,
    world: dict[str, Any] | None = None,
    physics: dict[str, Any] | None = None,
    seed: int = 0,
    ball: bool = True,
) -> tuple[MujocoWorld, list[MujocoBackend]]:
    """A world with the given robot instances (dicts of RobotInstance fields, unit strings)."""
    robot = robot or robot_section()
    raw = raw_robot_file()
    wdict = copy.deepcopy(raw["world"])
    wdict["robots"] = []
    if world:
        wdict.update(world)
    if not ball:
        wdict["ball"] = None
    ws = WorldSection.model_validate(wdict)
    ps = PhysicsSection.model_validate(physics or raw["run"]["physics"])
    insts = [RobotInstance.model_validate(i) for i in (instances or [{"name": "jupp"}])]
    built = build_world([(robot, i) for i in insts], ws, ps)
    w = MujocoWorld(built, seed=seed)
    return w, [MujocoBackend(w, i) for i in range(len(insts))]


def yaml_text(data: dict[str, Any]) -> str:
    return yaml.safe_dump(data, sort_keys=False)
