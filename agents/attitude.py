"""Attitude conventions of the whole robot: the one value of g and the one tilt formula.

The paper's example of an abstract sensor is the attitude fused from accelerometer and gyros.
Here it is: the ``imu`` agent (agents/sensors.py) fuses them into ``attitude_rad`` = (roll,
pitch), the trunk aggregates that, and everything above (the robot layer's ``fallen`` percept,
``fall_guard``'s log, ``get_up``, attitude feedback of the gait) reads the trunk's attitude.
Nothing else derives a tilt from the accelerometer, so the conventions live in this module only.

Conventions (REP-103: x forward, y left, z up, trunk frame):

- ``roll`` > 0: the left side is up (rotation about x, counter-clockwise seen from behind);
  precisely the angle of the trunk's y axis above the horizontal.
- ``pitch`` > 0: the nose is down; the angle of the trunk's x axis below the horizontal.

These are the angles a dual-axis accelerometer (Jupp's ADXL203, x and y only) can measure: at
rest it reads the support force, +g along world up, whose trunk-frame components are
``a_x = -g sin(pitch)`` and ``a_y = g sin(roll)``. Without a z axis the quadrant is unknown, so
each angle lies in [-90, 90] deg: lying face down is pitch ~ +90 deg, face up ~ -90 deg, on the
right side roll ~ +90 deg (left side up), on the left side ~ -90 deg. For small tilts they equal
the Euler roll and pitch; sim/truth.py's ``base_rpy`` follows the same signs.

g: MuJoCo's default gravity, 9.81 m/s^2, which the simulated world uses (sim/model.py does not
set ``option.gravity``; tests/sim/test_sim_attitude.py checks that the model's gravity is this
value). It is also Bonn's local gravity to three digits. sim/units.py's ``g0`` = 9.80665 m/s^2
is a different thing: the unit "standard gravity" in which sensor ranges are written
("1.5 g0"), not the gravity the accelerometer measures.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from framework import Fields

G_MPS2 = 9.81

#: the attitude's components (REP-103 rotations about the trunk's x and y axes: roll > 0 lifts
#: the left side, pitch > 0 lowers the nose), and its rate's
ATTITUDE = Fields(roll_rad="rad", pitch_rad="rad")
ATTITUDE_RATE = Fields(roll_rad_s="rad/s", pitch_rad_s="rad/s")


def tilt_from_accel(a: Sequence[float]) -> tuple[float, float]:
    """(roll, pitch) in rad from a specific-force reading ``a`` (x forward, y left; m/s^2).

    Exact for a resting trunk. Each component is clipped to g first, so that shocks and the
    dynamic accelerations of walking (up to the sensor's 1.5 g range) give +-90 deg instead of
    an undefined asin.
    """
    roll = math.asin(max(-1.0, min(1.0, a[1] / G_MPS2)))
    pitch = math.asin(max(-1.0, min(1.0, -a[0] / G_MPS2)))
    return roll, pitch


def tilt_angle(roll_rad: float, pitch_rad: float) -> float:
    """Angle (rad, 0..pi/2) between the trunk's z axis and the vertical, from (roll, pitch).

    With the conventions above the trunk's up axis has horizontal components sin(pitch) and
    sin(roll) (the accelerometer's a_x, a_y over g), so the tilt is asin of their norm, clipped
    at 90 deg: the angle at which a dual-axis sensor can no longer tell lying from overturned.
    """
    return math.asin(min(1.0, math.hypot(math.sin(roll_rad), math.sin(pitch_rad))))
