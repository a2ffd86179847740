"""``play_position``: the robot layer's skill for the roles that do not chase the ball.

The team layer above (behaviors/team/layer.py) configures the robot layer with a ``role`` and a
``target`` pose (field frame). While the role is not striker this skill walks the robot to the
target with the self-localised ``pose`` and turns it to the target heading there (facing the
ball); the team layer's fragment lets it inhibit the striker skills, so a goalkeeper or defender
never goes for the ball on its own. Far from the target the robot walks facing its way (the gait
is three times faster forward than sideways); within ``turn_in_m`` it turns to the target
heading and steps sideways, so a goalkeeper shuffles along its line facing the play; within
``arrive_m`` and ``heading_tol_rad`` it stands still.

Activation: 1 while ``role`` (config) is defender or goalkeeper or ``mode`` is not play (the
game controller's ready: walk to the kick-off target; initial, set, finished: stand), else 0.
Writes: ``walk``, ``gait_enable``.
"""

from __future__ import annotations

import math
from typing import ClassVar

from pydantic import Field

from behaviors.robot.perception import POSE, POSE_SPEC
from behaviors.robot.soccer import WalkParams, _Skill
from behaviors.robot.soccer_geometry import pose_command, world_to_ego, wrap_angle
from behaviors.team.layer import MODE_SPEC, PLAY, ROLE_SPEC, STAND, STRIKER, TARGET, TARGET_SPEC
from framework import ValueSpec, register_behavior


class PlayPositionParams(WalkParams):
    arrive_m: float = Field(
        default=0.08, gt=0, le=1.0,
        description="within this distance of the target the robot stands (chosen: a quarter "
                    "of a step ahead)")
    heading_tol_rad: float = Field(
        default=0.15, gt=0, le=3.15,
        description="within this heading error at the target the robot stands (chosen: ~9 deg)")
    turn_in_m: float = Field(
        default=0.4, gt=0, le=5.0,
        description="within this distance the robot faces the target heading and steps "
                    "sideways, farther it walks facing its way (chosen: about three steps)")


@register_behavior("play_position")
class PlayPosition(_Skill):
    """Walk to the team layer's target pose unless striker (see the module docstring)."""

    Params = PlayPositionParams
    config_reads: ClassVar[dict[str, ValueSpec]] = {"role": ROLE_SPEC, "target": TARGET_SPEC,
                                                     "mode": MODE_SPEC}
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {"pose": POSE_SPEC}

    def setup(self) -> None:
        super().setup()
        self._standing = False

    def activation(self) -> float:
        c = self.config
        return 0.0 if int(c["mode"]) == PLAY and int(c["role"]) == STRIKER else 1.0

    def execute(self) -> None:
        """Every robot tick while active: a proportional walk to the target pose."""
        p, pose, tg = self.params, self.sensors["pose"], self.config["target"]
        me = (float(pose[POSE.x_m]), float(pose[POSE.y_m]), float(pose[POSE.heading_rad]))
        ex, ey = world_to_ego(me, (float(tg[TARGET.x_m]), float(tg[TARGET.y_m])))
        d = math.hypot(ex, ey)
        dh = wrap_angle(float(tg[TARGET.heading_rad]) - me[2])
        if int(self.config["mode"]) == STAND or (d < p.arrive_m and abs(dh) < p.heading_tol_rad):
            self._v[:] = 0.0
            self.write("walk", self._v)
            self.write("gait_enable", False)
            return
        h = math.atan2(ey, ex) if d > p.turn_in_m else dh
        self._walk(pose_command((ex, ey, h), self.lim))
