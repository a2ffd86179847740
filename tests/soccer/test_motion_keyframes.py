"""Unit tests of the keyframe machinery (behaviors/body/motions/keyframes.py)."""

import numpy as np
import pytest

from behaviors.body.motions.keyframes import Keyframe, Motion, MotionPlayer, min_jerk

JOINTS = ("left_knee", "right_knee", "left_hip_roll", "right_hip_roll")


def _motion():
    return Motion(
        "m",
        (
            Keyframe(1.0, {"left_knee": -1.0, "left_hip_roll": 0.2}),
            Keyframe(0.5, {"right_knee": -0.5}),
        ),
    )


def test_min_jerk_profile():
    assert min_jerk(0.0) == 0.0 and min_jerk(1.0) == 1.0
    assert min_jerk(0.5) == pytest.approx(0.5)
    assert min_jerk(-1) == 0.0 and min_jerk(2) == 1.0
    # zero slope at both ends
    assert min_jerk(1e-3) < 1e-7 and 1 - min_jerk(1 - 1e-3) < 1e-7


def test_player_starts_from_current_pose_and_holds_unnamed_joints():
    p = MotionPlayer(_motion(), JOINTS)
    q0 = np.array([0.1, 0.2, 0.0, 0.3])
    p.start(q0)
    assert p.sample(0.0) == pytest.approx(q0)
    mid = p.sample(0.5)
    assert mid[0] == pytest.approx(0.1 + 0.5 * (-1.1))
    assert mid[1] == pytest.approx(0.2) and mid[3] == pytest.approx(0.3)
    assert p.sample(1.0) == pytest.approx([-1.0, 0.2, 0.2, 0.3])
    assert p.sample(1.5) == pytest.approx([-1.0, -0.5, 0.2, 0.3])
    assert p.sample(9.0) == pytest.approx([-1.0, -0.5, 0.2, 0.3])
    assert p.done(1.5) and not p.done(1.49)
    assert p.duration_s == pytest.approx(1.5)


def test_player_is_continuous():
    p = MotionPlayer(_motion(), JOINTS)
    p.start(np.zeros(4))
    ts = np.linspace(0, 1.5, 1501)
    qs = np.array([p.sample(t).copy() for t in ts])
    assert np.max(np.abs(np.diff(qs, axis=0))) < 0.01


def test_unknown_joint_and_bad_duration_rejected():
    with pytest.raises(ValueError, match="unknown joints"):
        MotionPlayer(Motion("x", (Keyframe(1.0, {"nose": 1.0}),)), JOINTS)
    with pytest.raises(ValueError, match="duration"):
        Keyframe(0.0, {})


def test_mirror_swaps_sides_and_negates_roll():
    def swap(n):
        return n.replace("left_", "@").replace("right_", "left_").replace("@", "right_")

    m = _motion().mirrored("r", swap, lambda n: n.endswith("roll"))
    assert m.keyframes[0].targets_rad == {"right_knee": -1.0, "right_hip_roll": -0.2}
    assert m.keyframes[1].targets_rad == {"left_knee": -0.5}
