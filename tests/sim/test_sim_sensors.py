"""Sensor models: saturation, noise, rate and latency from the robot file; camera perception.

Noise-free variants of the Jupp file isolate timing; the camera tests place the ball and other
robots around a robot and compare detections with the geometry (bearing ccw from the trunk's
heading, ground distance from the camera).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from simtest_helpers import make_world, raw_robot_file, robot_section

from sim.robot_sensors import RobotSensors
from sim.sensors import SampledSignal


def _quiet_robot(**changes):
    raw = raw_robot_file()
    s = raw["robot"]["sensors"]
    s["joints"].update(noise="0 deg", resolution="0 deg", duty_noise=0.0)
    s["accelerometer"]["noise"] = "0 m/s2"
    s["gyro"]["noise"] = "0 rad/s"
    s["compass"]["noise"] = "0 deg"
    s["camera"].update(angle_noise="0 deg", distance_noise="0 %", detection_probability=1.0)
    for path, value in changes.items():
        node = s
        *head, last = path.split(".")
        for h in head:
            node = node[h]
        node[last] = value
    return robot_section(raw=raw)


def test_sampled_signal_delivers_after_latency():
    sig = SampledSignal(1, period_steps=5, latency_steps=12)
    for step in range(0, 60):
        if sig.due(step):
            sig.slot(step)[0] = step
        got = sig.latest(step)
        if step < 12:
            assert got is None
        else:
            # newest sample taken at or before step - 12, on the 5-step grid
            assert got[0] == (step - 12) // 5 * 5


def test_joint_sensor_latency_and_rate():
    world, (b,) = make_world([{"name": "r", "fixed": True}], robot=_quiet_robot(), ball=False)
    i = b.joint_names.index("left_thigh_yaw")
    q = np.zeros(19)
    q[i] = 0.6
    b.write_joint_targets(q)
    lay = world.built.robots[0]
    true_at: dict[int, float] = {}
    for _ in range(300):
        world.advance_to(world.time_s + 1 / 900)
        true_at[world.step] = float(world.data.qpos[lay.qpos_adr[i]])
        f = b.read()
        lat = round(0.006 * 900)  # 6 ms -> 5 steps
        sample_step = (world.step - lat) // 5 * 5  # 180 Hz = every 5 steps
        if sample_step >= 5:
            assert f.joint_pos_rad[i] == pytest.approx(true_at[sample_step], abs=1e-12)


def test_accelerometer_and_gyro_saturate():
    _, (b,) = make_world(robot=_quiet_robot())
    b.advance_to(0.5)
    b.push(np.array([0.0, 400.0, 0.0]), 0.02, segment="trunk")  # a hard sideways hit
    acc, gyro = [], []
    for k in range(1, 200):
        b.advance_to(0.5 + k / 900)
        f = b.read()
        acc.append(f.accel_mps2.copy())
        gyro.append(f.gyro_rps.copy())
    acc, gyro = np.array(acc), np.array(gyro)
    g15 = 1.5 * 9.80665
    assert np.abs(acc).max() == pytest.approx(g15)  # clipped at +-1.5 g
    rng = robot_section().sensors.gyro.range
    assert np.abs(gyro[:, 0]).max() == pytest.approx(rng[0])  # roll gyro: +-150 deg/s


def test_compass_rate_and_latency():
    world, (b,) = make_world(robot=_quiet_robot())
    values = []
    for _ in range(int(0.5 * 900)):
        world.advance_to(world.time_s + 1 / 900)
        values.append(b.read().compass_rad)
    changes = sum(1 for a, c in itertools.pairwise(values) if a != c)
    # 15 Hz for 0.5 s, the first reading arrives after the 70 ms latency
    assert 5 <= changes <= 8


def test_noise_is_as_configured():
    # the same physics with and without sensor noise (noise never feeds back without agents):
    # the difference of the readings is the noise alone
    world, (b,) = make_world()
    wq, (bq,) = make_world(robot=_quiet_robot())
    acc, joint, gyro = [], [], []
    for k in range(1, 361):
        b.advance_to(k / 180)
        bq.advance_to(k / 180)
        f, fq = b.read(), bq.read()
        acc.append(f.accel_mps2 - fq.accel_mps2)
        gyro.append(f.gyro_rps - fq.gyro_rps)
        joint.append(f.joint_pos_rad - fq.joint_pos_rad)
    assert np.array_equal(world.data.qpos, wq.data.qpos)
    assert np.std(acc) == pytest.approx(0.02, rel=0.15)
    assert np.std(gyro) == pytest.approx(0.005, rel=0.15)
    # 0.2 deg noise, then rounded to the 0.3 deg resolution
    expected = math.radians(math.hypot(0.2, 0.3 / math.sqrt(12)))
    assert np.std(joint) == pytest.approx(expected, rel=0.2)


def _ball_detection(b, world):
    world.advance_to(world.time_s + 0.2)  # > camera latency, several frames
    return [d for d in b.read().detections if d.kind == "ball"]


@pytest.mark.parametrize("bearing_deg,seen", [(0, True), (40, True), (-50, True),
                                              (62, False), (120, False), (180, False)])
def test_camera_field_of_view(bearing_deg, seen):
    world, (b,) = make_world(robot=_quiet_robot())
    r = 1.0
    a = math.radians(bearing_deg)
    world.set_ball(np.array([r * math.cos(a), r * math.sin(a)]))
    dets = _ball_detection(b, world)
    assert bool(dets) is seen
    if seen:
        cam = world.data.site_xpos[world.built.robots[0].camera_site_id]
        ball = world.data.xpos[world.built.ball_body_id]
        expect = math.atan2(ball[1] - cam[1], ball[0] - cam[0])
        # the image is 80 ms old and the standing robot sways by a fraction of a degree
        assert dets[0].angle_rad == pytest.approx(expect, abs=2e-3)
        assert dets[0].distance_m == pytest.approx(math.hypot(*(ball[:2] - cam[:2])), abs=2e-3)


def test_camera_range_and_goals_and_robots():
    world, (b, other) = make_world(
        [{"name": "a", "pos": "0 0 m"}, {"name": "b", "pos": "1.5 0.4 m", "yaw": "180 deg"}],
        robot=_quiet_robot())
    world.set_ball(np.array([-2.0, 0.0]))  # behind robot a
    world.advance_to(0.3)
    kinds = {d.kind: d for d in b.read().detections}
    assert "ball" not in kinds
    assert "goal_yellow" in kinds and "goal_blue" not in kinds
    assert kinds["robot"].angle_rad == pytest.approx(math.atan2(0.4, 1.5 - 0.045), abs=0.02)
    kinds_b = {d.kind for d in other.read().detections}
    assert "robot" in kinds_b and "ball" in kinds_b  # b faces a and the ball behind it


def test_camera_noise_and_detection_rate():
    world, (b,) = make_world()
    world.set_ball(np.array([1.0, 0.0]))
    world.advance_to(0.2)
    dist, seen, frames = [], 0, 0
    last_t = None
    for _ in range(400):
        world.advance_to(world.time_s + 1 / 25)
        dets = b.read().detections
        frames += 1
        balls = [d for d in dets if d.kind == "ball"]
        if balls:
            seen += 1
            dist.append(balls[0].distance_m)
            assert last_t is None or balls[0].t_s > last_t
            last_t = balls[0].t_s
    assert seen / frames == pytest.approx(0.95, abs=0.04)
    assert np.mean(dist) == pytest.approx(1.0 - 0.045, rel=0.02)
    assert np.std(dist) / np.mean(dist) == pytest.approx(0.10, rel=0.2)


def test_mujoco_camera_looks_where_the_perception_model_looks():
    # the model's camera (MuJoCo viewer, Rerun frustum) and the perception model share one axis
    import mujoco

    world, _ = make_world()
    m, d = world.model, world.data
    cid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "jupp/camera")
    R = d.cam_xmat[cid].reshape(3, 3)
    pitch = robot_section().sensors.camera.pitch
    trunk = d.xmat[m.body("jupp/trunk").id].reshape(3, 3)
    expected = trunk @ np.array([math.cos(pitch), 0.0, math.sin(pitch)])
    np.testing.assert_allclose(-R[:, 2], expected, atol=1e-9)  # MuJoCo cameras look along -z
    assert m.cam_fovy[cid] == pytest.approx(150.0)  # the vertical field of view, degrees


def test_joint_readings_saturate_at_the_potentiometer_range():
    robot = _quiet_robot(**{"joints.range": "20 deg"})
    world, (b,) = make_world([{"name": "r", "fixed": True}], robot=robot, ball=False)
    i = b.joint_names.index("left_hip_pitch")
    q = np.zeros(19)
    q[i] = 0.8  # 46 deg, beyond the 20 deg potentiometer travel of this variant
    b.write_joint_targets(q)
    world.advance_to(1.0)
    f = b.read()
    assert f.truth["joint_pos"][i] == pytest.approx(0.8, abs=0.02)
    assert f.joint_pos_rad[i] == pytest.approx(math.radians(20))


def test_paired_imu_sampling_gives_the_values_of_separate_sampling():
    # Jupp's accelerometer and gyros share rate, latency and adjacent MuJoCo sensors, so they
    # are sampled as one (acc, gyro) row, and with the joints (the same board cycle) as one
    # (positions, duties, acc, gyro) row; the same sensors sampled one by one (from the same
    # seed, along the same physics) must read the same bits, noise and saturation included
    world, (b,) = make_world()
    lay = world.built.robots[0]
    paired, single = (RobotSensors(lay, world.rate, np.random.SeedSequence(7)) for _ in "ps")
    assert paired._imu_rows is not None and paired.fused_rows is not None
    single._imu_rows = single.fused_rows = None  # the per-sensor path, before any sample
    _, duty, objects = world._sample_args[0]
    b.advance_to(0.3)
    b.push(np.array([0.0, 400.0, 0.0]), 0.02, segment="trunk")  # saturates the roll gyro
    gyro = []
    for k in range(1, 400):
        step = world.step + 1
        b.advance_to(step / world.rate)
        for rs in (paired, single):
            rs.sample(step, world.data, duty, world.dt, world.built.world.magnetic_north,
                      objects)
        for name in ("joints", "acc", "gyro"):
            ps, ss = getattr(paired, name), getattr(single, name)
            assert ps.step == ss.step
            assert np.array_equal(ps.buf, ss.buf), (k, name)
        gyro.append(paired.gyro.buf.copy())
    gyro = np.concatenate(gyro)
    assert len({g.tobytes() for g in gyro}) > 50  # the readings changed along the way
    assert np.abs(gyro[:, 0]).max() == robot_section().sensors.gyro.range[0]


def test_fused_joint_and_imu_ring_delivers_what_separate_rings_deliver(monkeypatch):
    # the fused ring (joints and IMU in one row, one copy into the frame) against the same
    # world sampling and reading each signal on its own: every delivered value bit for bit
    import sim.physics

    def separate(*args, **kw) -> RobotSensors:
        rs = RobotSensors(*args, **kw)
        rs.fused_rows = rs._imu_rows = None  # before the first sample (at reset)
        return rs

    frames = []
    for fused in (True, False):
        world, (b,) = make_world()
        assert world.sensors[0].fused_rows is not None
        if not fused:
            monkeypatch.setattr(sim.physics, "RobotSensors", separate)
            b.reset(0)
            assert world.sensors[0].fused_rows is None
        out = []
        for k in range(1, 200):
            b.advance_to(k / 180)
            f = b.read()
            out.append((f.measurement_block.copy(), f.joints_t_s, f.accel_t_s, f.gyro_t_s))
        frames.append(out)
    for (a, *ta), (c, *tc) in zip(*frames, strict=True):
        assert np.array_equal(a, c) and ta == tc
    assert len({a.tobytes() for a, *_ in frames[0]}) > 100  # noisy samples kept arriving


def test_imu_sensors_of_different_rates_are_sampled_separately():
    world, (b,) = make_world(robot=_quiet_robot(**{"gyro.rate": "90 Hz"}))
    s = world.sensors[0]
    assert s._imu_rows is None and s.gyro.period == 2 * s.acc.period
    b.advance_to(0.2)
    assert np.isfinite(b.read().gyro_rps).all() and b.read().accel_mps2[2] > 9.0
