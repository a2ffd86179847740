"""``jupp tune gait``: a small study through the local pool and local Ray, resumed after an
interruption, and its result file loads as a robot file."""

from __future__ import annotations

from pathlib import Path

import pytest

from benchmarks import tune
from benchmarks.tune_write import write_overlay

ROOT = Path(__file__).resolve().parents[2]
JUPP = ROOT / "robots" / "jupp.yaml"
SHORT = {"run_s": 1.5, "transition_s": 1.5}  # short rollouts: the mechanics, not the figures
N, SEEDS, POP = 5, 2, 2  # the baseline and two generations of two, each on two seeds


class Interrupt(Exception):
    pass


def _record(study) -> list[tuple]:
    return [(t.number, tuple(sorted(t.params.items())), t.value) for t in study.trials]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    path = tmp_path_factory.mktemp("tune") / "whole.journal"
    study = tune.open_study(path, JUPP)
    tune.run_study(study, JUPP, N, SEEDS, popsize=POP, workers=2, log=lambda m: None, **SHORT)
    return path, study


def test_a_study_runs_on_the_local_pool(uninterrupted):
    _, study = uninterrupted
    assert len(study.trials) == N
    assert study.trials[0].params == pytest.approx(study.user_attrs["start"])
    assert all(len(t.user_attrs["seeds"]) == SEEDS for t in study.trials)
    # the candidates move: CMA-ES proposes other values than the start
    assert {t.params["psi"] for t in study.trials[1:]} != {study.trials[0].params["psi"]}


@pytest.mark.ray
def test_an_interrupted_study_resumes_on_ray_to_the_same_result(uninterrupted, tmp_path):
    ray = pytest.importorskip("ray")
    path = tmp_path / "resumed.journal"
    study = tune.open_study(path, JUPP)

    def interrupt(msg: str) -> None:
        raise Interrupt(msg)  # like Ctrl-C right after the first generation was stored

    with pytest.raises(Interrupt):
        tune.run_study(study, JUPP, N, SEEDS, popsize=POP, workers=1, log=interrupt, **SHORT)
    assert len(study.trials) == 1 + POP
    try:
        study = tune.open_study(path, JUPP)  # a new process would do the same
        tune.run_study(study, JUPP, N, SEEDS, popsize=POP, workers=2, ray_address="local",
                       log=lambda m: None, **SHORT)
    finally:
        ray.shutdown()
    assert _record(study) == _record(uninterrupted[1])


def test_the_result_loads_as_a_robot_file(uninterrupted, tmp_path):
    from benchmarks.walk_sim import WalkRig
    from framework.composition import load_composition

    path, study = uninterrupted
    out = write_overlay(study, path, JUPP, tmp_path / "jupp_tuned.yaml", verify_s=1.0,
                        workers=2)
    text = out.read_text()
    assert "extends: " in text and "tuned, was" in text and study.study_name in text
    load_composition(out)
    best = study.best_trial
    c = WalkRig(out).constants
    assert c.psi == pytest.approx(round(best.params["psi"], 4))


def test_check_reports_limits_and_transitions(uninterrupted, tmp_path, capsys):
    import json

    from benchmarks.tune_check import main as check_main

    path, study = uninterrupted
    out = write_overlay(study, path, JUPP, tmp_path / "jupp_tuned.yaml", verify_s=1.0,
                        workers=1)
    assert check_main([str(out), "--seeds", "5", "--limit-s", "1", "--transition-s", "2",
                       "--workers", "2", "--json"]) in (0, 1)
    r = json.loads(capsys.readouterr().out)
    assert [d["row"] for d in r["limits"]] == ["forward", "backward", "right", "left",
                                                "turn cw", "turn ccw"]
    assert r["transitions"][0]["seed"] == 5 and r["transition_total_s"] == 2.0


def test_a_study_keeps_its_start_step_and_objective_options(tmp_path):
    fast = ROOT / "robots" / "jupp_fast.yaml"
    path = tmp_path / "refine.journal"
    tune.open_study(path, JUPP, start=fast, sigma=0.05, objective={"combined_s": 1.0, **SHORT})
    study = tune.open_study(path, JUPP)  # resumed: the stored options hold, not the defaults
    assert study.user_attrs["sigma0"] == 0.05 and study.user_attrs["start_file"].endswith(
        "jupp_fast.yaml")
    tune.run_study(study, JUPP, 1, 1, popsize=2, workers=1, log=lambda m: None)
    base = study.trials[0]
    assert base.params == pytest.approx(tune.start_values(fast))
    runs = base.user_attrs["seeds"][0]["runs"]
    assert {"forward+turn", "forward+side"} <= set(runs)
    assert runs["transitions"]["commands"] >= 1


def test_limits_count_speed_only_along_the_command():
    from benchmarks.tune_write import along

    r = {"left_mps": 0.05, "forward_mps": -0.2, "ccw_rps": 0.3}
    assert along(r, 0, 0.1) == -0.05   # commanded right (a_r > 0), walked left: the wrong way
    assert along(r, 0, -0.1) == 0.05   # commanded left
    assert along(r, 1, -0.3) == 0.2    # backward (a_p < 0), walked backward
    assert along(r, 2, -0.5) == 0.3    # ccw (a_y < 0), turned ccw
