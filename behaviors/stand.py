"""``stand``: hold a standing pose in the trunk layer (and so in every limb below it).

Activation: 1 while the robot's ``gait_enable`` actuator is False (``always: true`` makes it
unconditional, e.g. for a robot that should only stand). In the robot file it inhibits the
``gait`` behavior of the same layer, so standing is "the gait inhibited", and releasing it lets
the gait fade in from this pose (behaviors/gait_engine.py). On activation it blends from the
targets the trunk held (mid-step, say) to the standing pose over ``fade_s`` with a raised
cosine, so stopping never jumps either.

The pose is given in the limb interfaces (not in joint space): per leg (leg roll, pitch, yaw,
foot roll, pitch, gamma), mirrored for the right leg by the interface's per-leg conventions;
per arm (roll, pitch, extension); the trunk joint pitch.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from framework import Behavior, BehaviorParams, register_behavior


class StandParams(BehaviorParams):
    leg: list[float] = Field(default_factory=lambda: [0.0] * 6, min_length=6, max_length=6,
                             description="leg roll, pitch, yaw, foot roll, pitch (rad), gamma")
    arm: list[float] = Field(default_factory=lambda: [0.15, 0.0, -0.3], min_length=3,
                             max_length=3, description="arm roll, pitch (rad), extension")
    trunk_pitch: float = 0.0
    fade_s: float = Field(default=0.5, ge=0.0, description="s, blend into the pose")
    always: bool = False


@register_behavior("stand")
class Stand(Behavior):
    """Hold the standing pose (trunk layer); inhibits the gait while active."""

    Params = StandParams
    writes: ClassVar[tuple[str, ...]] = ("leg_targets", "arm_targets", "trunk_pitch",
                                         "gait_velocity")

    def setup(self) -> None:
        """Once before t = 0: the pose as arrays."""
        p = self.params
        self._legs = np.array([p.leg, p.leg], dtype=float)
        self._arms = np.array([p.arm, p.arm], dtype=float)
        self._from_legs = np.zeros((2, 6))
        self._from_arms = np.zeros((2, 3))
        self._from_trunk = 0.0
        self._out_legs = np.zeros((2, 6))
        self._out_arms = np.zeros((2, 3))
        self._t = 0.0

    def activation(self) -> float:
        """Every tick: 1 while the robot layer does not ask to step (or ``always``)."""
        if self.params.always:
            return 1.0
        return 0.0 if self.config.get("gait_enable", True) else 1.0

    def on_activate(self) -> None:
        """The tick standing starts: remember the current targets to blend from."""
        a = self.actuators
        self._from_legs[...] = a["leg_targets"]
        self._from_arms[...] = a["arm_targets"]
        self._from_trunk = float(a["trunk_pitch"])
        self._t = 0.0

    def execute(self) -> None:
        """Every tick while active: blend into the standing pose, then hold it."""
        self._t += self.dt
        fade_s = self.params.fade_s
        f = 1.0 if self._t >= fade_s else 0.5 - 0.5 * math.cos(math.pi * self._t / fade_s)
        np.multiply(self._legs, f, out=self._out_legs)
        self._out_legs += (1.0 - f) * self._from_legs
        np.multiply(self._arms, f, out=self._out_arms)
        self._out_arms += (1.0 - f) * self._from_arms
        self.write("leg_targets", self._out_legs)
        self.write("arm_targets", self._out_arms)
        self.write("trunk_pitch", f * self.params.trunk_pitch + (1.0 - f) * self._from_trunk)
        self.write("gait_velocity", _ZERO3)


_ZERO3 = np.zeros(3)
