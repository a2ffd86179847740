"""``fall_guard``: the robot layer's reaction to a fall, present in every composition.

A fall is a runtime fault like a NaN sensor value: it must be noticed, logged and handled by the
hierarchy, not only seen in the simulator's ground truth. The detection itself is the robot
layer's ``fallen`` percept (aggregator ``fall_state``, behaviors/perception.py and
percepts.FallDetector: the tilt of gravity in the trunk frame from the trunk's mean
accelerometer, with an entry threshold held for a while and a lower exit threshold, so a
wobble does not toggle it). robots/jupp.yaml declares that percept on the robot agent, so the
default hierarchy has it; the soccer layer (behaviors/soccer_layer.yaml) uses the same sensor
for its ``get_up`` skill.

This behavior does the rest:

* **Log once per fall.** ``on_activate`` (the tick ``fallen`` becomes non-zero) writes one
  warning, "fall detected: face down at t = 1.25 s (pitch 84 deg, roll 3 deg)", with the side
  the trunk lies on: face down / face up from the sign of the forward tilt, "on its left/right
  side" when the roll dominates (the detector itself only tells down from up, which is what the
  get-up routines need). ``on_deactivate`` logs when the robot is upright again.
* **Stop stepping.** While fallen it writes ``gait_enable`` = False, so the trunk's ``stand``
  inhibits the gait: the legs stop swinging on the floor. The value is held after the robot is
  upright again; a skill that walks writes True (the default composition then simply stands).

With the soccer layer (behaviors/soccer_layer.yaml) the ``get_up`` skill takes over: it reads
the same ``fallen`` percept, logs the fall and plays a get-up routine, and the layer disables
this behavior -- during a routine the trunk passes through upright and tilted again, which a
guard that knows nothing of the routine would log as new falls. (Were both enabled, get_up
would still win ``gait_enable``: same activation, higher declared priority.)

Sensors read: ``fallen`` (int: 0 upright, 1 face down, 2 face up) and ``fall_accel_mps2`` (the
trunk accelerometer's mean over the robot tick, x forward, y left, only for the log text).
"""

from __future__ import annotations

import math
from typing import ClassVar

from behaviors.percepts import GRAVITY_MPS2, UPRIGHT
from framework import Behavior, BehaviorParams, register_behavior


class FallGuardParams(BehaviorParams):
    pass


def describe_fall(state: int, accel_x_mps2: float, accel_y_mps2: float) -> tuple[str, float,
                                                                                   float]:
    """(side text, pitch deg, roll deg) for the log, from the state and the accelerometer.

    Resting, the accelerometer measures the support force (up): leaning forward by p it reads
    a_x = -g sin p, so pitch = asin(-a_x / g) (nose down > 0); rolled by r (left side up > 0)
    it reads a_y = g sin r, so roll = asin(a_y / g) (the imu agent's conventions).
    """
    if not math.isfinite(accel_x_mps2 + accel_y_mps2):  # a sensor fault: the state decides
        return ("face down" if state == 1 else "face up"), math.nan, math.nan
    sx = max(-1.0, min(1.0, -accel_x_mps2 / GRAVITY_MPS2))
    sy = max(-1.0, min(1.0, accel_y_mps2 / GRAVITY_MPS2))
    pitch, roll = math.degrees(math.asin(sx)), math.degrees(math.asin(sy))
    if abs(roll) > abs(pitch):
        side = "on its right side" if roll > 0 else "on its left side"
    else:
        side = "face down" if state == 1 else "face up"
    return side, pitch, roll


@register_behavior("fall_guard")
class FallGuard(Behavior):
    """Robot layer: log each fall once and stop the gait while the robot lies on the floor.

    Activation: 1 while the ``fallen`` percept is non-zero. Writes ``gait_enable`` = False.
    """

    Params = FallGuardParams
    writes: ClassVar[tuple[str, ...]] = ("gait_enable",)

    def setup(self) -> None:
        """Once before t = 0: the number of falls so far (for the log)."""
        self.falls = 0

    def activation(self) -> float:
        """Every robot tick: 1 while fallen."""
        return 0.0 if int(self.sensors["fallen"]) == UPRIGHT else 1.0

    def on_activate(self) -> None:
        """The tick the fall is detected: one warning naming the side and the time."""
        self.falls += 1
        acc = self.sensors.get("fall_accel_mps2")
        ax, ay = (float(acc[0]), float(acc[1])) if acc is not None else (math.nan, math.nan)
        side, pitch, roll = describe_fall(int(self.sensors["fallen"]), ax, ay)
        self.log("warning", f"fall detected: {side} at t = {self.t:.2f} s "
                            f"(pitch {pitch:.0f} deg, roll {roll:.0f} deg; fall {self.falls}); "
                            "gait stopped")

    def execute(self) -> None:
        """Every robot tick while fallen: no stepping on the floor."""
        self.write("gait_enable", False)

    def on_deactivate(self) -> None:
        """The tick the robot is upright again."""
        self.log("info", f"upright again at t = {self.t:.2f} s")
