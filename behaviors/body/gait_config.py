"""Gait constants of a robot file without running it (``jupp plot gait``, the walk benchmark).

The constants live in the robot file as the ``params:`` of the behavior of type ``gait``
(files that ``extends:`` another are merged first, by the framework's loader); l of eq (3)
defaults to the file's ``robot.leg_length``. The plots thereby show the numbers the robot walks
with.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from behaviors.body.gait_engine import RampLimits
from behaviors.body.gait_equations import GaitConstants


def find_gait_params(agents: dict[str, Any]) -> dict[str, Any] | None:
    """The ``params`` of the first behavior of type ``gait`` in an ``agents:`` tree."""
    for decl in agents.values():
        if not isinstance(decl, dict):
            continue
        for b in (decl.get("behaviors") or {}).values():
            if isinstance(b, dict) and b.get("type") == "gait":
                return dict(b.get("params") or {})
        found = find_gait_params(decl.get("children") or {})
        if found is not None:
            return found
    return None


def gait_constants_from_file(path: Path, overrides: dict[str, Any] | None = None
                             ) -> tuple[GaitConstants, RampLimits]:
    """Constants and ramp limits of the gait in ``path``.

    Raises FileNotFoundError if the file is absent, :class:`framework.ConfigError` (file, line,
    key path) if it is not a valid composition -- the whole file is validated first, so a bad
    gait param is reported like ``jupp check`` reports it -- and ValueError if it has no gait.
    """
    from behaviors.body.gait import GaitParams, split_params
    from framework.composition import load_composition
    from framework.yamlio import load_yaml

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(path)
    composition = load_composition(path)
    data, _ = load_yaml(path)
    params = find_gait_params(data.get("agents") or {})
    if params is None:
        raise ValueError(f"{path}: no behavior of type 'gait' under agents:")
    params.update(overrides or {})
    return split_params(GaitParams(**params), composition)
