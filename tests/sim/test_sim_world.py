"""The world: field and goals as configured, the ball rolls out on carpet, robots coexist."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from simtest_helpers import make_world, raw_robot_file, robot_section

from sim.model import ModelError, build_world
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection


def test_field_goals_and_ball_match_the_world_section():
    world, _ = make_world()
    m = world.model
    w = raw_robot_file()["world"]
    carpet = m.geom("carpet")
    assert carpet.size[0] == pytest.approx(3.0 + 0.7) and carpet.size[1] == pytest.approx(2.0 + 0.7)
    for colour, sign in (("yellow", 1), ("blue", -1)):
        left = m.geom(f"goal_{colour}_post_left").id
        right = m.geom(f"goal_{colour}_post_right").id
        d = world.data
        gap = d.geom_xpos[left][1] - d.geom_xpos[right][1] - 2 * m.geom_size[left][0]
        assert gap == pytest.approx(1.5)  # goal width between the posts
        assert sign * d.geom_xpos[left][0] > 3.0
        assert m.geom_size[left][1] * 2 == pytest.approx(0.9)  # post height
    ball = m.geom("ball")
    assert ball.size[0] == pytest.approx(0.033)
    assert m.body("ball").mass[0] == pytest.approx(0.057)
    assert w["field"]["source"]


def _roll(rolling_friction: str, speed: float = 1.0, seconds: float = 6.0) -> tuple[float, float]:
    world, _ = make_world(world={"ball": {**raw_robot_file()["world"]["ball"],
                                          "pos": "-2 1 m", "rolling_friction": rolling_friction}})
    world.set_ball(np.array([-2.0, 1.0]), np.array([speed, 0.0]))
    start = world.data.qpos[world.built.ball_qpos_adr]
    world.advance_to(seconds)
    b = world.built
    x = world.data.qpos[b.ball_qpos_adr]
    v = np.linalg.norm(world.data.qvel[b.ball_dof_adr:b.ball_dof_adr + 2])
    return float(x - start), float(v)


def test_ball_rolls_out_on_carpet():
    # 1.5 mm rolling friction on a hollow ball: ~0.27 m/s^2, a 1 m/s roll stops after ~2.2 m
    dist, v = _roll("1.5 mm", seconds=10.0)
    assert 1.5 < dist < 3.0
    assert v < 0.005
    dist_free, v_free = _roll("0 mm")
    assert dist_free > 4.0 and v_free > 0.5  # without rolling friction it keeps rolling


def test_several_robots_in_one_world_stand():
    jupp, max_ = robot_section(), robot_section("max.yaml")
    raw = raw_robot_file()
    ws = WorldSection.model_validate({**raw["world"], "robots": []})
    built = build_world([
        (jupp, RobotInstance(name="jupp", pos="0 0 m")),
        (jupp, RobotInstance(name="sepp", pos="-1 1 m", yaw="90 deg")),
        (max_, RobotInstance(name="max", pos="1 -1 m", yaw="-45 deg")),
    ], ws, PhysicsSection())
    from sim.backend import MujocoBackend, MujocoWorld

    world = MujocoWorld(built, seed=1)
    backends = [MujocoBackend(world, name) for name in ("jupp", "sepp", "max")]
    assert [b.layout.instance for b in backends] == ["jupp", "sepp", "max"]
    assert world.servos.n == 57
    for k in range(1, 5 * 180 + 1):
        for b in backends:
            b.advance_to(k / 180)  # every robot's runner calls it; the world steps once
    assert world.step == 5 * 900
    for b, (x, y), mass in zip(backends, [(0, 0), (-1, 1), (1, -1)], [2.3, 2.3, 3.0], strict=True):
        tr = b.read().truth
        assert tr["base_pos"][:2] == pytest.approx([x, y], abs=0.01)
        assert abs(tr["base_rpy"][0]) < math.radians(2) and abs(tr["base_rpy"][1]) < math.radians(2)
        assert tr["foot_force"].sum() == pytest.approx(mass * 9.81, rel=0.03)
    assert backends[1].read().compass_rad == pytest.approx(math.pi / 2, abs=0.1)
    # joint targets go to the right robot only
    q = np.zeros(19)
    q[backends[2].joint_names.index("left_shoulder_pitch")] = 1.0
    backends[2].write_joint_targets(q)
    world.advance_to(6.0)
    i = backends[2].joint_names.index("left_shoulder_pitch")
    assert backends[2].read().truth["joint_pos"][i] == pytest.approx(1.0, abs=0.05)
    assert abs(backends[0].read().truth["joint_pos"][i]) < 0.02


def test_instance_names_must_be_unique():
    jupp = robot_section()
    with pytest.raises(ModelError, match="unique"):
        build_world([(jupp, RobotInstance(name="a")), (jupp, RobotInstance(name="a"))],
                    WorldSection(ball=None), PhysicsSection())


def test_lying_postures_start_on_the_carpet():
    for posture, sign in (("face_down", -1.0), ("face_up", 1.0)):
        world, (b,) = make_world([{"name": "r", "posture": posture}], ball=False)
        b.advance_to(2.0)
        f = b.read()
        assert f.truth["base_pos"][2] < 0.1  # lying
        assert sign * f.accel_mps2[0] == pytest.approx(9.81, rel=0.05)  # gravity along the trunk x
        assert mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "r/pelvis") >= 0


def test_diverging_physics_is_an_error_not_a_silent_reset():
    from sim.backend import SimulationError

    world, (b,) = make_world(ball=False)
    world.data.qvel[0] = float("nan")
    with pytest.raises(SimulationError, match="physics diverged"):
        b.advance_to(0.1)


def test_non_finite_targets_are_refused():
    _, (b,) = make_world(ball=False)
    q = np.zeros(19)
    q[3] = float("nan")
    with pytest.raises(ValueError, match="left_knee"):
        b.write_joint_targets(q)
    assert np.isfinite(b.targets).all()
