"""The motion library and its conversion into the limb interfaces (no simulation)."""

import math

import numpy as np
import pytest

from agents.arm import arm_interface_to_joints
from agents.leg_interface import gamma_limit, leg_interface_to_joints
from behaviors.body.motions import library as L
from behaviors.body.motions.keyframes import MotionPlayer
from behaviors.body.motions.whole_body import (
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
            arm_interface_to_joints(a, 0.5, 1.0, qa)
            assert qa == pytest.approx(q[_A[i]], abs=1e-9)
        assert -0.6 < q[_T] < 1.6  # trunk joint range -30..90 deg


def _motion_and_limbs(agents):
    """(motion params, [leg params], [arm params]) of every agent with a ``motion`` behavior."""
    from agents.arm import ArmParams
    from agents.leg import LegParams
    from behaviors.body.motions.whole_body import MotionParams

    for decl in agents.values():
        for b in decl.behaviors.values():
            if b.type == "motion":
                kids = decl.children.values()
                yield (MotionParams(**b.params),
                       [LegParams(**c.params) for c in kids if c.kind == "leg"],
                       [ArmParams(**c.params) for c in kids if c.kind == "arm"])
        yield from _motion_and_limbs(decl.children)


def test_every_composition_gives_the_motion_its_limbs_kinematics():
    """The motion converts with its own params; they must be the limbs' (whole_body.py)."""
    from pathlib import Path

    from framework.composition import load_composition

    root = Path(__file__).resolve().parents[2]
    files = [*sorted((root / "demos").glob("*.yaml")), root / "tests/soccer/kick.yaml"]
    seen = 0
    for path in files:
        for motion, legs, arms in _motion_and_limbs(load_composition(path).agents):
            assert len(legs) == len(arms) == 2, path
            for leg in legs:
                assert (leg.eta_min, leg.knee_min_rad) == (motion.leg_eta_min,
                                                           motion.knee_min_rad), path
            for arm in arms:
                assert (arm.eta_min, arm.elbow_flex_sign) == (motion.arm_eta_min,
                                                              motion.elbow_flex_sign), path
            seen += 1
    assert seen >= 5
