"""``jupp sim`` and ``jupp bench sim`` end to end (short runs)."""

from __future__ import annotations

import json

import pytest
from simtest_helpers import ROOT

from benchmarks import sim as bench_sim
from sim import cli

JUPP = str(ROOT / "robots" / "jupp.yaml")


def test_jupp_sim_prints_a_summary(capsys):
    assert cli.main([JUPP, "--duration", "1", "--no-agents"]) == 0
    out = capsys.readouterr().out
    assert "simulated 1.000 s" in out and "jupp: upright" in out


def test_jupp_sim_json_with_agents(capsys):
    assert cli.main([JUPP, "--duration", "0.5", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["sim_s"] == 0.5 and s["physics_steps"] == 450
    (r,) = s["robots"]
    assert r["name"] == "jupp" and r["fallen_at_s"] is None
    assert sum(r["mean_foot_force_n"]) == pytest.approx(2.3 * 9.81, rel=0.1)


def test_viewer_without_display_says_so(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main([JUPP, "--viewer"]) == 2
    assert "needs a display" in capsys.readouterr().err


def test_viewer_with_a_display_nobody_answers_says_so(capsys, monkeypatch):
    # DISPLAY set (stale, ssh without X forwarding) but no X server: a clear message and
    # status 2 before anything runs, not GLFW's bare "could not initialize GLFW"
    monkeypatch.setenv("DISPLAY", ":4711")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main([JUPP, "--viewer", "--duration", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "':4711' is set but cannot be opened" in err and "without --viewer" in err


@pytest.mark.parametrize("argv", [["--seed", "-1"], ["--duration", "0"], ["--duration", "-1"],
                                  ["--duration", "inf"], ["--duration", "nan"]])
def test_bad_arguments_are_argument_errors(capsys, argv):
    with pytest.raises(SystemExit) as info:
        cli.main([JUPP, *argv])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {argv[0]}: expected" in err and "Traceback" not in err


@pytest.mark.parametrize("argv", [["--duration", "-1"], ["--duration", "0"], ["--repeat", "0"]])
def test_bench_sim_bad_arguments_are_argument_errors(capsys, argv):
    with pytest.raises(SystemExit) as info:
        bench_sim.main(argv)
    assert info.value.code == 2
    assert f"argument {argv[0]}: expected" in capsys.readouterr().err


def test_robot_stats_mean_foot_force_is_a_mean():
    # the accumulator is a sum over samples; mean_foot_force_n divides by the count
    from sim.session import Session

    s = Session(JUPP, agents=False)
    s.run(0.3)
    (st,) = s.stats
    assert st.samples == 25
    assert st.mean_foot_force_n == pytest.approx(st.foot_force_sum_n / 25)
    assert sum(st.mean_foot_force_n) == pytest.approx(2.3 * 9.81, rel=0.1)


def test_invalid_file_is_reported(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot:\n  name: x\n")
    assert cli.main([str(bad)]) == 1
    assert "bad.yaml" in capsys.readouterr().err


def test_bench_sim_json(capsys):
    assert bench_sim.main(["--json", "--duration", "0.3", "--repeat", "1"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert set(res["rows"]) == {"bare_mj_step", "servos", "servos_sensors", "full_hierarchy"}
    c = res["composition"]
    assert set(c["rows"]) == {"bare_mj_step", "composition"} and c["cpu_cost_ratio"] > 1.0
    assert all(r["sim_s_per_wall_s"] > 0 for r in res["rows"].values())


def test_bench_sim_layer_costs_cover_every_layer_at_its_rate(capsys):
    assert bench_sim.main(["--json", "--duration", "0.5", "--repeat", "1", "--layers"]) == 0
    lc = json.loads(capsys.readouterr().out)["composition"]["layer_costs"]
    layers = lc["layers"]
    assert {"jupp", "trunk", "joint_group", "imu", "camera"} <= set(layers)
    # tick counts, not timings: 0.5 s holds 90 ticks at 180 Hz, 13 at 25 Hz (t = 0 included)
    assert layers["joint_group"]["rate_hz"] == 180.0 and layers["camera"]["rate_hz"] == 26.0
    assert all(r["ms_per_sim_s"] >= 0.0 for r in layers.values())
