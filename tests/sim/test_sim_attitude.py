"""The imu agent's fused attitude tracks the ground-truth tilt of the trunk (seeded MuJoCo runs
of robots/jupp.yaml through the whole hierarchy): standing, stepping, walking and after a fall,
and the values it relies on (g, the gyros' range) are the simulated world's.

The reference is the IMU site's orientation in the physics state (what sim/truth.py's
``base_rpy`` is for the pelvis), as the two angles agents/attitude.py defines: the trunk's y axis
above the horizontal (roll) and its x axis below it (pitch)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from simtest_helpers import ROOT, raw_robot_file, robot_section

from agents.attitude import G_MPS2
from sim.session import Session


def _truth(s: Session) -> np.ndarray:
    b = s.controlled[0]
    r = s.sim.world.data.site_xmat[b.layout.imu_site_id].reshape(3, 3)
    return np.array([math.asin(r[2, 1]), math.asin(-r[2, 0])])


def _errors_deg(s: Session, duration_s: float, skip_s: float = 1.0) -> np.ndarray:
    """|attitude - truth| (deg) per 12 ms sample after ``skip_s`` (the gait's fade-in)."""
    imu = s.runtimes[0].agents["imu"]
    out = []
    for k in range(round(duration_s / 0.012)):
        s.run(0.012)
        if (k + 1) * 0.012 > skip_s:
            out.append(np.degrees(np.abs(imu.sensors["attitude_rad"] - _truth(s))))
    return np.array(out)


def test_the_world_gravity_is_the_attitude_g():
    s = Session(ROOT / "robots" / "jupp.yaml", seed=0, agents=False)
    assert s.sim.world.model.opt.gravity.tolist() == [0.0, 0.0, -G_MPS2]


@pytest.mark.parametrize("name", ["jupp.yaml", "max.yaml"])
def test_imu_knows_the_gyro_range(name):
    gyro = robot_section(name).sensors.gyro.range
    raw = raw_robot_file(name)["agents"]["jupp"]["children"]["trunk"]["children"]["imu"]
    assert raw["params"]["gyro_range_rps"] == pytest.approx(list(gyro[:2]), abs=5e-4)


def test_attitude_tracks_truth_standing():
    s = Session(ROOT / "robots" / "jupp.yaml", seed=0, on_error="raise")
    e = _errors_deg(s, 3.0, skip_s=0.0)
    assert e.max() < 0.3


# walk: the robot layer's command (forward m/s, left m/s, ccw rad/s)
@pytest.mark.parametrize(("walk", "rms_deg", "max_deg"), [
    ((0.0, 0.0, 0.0), 1.5, 3.5),   # stepping in place: the accelerometer reads the sway
    ((0.15, 0.0, 0.0), 1.5, 4.0),  # forward
    ((0.0, -0.05, 0.0), 2.5, 6.0),  # sideways (right): the largest lateral accelerations
])
def test_attitude_tracks_truth_walking(walk, rms_deg, max_deg):
    s = Session(ROOT / "robots" / "jupp.yaml", seed=0, on_error="raise")
    robot = s.runtimes[0].agents["jupp"]
    robot.actuators["gait_enable"] = True
    robot.actuators["walk"][:] = walk
    e = _errors_deg(s, 6.0)
    assert s.stats[0].fallen_at_s is None
    assert np.sqrt((e ** 2).mean(axis=0)).max() < rms_deg
    assert e.max() < max_deg


def test_attitude_after_a_fall_agrees_with_the_lying_trunk(tmp_path):
    # pushed over forward: the pitch gyro saturates at 300 deg/s during the fall, so the
    # integrated angle lags; the accelerometer re-anchors it once the trunk hits the floor
    path = tmp_path / "pushed.yaml"
    path.write_text(
        f"extends: {str(ROOT / 'robots' / 'jupp.yaml')!r}\n"
        "world_agents:\n"
        "  referee: {kind: scenario, rate_hz: 83.333333333333, "
        "params: {pushes: [[1.0, 40.0, 0.0, 0.0, 0.15]]}}\n")
    s = Session(path, seed=0, on_error="raise")
    s.run(1.25)
    gyro = s.runtimes[0].agents["imu"].sensors["gyro_rps"]
    assert gyro[1] == pytest.approx(robot_section().sensors.gyro.range[1], rel=1e-3)
    s.run(0.5)  # 0.4 s after the impact
    truth = _truth(s)
    assert truth[1] > math.radians(80)  # lying face down
    att = s.runtimes[0].agents["imu"].sensors["attitude_rad"]
    # measured 5 deg (near 90 deg asin magnifies the accelerometer's noise and the legs'
    # motion); without the re-anchoring (gyro_range_rps unset) 22 deg
    assert np.degrees(np.abs(att - truth)).max() < 8.0
