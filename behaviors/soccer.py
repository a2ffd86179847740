"""Robot-level soccer behaviors: they configure the body-part layer through the robot's actuators.

Each behavior computes an activation from the robot layer's percepts (behaviors/perception.py)
and, while active, writes the robot agent's actuators:

* ``walk`` (3,) = v_Robot in the paper's signs (v_x right, v_y forward, v_theta clockwise,
  agents/robot.py). Arbitration is activation-weighted, so two skills with partial activations
  blend their walking directions (approaching fades into positioning as the ball gets near).
  The geometry is computed egocentrically (forward, left, ccw; soccer_geometry.py) and converted
  once, in ``_walk``.
* ``motion`` (int, priority): a whole-body motion request (behaviors/motions/library.py ids),
  read by the trunk's ``motion`` behavior. Requests are pulses: the id for ``request_s``, then 0.
* ``gait_enable`` (bool, priority): False lets the trunk's ``stand`` hold still (around a
  kick); every walking skill writes True.

Inhibitions are declared in the composition, not here (demos/*.yaml): ``get_up`` inhibits every
other behavior; ``stay_in_field`` inhibits the ball skills in proportion to how close the robot
is to a side line; ``kick`` inhibits positioning while it runs; ``circle_ball`` inhibits
``position_for_kick``.

Sensors every behavior may read (declared on the robot agent): ``ball`` (seen, angle, distance,
age, x, y), ``ball_seen``, ``ball_angle_rad``, ``ball_distance_m``, ``pose`` (x, y, heading,
fixes), ``goal`` (angle, distance of the target goal), ``alignment_rad``, ``fallen``.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from behaviors.motions import library
from behaviors.soccer_geometry import (
    WalkLimits,
    approach_command,
    circle_command,
    clip_walk,
    field_return_command,
    in_kick_box,
    kick_pose,
    pose_command,
    wrap_angle,
)
from framework import Behavior, BehaviorParams, register_behavior


class WalkParams(BehaviorParams):
    forward_mps: float = 0.14  # paper: 14.4 cm/s forward at a_p = 0.25
    backward_mps: float = 0.06
    sideways_mps: float = 0.04  # paper: 3.8 cm/s sideways at a_r = 0.0625
    turn_rps: float = 0.40  # paper: 23.6 deg/s = 0.41 rad/s at a_y = 0.25


class _Skill(Behavior):
    """Common helpers: the walking limits and the egocentric -> paper-sign conversion."""

    Params: ClassVar = WalkParams
    writes: ClassVar[tuple[str, ...]] = ("walk", "gait_enable")

    def setup(self) -> None:
        """Once before t = 0: the walking envelope and the output buffer."""
        p = self.params
        self.lim = WalkLimits(p.forward_mps, p.backward_mps, p.sideways_mps, p.turn_rps)
        self._v = np.zeros(3)

    def _walk(self, v: tuple[float, float, float]) -> None:
        fwd, left, turn = v
        self._v[0], self._v[1], self._v[2] = -left, fwd, -turn
        self.write("walk", self._v)
        # a skill that walks wants the gait (a kick leaves gait_enable False behind it)
        self.write("gait_enable", True)

    def _ball_xy(self) -> tuple[float, float]:
        b = self.sensors["ball"]
        return float(b[4]), float(b[5])

    def _goal_xy(self) -> tuple[float, float]:
        a, d = self.sensors["goal"]
        return d * math.cos(a), d * math.sin(a)

    def _aim_xy(self, side: str) -> tuple[float, float]:
        """The point to line the kick up with: the goal rotated about the ball against the
        direction the kick really takes (``kick_dir_left_rad`` / ``kick_dir_right_rad``: the
        ball's direction ccw from the robot's heading, measured in simulation), so that the
        kick goes at the goal."""
        p = self.params
        dev = getattr(p, "kick_dir_left_rad" if side == "left" else "kick_dir_right_rad", 0.0)
        if dev == 0.0:
            return self._goal_xy()
        bx, by = self._ball_xy()
        gx, gy = self._goal_xy()
        c, s = math.cos(-dev), math.sin(-dev)
        dx, dy = gx - bx, gy - by
        return bx + c * dx - s * dy, by + s * dx + c * dy


# ----------------------------------------------------------------------------- safety
class GetUpParams(BehaviorParams):
    request_s: float = 0.1  # s the request pulse lasts (> one trunk period)
    settle_s: float = 0.8  # s after the motion before the fall state counts again


@register_behavior("get_up")
class GetUp(Behavior):
    """Get up when fallen.

    Activation: 1 while ``fallen`` != 0 (face down: 1, face up: 2); non-interruptible until the
    get-up motion has played and ``settle_s`` passed (a failed attempt re-activates it, and the
    motion is requested again). Inhibits everything else (composition).
    Writes: ``motion`` (getup_front / getup_back pulse), ``walk`` = 0.
    """

    Params = GetUpParams
    interruptible: ClassVar[bool] = False
    writes: ClassVar[tuple[str, ...]] = ("motion", "walk", "gait_enable")

    def setup(self) -> None:
        """Once before t = 0."""
        self._t0 = 0.0
        self._id = library.GETUP_FRONT
        self._zero = np.zeros(3)

    def activation(self) -> float:
        """Every robot tick: fallen?"""
        return 1.0 if int(self.sensors["fallen"]) != 0 else 0.0

    def on_activate(self) -> None:
        """Fall detected: pick the routine for the side the robot lies on."""
        self._attempt()

    def _attempt(self) -> None:
        self._t0 = self.t
        side = int(self.sensors["fallen"])
        self._id = library.GETUP_FRONT if side == 1 else library.GETUP_BACK
        self.log("warning", f"fallen {'face down' if side == 1 else 'face up'}: "
                            f"{library.NAMES[self._id]}")

    def execute(self) -> None:
        """Every robot tick while active: request pulse, stand still; still lying after an
        attempt (and its settling time): try again, choosing the routine anew."""
        if self.done():
            self._attempt()
        self.write("motion", self._id if self.t - self._t0 < self.params.request_s else 0)
        self.write("walk", self._zero)
        self.write("gait_enable", True)

    def done(self) -> bool:
        """Motion played and settled."""
        m = library.MOTIONS[self._id]
        return self.t - self._t0 >= m.duration_s + self.params.settle_s


class FieldParams(WalkParams):
    half_length_m: float = 3.0  # field 6 x 4 m (robots/jupp.yaml world.field)
    half_width_m: float = 2.0
    margin_m: float = 0.6  # urgency rises from 0 at this depth inside a line to 1 on it


@register_behavior("stay_in_field")
class StayInField(_Skill):
    """Walk back toward the centre near a side or goal line.

    Activation: urgency in [0, 1] from the localised ``pose`` (0 deeper than ``margin_m``
    inside every line, 1 on a line); it inhibits the ball skills by that much (composition), so
    the walk blends from the skill's command to the return command. Writes: ``walk``.
    """

    Params = FieldParams

    def activation(self) -> float:
        """Every robot tick: how close to a line the robot believes it is."""
        pose = self.sensors["pose"]
        p = self.params
        *self._cmd, u = field_return_command((float(pose[0]), float(pose[1]), float(pose[2])),
                                             p.half_length_m, p.half_width_m, p.margin_m,
                                             self.lim)
        return u

    def execute(self) -> None:
        """Every robot tick while active: walk toward the centre spot."""
        self._walk(tuple(self._cmd))


# ----------------------------------------------------------------------------- ball skills
class SearchParams(WalkParams):
    turn_s: float = 12.0  # s of turning in place (a bit more than one full turn at 0.4 rad/s)
    walk_s: float = 5.0  # s of walking toward the field centre before turning again


@register_behavior("search_ball")
class SearchBall(_Skill):
    """Find the ball: turn in place toward where it was last seen, then walk, then turn again.

    Activation: 1 while ``ball_seen`` is False. Writes: ``walk``.
    """

    Params = SearchParams

    def activation(self) -> float:
        """Every robot tick: ball not seen."""
        return 0.0 if self.sensors["ball_seen"] else 1.0

    def on_activate(self) -> None:
        """Ball lost: turn toward the side it was last seen on."""
        self._t0 = self.t
        self._dir = 1.0 if self.sensors["ball"][1] >= 0.0 else -1.0

    def execute(self) -> None:
        """Every robot tick while active: turn phase, then walk phase, repeating."""
        p = self.params
        phase = (self.t - self._t0) % (p.turn_s + p.walk_s)
        if phase < p.turn_s:
            self._walk((0.0, 0.0, self._dir * self.lim.turn_rps))
        else:
            pose = self.sensors["pose"]
            cx, cy = -float(pose[0]), -float(pose[1])  # the centre spot, field frame offset
            h = float(pose[2])
            bearing = wrap_angle(math.atan2(cy, cx) - h)
            self._walk(clip_walk((self.lim.forward_mps * max(0.0, math.cos(bearing)), 0.0,
                                  1.5 * bearing), self.lim))


class NearParams(WalkParams):
    near_m: float = 0.5  # the ball counts as near inside this distance
    blend_m: float = 0.2  # approach fades into positioning over this distance


@register_behavior("approach_ball")
class ApproachBall(_Skill):
    """Walk to the ball, turning to face it.

    Activation: ball seen, rising from 0 at ``near_m`` to 1 at ``near_m + blend_m`` (below it
    the positioning skills take over smoothly). Writes: ``walk``.
    """

    Params = NearParams

    def activation(self) -> float:
        """Every robot tick: ball seen and not yet near."""
        if not self.sensors["ball_seen"]:
            return 0.0
        d = float(self.sensors["ball_distance_m"])
        return float(np.clip((d - self.params.near_m) / self.params.blend_m, 0.0, 1.0))

    def execute(self) -> None:
        """Every robot tick while active: approach command."""
        self._walk(approach_command(float(self.sensors["ball_angle_rad"]),
                                    float(self.sensors["ball_distance_m"]), self.lim,
                                    stop_m=0.0, slow_m=self.params.near_m))


def _near(b: Behavior) -> float:
    """Shared by the near-ball skills: 1 inside near_m, fading out over blend_m beyond it."""
    if not b.sensors["ball_seen"]:
        return 0.0
    d = float(b.sensors["ball_distance_m"])
    return float(np.clip((b.params.near_m + b.params.blend_m - d) / b.params.blend_m, 0.0, 1.0))


class KickPoseParams(NearParams):
    behind_m: float = 0.10  # ball centre ahead of the camera at the kick (motion design)
    foot_offset_m: float = 0.07  # ball centre beside the robot's centre line (hip spacing / 2)
    side_hysteresis_m: float = 0.02  # the kicking foot changes only past this much offset
    # where the ball goes, ccw from the heading (sim, demo penalty: left 11-13 deg outward,
    # right 15-34 deg outward; the stance foot turns a little during the kick)
    kick_dir_left_rad: float = 0.22
    kick_dir_right_rad: float = -0.40
    near_turn_rps: float = 0.3  # turning limit close to the ball (sideways + turning is hard)


class _NearBall(_Skill):
    """Shared by the skills around the ball: which foot, where to stand, how far around.

    The foot is the side the ball lies on, with a hysteresis of ``side_hysteresis_m`` so that a
    ball near the centre line does not flip the target pose by a hip spacing every tick. Every
    near-ball skill evaluates the same rule on the same sensors, so they agree.
    """

    Params: ClassVar = KickPoseParams

    def setup(self) -> None:
        """Once before t = 0: walking limits (tighter turning near the ball), the foot."""
        super().setup()
        p = self.params
        self.lim_near = WalkLimits(p.forward_mps, p.backward_mps, p.sideways_mps,
                                   min(p.turn_rps, p.near_turn_rps))
        self.side = "left"

    def _update_side(self) -> str:
        y = self._ball_xy()[1]
        h = self.params.side_hysteresis_m
        if self.side == "left" and y < -h:
            self.side = "right"
        elif self.side == "right" and y > h:
            self.side = "left"
        return self.side

    def _target(self) -> tuple[float, float, float]:
        """Egocentric kick pose for the current foot (kick deviation accounted for)."""
        p = self.params
        return kick_pose(self._ball_xy(), self._aim_xy(self.side), p.behind_m,
                         p.foot_offset_m, self.side)

    def _around_error(self) -> float:
        """Angle about the ball between where the robot is and where the kick pose is (rad);
        > 0: the robot lies counter-clockwise of it (seen from above)."""
        bx, by = self._ball_xy()
        tx, ty, _ = self._target()
        return wrap_angle(math.atan2(-by, -bx) - math.atan2(ty - by, tx - bx))

    def _heading_error(self) -> float:
        """Angle (rad) of the aim point, seen from the ball, in the robot's frame: 0 when the
        robot faces the direction the kick must go."""
        bx, by = self._ball_xy()
        ax, ay = self._aim_xy(self.side)
        return math.atan2(ay - by, ax - bx)


class CircleParams(KickPoseParams):
    radius_m: float = 0.3  # circle radius around the ball
    align_on_rad: float = 0.8  # full activation beyond this angle about the ball
    align_off_rad: float = 0.4  # no activation below it (positioning takes over)
    direction: float = 0.0  # 0: the way toward the kick pose; +1 left, -1 right


@register_behavior("circle_ball")
class CircleBall(_NearBall):
    """Walk around the ball while keeping it in view (straight ahead).

    Activation: ball near, times how far around the ball the robot is from its kick pose (an
    angle about the ball between ``align_off_rad`` and ``align_on_rad``); with ``direction`` set
    it circles forever (circle_ball demo). Writes: ``walk``.
    """

    Params = CircleParams

    def activation(self) -> float:
        """Every robot tick: ball near and the robot on the wrong side of it."""
        p = self.params
        if p.direction != 0.0:
            return _near(self)
        if not self.sensors["ball_seen"]:
            return 0.0
        self._update_side()
        self._err = self._around_error()
        return _near(self) * float(np.clip((abs(self._err) - p.align_off_rad)
                                           / (p.align_on_rad - p.align_off_rad), 0.0, 1.0))

    def execute(self) -> None:
        """Every robot tick while active: sideways around the ball, turning toward it."""
        p = self.params
        # walking left while facing the ball moves the robot clockwise about it
        d = p.direction or math.copysign(1.0, self._err)
        self._walk(circle_command(float(self.sensors["ball_angle_rad"]),
                                  float(self.sensors["ball_distance_m"]), d, p.radius_m,
                                  self.lim_near))


@register_behavior("position_for_kick")
class PositionForKick(_NearBall):
    """Walk to the kick pose: behind the ball on the goal line, the ball before one foot.

    Activation: ball near (the composition lets ``circle_ball`` inhibit it while the robot is
    far around the ball). Writes: ``walk``.
    """

    def activation(self) -> float:
        """Every robot tick: ball near."""
        if self.sensors["ball_seen"]:
            self._update_side()
        return _near(self)

    def execute(self) -> None:
        """Every robot tick while active: omnidirectional walk to the kick pose."""
        self._walk(pose_command(self._target(), self.lim_near))


class KickParams(KickPoseParams):
    x_range_m: tuple[float, float] = (0.06, 0.14)  # ball ahead of the camera, m
    y_tolerance_m: float = 0.02
    align_tol_rad: float = 0.2  # kick only if the kick line points this close at the aim
    max_goal_m: float = 10.0  # kick only this close to the goal (dribble farther away)
    step_in_place_s: float = 1.0  # s stepping in place first: the feet come side by side
    prepare_s: float = 1.6  # s standing still before the kick (the stop's sway decays)
    average_s: float = 1.0  # s over which the ball is averaged before the check (~ a sway)
    smooth_s: float = 0.6  # s, time constant of the ball position that triggers the kick
    request_s: float = 0.1
    settle_s: float = 0.8  # s standing still after the kick before walking on


@register_behavior("kick")
class Kick(_NearBall):
    """Kick the ball toward the goal with the foot on the ball's side.

    Activation: 1 when the ball lies in front of the chosen foot (``x_range_m``,
    ``y_tolerance_m``), the robot faces the aim point (the goal, corrected for the kick's
    deviation) within ``align_tol_rad`` and the goal is nearer than ``max_goal_m``;
    non-interruptible until the kick has played and the robot settled. Writes: ``walk`` = 0,
    ``gait_enable`` = False (the trunk's ``stand`` holds still before and after the motion),
    ``motion`` (kick pulse).
    """

    Params = KickParams
    interruptible: ClassVar[bool] = False
    writes: ClassVar[tuple[str, ...]] = ("walk", "motion", "gait_enable")

    def activation(self) -> float:
        """Every robot tick: ball at a foot and the kick line on the goal."""
        s, p = self.sensors, self.params
        if not s["ball_seen"] or float(s["goal"][1]) > p.max_goal_m:
            return 0.0
        side = self._update_side()
        # the ball's position low-passed over ~ a gait cycle: the trunk's sway moves the camera
        # by +-4 cm sideways, as much as the kick box is wide
        bx, by = self._ball_xy()
        k = min(1.0, self.dt / p.smooth_s)
        self._ema[0] += k * (bx - self._ema[0])
        self._ema[1] += k * (by - self._ema[1])
        if abs(self._heading_error()) > p.align_tol_rad:
            return 0.0
        ok = in_kick_box(tuple(self._ema), side, p.foot_offset_m, p.x_range_m, p.y_tolerance_m)
        return 1.0 if ok else 0.0

    def setup(self) -> None:
        """Once before t = 0: the smoothed ball position."""
        super().setup()
        self._ema = [0.0, 0.0]

    def on_activate(self) -> None:
        """Kick decided: remember the foot."""
        self._t0 = self.t
        self._id = library.KICK_LEFT if self.side == "left" else library.KICK_RIGHT
        self._aborted = self._checked = False
        self._acc = [0.0, 0.0, 0.0]
        self.log("info", f"kick with the {self.side} foot: preparing")

    def execute(self) -> None:
        """Every robot tick while active: step in place until the feet are side by side, stand,
        check the ball is still at the foot (stopping shuffles the feet), request the kick, wait
        for it; still standing while the robot settles."""
        p = self.params
        dt = self.t - self._t0
        self._walk((0.0, 0.0, 0.0))
        at_kick = p.step_in_place_s + p.prepare_s
        if at_kick - p.average_s <= dt < at_kick:
            # standing still: average the ball's position (the single estimate jitters by a
            # few cm at the feet, as much as the foot is wide)
            bx, by = self._ball_xy()
            self._acc[0] += bx
            self._acc[1] += by
            self._acc[2] += 1.0
        if not self._checked and dt >= at_kick:
            self._checked = True
            lo, hi = p.x_range_m
            side = "left" if self._id == library.KICK_LEFT else "right"
            n = max(self._acc[2], 1.0)
            mean = (self._acc[0] / n, self._acc[1] / n) if self._acc[2] else self._ball_xy()
            if not in_kick_box(mean, side, p.foot_offset_m, (lo - 0.01, hi + 0.01),
                               p.y_tolerance_m):
                self._aborted = True
                self.log("info", f"kick aborted: the ball is no longer at the foot "
                                 f"({mean[0]:.3f}, {mean[1]:.3f}) m")
        self.write("gait_enable", dt < p.step_in_place_s or self._aborted)
        kicking = self._checked and not self._aborted and dt < at_kick + p.request_s
        self.write("motion", self._id if kicking else 0)

    def done(self) -> bool:
        """Prepared, kicked and settled (or aborted)."""
        p = self.params
        if self._aborted:
            return True
        m = library.MOTIONS[self._id]
        return self.t - self._t0 >= p.step_in_place_s + p.prepare_s + m.duration_s + p.settle_s


class DribbleParams(NearParams):
    align_tol_rad: float = 0.35  # dribble while the goal lies this close to the ball line
    min_goal_m: float = 0.0  # dribble only farther than this from the goal (kick nearer)
    speed_mps: float = 0.10


@register_behavior("dribble")
class Dribble(_Skill):
    """Walk through the ball toward the goal, keeping it between the feet.

    Activation: ball near and aligned with the goal (``align_tol_rad``), goal farther than
    ``min_goal_m``. Writes: ``walk``.
    """

    Params = DribbleParams

    def activation(self) -> float:
        """Every robot tick: ball near, goal behind it."""
        s, p = self.sensors, self.params
        if float(s["goal"][1]) < p.min_goal_m:
            return 0.0
        a = abs(float(s["alignment_rad"]))
        return _near(self) * float(np.clip((p.align_tol_rad - a) / (0.5 * p.align_tol_rad),
                                           0.0, 1.0))

    def execute(self) -> None:
        """Every robot tick while active: forward into the ball, steering it at the goal."""
        _bx, by = self._ball_xy()
        align = float(self.sensors["alignment_rad"])
        turn = 1.2 * float(self.sensors["ball_angle_rad"]) + 0.8 * align
        self._walk(clip_walk((self.params.speed_mps, 0.8 * by, turn), self.lim))


# ----------------------------------------------------------------------------- scripted
class ScriptParams(BehaviorParams):
    #: [t_s, forward m/s, left m/s, turn ccw rad/s]: from t_s on, walk with that command
    script: list[tuple[float, float, float, float]] = Field(min_length=1)


@register_behavior("walk_script")
class WalkScript(Behavior):
    """Scripted walking directions (omni_walk demo): piecewise constant commands in time.

    Activation: always 1. Writes: ``walk`` (the gait ramps between the pieces).
    """

    Params = ScriptParams
    writes: ClassVar[tuple[str, ...]] = ("walk",)

    def setup(self) -> None:
        """Once before t = 0: sort the script."""
        self._script = sorted(self.params.script)
        self._v = np.zeros(3)

    def execute(self) -> None:
        """Every robot tick: the command of the current piece."""
        cur = self._script[0]
        for row in self._script:
            if row[0] <= self.t:
                cur = row
        _, fwd, left, turn = cur
        self._v[0], self._v[1], self._v[2] = -left, fwd, -turn
        self.write("walk", self._v)
