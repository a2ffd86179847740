"""3D world logging from a MuJoCo model (sim/rerun_world.py), checked by reading the .rrd back.

The model is a small MjSpec built here (a capsule-legged trunk with a camera, a free ball, a
goal post and a field plane), so the test needs nothing from the robot files.
"""

from __future__ import annotations

import math

import mujoco
import pytest
import rerun as rr
from inspect_rrd import at, read_recording

from framework.recording.paths import t_ns
from sim.rerun_world import MujocoWorldLog


def small_model() -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    wb = spec.worldbody
    wb.add_geom(name="field", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3.0, 2.0, 0.1],
                rgba=[0.1, 0.6, 0.1, 1])
    wb.add_geom(name="goal_post", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.05, 0.4, 0],
                pos=[3.0, 0.7, 0.4])
    goal = wb.add_body(name="goal", pos=[-3.0, 0.0, 0.0])  # welded to the world: static
    goal.add_geom(name="crossbar", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.75, 0.05],
                  pos=[0, 0, 0.9])
    trunk = wb.add_body(name="robot/trunk", pos=[0, 0, 0.5])
    trunk.add_freejoint()
    trunk.add_geom(name="torso", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.08, 0.1],
                   mass=1.0)
    trunk.add_camera(name="eye", pos=[0.05, 0, 0.08], fovy=60.0)
    leg = trunk.add_body(name="leg", pos=[0, 0.05, -0.1])
    leg.add_joint(name="hip", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    leg.add_geom(name="shank", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.02, 0.1, 0],
                 pos=[0, 0, -0.1], mass=0.2)
    ball = wb.add_body(name="ball", pos=[0.5, 0.0, 0.3])
    ball.add_freejoint()
    ball.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.045, 0, 0], mass=0.06)
    return spec.compile()


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    model = small_model()
    data = mujoco.MjData(model)
    path = tmp_path_factory.mktemp("world") / "world.rrd"
    rec = rr.RecordingStream("jupp_test_world")
    rec.save(str(path))
    world = MujocoWorldLog(model, data, capacity=7)  # small capacity: several flushes
    world.log_static(rec)
    samples = {}
    for k in range(20):
        mujoco.mj_step(model, data)
        t = k * 0.01
        world.record(t_ns(t))
        samples[t_ns(t)] = (data.xpos.copy(), data.xquat.copy())
    world.flush()
    rec.flush()
    rec.disconnect()
    return model, read_recording(path), samples


def test_static_shapes_and_camera(recorded):
    _model, rec, _ = recorded
    assert "world/static/field" in rec and "world/static/goal_post" in rec
    assert rec["world/bodies/robot.trunk/torso"]["Boxes3D:half_sizes"][1][0][0] == pytest.approx(
        [0.05, 0.08, 0.1])
    # capsule: MuJoCo centres it, Rerun starts it at the origin; length is the full 2*half
    shank = rec["world/bodies/leg/shank"]
    assert shank["Capsules3D:lengths"][1][0] == pytest.approx([0.2])
    assert shank["Capsules3D:translations"][1][0][0] == pytest.approx([0, 0, -0.1])
    assert shank["Transform3D:translation"][1][0][0] == pytest.approx([0, 0, -0.1], abs=1e-6)
    assert rec["world/bodies/ball/ball"]["Ellipsoids3D:half_sizes"][1][0][0] == pytest.approx(
        [0.045] * 3)
    eye = rec["world/bodies/robot.trunk/eye"]
    focal = eye["Pinhole:image_from_camera"][1][0][0]
    # fov_y 60 degrees on a 480 px high image: f = 240 / tan(30 deg)
    assert focal[4] == pytest.approx(240 / math.tan(math.radians(30)), rel=1e-5)


def test_body_poses_equal_mujoco_at_the_same_times(recorded):
    _model, rec, samples = recorded
    trunk = rec["world/bodies/robot.trunk"]
    ball = rec["world/bodies/ball"]
    assert len(trunk["Transform3D:translation"][0]) == len(samples)
    for tn, (xpos, xquat) in samples.items():
        # Rerun stores transforms as float32: compare to 1e-6 m / 1e-6
        assert at(trunk["Transform3D:translation"], tn)[0] == pytest.approx(xpos[2], abs=1e-6)
        w, x, y, z = xquat[2]
        assert at(trunk["Transform3D:quaternion"], tn)[0] == pytest.approx([x, y, z, w], abs=1e-6)
        assert at(ball["Transform3D:translation"], tn)[0] == pytest.approx(xpos[4], abs=1e-6)
    # the goal is welded to the world: one static pose, no time series
    goal = rec["world/bodies/goal"]["Transform3D:translation"]
    assert goal[0] is None and goal[1][0][0] == pytest.approx([-3.0, 0.0, 0.0])
    assert rec["world/bodies/goal/crossbar"]["Boxes3D:half_sizes"][1][0][0] == pytest.approx(
        [0.05, 0.75, 0.05])
    # the ball falls under gravity, so the logged heights really change over time
    zs = [v[0][2] for v in ball["Transform3D:translation"][1]]
    assert zs[-1] < zs[0]


def test_resting_bodies_are_not_repeated(tmp_path):
    """``drop_repeats`` (default detail): a body whose stored (float32) pose does not change is
    sent as the ends of its constant run; the latest-at pose is unchanged at every sample."""
    from inspect_rrd import latest_at

    model = small_model()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)  # no stepping: every body rests where it was put
    path = tmp_path / "rest.rrd"
    rec = rr.RecordingStream("jupp_test_world_rest")
    rec.save(str(path))
    world = MujocoWorldLog(model, data)
    world.drop_repeats = True
    world.log_static(rec)
    times = [t_ns(k * 0.05) for k in range(10)]
    ball = model.body("ball").id
    for k, tn in enumerate(times):
        if k == 6:
            data.xpos[ball, 0] += 0.1  # the ball moves once
        world.record(tn)
    world.flush()
    rec.flush()
    rec.disconnect()
    got = read_recording(path)
    trunk = got["world/bodies/robot.trunk"]["Transform3D:translation"]
    assert [int(t) for t in trunk[0]] == [times[0], times[-1]]
    balls = got["world/bodies/ball"]["Transform3D:translation"]
    assert [int(t) for t in balls[0]] == [times[0], times[5], times[6], times[-1]]
    for k, tn in enumerate(times):
        assert latest_at(balls, tn)[0][0] == pytest.approx(0.5 + (0.1 if k >= 6 else 0.0))
