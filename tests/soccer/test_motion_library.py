"""The motion library and its conversion into the limb interfaces (no simulation)."""

import math

import numpy as np
import pytest

from agents.arm import arm_interface_to_joints
from agents.leg_interface import gamma_limit, leg_interface_to_joints
from behaviors.motions import library as L
from behaviors.motions.keyframes import MotionPlayer
from behaviors.motions.whole_body import (
    _A,
    _L,
    _T,
    JOINT_NAMES,
    arm_joints_to_interface,
    motions,
)
from sim.schema import HUMANOID_JOINTS


def test_joint_names_are_the_robots():
    assert set(JOINT_NAMES) == set(HUMANOID_JOINTS)
    assert len(JOINT_NAMES) == 19


def test_every_motion_plays_over_the_robot_joints():
    assert set(motions()) == {L.KICK_LEFT, L.KICK_RIGHT, L.GETUP_FRONT, L.GETUP_BACK}
    for m in motions().values():
        p = MotionPlayer(m, JOINT_NAMES)
        p.start(np.zeros(len(JOINT_NAMES)))
        assert 1.0 < p.duration_s < 8.0


def test_right_kick_mirrors_left_kick():
    left, right = L.KICK_LEFT_MOTION, L.KICK_RIGHT_MOTION
    for kl, kr in zip(left.keyframes, right.keyframes, strict=True):
        assert kl.duration_s == kr.duration_s
        assert {L.swap_side(j): q for j, q in kl.targets_rad.items()} == kr.targets_rad


@pytest.mark.parametrize("mid", sorted(L.MOTIONS))
def test_interface_round_trip_reproduces_the_joint_angles(mid):
    """What the trunk writes (leg and arm interfaces) turns back into the designed joints."""
    from agents.leg_interface import joints_to_leg_interface

    p = MotionPlayer(L.MOTIONS[mid], JOINT_NAMES)
    p.start(np.zeros(19))
    gmin = gamma_limit(0.875, math.radians(-150))
    for t in np.linspace(0.0, p.duration_s, 40):
        q = p.sample(t).copy()
        for i in range(2):
            leg, foot, gamma = joints_to_leg_interface(q[_L[i]])
            back = leg_interface_to_joints(leg, foot, gamma, gamma_min=gmin)
            assert back == pytest.approx(q[_L[i]], abs=1e-6)  # acos is steep near a straight knee
            a = np.zeros(3)
            arm_joints_to_interface(q[_A[i]], 0.5, 1.0, a)
            qa = np.zeros(3)
            arm_interface_to_joints(a[:2], a[2], 0.5, 1.0, qa)
            assert qa == pytest.approx(q[_A[i]], abs=1e-9)
        assert -0.6 < q[_T] < 1.6  # trunk joint range -30..90 deg
