"""Arm interface: hand-derived cases (the arm mirrors the leg interface of section V-A)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.arm import arm_gamma_limit, arm_interface_to_joints


def q_of(angle, gamma, gamma_min=-1.0):
    return arm_interface_to_joints(np.array([*angle, gamma], float), 0.5, 1.0, np.zeros(3),
                                   gamma_min)


def test_straight_arm_passes_the_angles_through():
    np.testing.assert_allclose(q_of([0.2, -0.3], 0.0), [-0.3, 0.2, 0.0])


def test_full_extension_bends_the_elbow_and_keeps_the_shoulder_wrist_line():
    # eta = 1 + 0.5 * (-1) = 0.5: elbow 2 acos(0.5) = 120 deg, shoulder gives back 60 deg
    q = q_of([0.0, 0.0], -1.0)
    np.testing.assert_allclose(q, [-math.pi / 3, 0.0, 2 * math.pi / 3])
    # planar check with equal segments: the wrist stays straight below the shoulder
    upper, fore = q[0], q[0] + q[2]
    assert math.sin(upper) + math.sin(fore) == pytest.approx(0.0, abs=1e-12)


def test_extension_is_clipped_at_the_elbow_limit():
    g_min = arm_gamma_limit(0.5, 2.6)
    assert q_of([0, 0], -10.0, g_min)[2] == pytest.approx(2.6)
    assert q_of([0, 0], -10.0)[2] == pytest.approx(2 * math.pi / 3)  # default: gamma >= -1
    assert q_of([0, 0], 0.7)[2] == 0.0
