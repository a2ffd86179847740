"""``fall_guard``: the robot layer's reaction to a fall, present in every composition.

A fall is a runtime fault like a NaN sensor value: it must be noticed, logged and handled by the
hierarchy, not only seen in the simulator's ground truth. The detection itself is the robot
layer's ``fallen`` percept (aggregator ``fall_state``, behaviors/perception.py and
percepts.FallDetector: the tilt of the trunk from its fused attitude, the imu agent's
``attitude_rad`` aggregated by the trunk, with an entry threshold held for a while and a lower
exit threshold, so a wobble does not toggle it). robots/jupp.yaml declares that percept on the
robot agent, so the default hierarchy has it; the soccer layer (behaviors/soccer_layer.yaml)
uses the same sensor for its ``get_up`` skill.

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

Sensors read: ``fallen`` (int: 0 upright, 1 face down, 2 face up) and ``attitude_rad`` (the
trunk's (roll, pitch), the same attitude the detector used; only for the log text).
"""

from __future__ import annotations

import math
from typing import ClassVar

from behaviors.percepts import UPRIGHT
from framework import Behavior, BehaviorParams, register_behavior


class FallGuardParams(BehaviorParams):
    pass


def describe_fall(state: int, roll_rad: float, pitch_rad: float) -> tuple[str, float, float]:
    """(side text, roll deg, pitch deg) for the log, from the state and the trunk's attitude.

    agents/attitude.py conventions: roll > 0 = left side up, so a dominant positive roll is
    lying on the right side; pitch > 0 = nose down.
    """
    if not math.isfinite(roll_rad + pitch_rad):  # a sensor fault: the state decides
        return ("face down" if state == 1 else "face up"), math.nan, math.nan
    roll, pitch = math.degrees(roll_rad), math.degrees(pitch_rad)
    if abs(roll) > abs(pitch):
        side = "on its right side" if roll > 0 else "on its left side"
    else:
        side = "face down" if state == 1 else "face up"
    return side, roll, pitch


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
        att = self.sensors.get("attitude_rad")
        r, p = (float(att[0]), float(att[1])) if att is not None else (math.nan, math.nan)
        if not self.sensors.get("attitude_valid", True):  # detected from the camera's horizon
            r = p = math.nan
        side, roll, pitch = describe_fall(int(self.sensors["fallen"]), r, p)
        self.log("warning", f"fall detected: {side} at t = {self.t:.2f} s "
                            f"(pitch {pitch:.0f} deg, roll {roll:.0f} deg; fall {self.falls}); "
                            "gait stopped")

    def execute(self) -> None:
        """Every robot tick while fallen: no stepping on the floor."""
        self.write("gait_enable", False)

    def on_deactivate(self) -> None:
        """The tick the robot is upright again."""
        self.log("info", f"upright again at t = {self.t:.2f} s")
