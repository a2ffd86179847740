"""Runtime: observers' snapshots, determinism, reset, the event log, CLI check/schema, bench."""

from __future__ import annotations

import numpy as np
import pytest
from fw_helpers import compose, runtime, write

from framework.check import main as check_main

COMP = """
agents:
  robot:
    kind: t_node
    period_s: 0.02
    sensors:
      leg_x: {aggregate: mean, source: leg.x}
    behaviors:
      walk: {type: t_sched, params: {schedule: [[0, 1.0]], value: 1.0}}
      kick: {type: t_sched, params: {schedule: [[0, 0.0], [0.04, 0.6]], value: 2.0},
             inhibits: [walk]}
    children:
      leg: {kind: t_node, period_s: 0.01, params: {signal: ramp}}
"""


def test_observer_sees_every_ticked_layer_with_values_and_activations(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    got = []
    rt.add_observer(lambda inst: got.append((inst.t_s, [v.record() for v in inst.layers])))
    rt.run(0.06)
    assert [round(t, 3) for t, _ in got] == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]
    assert [[r["agent"] for r in recs] for _, recs in got][:2] == [["leg", "robot"], ["leg"]]
    _, recs = got[4]
    robot = recs[1]
    assert robot["t_s"] == pytest.approx(0.04)
    assert robot["sensors"]["leg_x"] == pytest.approx((0.03 + 0.04) / 2)
    assert robot["behaviors"]["kick"] == (0.6, 0.6, True)
    assert robot["behaviors"]["walk"] == (1.0, pytest.approx(0.4), True)
    assert robot["actuators"]["out"] == pytest.approx((0.4 * 1 + 0.6 * 2) / 1.0)
    np.testing.assert_allclose(robot["actuators"]["vec"], np.full(3, 1.6))


def test_views_are_read_only(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    rt.step()
    v = rt.views["robot"]
    with pytest.raises(TypeError):
        v.sensors["x"] = 3.0  # type: ignore[index]
    with pytest.raises(ValueError):
        v.actuators["vec"][0] = 3.0
    assert v.path == "robot" and rt.views["leg"].path == "robot/leg"


def test_same_composition_and_seed_give_identical_runs_and_reset_repeats(tmp_path):
    comp = compose(tmp_path, COMP)

    def trace(rt):
        out = []
        rt.add_observer(lambda i: out.append([(v.agent, v.sensors.copy(), v.actuators.copy())
                                              for v in i.layers]))
        rt.run(0.2)
        return out

    a = trace(runtime(comp))
    b = trace(runtime(comp))
    rt = runtime(comp)
    trace(rt)
    rt.reset(0)
    c = []
    rt.add_observer(lambda i: c.append([(v.agent, v.sensors.copy(), v.actuators.copy())
                                        for v in i.layers]))
    rt.run(0.2)
    c = c[: len(a)]

    def same(x, y):
        assert len(x) == len(y)
        for lx, ly in zip(x, y, strict=True):
            for (na, sa, aa), (nb, sb, ab) in zip(lx, ly, strict=True):
                assert na == nb
                for k in sa:
                    np.testing.assert_array_equal(sa[k], sb[k])
                for k in aa:
                    np.testing.assert_array_equal(aa[k], ab[k])

    same(a, b)
    same(a, c)


def test_event_log_has_activation_changes_with_sim_time(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    seen = []
    rt.events.subscribe(seen.append)
    rt.run(0.06)
    texts = [(round(e.t_s, 3), e.source, e.text) for e in rt.events]
    assert (0.0, "robot/walk", "activated (a=1)") in texts
    assert (0.04, "robot/kick", "activated (a=0.6)") in texts
    assert seen == list(rt.events)
    assert "robot/kick" in str(seen[-1])


def test_timing_records_layer_cost(tmp_path):
    rt = runtime(compose(tmp_path, COMP), timing=True)
    rt.run(0.05)
    assert rt.views["robot"].cost_s > 0.0


def test_describe_lists_the_tree(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    text = rt.describe()
    first = "robot [t_node, 50 Hz] behaviors: kick:t_sched, walk:t_sched"
    assert text.splitlines()[0].startswith(first)
    assert text.splitlines()[1].startswith("  leg [t_node, 100 Hz]")


def test_jupp_check_reports_ok_and_errors(tmp_path, capsys):
    good = write(tmp_path, "good.yaml", COMP)
    bad = write(tmp_path, "bad.yaml", COMP.replace("kind: t_node\n    period", "kind: t_nod\n"
                                                                               "    period"))
    assert check_main([str(good), "--no-entry-points"]) == 0
    assert "good.yaml: ok (2 agents)" in capsys.readouterr().out
    assert check_main([str(good), str(bad), "--no-entry-points"]) == 1
    out = capsys.readouterr().out
    assert "bad.yaml:4: agents.robot.kind: expected a registered agent kind" in out
    assert "did you mean 't_node'?" in out
    assert "bad.yaml: 1 error(s)" in out


def test_bench_hierarchy_builds_and_runs():
    """The benchmark's hierarchy is Jupp-shaped and runs (the speed itself is the bench's job)."""
    from benchmarks.framework_hierarchy import JOINTS, build
    from framework.runtime import tick_counts

    rt = build()
    assert len(JOINTS) == 19
    assert rt.groups["bench_joint_group"].n == 19
    rt.run(0.5)
    ticks = tick_counts(rt)
    assert ticks["bench_joint_group"] == 90 and ticks["leg_left"] == 42 and ticks["robot"] == 21
    assert all(len(ly.behaviors) >= 2 for ly in rt.layers)
    assert rt.backend.writes == 90


def test_framework_imports_no_simulator_and_no_robot_packages():
    import subprocess
    import sys

    code = (
        "import sys, framework, framework.runtime, framework.composition, framework.check, "
        "framework.jsonschema, framework.build\n"
        "bad = [m for m in ('mujoco', 'agents', 'behaviors', 'sim', 'rerun') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_steady_state_ticks_do_not_accumulate_memory():
    """Over 2 simulated s of the bench hierarchy (~1300 layer ticks) the net allocation is
    a few small ints, not per-tick objects."""
    import gc
    import tracemalloc

    from benchmarks.framework_hierarchy import build

    rt = build()
    rt.run(0.5)
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        rt.run(2.0)
        gc.collect()
        after = tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()
    assert after - before < 4096


def test_jupp_check_list_prints_registries(capsys):
    assert check_main(["--list", "--no-entry-points"]) == 0
    out = capsys.readouterr().out
    assert "agent kinds:" in out and "behaviors:" in out and "sections:" in out
    assert "t_node" in out and "t_const" in out


def test_kinematic_backend_is_an_ideal_position_servo():
    from framework import KinematicBackend

    b = KinematicBackend(("a", "b"))
    b.reset(0)
    b.write_joint_targets(np.array([0.1, 0.2]))
    assert b.read().joint_pos_rad.tolist() == [0.0, 0.0]  # applied from the next advance
    b.advance_to(0.01)
    assert b.read().joint_pos_rad.tolist() == [0.1, 0.2]
    b.set_relaxed(np.array([False, True]))
    b.write_joint_targets(np.array([0.3, 0.4]))
    b.advance_to(0.02)
    assert b.read().joint_pos_rad.tolist() == [0.3, 0.2]  # relaxed joint keeps its position
    assert b.read().accel_mps2.tolist() == [0.0, 0.0, 9.81] and b.frame.t_s == 0.02
