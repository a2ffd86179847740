"""The tilt helper of agents/attitude.py on known orientations: the specific force a resting
accelerometer reads is R^T (0, 0, g) for the trunk's rotation R (columns: trunk axes in the
world frame), and the helper must return the angles that built R."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.attitude import G_MPS2, tilt_angle, tilt_from_accel

DEG = math.pi / 180


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _reading(r: np.ndarray) -> np.ndarray:
    return r.T @ np.array([0.0, 0.0, G_MPS2])  # support force, up, in the trunk frame


def test_upright_reads_zero():
    assert tilt_from_accel((0.0, 0.0, G_MPS2)) == (0.0, 0.0)
    assert tilt_angle(0.0, 0.0) == 0.0


@pytest.mark.parametrize("roll_deg", [-80.0, -30.0, 5.0, 45.0, 89.0])
def test_roll_left_side_up_is_positive(roll_deg):
    r = _rx(roll_deg * DEG)  # counter-clockwise about x (seen from behind): left side up
    assert (r[2, 1] > 0) == (roll_deg > 0)  # the trunk's y axis (left) points up
    roll, pitch = tilt_from_accel(_reading(r))
    assert roll == pytest.approx(roll_deg * DEG, abs=1e-12)
    assert pitch == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("pitch_deg", [-89.0, -20.0, 3.0, 60.0, 90.0])
def test_pitch_nose_down_is_positive(pitch_deg):
    r = _ry(pitch_deg * DEG)  # positive about y: x (the nose) turns toward -z
    assert (r[2, 0] < 0) == (pitch_deg > 0)
    roll, pitch = tilt_from_accel(_reading(r))
    assert pitch == pytest.approx(pitch_deg * DEG, abs=1e-7)
    assert roll == pytest.approx(0.0, abs=1e-12)


def test_lying_face_down_face_up_and_on_the_sides():
    assert tilt_from_accel((-G_MPS2, 0.0, 0.0)) == pytest.approx((0.0, math.pi / 2))
    assert tilt_from_accel((G_MPS2, 0.0, 0.0)) == pytest.approx((0.0, -math.pi / 2))
    assert tilt_from_accel((0.0, G_MPS2, 0.0)) == pytest.approx((math.pi / 2, 0.0))  # right side
    assert tilt_from_accel((0.0, -G_MPS2, 0.0)) == pytest.approx((-math.pi / 2, 0.0))


def test_combined_tilt_is_the_angle_of_the_up_axis():
    # yaw, then pitch 30 deg, then roll 40 deg (z-y-x): the trunk's z axis is
    # acos(cos 30 cos 40) from vertical; the helper's angles are those of the x and y axes
    r = _ry(30 * DEG) @ _rx(40 * DEG)
    roll, pitch = tilt_from_accel(_reading(r))
    assert pitch == pytest.approx(30 * DEG)
    assert roll == pytest.approx(math.asin(math.cos(30 * DEG) * math.sin(40 * DEG)))
    assert tilt_angle(roll, pitch) == pytest.approx(math.acos(r[2, 2]))
    assert tilt_angle(math.pi / 2, 0.0) == pytest.approx(math.pi / 2)
    assert tilt_angle(-math.pi / 2, math.pi / 2) == pytest.approx(math.pi / 2)  # clipped


def test_shocks_beyond_g_clip_to_ninety_degrees():
    # the ADXL203 reads up to 1.5 g: an impact must give +-90 deg, not a math domain error
    assert tilt_from_accel((-1.5 * G_MPS2, 1.5 * G_MPS2, 0.0)) == (math.pi / 2, math.pi / 2)
    assert tilt_from_accel((1.5 * G_MPS2, -1.5 * G_MPS2, 0.0)) == (-math.pi / 2, -math.pi / 2)
