"""Leg interface, eqs (1)-(2), against hand-derived cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.leg_interface import (
    ANKLE_PITCH,
    ANKLE_ROLL,
    HIP_PITCH,
    HIP_ROLL,
    KNEE,
    THIGH,
    gamma_limit,
    joints_to_leg_interface,
    leg_interface_to_joints,
)

H = math.acos(0.875)  # half knee angle at gamma = -1, eta_min = 0.875: 0.50536 rad


def q_of(leg, foot, gamma, **kw):
    return leg_interface_to_joints(np.array(leg, float), np.array(foot, float), gamma, **kw)


def test_straight_leg_is_all_zero():
    np.testing.assert_array_equal(q_of([0, 0, 0], [0, 0], 0.0), np.zeros(6))


def test_pure_extension():
    # eta = 1 + (1 - 0.875) * (-1) = 0.875; knee = -2 acos(0.875); hip and ankle pitch +acos(0.875)
    q = q_of([0, 0, 0], [0, 0], -1.0)
    assert q[KNEE] == pytest.approx(-2 * H)
    assert q[HIP_PITCH] == pytest.approx(H)
    assert q[ANKLE_PITCH] == pytest.approx(H)
    assert q[HIP_ROLL] == q[ANKLE_ROLL] == q[THIGH] == 0.0
    assert pytest.approx(0.505360510284157) == H
    # half extension: eta = 0.9375
    q = q_of([0, 0, 0], [0, 0], -0.5)
    assert q[KNEE] == pytest.approx(-2 * math.acos(0.9375))


def test_pure_extension_keeps_hip_ankle_line_and_foot_parallel():
    # planar check with equal thigh and shank: the ankle stays under the hip at eta * length,
    # and the foot stays parallel to the pelvis (sum of pitch joints = 0).
    q = q_of([0, 0, 0], [0, 0], -0.6)
    thigh = q[HIP_PITCH]
    shank = thigh + q[KNEE]
    x = math.sin(thigh) + math.sin(shank)  # forward offset of the ankle, unit segments
    z = math.cos(thigh) + math.cos(shank)
    assert x == pytest.approx(0.0, abs=1e-12)
    assert z / 2 == pytest.approx(1 + 0.125 * -0.6)
    assert q[HIP_PITCH] + q[KNEE] + q[ANKLE_PITCH] == pytest.approx(0.0)


def test_leg_and_foot_angle_untwisted():
    # leg angle goes into the hip, is subtracted from the ankle; foot angle added to the ankle
    q = q_of([0.1, 0.2, 0.0], [0.03, -0.05], 0.0)
    np.testing.assert_allclose(q, [0.0, 0.1, 0.2, 0.0, -0.25, -0.07])


def test_twisted_leg_quarter_turn():
    # theta_Thigh = pi/2: R = [[0, 1], [-1, 0]]; the knee bend is compensated by the hip *roll*
    # (R (0, h) = (h, 0)) while the ankle pitch (below the thigh joint) still gets +h.
    q = q_of([0, 0, math.pi / 2], [0, 0], -1.0)
    np.testing.assert_allclose(q, [math.pi / 2, H, 0.0, -2 * H, H, 0.0], atol=1e-12)


def test_twisted_leg_general():
    y, lr, lp, fr, fp = 0.3, 0.05, -0.1, 0.02, 0.04
    q = q_of([lr, lp, y], [fr, fp], -1.0)
    c, s = math.cos(y), math.sin(y)
    # eq (1): (lr, lp) + [[c, s], [-s, c]] (0, H)
    assert q[HIP_ROLL] == pytest.approx(lr + s * H)
    assert q[HIP_PITCH] == pytest.approx(lp + c * H)
    # eq (2): (0, H) + [[c, -s], [s, c]] (fr - lr, fp - lp)
    assert q[ANKLE_ROLL] == pytest.approx(c * (fr - lr) - s * (fp - lp))
    assert q[ANKLE_PITCH] == pytest.approx(H + s * (fr - lr) + c * (fp - lp))
    assert q[THIGH] == y


def test_vectorised_matches_rows_and_out_is_filled_in_place():
    rng = np.random.default_rng(1)
    leg = rng.uniform(-0.4, 0.4, (50, 3))
    foot = rng.uniform(-0.3, 0.3, (50, 2))
    gamma = rng.uniform(-1, 0, 50)
    out = np.empty((50, 6))
    res = leg_interface_to_joints(leg, foot, gamma, out=out)
    assert res is out
    for i in range(50):
        np.testing.assert_allclose(out[i], q_of(leg[i], foot[i], gamma[i]))


def test_inverse_roundtrip():
    rng = np.random.default_rng(2)
    leg = rng.uniform(-0.5, 0.5, (100, 3))
    foot = rng.uniform(-0.5, 0.5, (100, 2))
    gamma = rng.uniform(-3, 0, 100)
    q = leg_interface_to_joints(leg, foot, gamma, gamma_min=-10)
    leg2, foot2, gamma2 = joints_to_leg_interface(q)
    np.testing.assert_allclose(leg2, leg, atol=1e-12)
    np.testing.assert_allclose(foot2, foot, atol=1e-12)
    np.testing.assert_allclose(gamma2, gamma, atol=1e-9)


def test_extension_is_clipped_to_the_knee_and_to_straight():
    g_min = gamma_limit(0.875, -2.3)
    assert math.cos(1.15) == pytest.approx(1 + 0.125 * g_min)
    q = q_of([0, 0, 0], [0, 0], -50.0, gamma_min=g_min)
    assert q[KNEE] == pytest.approx(-2.3)
    q = q_of([0, 0, 0], [0, 0], 0.5)  # longer than straight is impossible: straight
    assert q[KNEE] == 0.0
    assert np.isfinite(q_of([0, 0, 0], [0, 0], -1e9)).all()


def test_nan_is_an_error_not_a_joint_target():
    with pytest.raises(ValueError, match="non-finite"):
        q_of([math.nan, 0, 0], [0, 0], 0.0)
    with pytest.raises(ValueError):
        gamma_limit(1.2, -2.0)


def test_arguments_broadcast_and_a_strided_out_is_filled():
    """One gamma for many legs, one foot for all, an ``out`` that is a column slice."""
    from agents.leg_interface import leg_to_joints

    rng = np.random.default_rng(7)
    leg = rng.uniform(-1, 1, (4, 3))
    foot = rng.uniform(-1, 1, 2)
    big = np.zeros((4, 8))
    res = leg_interface_to_joints(leg, foot, -0.4, 0.875, -1.2, out=big[:, 1:7])
    assert res.base is big
    for i in range(4):
        assert big[i, 1:7].tolist() == list(leg_to_joints(*leg[i], *foot, -0.4, 0.875, -1.2))
    np.testing.assert_array_equal(big[:, [0, 7]], 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        leg_to_joints(0.0, math.nan, 0.0, 0.0, 0.0, 0.0, 0.875, -1.0)
