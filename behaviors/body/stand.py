"""``stand``: hold a standing pose in the trunk layer (and so in every limb below it).

Activation: 1 while the robot's ``gait_enable`` actuator is False (``always: true`` makes it
unconditional, e.g. for a robot that should only stand). In the robot file it inhibits the
``gait`` behavior of the same layer, so standing is "the gait inhibited", and releasing it lets
the gait fade in from this pose (behaviors/body/gait_engine.py). On activation it blends from the
targets the trunk held (mid-step, say) to the standing pose over ``fade_s`` with a raised
cosine, so stopping never jumps either.

The pose is given in the limb interfaces (not in joint space): ``leg`` in
:data:`agents.leg_interface.LEG_COMMAND` order (leg roll, pitch, yaw, foot roll, pitch, gamma),
``arm`` in :data:`agents.arm.ARM_COMMAND` order (roll, pitch, extension), and the trunk joint
pitch. The interfaces are mirror-symmetric, so one pose serves every leg (every arm): the
behavior writes it into every row of the trunk's per-child ``leg_command`` (``arm_command``)
and needs no names. It does not write ``gait_velocity``: the trunk's actuator reads 0 on any tick
the gait does not write it (agents/trunk.py).

Attitude feedback while standing (``feedback.enabled``): the ankle and hip strategy of
behaviors/body/attitude_feedback.py, with the same gains' meaning, added to the pose. It reuses
:class:`AttitudeFeedback` with one reference bin: standing has no cycle, so the reference is the
standing attitude itself, learned slowly while quiet (``ref_weight`` per tick, not per cycle),
first set when the blend into the pose is over (the blend's own motion is no disturbance) and
reset on activation. Standing has no swing leg, so the lunge terms stay 0. The gains and what
they were measured to do are in robots/jupp.yaml.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.attitude import ATTITUDE, ATTITUDE_RATE
from behaviors.body.attitude_feedback import AttitudeFeedback, AttitudeFeedbackParams
from behaviors.body.limbs import LegNames, WritesLimbs, side_rows
from framework import Behavior, BehaviorParams, Read, register_behavior
from framework.params import bounded, unit

_ANGLE = bounded(-math.pi, math.pi)


class StandParams(BehaviorParams):
    # the leg and arm interface values are angles, and extensions in [-1, 0] (within the same
    # bound)
    leg: list[_ANGLE] = Field(default_factory=lambda: [0.0] * 6, min_length=6, max_length=6,
                              description="leg roll, pitch, yaw, foot roll, pitch (rad), gamma")
    arm: list[_ANGLE] = Field(default_factory=lambda: [0.15, 0.0, -0.3], min_length=3,
                              max_length=3, description="arm roll, pitch (rad), extension")
    trunk_pitch: float = Field(
        0.0, ge=-math.pi / 2, le=math.pi / 2, **unit("rad"),
        description="trunk joint pitch of the standing pose")
    fade_s: float = Field(default=0.5, ge=0.0, description="s, blend into the pose")
    always: bool = Field(
        False,
        description="true: active whatever the robot layer asks (a test pose); false: while "
                    "gait_enable is false")
    feedback: AttitudeFeedbackParams = Field(
        default_factory=AttitudeFeedbackParams,
        description="attitude feedback while standing: ankle and hip strategy against the "
        "standing attitude (behaviors/body/attitude_feedback.py, ref_bins 1); off by default")
    legs: LegNames = Field(default_factory=LegNames,
                           description="the trunk's children that are the left and right leg "
                           "(the feedback's roll terms have a side)")


@register_behavior("stand")
class Stand(WritesLimbs, Behavior):
    """Hold the standing pose (trunk layer); inhibits the gait while active."""

    Params = StandParams
    writes: ClassVar[tuple[str, ...]] = ("leg_command", "arm_command", "trunk_pitch")
    limb_params: ClassVar[dict[str, str]] = {"legs": "leg_command"}
    config_reads: ClassVar[dict] = {
        "gait_enable": Read(dtype="bool", doc="False: stand"),
    }
    # the trunk's attitude for the feedback; optional (a stand without feedback needs no imu)
    sensor_reads: ClassVar[dict] = {
        "attitude_rad": ATTITUDE.read(optional=True, frame="trunk", doc="fused trunk attitude"),
        "attitude_rate_rad_s": ATTITUDE_RATE.read(optional=True, frame="trunk",
                                                  doc="the x, y gyros"),
    }

    def setup(self) -> None:
        """Once before t = 0: the pose as arrays, one row per limb row of the trunk."""
        p, a = self.params, self.actuators
        self._legs = np.empty_like(a["leg_command"])
        self._legs[...] = p.leg
        self._arms = np.empty_like(a["arm_command"])
        self._arms[...] = p.arm
        self._from_legs = np.zeros_like(self._legs)
        self._from_arms = np.zeros_like(self._arms)
        self._from_trunk = 0.0
        self._out_legs = np.zeros_like(self._legs)
        self._out_arms = np.zeros_like(self._arms)
        self._t = 0.0
        fp = p.feedback
        self.feedback = AttitudeFeedback(fp) if fp.enabled else None
        if self.feedback is not None:
            missing = [n for n in self.sensor_reads if n not in self.sensors]
            if missing:
                raise ValueError(f"feedback.enabled needs the trunk sensors {missing} (the "
                                 "imu's attitude, aggregated by the trunk)")
            self._att = self.sensors["attitude_rad"]
            self._rate = self.sensors["attitude_rate_rad_s"]
            self._rows = side_rows(self, "legs")
            self._pair = np.zeros((2, self._legs.shape[1]))

    def activation(self) -> float:
        """Every tick: 1 while the robot layer does not ask to step (or ``always``)."""
        if self.params.always:
            return 1.0
        return 0.0 if self.config["gait_enable"] else 1.0

    def on_activate(self) -> None:
        """The tick standing starts: remember the current targets to blend from."""
        a = self.actuators
        self._from_legs[...] = a["leg_command"]
        self._from_arms[...] = a["arm_command"]
        self._from_trunk = float(a["trunk_pitch"])
        self._t = 0.0
        if self.feedback is not None:
            self.feedback.reset()

    def execute(self) -> None:
        """Every tick while active: blend into the standing pose, then hold it."""
        self._t += self.dt
        fade_s = self.params.fade_s
        f = 1.0 if self._t >= fade_s else 0.5 - 0.5 * math.cos(math.pi * self._t / fade_s)
        np.multiply(self._legs, f, out=self._out_legs)
        self._out_legs += (1.0 - f) * self._from_legs
        np.multiply(self._arms, f, out=self._out_arms)
        self._out_arms += (1.0 - f) * self._from_arms
        fb = self.feedback
        # not while blending: the pose's own motion is no disturbance, and the reference is
        # the attitude the pose settles at (its first visit sets it)
        if fb is not None and f == 1.0:
            att, rate = self._att, self._rate
            fb.update(float(att[0]), float(att[1]), float(rate[0]), float(rate[1]), 0.0,
                      self.dt)
            pair, rows = self._pair, self._rows
            np.take(self._out_legs, rows, axis=0, out=pair)
            fb.apply_posture(pair, self.dt)
            self._out_legs[rows] = pair
        self.write("leg_command", self._out_legs)
        self.write("arm_command", self._out_arms)
        self.write("trunk_pitch", f * self.params.trunk_pitch + (1.0 - f) * self._from_trunk)
