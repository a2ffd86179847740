"""Gait constants from a robot file (used by ``jupp plot gait`` and the walk benchmark).

The constants live in the robot file as the ``params:`` of the gait behavior; this module finds
them without running a composition, so the plots show the same numbers the robot walks with.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from behaviors.gait_equations import GaitConstants


def _find_gait_params(node: Any) -> dict | None:
    if isinstance(node, dict):
        if any(node.get(k) == "gait" for k in ("behavior", "type", "kind")) and isinstance(
            node.get("params"), dict
        ):
            return node["params"]
        for value in node.values():
            found = _find_gait_params(value)
            if found is not None:
                return found
    elif isinstance(node, list):
        for value in node:
            found = _find_gait_params(value)
            if found is not None:
                return found
    return None


def gait_constants_from_file(path: Path) -> GaitConstants:
    """GaitConstants with the gait params of ``path`` applied (FileNotFoundError if absent)."""
    text = Path(path).read_text()
    params = _find_gait_params(yaml.safe_load(text)) or {}
    known = set(GaitConstants.names())
    return GaitConstants(**{k: float(v) for k, v in params.items() if k in known})
