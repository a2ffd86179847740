"""The built robots: totals match the files, they stand, sensors agree with physics, runs repeat.

Scenario tests on the real models (900 Hz physics, 300 Hz servos), servos holding the stand pose
(no agents: the standing of the hardware model itself is what is tested here).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from simtest_helpers import make_world, robot_section

from sim.session import tilt_rad


@pytest.mark.parametrize("name", ["jupp.yaml", "max.yaml"])
def test_model_mass_and_height_match_the_file(name):
    section = robot_section(name)
    world, _ = make_world(robot=section)
    lay = world.built.robots[0]
    assert lay.mass_kg == pytest.approx(section.mass, rel=0.02)
    assert lay.height_m == pytest.approx(section.height, rel=0.02)
    # measured in the compiled model, not in the file: geoms' extent at the zero pose
    m, d = world.model, world.data
    ids = [g for g in range(m.ngeom) if m.body(m.geom_bodyid[g]).name.startswith("jupp/")]
    top = max(d.geom_xpos[g][2] + _half_height(m, g) for g in ids)
    bottom = min(d.geom_xpos[g][2] - _half_height(m, g) for g in ids)
    assert top - bottom == pytest.approx(section.height, rel=0.02)
    assert bottom == pytest.approx(0.0, abs=2e-3)  # feet on the carpet
    mass = float(sum(m.body_mass[m.geom_bodyid[g]] for g in ids))
    assert mass == pytest.approx(section.mass, rel=0.02)


def _half_height(m, g) -> float:
    t, s = m.geom_type[g], m.geom_size[g]
    return {6: s[2], 3: s[1] + s[0], 5: s[1], 2: s[0]}[int(t)]  # box, capsule, cylinder, sphere


def _stand(world, b, seconds: float) -> tuple[float, float, float]:
    """Max tilt (deg), min and max base height over the run, sampled every 12 ms."""
    max_tilt, hmin, hmax = 0.0, math.inf, -math.inf
    steps = round(seconds / 0.012)
    for k in range(1, steps + 1):
        b.advance_to(k * 0.012)
        tr = b.read().truth
        max_tilt = max(max_tilt, math.degrees(tilt_rad(tr["base_quat"])))
        h = float(tr["base_pos"][2])
        hmin, hmax = min(hmin, h), max(hmax, h)
    return max_tilt, hmin, hmax


def test_jupp_stands_60_s_on_the_field():
    world, (b,) = make_world()
    h0 = float(b.read().truth["base_pos"][2])
    max_tilt, hmin, hmax = _stand(world, b, 60.0)
    assert max_tilt < 2.0
    assert hmin > h0 - 0.01 and hmax < h0 + 0.01
    forces = b.read().truth["foot_force"]
    assert forces.sum() == pytest.approx(2.3 * 9.81, rel=0.03)  # the feet carry the robot


def test_second_robot_file_builds_and_stands():
    world, (b,) = make_world([{"name": "max"}], robot=robot_section("max.yaml"))
    max_tilt, hmin, _ = _stand(world, b, 20.0)
    assert max_tilt < 2.0
    assert hmin > 0.3
    assert b.read().truth["foot_force"].sum() == pytest.approx(3.0 * 9.81, rel=0.03)


def test_standing_sensors_agree_with_physics():
    yaw = 0.7
    world, (b,) = make_world([{"name": "jupp", "yaw": f"{yaw} rad"}])
    b.advance_to(1.0)  # settle
    acc, gyro, compass, omega = [], [], [], []
    lay = world.built.robots[0]
    for k in range(1, 361):
        b.advance_to(1.0 + k / 180)
        f = b.read()
        acc.append(f.accel_mps2.copy())
        gyro.append(f.gyro_rps.copy())
        compass.append(f.compass_rad)
        # free-joint angular velocity is in the pelvis frame (trunk joint at 0: same axes)
        omega.append(world.data.qvel[lay.root_dof_adr + 3:lay.root_dof_adr + 6].copy())
    acc, gyro, omega = np.array(acc), np.array(gyro), np.array(omega)
    # accelerometer: specific force of gravity, +g up the trunk, x/y ~ 0 (upright)
    assert np.linalg.norm(acc.mean(axis=0)) == pytest.approx(9.81, rel=0.01)
    assert acc.mean(axis=0)[2] == pytest.approx(9.81, rel=0.01)
    assert np.abs(acc.mean(axis=0)[:2]).max() < 0.3
    assert list(f.accel_available) == [True, True, False]
    # gyros: ~0 (the servos' dead band and backlash let the robot sway by well under a degree)
    # and equal to the body's true rate within the configured noise (0.005 rad/s)
    assert np.abs(gyro.mean(axis=0)).max() < 0.02
    np.testing.assert_allclose(gyro.mean(axis=0), omega.mean(axis=0), atol=0.002)
    assert (gyro - omega)[:, 0].std() == pytest.approx(0.005, rel=0.3)
    # compass: the heading (north = +x), within its 2 deg noise
    assert np.mean(compass) == pytest.approx(yaw, abs=math.radians(0.5))
    assert np.std(compass) == pytest.approx(math.radians(2.0), rel=0.3)
    # joints: measured within noise + resolution of the true position
    err = f.joint_pos_rad - f.truth["joint_pos"]
    assert np.abs(err).max() < math.radians(1.2)


def _trajectory(seed: int, seconds: float = 2.0):
    world, (b,) = make_world(seed=seed)
    qs, sens = [], []
    for k in range(1, round(seconds * 180) + 1):
        b.advance_to(k / 180)
        f = b.read()
        if k % 30 == 0:  # wiggle the arms so the trajectory is not trivial
            q = np.zeros(19)
            q[12] = q[15] = 0.5 * math.sin(k / 30)
            b.write_joint_targets(q)
        qs.append(world.data.qpos.copy())
        sens.append(np.concatenate([f.joint_pos_rad, f.accel_mps2, f.gyro_rps, [f.compass_rad]]))
    return np.array(qs), np.array(sens), [(d.kind, d.angle_rad, d.distance_m) for d in f.detections]


def test_same_seed_same_trajectory_bit_for_bit():
    q1, s1, d1 = _trajectory(7)
    q2, s2, d2 = _trajectory(7)
    assert np.array_equal(q1, q2)
    assert np.array_equal(s1, s2)
    assert d1 == d2
    _, s3, _ = _trajectory(8)
    assert not np.array_equal(s1, s3)  # the seed drives the sensor noise


def test_reset_repeats_the_run():
    world, (b,) = make_world(seed=3)
    b.advance_to(0.5)
    first = world.data.qpos.copy()
    b.reset(3)
    b.advance_to(0.5)
    assert np.array_equal(first, world.data.qpos)
