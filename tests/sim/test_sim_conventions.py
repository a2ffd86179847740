"""The joint sign conventions of robots/jupp.yaml match the paper's leg interface, eqs (1)-(2).

Each case puts a leg-interface command through the forward function
(:func:`agents.leg_interface.leg_interface_to_joints`), sets the joints of the built MuJoCo model
and checks the geometry: where the ankle is relative to the hip (leg angle, leg extension) and
how the foot plate is oriented relative to the pelvis plate (foot angle). Left and right legs
are checked alike: positive roll is outward, positive yaw turns the toe outward on both sides.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from simtest_helpers import robot_section

from agents.leg_interface import leg_interface_to_joints
from sim.model import build_world
from sim.schema import LEG_JOINTS
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection

L = robot_section().leg_length  # hip-to-ankle, from robots/jupp.yaml


@pytest.fixture(scope="module")
def kin():
    section = robot_section()
    built = build_world([(section, RobotInstance(name="r"))], WorldSection(ball=None),
                        PhysicsSection())
    model = built.model
    data = mujoco.MjData(model)
    return model, data, built.robots[0]


def _pose(kin, side: str, leg_angle, foot_angle, gamma):
    model, data, lay = kin
    mujoco.mj_resetData(model, data)
    q = leg_interface_to_joints(np.array(leg_angle), np.array(foot_angle), gamma, gamma_min=-3)
    for name, v in zip(LEG_JOINTS, q, strict=True):
        data.qpos[lay.qpos_adr[lay.joint_names.index(f"{side}_{name}")]] = v
    mujoco.mj_kinematics(model, data)
    pelvis = model.body("r/pelvis").id
    hip = model.body(f"r/{side}_hip_block").id
    ankle = model.body(f"r/{side}_ankle_block").id
    foot = model.body(f"r/{side}_foot").id
    Rp = data.xmat[pelvis].reshape(3, 3)
    rel = Rp.T @ (data.xpos[ankle] - data.xpos[hip])  # ankle in the pelvis frame
    Rf = Rp.T @ data.xmat[foot].reshape(3, 3)  # foot plate in the pelvis frame
    return rel, Rf


@pytest.mark.parametrize("side,out", [("left", 1.0), ("right", -1.0)])
def test_zero_pose_is_straight_leg(kin, side, out):
    rel, Rf = _pose(kin, side, [0, 0, 0], [0, 0], 0.0)
    np.testing.assert_allclose(rel, [0, 0, -L], atol=1e-9)
    np.testing.assert_allclose(Rf, np.eye(3), atol=1e-9)


@pytest.mark.parametrize("side", ["left", "right"])
def test_leg_pitch_positive_is_in_front(kin, side):
    rel, Rf = _pose(kin, side, [0, 0.3, 0], [0, 0], 0.0)
    np.testing.assert_allclose(rel, [L * math.sin(0.3), 0, -L * math.cos(0.3)], atol=1e-9)
    np.testing.assert_allclose(Rf, np.eye(3), atol=1e-9)  # foot stays parallel to the pelvis


@pytest.mark.parametrize("side,out", [("left", 1.0), ("right", -1.0)])
def test_leg_roll_positive_is_outward(kin, side, out):
    rel, Rf = _pose(kin, side, [0.2, 0, 0], [0, 0], 0.0)
    np.testing.assert_allclose(rel, [0, out * L * math.sin(0.2), -L * math.cos(0.2)], atol=1e-9)
    np.testing.assert_allclose(Rf, np.eye(3), atol=1e-9)


@pytest.mark.parametrize("side,out", [("left", 1.0), ("right", -1.0)])
def test_leg_yaw_positive_turns_toe_outward(kin, side, out):
    _, Rf = _pose(kin, side, [0, 0, 0.3], [0, 0], 0.0)
    toe = Rf[:, 0]
    np.testing.assert_allclose(toe, [math.cos(0.3), out * math.sin(0.3), 0], atol=1e-9)


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("gamma", [-0.5, -1.0])
def test_leg_extension_shortens_straight_down(kin, side, gamma):
    rel, Rf = _pose(kin, side, [0, 0, 0], [0, 0], gamma)
    eta = 1 + (1 - 0.875) * gamma
    np.testing.assert_allclose(rel, [0, 0, -eta * L], atol=1e-9)
    np.testing.assert_allclose(Rf, np.eye(3), atol=1e-9)


def test_knee_negative_bends_backward(kin):
    model, data, lay = kin
    _pose(kin, "left", [0, 0, 0], [0, 0], 0.0)
    data.qpos[lay.qpos_adr[lay.joint_names.index("left_knee")]] = -0.5
    mujoco.mj_kinematics(model, data)
    ankle = data.xpos[model.body("r/left_ankle_block").id]
    knee = data.xpos[model.body("r/left_shank").id]
    assert ankle[0] < knee[0] - 0.05  # the shank swings back, the knee points forward


@pytest.mark.parametrize("side,out", [("left", 1.0), ("right", -1.0)])
def test_foot_angle_signs(kin, side, out):
    _, Rf = _pose(kin, side, [0, 0, 0], [0, 0.2], 0.0)
    assert Rf[2, 0] == pytest.approx(math.sin(0.2))  # foot pitch > 0 lifts the toe
    _, Rf = _pose(kin, side, [0, 0, 0], [0.2, 0], 0.0)
    assert out * Rf[2, 1] == pytest.approx(math.sin(0.2))  # foot roll > 0 lifts the outer edge


@pytest.mark.parametrize("side", ["left", "right"])
def test_twisted_bent_leg_keeps_ankle_under_hip(kin, side):
    # eq (1) rotates the knee compensation by the thigh yaw: with leg angle (0, 0, yaw) and a
    # bent knee, the ankle stays below the hip and the foot stays level. The paper's rotation of
    # the compensation into hip roll/pitch is exact only to first order (two hip rotations in
    # sequence are not the planar rotation R), so a few millimetres / hundredths of a radian
    # remain at yaw 0.3 rad with the knee bent to gamma = -1.
    rel, Rf = _pose(kin, side, [0, 0, 0.3], [0, 0], -1.0)
    np.testing.assert_allclose(rel, [0, 0, -0.875 * L], atol=3e-3)
    assert abs(Rf[2, 0]) < 0.02 and abs(Rf[2, 1]) < 0.02
