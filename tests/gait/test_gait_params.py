"""Gait params outside their ranges are configuration errors with file, line and key path."""

from __future__ import annotations

from pathlib import Path

import pytest

from framework import ConfigError
from framework.composition import load_composition

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"


def _with_gait_param(tmp_path: Path, key: str, value: str) -> Path:
    path = tmp_path / "tuned.yaml"
    path.write_text(f"extends: {str(ROBOT)!r}\nagents:\n  jupp:\n    children:\n      trunk:\n"
                    f"        behaviors:\n          gait:\n            params:\n"
                    f"              {key}: {value}\n")
    return path


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("psi", "-1.5", "greater than or equal to 0.2"),
    ("psi", "0", "greater than or equal to 0.2"),
    ("a_p_max", "5.0", "less than or equal to 1.2"),
    ("a_r_max", "0", "greater than 0"),
    ("a_p_min", "0.1", "less than 0"),
    ("ramp_p", "0", "greater than 0"),
    ("fade_s", "-1", "greater than or equal to 0"),
    ("v_swing", "-2", "greater than 0"),
    ("leg_length_m", "-0.28", "greater than 0"),
])
def test_out_of_range_gait_param_is_an_error_at_its_line(tmp_path, key, value, expected):
    path = _with_gait_param(tmp_path, key, value)
    with pytest.raises(ConfigError) as err:
        load_composition(path)
    (issue,) = err.value.issues
    text = str(issue)
    assert text.startswith(f"{path}:9:"), text
    assert f"gait.params.{key}" in text and expected in text


def test_the_robot_files_own_values_are_inside_the_ranges(tmp_path):
    load_composition(ROBOT)
    load_composition(_with_gait_param(tmp_path, "a_p_max", "0.5"))  # tuning room is kept
