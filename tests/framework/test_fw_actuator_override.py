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


def test_array_writes_of_another_shape_are_refused_not_broadcast() -> None:
    import numpy as np
    import pytest

    from framework.actuators import make_port
    from framework.values import ActuatorSpec

    for arbitration in ("weighted", "priority"):
        spec = ActuatorSpec(shape=(3,), arbitration=arbitration)
        values = {"walk": spec.allocate()}
        port = make_port(values, "walk", spec)
        for bad in (0.1, np.array([0.1]), [0.1, 0.2]):  # numpy would broadcast the first two
            with pytest.raises(ValueError, match=r"'walk' takes a value of shape \(3,\)"):
                port.write(bad, 1.0, 0)
        assert port.write(np.array([0.1, 0.0, 0.2]), 1.0, 0)
        port.resolve()
        assert values["walk"].tolist() == [0.1, 0.0, 0.2]
    # a per-child actuator (one row per child) also takes one row meant for every child
    spec = ActuatorSpec(shape=(), per_child=True, dtype="bool")
    values = {"relax": spec.allocate(4)}
    port = make_port(values, "relax", spec)
    assert port.write(True, 1.0, 0)
    port.resolve()
    assert values["relax"].tolist() == [True] * 4
    with pytest.raises(ValueError, match="or one row of shape"):
        port.write([True, False], 1.0, 0)
