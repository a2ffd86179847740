"""``avoid_robots``: the robot layer's reactive walk around other robots.

The paper's robots "could maneuver around obstacles"; here the obstacles are the other robots,
teammates and opponents alike. The camera reports the nearest robot in view (agents/sensors.py
``robot_*``); the percept ``obstacle`` (the ``ball_filter`` aggregator on those sources, so the
same odometry-held estimate with ``seen`` and ``age_s``, egocentric) keeps it while it leaves
the image for a moment as the robot turns.

The behavior is a small boundary follower (the tangent-bug idea). The skills it inhibits all
walk toward the ball; a robot is in the way when it stands in the corridor from this robot to
the ball: ahead along the ball's direction by less than ``start_m`` and nearer than the ball by
``ball_margin_m`` (a robot at the ball is contested, not avoided: a striker that gave way to
every opponent at the ball would never play it; the collisions stay physical and a fallen
robot gets up), and less than ``clearance_m`` beside that line. Then the avoidance takes over
the walk, by its activation, and follows the obstacle's boundary: it turns so that the
obstacle lies at ``pass_bearing_rad`` on the side where it already is and steps forward, and
nearer than ``repel_m`` also steps sideways away from it. It lets go, tangent-bug's leaving
condition, as soon as the corridor to the ball is free (the obstacle more than
``clear_release_m`` beside the line, or behind) or the obstacle is farther than ``release_m``;
the skills then walk to the ball past it. The obstacle counts while the camera should see it
(within ``view_rad``) only if it was seen within ``start_age_s`` (not seen there, it is gone),
and out of view while its odometry-held estimate is younger than ``max_age_s``: a robot being
passed leaves the image.

Its command does not depend on the command it inhibits, so the blend of the two (the layer's
activation-weighted mean with inhibition, framework/layer.py) cannot feed back on itself, and
the activation's slew limit (``blend_s``) hands the walk over smoothly both ways.

Activation: as described, slew-limited. Writes: ``walk``, ``gait_enable``.
"""

from __future__ import annotations

import math
from typing import ClassVar

from pydantic import Field

from behaviors.robot.perception import BALL, BALL_SPEC
from behaviors.robot.soccer import WalkParams, _Skill
from framework import ValueSpec, register_behavior
from framework.params import unit

OBSTACLE_SPEC = BALL.spec(frame="robot", doc="the nearest robot seen, egocentric, held with "
                          "odometry (the ball filter's fields)")
_SEEN, _ANGLE, _DIST, _AGE, _X, _Y = (BALL.seen, BALL.angle_rad, BALL.distance_m, BALL.age_s,
                                     BALL.x_m, BALL.y_m)


class AvoidRobotsParams(WalkParams):
    start_m: float = Field(
        default=0.6, gt=0, le=5.0,
        description="a robot in the way nearer than this (pelvis to pelvis) is walked around "
                    "(chosen: two robots' widths plus three steps)")
    release_m: float = Field(
        default=0.8, gt=0, le=5.0,
        description="farther than this the avoidance lets go (chosen: start_m plus margin)")
    repel_m: float = Field(
        default=0.35, gt=0, le=5.0,
        description="nearer than this the robot also steps sideways away (chosen: just over "
                    "two half-widths of the robots' arms)")
    clearance_m: float = Field(
        default=0.45, gt=0, le=5.0,
        description="a robot less than this beside the line to the ball is in the way "
                    "(chosen: two robots' half-widths with the arms, 0.3 m, and a margin for "
                    "the sway)")
    clear_release_m: float = Field(
        default=0.55, gt=0, le=5.0,
        description="the corridor is free once the robot is this far beside the line "
                    "(chosen: clearance_m plus a margin against switching back and forth)")
    pass_bearing_rad: float = Field(
        default=1.1, gt=0, le=math.pi,
        description="the robot turns until the obstacle lies at this bearing, on its side "
                    "(chosen: ~63 deg: it walks away from the line to the ball at an angle, "
                    "turning less than abeam, and keeps the ball near the image)")
    ball_margin_m: float = Field(
        default=0.25, ge=0, le=5.0,
        description="a robot is avoided only if it is this much nearer than the ball "
                    "(chosen: a robot beside the ball is contested, not avoided)")
    start_age_s: float = Field(
        default=0.3, gt=0, le=10.0,
        description="an obstacle where the camera looks (within view_rad) counts only if seen "
                    "this recently (chosen: a few images at 25 Hz; not seen there, it is gone)")
    view_rad: float = Field(
        default=0.85, gt=0, le=math.pi,
        description="bearing within which the camera would see the obstacle (chosen: 7 deg "
                    "inside the camera's 56 deg half field of view)")
    max_age_s: float = Field(
        default=8.0, gt=0, le=30.0,
        description="an obstacle out of view counts while its odometry-held estimate is "
                    "younger than this (chosen: a pass takes 5-8 s and the obstacle leaves the "
                    "image on the way; the obstacle percept's seen_timeout_s)")
    turn_gain: float = Field(
        default=1.5, gt=0, le=20.0, **unit("1/s"),
        description="turning rate per rad of bearing error toward pass_bearing_rad (chosen)")
    pass_mps: float = Field(
        default=0.10, gt=0, le=1.0,
        description="forward speed while walking past (chosen: a bit slower than the "
                    "skills' 0.14 m/s, so the turn keeps up)")


@register_behavior("avoid_robots")
class AvoidRobots(_Skill):
    """Walk around a robot in the way (see the module docstring)."""

    Params = AvoidRobotsParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {"obstacle": OBSTACLE_SPEC, "ball": BALL_SPEC}

    def setup(self) -> None:
        super().setup()
        self._on = False
        self._side = 1.0

    def desired(self) -> float:
        """1 from a robot in the way until the corridor to the ball is free, else 0 (the
        module docstring)."""
        p, o, ball = self.params, self.sensors["obstacle"], self.sensors["ball"]
        age = float(o[_AGE]) if o[_SEEN] else math.inf
        # the ball as the filter holds it (it leaves the image while the robot turns away);
        # an obstacle where the camera looks must be seen, one beside the robot remembered
        limit = p.start_age_s if abs(float(o[_ANGLE])) < p.view_rad else p.max_age_s
        if float(ball[BALL.age_s]) >= p.max_age_s or age >= limit:
            self._on = False
            return 0.0
        bx, by, bd = float(ball[BALL.x_m]), float(ball[BALL.y_m]), float(ball[BALL.distance_m])
        ox, oy, d = float(o[_X]), float(o[_Y]), float(o[_DIST])
        ux, uy = (bx / bd, by / bd) if bd > 1e-6 else (1.0, 0.0)
        along, beside = ox * ux + oy * uy, ux * oy - uy * ox
        ahead = 0.0 < along < bd - p.ball_margin_m
        if self._on:
            self._on = ahead and abs(beside) < p.clear_release_m and d < p.release_m
        elif ahead and along < p.start_m and abs(beside) < p.clearance_m:
            self._on = True
            # pass it on the side where it is: a robot left of the line is kept on the left
            self._side = 1.0 if beside >= 0.0 else -1.0
        return 1.0 if self._on else 0.0

    def execute(self) -> None:
        """Turn the obstacle to the side and walk past it; step away when too close."""
        p, o = self.params, self.sensors["obstacle"]
        d, b = float(o[_DIST]), float(o[_ANGLE])
        err = b - self._side * p.pass_bearing_rad
        ccw = max(-p.turn_rps, min(p.turn_rps, p.turn_gain * err))
        # slower while the obstacle is still ahead of the pass bearing: the turn comes first
        fwd = p.pass_mps * max(0.0, min(1.0, 1.0 - abs(err) / p.pass_bearing_rad))
        left = -self._side * p.sideways_mps if d < p.repel_m else 0.0
        self._walk((fwd, left, ccw))
