"""Injected faults (sim/faults.py): the schema, the injection, detection and the safe answers."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from framework.composition import load_composition
from framework.errors import ConfigError
from sim.loader import load_sim
from sim.session import Session

ROOT = Path(__file__).resolve().parents[2]
JUPP = ROOT / "robots" / "jupp.yaml"


def _comp(tmp_path: Path, faults: str, walk: bool = True) -> Path:
    walk_part = textwrap.dedent("""\
        plugins: [behaviors.robot.soccer]
        agents:
          jupp:
            behaviors:
              walk: {type: walk_script, params: {script: [[0.0, 0.1, 0.0, 0.0]]}}
              fall_guard: {inhibits: [walk]}
        world:
          ball: null
        """) if walk else ""
    p = tmp_path / "faults.yaml"
    p.write_text(f"extends: {JUPP}\n{walk_part}faults:\n" + textwrap.indent(
        textwrap.dedent(faults), "  "))
    return p


def _warnings(rt, source: str | None = None, word: str = "") -> list:
    return [e for e in rt.events.of(level="warning", source=source) if word in e.text]


@pytest.mark.parametrize(("fault", "expected", "found"), [
    ("x: {sensor: camera, kind: stuck, start_s: 1}", "names a servo", "stuck"),
    ("x: {sensor: gyro, kind: bias, start_s: 1}", "value: belongs to", "bias"),
    ("x: {sensor: gyro, kind: melt, start_s: 1}", "'nan'", "melt"),
    ("x: {sensor: compass, kind: nan, start_s: .inf}", "finite", "inf"),
    ("x: {sensor: gyro, kind: latency, delay_s: 5.0, start_s: 1}", "less than or equal to 2", "5"),
    ("x: {sensor: gyro, kind: blind, start_s: 1}", "only the camera", "blind"),
])
def test_fault_schema_errors_name_file_and_line(tmp_path, fault, expected, found):
    p = _comp(tmp_path, fault)
    with pytest.raises(ConfigError) as exc:
        load_composition(p)
    text = str(exc.value)
    line = len(p.read_text().splitlines())  # the fault is the file's last line
    assert f"faults.yaml:{line}:" in text and "faults.x" in text
    assert expected in text and found in text


def test_fault_naming_an_unknown_joint_is_a_config_error(tmp_path):
    p = _comp(tmp_path, "x: {servo: left_kne, kind: limp, start_s: 1}")
    with pytest.raises(ConfigError) as exc:
        load_sim(p)
    text = str(exc.value)
    assert "faults.x.servo" in text and "left_knee" in text and "faults.yaml:" in text


def test_imu_nan_is_detected_once_and_a_push_is_caught_by_the_horizon(tmp_path):
    p = _comp(tmp_path, """\
        acc: {sensor: accelerometer, kind: nan, start_s: 2.0}
        gyro: {sensor: gyro, kind: nan, start_s: 2.0}
        """)
    s = Session(p, seed=0)
    rt, b = s.runtimes[0], s.sim.backends[0]
    s.run(3.0)
    onset = _warnings(rt, "sim/faults", "started")
    assert [e.t_s for e in onset] == [pytest.approx(2.0)] * 2
    for sensor in ("accel_mps2", "gyro_rps"):
        (w,) = _warnings(rt, "imu", f"sensor {sensor} invalid (non-finite)")
        assert 2.0 <= w.t_s <= 2.0 + 1 / 180 + 1e-9  # the first imu tick after the onset
    assert not rt.agents["trunk"].sensors["attitude_valid"]
    assert not _warnings(rt, "jupp/fall_guard")  # upright: the horizon says so
    b.push(np.array([40.0, 0.0, 0.0]), 0.1)
    s.run(3.0)
    assert s.stats[0].fallen_at_s is not None
    (fall,) = _warnings(rt, "jupp/fall_guard", "fall detected")
    assert 3.0 < fall.t_s < s.stats[0].fallen_at_s + 0.6  # camera latency + the detector's hold
    assert "gait stopped" in fall.text
    assert not rt.agents["jupp"].actuators["gait_enable"]
    acts = {v.name: v.activation for v in rt.views["trunk"].behaviors}
    assert acts["gait"] == 0.0  # the stand took over
    # each detection once per episode
    assert len(_warnings(rt, "imu", "accel_mps2 invalid (non-finite)")) == 1


@pytest.mark.parametrize(("fault", "source", "reason", "bound_s"), [
    # bound: the agent's check (max_age_s / frozen_s) + one sample and one agent period
    ("{sensor: gyro, kind: freeze, start_s: 1.0}", "imu", "gyro_rps invalid (frozen)",
     0.1 + 2 / 180),
    ("{sensor: accelerometer, kind: dropout, start_s: 1.0}", "imu",
     "accel_mps2 invalid (stale)", 0.03 + 2 / 180),
    ("{sensor: compass, kind: latency, delay_s: 0.5, start_s: 1.0}", "compass",
     "heading_rad invalid (stale)", 0.3 + 2 / 15),
    # a latency spike on one of the two imu sensors gives its ring more rows than the other's
    ("{sensor: accelerometer, kind: latency, delay_s: 0.1, start_s: 1.0}", "imu",
     "accel_mps2 invalid (stale)", 0.03 + 2 / 180),
    ("{sensor: camera, kind: blind, start_s: 1.0}", "camera", "image invalid (blind)", 0.04),
    ("{sensor: joints, joint: left_knee, kind: bias, value: 0.3, start_s: 1.0}", "joint_group",
     "left_knee invalid (implausible step)", 0.006 + 2 / 180),
])
def test_sensor_faults_are_detected_within_their_bound(tmp_path, fault, source, reason,
                                                       bound_s):
    s = Session(_comp(tmp_path, f"f: {fault}"), seed=1)
    s.run(2.0)
    hits = _warnings(s.runtimes[0], source, reason)
    assert len(hits) == 1, [str(e) for e in s.runtimes[0].events]
    assert 1.0 <= hits[0].t_s <= 1.0 + bound_s


def test_no_fault_no_invalid_sensor(tmp_path):
    s = Session(_comp(tmp_path, "{}"), seed=0)
    s.run(4.0)
    assert not _warnings(s.runtimes[0], word="invalid")


def test_servo_faults_act_on_the_servo_bank(tmp_path):
    p = _comp(tmp_path, """\
        stuck: {servo: left_knee, kind: stuck, start_s: 1.0, end_s: 3.0}
        weak: {servo: right_knee, kind: weak, scale: 0.25, start_s: 1.0}
        limp: {servo: left_elbow, kind: limp, start_s: 1.0, duration_s: 1.5}
        """)
    s = Session(p, seed=0)
    b, sv = s.sim.backends[0], s.sim.world.servos
    k, rk, e = (b.joint_names.index(n) for n in ("left_knee", "right_knee", "left_elbow"))
    s.run(1.5)
    held = b.targets[k]
    s.run(0.5)
    assert b.targets[k] == held  # the gait moves the knee; the jammed servo does not follow
    assert sv.stall[rk] == pytest.approx(0.25 * sv.stall_nominal[rk])
    assert sv.relaxed[e] and b.duty[e] == 0.0
    s.run(1.5)
    assert not sv.relaxed[e] and not sv.stuck[k]  # both ended
    ended = _warnings(s.runtimes[0], "sim/faults", "ended")
    assert sorted(e.text.split("'")[1] for e in ended) == ["limp", "stuck"]


def test_faults_are_deterministic_and_reset_rearms_them(tmp_path):
    p = _comp(tmp_path, """\
        n: {sensor: gyro, kind: noise, std: 2.0, start_s: 0.5}
        j: {sensor: joints, kind: noise, std: 0.05, start_s: 0.5}
        """)
    a, b = Session(p, seed=3), Session(p, seed=3)
    a.run(1.5)
    b.run(1.5)
    fa, fb = a.sim.backends[0].frame, b.sim.backends[0].frame
    assert np.array_equal(fa.gyro_rps, fb.gyro_rps)
    assert np.array_equal(fa.joint_pos_rad, fb.joint_pos_rad)
    a.reset(3)
    a.run(1.5)
    assert np.array_equal(a.sim.backends[0].frame.gyro_rps, fb.gyro_rps)
    assert len(_warnings(a.runtimes[0], "sim/faults", "started")) == 2


def test_an_imu_bias_is_caught_by_the_camera_horizon(tmp_path):
    # the imu's own checks cannot see a bias; the attitude drifts from the horizon
    s = Session(_comp(tmp_path, "b: {sensor: gyro, kind: bias, value: 0.5, start_s: 1.0}"),
                seed=0)
    s.run(5.0)
    rt = s.runtimes[0]
    assert not _warnings(rt, "imu", "invalid")
    (w,) = _warnings(rt, "jupp/attitude_monitor", "disagrees with the camera's horizon")
    assert 2.0 < w.t_s < 4.0  # the filter drifts within ~tau, then hold_s = 1 s
