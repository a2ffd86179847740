"""``fall_guard``: the robot layer's reaction to a fall, present in every composition.

A fall is a runtime fault like a NaN sensor value: it must be noticed, logged and handled by the
hierarchy, not only seen in the simulator's ground truth. The detection itself is the robot
layer's ``fallen`` percept (aggregator ``fall_state``, behaviors/robot/perception.py and
percepts.FallDetector: the tilt of the trunk from its fused attitude, the imu agent's
``attitude_rad`` aggregated by the trunk, with an entry threshold held for a while and a lower
exit threshold, so a wobble does not toggle it). robots/jupp.yaml declares that percept on the
robot agent, so the default hierarchy has it; the soccer layer (behaviors/robot/soccer_layer.yaml)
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

With the soccer layer (behaviors/robot/soccer_layer.yaml) the ``get_up`` skill takes over: it reads
the same ``fallen`` percept, logs the fall and plays a get-up routine, and the layer disables
this behavior -- during a routine the trunk passes through upright and tilted again, which a
guard that knows nothing of the routine would log as new falls. (Were both enabled, get_up
would still win ``gait_enable``: same activation, higher declared priority.)

Sensors read (declared in ``sensor_reads``): ``fallen`` (int: 0 upright, 1 face down, 2 face
up) and ``attitude_rad`` (the trunk's (roll, pitch), the same attitude the detector used; only
for the log text).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.attitude import ATTITUDE
from behaviors.robot.perception import FALLEN_SPEC
from behaviors.robot.percepts import UPRIGHT
from framework import Behavior, BehaviorParams, Read, ValueSpec, register_behavior
from framework.params import unit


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
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        "fallen": FALLEN_SPEC, "attitude_rad": ATTITUDE.read(frame="trunk"),
        # a robot with the imu's fault detection (robots/jupp.yaml) says when not to trust it
        "attitude_valid": Read(dtype="bool", optional=True)}

    def setup(self) -> None:
        """Once before t = 0: the number of falls so far (for the log)."""
        self.falls = 0
        self._check_valid = "attitude_valid" in self.sensors

    def activation(self) -> float:
        """Every robot tick: 1 while fallen."""
        return 0.0 if int(self.sensors["fallen"]) == UPRIGHT else 1.0

    def on_activate(self) -> None:
        """The tick the fall is detected: one warning naming the side and the time."""
        self.falls += 1
        att = self.sensors["attitude_rad"]
        r, p = float(att[ATTITUDE.roll_rad]), float(att[ATTITUDE.pitch_rad])
        if self._check_valid and not self.sensors["attitude_valid"]:
            r = p = math.nan  # detected from the camera's horizon: the attitude is not trusted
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


class AttitudeMonitorParams(BehaviorParams):
    # chosen: the camera's image is 80 ms old when it arrives; 3 robot ticks (72 ms) back
    # the attitude describes about the same instant
    image_lag_ticks: int = Field(3, ge=0, le=20, **unit("ticks"),
                                 description="robot ticks back to the attitude that matches "
                                 "the camera image's instant")
    # chosen: a disagreement beyond this (rad, roll or pitch) for longer than hold_s is a fault:
    # walking and playing stay below 0.1 rad, while a gyro bias of 0.5 rad/s tilts the filtered
    # attitude by its time constant times the bias (0.5 rad), an accelerometer bias of b by b / g
    max_diff_rad: float = Field(0.3, gt=0, description="camera and imu attitude disagreeing "
                                "by more than this (roll or pitch) for hold_s is a fault")
    hold_s: float = Field(1.0, gt=0, description="how long the disagreement must last")


@register_behavior("attitude_monitor")
class AttitudeMonitor(Behavior):
    """Robot layer: the imu's attitude against the camera's horizon, the one redundant tilt.

    A bias of the accelerometer or the gyros keeps the imu's own checks (agents/health.py)
    quiet: the readings stay finite, fresh and noisy. The horizon in the image is an independent
    measurement of the same tilt, so a lasting disagreement while both are valid is logged once
    per episode (a warning with both values and the time). It writes nothing and never runs:
    the check is in ``activation`` (every robot tick), which returns 0.

    Sensors read: ``attitude_rad``, ``attitude_valid``, ``horizon_rad``, ``horizon_seen``,
    ``camera_valid``.
    """

    Params = AttitudeMonitorParams
    writes: ClassVar[tuple[str, ...]] = ()
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        "attitude_rad": ValueSpec(shape=(2,), unit="rad"),
        "attitude_valid": ValueSpec(dtype="bool"),
        "horizon_rad": ValueSpec(shape=(2,), unit="rad"),
        "horizon_seen": ValueSpec(dtype="bool"),
        "camera_valid": ValueSpec(dtype="bool"),
    }

    def setup(self) -> None:
        """Once before t = 0: the attitude history (the image lags behind it)."""
        self._hist = np.zeros((self.params.image_lag_ticks + 1, 2))
        self._n = len(self._hist)
        self._i = 0
        self._since: float | None = None
        self._logged = False

    def activation(self) -> float:
        """Every robot tick: compare, log a lasting disagreement once; never active."""
        s = self.sensors
        hist, n = self._hist, self._n
        hist[self._i % n] = s["attitude_rad"]
        self._i += 1
        if not (s["attitude_valid"] and s["camera_valid"] and s["horizon_seen"]):
            self._since = None
            return 0.0
        # np.max(np.abs(past - horizon)) on two plain floats (a NaN wins, as in np.max):
        # 2.3 us -> 0.24 us per robot tick (CPU time, one process, before / after)
        p_r, p_p = hist[self._i % n if self._i >= n else 0].tolist()
        h_r, h_p = s["horizon_rad"].tolist()
        d_r, d_p = abs(p_r - h_r), abs(p_p - h_p)
        diff = d_r if d_r >= d_p or d_r != d_r else d_p
        if diff <= self.params.max_diff_rad:
            self._since = None
        elif self._since is None:
            self._since = self.t
        elif self.t - self._since >= self.params.hold_s and not self._logged:
            self._logged = True
            self.log("warning", f"sensor attitude_rad invalid (disagrees with the camera's "
                                f"horizon by {math.degrees(diff):.0f} deg for "
                                f"{self.t - self._since:.2f} s) at t = {self.t:.3f} s: imu bias?")
        return 0.0
