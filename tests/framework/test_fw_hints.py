"""Error hints say where a thing belongs, one run reports every error, params take units."""

from __future__ import annotations

from pathlib import Path

import pytest

from framework.composition import load_composition
from framework.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]


def _issues(tmp_path: Path, body: str) -> list[str]:
    f = tmp_path / "mine.yaml"
    f.write_text(f"extends: {ROOT / 'demos' / 'omni_walk.yaml'}\n{body}")
    with pytest.raises(ConfigError) as exc:
        load_composition(f)
    return [str(i) for i in exc.value.issues]


def test_a_gait_under_the_robot_says_it_is_a_trunk_layer_behavior(tmp_path):
    issues = _issues(tmp_path,
                     "agents:\n  jupp:\n    behaviors:\n      gait: {params: {psi: 1.4}}\n")
    (gait,) = [i for i in issues if "behaviors.gait.type" in i]
    assert "mine.yaml:5:" in gait and "expected the required key 'type'" in gait
    assert "`gait` is a trunk-layer behavior" in gait
    assert "agents.jupp.children.trunk.behaviors.gait: override it there" in gait


def test_a_gait_with_its_type_in_the_wrong_layer_names_its_layer(tmp_path):
    issues = _issues(tmp_path, "agents:\n  jupp:\n    behaviors:\n      g2: {type: gait}\n")
    assert any("that 'gait' writes" in i and "[`gait` is a trunk-layer behavior]" in i
               for i in issues)


def test_every_error_is_reported_in_one_run(tmp_path):
    issues = _issues(tmp_path, (
        "agents:\n  jupp:\n    behaviors:\n      gait: {params: {psi: 1.4}}\n"
        "    sensors:\n      b2: {aggregate: lastt, source: camera.ball_seen}\n"
        "run: {duration_s: -3}\n"))
    text = "\n".join(issues)
    assert "behaviors.gait.type" in text  # structural
    assert "run.duration_s" in text
    assert "found 'lastt' (did you mean 'last'?)" in text  # semantic, found in the same run
    assert len(issues) == 3


def test_behavior_params_take_units_or_name_the_unit_expected(tmp_path):
    gait = "agents:\n  jupp:\n    children:\n      trunk:\n        behaviors:\n          gait:"
    f = tmp_path / "ok.yaml"
    f.write_text(f"extends: {ROOT / 'demos' / 'omni_walk.yaml'}\n"
                 f"{gait} {{params: {{psi: 1.4 steps/s, fade_s: 500 ms}}}}\n")
    comp = load_composition(f)
    trunk = comp.agents["jupp"].children["trunk"]
    from framework import registry

    params = registry.BEHAVIORS.get("gait").Params(**trunk.behaviors["gait"].params)
    assert params.psi == pytest.approx(1.4) and params.fade_s == pytest.approx(0.5)
    (issue,) = _issues(tmp_path, f"{gait} {{params: {{psi: 1.4 m}}}}\n")
    assert "params.psi: expected a step rate with a unit (steps/s)" in issue
    assert "'m' is a unit of length, found '1.4 m'" in issue
