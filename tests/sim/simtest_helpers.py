"""Helpers for the simulator tests: robot sections and worlds built without the YAML loader."""

from __future__ import annotations

import copy
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from sim.schema import RobotSection

ROOT = Path(__file__).resolve().parents[2]


@lru_cache(maxsize=4)
def _raw(name: str) -> dict[str, Any]:
    return yaml.safe_load((ROOT / "robots" / name).read_text())


def raw_robot_file(name: str = "jupp.yaml") -> dict[str, Any]:
    """A deep copy of a robot file's parsed YAML (tests mutate it)."""
    return copy.deepcopy(_raw(name))


def robot_section(name: str = "jupp.yaml") -> RobotSection:
    return RobotSection.model_validate(raw_robot_file(name)["robot"])
