"""The skills close to the ball: circle it, position for the kick, kick.

They share :class:`_NearBall`: which foot kicks (the side the ball lies on, with hysteresis), the
kick pose for that foot (behind the ball on the line to the aim point, the ball before the foot),
and the angle about the ball between where the robot is and that pose. ``circle_ball`` walks
sideways around the ball while that angle is large, ``position_for_kick`` walks to the pose
omnidirectionally, ``kick`` fires when the (low-passed) ball lies in the foot's kick box.

The aim point is the goal rotated about the ball against the direction the kick really takes,
measured in simulation (``kick_dir_*_rad``), so a kick that leaves the foot at an angle still
goes in. Conventions and the written actuators: see soccer.py.
"""

from __future__ import annotations

import math
from typing import ClassVar

from pydantic import Field

from agents.attitude import ATTITUDE_RATE
from behaviors.body.motions import library
from behaviors.robot.perception import BALL_SPEC, GOAL_SPEC
from behaviors.robot.soccer import (
    _GOAL_DISTANCE,
    ANGLE,
    NEAR_READS,
    SEEN,
    NearParams,
    _near,
    _Skill,
)
from behaviors.robot.soccer_geometry import (
    WalkLimits,
    ball_after,
    circle_command,
    clip,
    in_kick_box,
    kick_pose,
    pose_command,
)
from framework import ValueSpec, register_behavior
from framework.params import bounded, unit


class KickPoseParams(NearParams):
    behind_m: float = Field(
        0.10, ge=0.0, le=5.0,
        description="ball centre ahead of the camera at the kick (motion design)")
    foot_offset_m: float = Field(
        0.07, ge=0.0, le=0.5,
        description="ball centre beside the robot's centre line at the kick (hip spacing / 2)")
    side_hysteresis_m: float = Field(
        0.02, ge=0.0, le=5.0,
        description="the kicking foot changes only past this much sideways offset")
    # where the ball goes, ccw from the heading at the kick (sim, penalty demo, 11 kicks: left
    # 0-7 deg outward, right 1-11 deg outward)
    kick_dir_left_rad: float = Field(
        0.09, ge=-math.pi, le=math.pi,
        description="where a left-foot kick sends the ball, ccw from the heading (measured)")
    kick_dir_right_rad: float = Field(
        -0.09, ge=-math.pi, le=math.pi,
        description="where a right-foot kick sends the ball, ccw from the heading (measured)")
    near_turn_rps: float = Field(
        0.3, ge=0.0, le=math.pi,
        description="turning limit close to the ball (sideways and turning together are hard)")


class _NearBall(_Skill):
    """Shared by the skills around the ball: which foot, where to stand, how far around.

    The foot is the side the ball lies on, with a hysteresis of ``side_hysteresis_m`` so that a
    ball near the centre line does not flip the target pose by a hip spacing every tick. Every
    near-ball skill evaluates the same rule on the same sensors, so they agree.
    """

    Params: ClassVar = KickPoseParams
    #: the kick pose and the aim point; each skill adds what else it reads
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {"ball": BALL_SPEC, "goal": GOAL_SPEC}

    def setup(self) -> None:
        """Once before t = 0: walking limits (tighter turning near the ball), the foot."""
        super().setup()
        p = self.params
        self.lim_near = WalkLimits(p.forward_mps, p.backward_mps, p.sideways_mps,
                                   min(p.turn_rps, p.near_turn_rps))
        self.side = "left"

    def _update_side(self, ball_y: float) -> str:
        h = self.params.side_hysteresis_m
        if self.side == "left" and ball_y < -h:
            self.side = "right"
        elif self.side == "right" and ball_y > h:
            self.side = "left"
        return self.side

    # The helpers below take the ball (``_ball_xy``) and the aim point from their caller: an
    # activation reads them once and hands them on instead of each helper reading them again.
    def _aim_xy(self, side: str, ball: tuple[float, float]) -> tuple[float, float]:
        """The point to line the kick up with: the goal rotated about the ball against the
        direction the kick really takes (``kick_dir_left_rad`` / ``kick_dir_right_rad``: the
        ball's direction ccw from the robot's heading, measured in simulation), so that the
        kick goes at the goal."""
        p = self.params
        dev = p.kick_dir_left_rad if side == "left" else p.kick_dir_right_rad
        if dev == 0.0:
            return self._goal_xy()
        bx, by = ball
        gx, gy = self._goal_xy()
        c, s = math.cos(-dev), math.sin(-dev)
        dx, dy = gx - bx, gy - by
        return bx + c * dx - s * dy, by + s * dx + c * dy

    def _target(self, ball: tuple[float, float], aim: tuple[float, float]
                ) -> tuple[float, float, float]:
        """Egocentric kick pose for the current foot, ``aim`` = ``_aim_xy(self.side, ball)``."""
        p = self.params
        return kick_pose(ball, aim, p.behind_m, p.foot_offset_m, self.side)

    def _around_error(self, ball: tuple[float, float]) -> float:
        """How far around the ball the robot is from its kick pose (rad): the bearing of the
        robot, seen from the ball, measured from the line through the kick pose parallel to the
        kick direction (so that the foot's sideways offset does not count as misalignment when
        the robot is close). > 0: the robot lies to the left of that line."""
        bx, by = ball
        aim = self._aim_xy(self.side, ball)
        ux, uy = aim[0] - bx, aim[1] - by
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        nx, ny = -uy, ux  # left normal of the kick direction
        tx, ty, _ = self._target(ball, aim)
        behind = bx * ux + by * uy  # (robot - ball) . (-u), robot at the origin
        lateral = -(bx * nx + by * ny) - ((tx - bx) * nx + (ty - by) * ny)
        return math.atan2(lateral, behind)

    def _heading_error(self, ball: tuple[float, float]) -> float:
        """Angle (rad) of the aim point, seen from the ball, in the robot's frame: 0 when the
        robot faces the direction the kick must go."""
        bx, by = ball
        ax, ay = self._aim_xy(self.side, ball)
        return math.atan2(ay - by, ax - bx)


class CircleParams(KickPoseParams):
    radius_m: float = Field(
        0.3, gt=0.0, le=5.0,
        description="radius of the circle walked around the ball")
    align_on_rad: float = Field(
        0.8, ge=0.0, le=math.pi,
        description="full activation beyond this angle about the ball")
    align_off_rad: float = Field(
        0.4, ge=0.0, le=math.pi,
        description="no activation below this angle (positioning takes over)")
    flip_rad: float = Field(
        0.0, ge=0.0,
        description="how far past the line the robot goes before the way round reverses")
    direction: float = Field(
        0.0, ge=-1.0, le=1.0, **unit("1"),
        description="0: circle the way toward the kick pose; +1 always left, -1 always right")


@register_behavior("circle_ball")
class CircleBall(_NearBall):
    """Walk around the ball while keeping it in view (straight ahead).

    Activation: ball near, while the robot is far around the ball from its kick pose (on
    beyond ``align_on_rad``, off below ``align_off_rad``); with ``direction`` set it circles
    forever (circle_ball demo). Writes: ``walk``.
    """

    Params = CircleParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        **_NearBall.sensor_reads, **NEAR_READS, "ball_angle_rad": ANGLE}

    def setup(self) -> None:
        """Once before t = 0: no way round chosen yet."""
        super().setup()
        self._err = 0.0
        self._dir = 1.0
        self._circling = False

    def desired(self) -> float:
        """Every robot tick: ball near and the robot on the wrong side of it: circling starts
        beyond ``align_on_rad`` about the ball and goes on until the robot is within
        ``align_off_rad`` (a Schmitt trigger: the angle jitters by a tenth of a radian with the
        ball's percept and the trunk's sway)."""
        p = self.params
        if p.direction != 0.0:
            return _near(self)
        if not self.sensors["ball_seen"]:
            self._circling = False
            return 0.0
        ball = self._ball_xy()
        self._update_side(ball[1])
        self._err = self._around_error(ball)
        err = abs(self._err)
        if err >= p.align_on_rad:
            self._circling = True
        elif err <= p.align_off_rad:
            self._circling = False
        return _near(self) if self._circling else 0.0

    def on_activate(self) -> None:
        """Circling starts: the way round that is shorter now."""
        self._dir = -math.copysign(1.0, self._err) if self.params.direction == 0.0 else 0.0

    def execute(self) -> None:
        """Every robot tick while active: sideways around the ball, turning toward it. The way
        round is kept while the robot is more than 90 deg off (directly in front of the ball
        the shorter way flips from tick to tick); closer it follows the error's sign once the
        robot has overshot by ``flip_rad`` (a reversal costs a stop and a restart)."""
        p = self.params
        # facing the ball, walking right moves a robot left of the line back toward it
        if p.direction == 0.0 and abs(self._err) < 0.5 * math.pi \
                and self._err * self._dir > p.flip_rad:
            self._dir = -self._dir
        d = p.direction or self._dir
        self._walk(circle_command(float(self.sensors["ball_angle_rad"]),
                                  float(self.sensors["ball_distance_m"]), d, p.radius_m,
                                  self.lim_near))


class PositionParams(KickPoseParams):
    contact_mps: float = Field(
        0.14, ge=0.0, le=1.0,
        description="forward speed with the ball at the kick "
                    "pose's distance (the foot reaches the ball slowly)")
    slow_m: float = Field(
        0.3, ge=0.0, le=5.0,
        description="from this distance to the ball the forward speed "
                    "falls linearly to contact_mps")


@register_behavior("position_for_kick")
class PositionForKick(_NearBall):
    """Walk to the kick pose: behind the ball on the goal line, the ball before one foot.

    Activation: ball near (the composition lets ``circle_ball`` inhibit it while the robot is
    far around the ball). Writes: ``walk``, forward at most ``contact_mps`` close to the ball
    (faster farther away, up to ``forward_mps`` at ``slow_m``), so that a foot that reaches
    the ball pushes it gently instead of stepping onto it.
    """

    Params = PositionParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {**_NearBall.sensor_reads, **NEAR_READS}

    def desired(self) -> float:
        """Every robot tick: ball near."""
        if self.sensors["ball_seen"]:
            self._update_side(self._ball_xy()[1])
        return _near(self)

    def execute(self) -> None:
        """Every robot tick while active: omnidirectional walk to the kick pose."""
        p = self.params
        ball = self._ball_xy()
        v = pose_command(self._target(ball, self._aim_xy(self.side, ball)), self.lim_near)
        d = float(self.sensors["ball_distance_m"])
        f = clip((d - p.behind_m) / max(p.slow_m - p.behind_m, 1e-6), 0.0, 1.0)
        cap = p.contact_mps + f * (p.forward_mps - p.contact_mps)
        if v[0] > cap:  # keep the direction: scale the whole translation
            k = cap / v[0]
            v = (cap, v[1] * k, v[2])
        self._walk(v)


class KickParams(KickPoseParams):
    x_range_m: tuple[bounded(0.0, 1.0), bounded(0.0, 1.0)] = Field(
        (0.06, 0.14),
        description="kick only while the ball is this far ahead of the camera (min, max)")
    y_tolerance_m: float = Field(
        0.02, ge=0.0, le=1.0,
        description="kick only while the ball is this close sideways to the kick pose")
    check_y_tolerance_m: float | None = Field(
        None, ge=0.0, le=1.0,
        description="how far the ball may lie beside the foot at the check before the kick "
                    "(after the stop); None: y_tolerance_m")
    predict_s: float = Field(
        0.0, ge=0.0,
        description="the kick is decided only if the ball also lies in the kick box this far "
                    "ahead at the current walking command (the smoothed ball's lag and the "
                    "stop); 0: off")
    align_tol_rad: float = Field(
        0.2, ge=0.0, le=math.pi,
        description="kick only if the kick line points this close at the aim point")
    max_goal_m: float = Field(
        10.0, ge=0.0, le=100.0,
        description="kick only this close to the goal (dribble farther away)")
    step_in_place_s: float = Field(
        1.0, ge=0.0, le=60.0,
        description="stepping in place first, so that the feet come side by side")
    prepare_s: float = Field(
        1.6, ge=0.0, le=60.0,
        description="standing still before the kick (the stop's sway decays)")
    average_s: float = Field(
        1.0, gt=0.0, le=60.0,
        description="the ball position is averaged this long before the final check (about one "
                    "sway)")
    smooth_s: float = Field(
        0.6, ge=0.0, le=60.0,
        description="time constant of the smoothed ball position that triggers the kick")
    request_s: float = Field(
        0.1, gt=0.0, le=10.0,
        description="how long the kick request pulse lasts (longer than one trunk period)")
    settle_s: float = Field(
        0.8, ge=0.0, le=10.0,
        description="standing still after the kick before walking on")
    sway_s: float = Field(
        0.3, gt=0.0, description="time constant of the trunk's sway (attitude rate magnitude)")
    max_sway_rad_s: float = Field(
        100.0, gt=0.0, description="the kick starts only below this sway (default: off)")
    max_start_sway_rad_s: float = Field(
        100.0, gt=0.0,
        description="the kick is decided (and the robot stops) only below this sway (default: "
                    "off)")
    sway_wait_s: float = Field(
        0.0, ge=0.0, description="how long the kick waits beyond prepare_s for the sway to decay")


@register_behavior("kick")
class Kick(_NearBall):
    """Kick the ball toward the goal with the foot on the ball's side.

    Activation: 1 when the ball lies in front of the chosen foot (``x_range_m``,
    ``y_tolerance_m``), the robot faces the aim point (the goal, corrected for the kick's
    deviation) within ``align_tol_rad`` and the goal is nearer than ``max_goal_m``;
    non-interruptible until the kick has played and the robot settled. Writes: ``walk`` = 0,
    ``gait_enable`` = False (the trunk's ``stand`` holds still before and after the motion),
    ``motion`` (kick pulse). The kick is requested only when the averaged ball still lies at
    the foot and the trunk's sway (``attitude_rate_rad_s``, low-passed over ``sway_s``) is below
    ``max_sway_rad_s``: a kick on one leg started while the trunk rocks tips the robot over.
    """

    Params = KickParams
    interruptible: ClassVar[bool] = False
    writes: ClassVar[tuple[str, ...]] = ("walk", "motion", "gait_enable")
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        **_NearBall.sensor_reads, "ball_seen": SEEN,
        "attitude_rate_rad_s": ATTITUDE_RATE.read(frame="trunk")}

    def activation(self) -> float:
        """Every robot tick: ball at a foot and the kick line on the goal."""
        s, p = self.sensors, self.params
        # the trunk's sway: the attitude rate's magnitude, low-passed over sway_s (the gait's
        # own rhythm while walking; it decays within a second of standing still)
        # the gyros' noise (~0.2 rad/s) averages out of the vector first, over sway_s / 2
        rate, lp = s["attitude_rate_rad_s"], self._rate_lp
        k = min(1.0, 2.0 * self.dt / p.sway_s)
        lp[0] += k * (float(rate[0]) - lp[0])
        lp[1] += k * (float(rate[1]) - lp[1])
        k = min(1.0, self.dt / p.sway_s)
        self._sway += k * (math.hypot(lp[0], lp[1]) - self._sway)
        if not s["ball_seen"]:
            self._ema_fresh = True
            return 0.0
        ball = self._ball_xy()
        side = self._update_side(ball[1])
        # the ball's position low-passed over ~ a gait cycle: the trunk's sway moves the camera
        # by +-4 cm sideways, as much as the kick box is wide. It starts at the first sight of
        # the ball (at t = 0 and after the ball was lost) and triggers only after smooth_s: a
        # filter that started elsewhere swept through the kick box on its way to a ball 0.3 m
        # away and started kicks the check then aborted (5 s lost each); one that triggered
        # at once would decide on a single sample
        bx, by = ball
        if self._ema_fresh:
            self._ema[0], self._ema[1] = bx, by
            self._ema_t0 = self.t
            self._ema_fresh = False
        k = min(1.0, self.dt / p.smooth_s)
        self._ema[0] += k * (bx - self._ema[0])
        self._ema[1] += k * (by - self._ema[1])
        if float(s["goal"][_GOAL_DISTANCE]) > p.max_goal_m:
            return 0.0
        if abs(self._heading_error(ball)) > p.align_tol_rad:
            return 0.0
        ok = self.t - self._ema_t0 >= p.smooth_s and in_kick_box(
            tuple(self._ema), side, p.foot_offset_m, p.x_range_m, p.y_tolerance_m)
        # the robot still moves while it stops (and the smoothed ball lags behind): a kick
        # decided while walking across the box found the ball beside the foot after the stop
        if ok and p.predict_s > 0.0 and not self.running:
            w = self.actuators["walk"]
            ok = in_kick_box(ball_after(tuple(self._ema), (float(w[0]), float(w[1]),
                                                           float(w[2])), p.predict_s),
                             side, p.foot_offset_m, p.x_range_m, p.y_tolerance_m)
        # a robot that rocks while it walks would still rock when it stops on one step: it
        # goes on positioning until the sway is that of calm walking
        return 1.0 if ok and (self.running or self._sway <= p.max_start_sway_rad_s) else 0.0

    def setup(self) -> None:
        """Once before t = 0: the smoothed ball position."""
        super().setup()
        self._ema = [0.0, 0.0]
        self._ema_fresh = True
        self._ema_t0 = 0.0
        self._sway = 0.0
        self._rate_lp = [0.0, 0.0]

    def on_activate(self) -> None:
        """Kick decided: remember the foot."""
        self._t0 = self.t
        self._id = library.KICK_LEFT if self.side == "left" else library.KICK_RIGHT
        self._aborted = self._checked = False
        self._t_kick = math.inf  # s after the start: set when the kick is requested
        self._acc = [0.0, 0.0, 0.0]
        self.log("info", f"kick with the {self.side} foot: preparing")

    def execute(self) -> None:
        """Every robot tick while active: step in place until the feet are side by side, stand,
        check the ball is still at the foot (stopping shuffles the feet) and the trunk has
        stopped swaying (waiting up to ``sway_wait_s`` for it), request the kick, wait for it;
        still standing while the robot settles."""
        p = self.params
        dt = self.t - self._t0
        # the gait steps in place first (the feet come side by side), then the stand holds
        self._walk((0.0, 0.0, 0.0), gait=dt < p.step_in_place_s or self._aborted)
        check_at = p.step_in_place_s + p.prepare_s
        if not self._checked and dt >= check_at - p.average_s:
            # standing still: average the ball's position (the single estimate jitters by a
            # few cm at the feet, as much as the foot is wide)
            bx, by = self._ball_xy()
            self._acc[0] += bx
            self._acc[1] += by
            self._acc[2] += 1.0
        swaying = self._sway > p.max_sway_rad_s
        if not self._checked and dt >= check_at and not (swaying and
                                                         dt < check_at + p.sway_wait_s):
            self._checked = True
            self._t_kick = dt
            lo, hi = p.x_range_m
            side = "left" if self._id == library.KICK_LEFT else "right"
            n = max(self._acc[2], 1.0)
            mean = (self._acc[0] / n, self._acc[1] / n) if self._acc[2] else self._ball_xy()
            if swaying:
                self._aborted = True
                self.log("info", f"kick aborted: the trunk still sways "
                                 f"({self._sway:.2f} rad/s)")
            elif not in_kick_box(mean, side, p.foot_offset_m, (lo - 0.01, hi + 0.01),
                                 p.y_tolerance_m if p.check_y_tolerance_m is None
                                 else p.check_y_tolerance_m):
                self._aborted = True
                self.log("info", f"kick aborted: the ball is no longer at the foot "
                                 f"({mean[0]:.3f}, {mean[1]:.3f}) m")
            else:
                self.log("info", f"kick: the ball at ({mean[0]:.3f}, {mean[1]:.3f}) m, sway "
                                 f"{self._sway:.2f} rad/s")
        kicking = self._checked and not self._aborted and dt < self._t_kick + p.request_s
        self.write("motion", self._id if kicking else 0)

    def done(self) -> bool:
        """Prepared, kicked and settled (or aborted)."""
        if self._aborted:
            return True
        m = library.MOTIONS[self._id]
        return self.t - self._t0 >= self._t_kick + m.duration_s + self.params.settle_s
