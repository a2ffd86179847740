"""A YAML actuator declaration over a kind's built-in actuator overrides only the keys it writes,
and an initial value of the wrong shape is a load-time error with a line (not a TypeError)."""

from __future__ import annotations

from pathlib import Path

import pytest

from framework.build import check_build
from framework.composition import load_composition
from framework.errors import ConfigError

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"


def _write(tmp_path: Path, initial: str) -> Path:
    f = tmp_path / "demo.yaml"
    f.write_text(
        f"extends: {ROBOT}\nagents:\n  jupp:\n    actuators:\n      walk: {{initial: {initial}}}\n"
    )
    return f


def test_override_keeps_the_builtin_shape(tmp_path: Path) -> None:
    check_build(load_composition(_write(tmp_path, "[0, 0.1, 0]")))


def test_wrong_initial_shape_is_a_config_error_with_line(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as exc:
        check_build(load_composition(_write(tmp_path, "[0, 0.1]")))
    (issue,) = exc.value.issues
    text = str(issue)
    assert "demo.yaml:5" in text
    assert "agents.jupp.actuators.walk.initial" in text
    assert "shape [3]" in text and "[0, 0.1]" in text
