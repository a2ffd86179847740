"""Robot-level soccer behaviors: they configure the body-part layer through the robot's actuators.

Each behavior computes an activation from the robot layer's percepts (behaviors/robot/perception.py)
and, while active, writes the robot agent's actuators:

* ``walk`` (3,) = (forward m/s, left m/s, ccw rad/s), the egocentric command the geometry
  computes (soccer_geometry.py), written as it is (agents/robot.py). Arbitration is
  activation-weighted, so two skills with partial activations blend their walking directions
  (approaching fades into positioning as the ball gets near).
* ``motion`` (int, priority): a whole-body motion request (behaviors/body/motions/library.py ids),
  read by the trunk's ``motion`` behavior. Requests are pulses: the id for ``request_s``, then 0.
* ``gait_enable`` (bool, priority): False lets the trunk's ``stand`` hold still (around a
  kick); every walking skill writes True.

The skills around the ball (circle, position for the kick, kick) are in soccer_ball.py.

Inhibitions are declared in the composition, not here (behaviors/robot/soccer_layer.yaml):
``get_up`` inhibits every other behavior; ``stay_in_field`` inhibits the ball skills in proportion
to how close the robot is to a side line; ``kick`` inhibits positioning while it runs;
``circle_ball`` inhibits ``position_for_kick``.

Sensors (the robot layer's percepts, behaviors/robot/perception.py; each skill declares the ones
it reads in ``sensor_reads``, so a composition that lacks one is a load error at the skill):
``ball`` (``BALL``: seen, angle_rad, distance_m, age_s, x_m, y_m), ``ball_seen``,
``ball_angle_rad``, ``ball_distance_m``, ``pose`` (``POSE``: x_m, y_m, heading_rad, fixes),
``goal`` (``GOAL``: angle_rad, distance_m of the target goal), ``alignment_rad``, ``fallen``.
Vector percepts are read by field name (``ball[BALL.x_m]``).

The field's size for ``stay_in_field`` defaults to the composition's ``world.field`` (read in
``setup``), like the goal's position of the percepts: no world constant is copied by hand.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from behaviors.body.motions import library
from behaviors.robot.perception import (
    BALL,
    BALL_SPEC,
    FALLEN_SPEC,
    GOAL,
    GOAL_SPEC,
    POSE,
    POSE_SPEC,
)
from behaviors.robot.soccer_geometry import (
    WalkLimits,
    approach_command,
    behind_ball_waypoint,
    clip,
    clip_walk,
    field_return_command,
    waypoint_command,
    wrap_angle,
)
from framework import Behavior, BehaviorParams, ValueSpec, register_behavior, register_check
from framework.errors import Issue
from framework.params import bounded

# the scalar percepts as the skills read them (soccer_layer.yaml: ``field``s of ``ball``)
SEEN = ValueSpec(dtype="bool")
DISTANCE = ValueSpec(unit="m")
ANGLE = ValueSpec(unit="rad")
# the field indices the skills read every tick, looked up once (a Fields attribute is a
# dictionary look-up behind __getattr__)
_BALL_X, _BALL_Y, _BALL_ANGLE = BALL.x_m, BALL.y_m, BALL.angle_rad
_GOAL_ANGLE, _GOAL_DISTANCE = GOAL.angle_rad, GOAL.distance_m
_POSE_X, _POSE_Y, _POSE_HEADING = POSE.x_m, POSE.y_m, POSE.heading_rad
#: what ``_near`` reads
NEAR_READS: dict[str, ValueSpec] = {"ball_seen": SEEN, "ball_distance_m": DISTANCE}


# the most a skill's command may change per second (m/s^2, rad/s^2): a fall-safe bound, ten
# times the gait's own acceleration
_Ramp = bounded(0.0, 10.0)
# a walk_script row: from t (s), forward and left (m/s), ccw (rad/s)
_ScriptRow = tuple[bounded(0.0, 1e6), bounded(-1.0, 1.0), bounded(-1.0, 1.0),
                   bounded(-math.pi, math.pi)]


class WalkParams(BehaviorParams):
    forward_mps: float = Field(
        0.14, ge=0.0, le=1.0,
        description="largest forward walking speed a skill commands (paper: 14.4 cm/s at a_p = "
                    "0.25)")
    backward_mps: float = Field(
        0.06, ge=0.0, le=1.0,
        description="largest backward walking speed a skill commands")
    sideways_mps: float = Field(
        0.04, ge=0.0, le=1.0,
        description="largest sideways walking speed a skill commands (paper: 3.8 cm/s at a_r = "
                    "0.0625)")
    turn_rps: float = Field(
        0.40, ge=0.0, le=math.pi,
        description="largest turning rate a skill commands (paper: 23.6 deg/s at a_y = 0.25)")
    blend_s: float = Field(
        0.0, ge=0.0,
        description="time for the activation to go from 0 to 1 (or back): hand-overs blend over "
                    "it instead of switching the walking command in one tick; 0 switches at once")
    ramp: tuple[_Ramp, _Ramp, _Ramp] = Field(
        (0.0, 0.0, 0.0),
        description="the most the written command changes per second (forward m/s^2, left "
                    "m/s^2, ccw rad/s^2), from the value the layer arbitrated at the last tick; "
                    "0: unlimited")


class _Skill(Behavior):
    """Common helpers: the walking limits, writing a walking command and the activation's
    slew limit.

    A skill states the activation it wants in ``desired()``; ``activation()`` moves toward it by
    at most ``dt / blend_s`` per tick, and ``_walk`` limits the command's rate (``ramp``).
    Every hand-over between walking skills (whose commands the ``walk`` actuator blends by
    activation) then takes ``blend_s``, so the blended command
    moves continuously from one skill's command to the next, and a percept that jitters across
    a threshold moves the activation by a few per cent instead of flipping it.
    """

    Params: ClassVar = WalkParams
    writes: ClassVar[tuple[str, ...]] = ("walk", "gait_enable")

    def setup(self) -> None:
        """Once before t = 0: the walking envelope and the output buffer."""
        p = self.params
        self.lim = WalkLimits(p.forward_mps, p.backward_mps, p.sideways_mps, p.turn_rps)
        self._v = np.zeros(3)
        self._a = 0.0
        self._slew = self.dt / p.blend_s if p.blend_s > 0.0 else 1.0
        self._ramp = [r * self.dt if r > 0.0 else math.inf for r in p.ramp]

    def desired(self) -> float:
        """Every robot tick: the activation the skill wants now (before the slew limit)."""
        return 1.0

    def activation(self) -> float:
        """Every robot tick: ``desired()``, slew-limited (a NaN is passed on for the layer to
        report, without entering the state)."""
        want = self.desired()
        if want != want:
            return want
        a, k = self._a, self._slew
        a += clip(clip(want, 0.0, 1.0) - a, -k, k)
        self._a = a
        return a

    def _walk(self, v: tuple[float, float, float], gait: bool = True) -> None:
        """Write ``v``, moved from the last arbitrated command by at most ``ramp`` per second:
        every skill limits its change from the same blended command, so the blend changes
        within the limits too, across hand-overs as well as within one skill. ``gait``: the
        ``gait_enable`` written with it (a behavior's second write of an actuator in one tick
        does not replace its first: the port keeps the earlier of equal writers)."""
        prev, out, r = self.actuators["walk"], self._v, self._ramp
        for i in (0, 1, 2):
            p = float(prev[i])
            out[i] = clip(v[i], p - r[i], p + r[i])
        self.write("walk", out)
        # a skill that walks wants the gait (a kick leaves gait_enable False behind it)
        self.write("gait_enable", gait)

    def _ball_xy(self) -> tuple[float, float]:
        """The ball, egocentric (m); the skill reads ``ball``."""
        b = self.sensors["ball"]
        return float(b[_BALL_X]), float(b[_BALL_Y])

    def _goal_xy(self) -> tuple[float, float]:
        """The target goal's centre, egocentric (m); the skill reads ``goal``."""
        g = self.sensors["goal"]
        # as Python floats: the same products as on numpy scalars, and every use downstream
        # does plain float arithmetic
        a, d = float(g[_GOAL_ANGLE]), float(g[_GOAL_DISTANCE])
        return d * math.cos(a), d * math.sin(a)


# ----------------------------------------------------------------------------- safety
class GetUpParams(BehaviorParams):
    request_s: float = Field(
        0.1, gt=0.0, le=10.0,
        description="how long the get-up request pulse lasts (longer than one trunk period)")
    settle_s: float = Field(
        0.8, ge=0.0, le=10.0,
        description="after the motion, how long before the fall state counts again")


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
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {"fallen": FALLEN_SPEC}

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
    half_length_m: float | None = Field(
        None, gt=0.0, le=100.0,
        description="half the field length; default: the composition's world.field.length / 2")
    half_width_m: float | None = Field(
        None, gt=0.0, le=100.0,
        description="half the field width; default: world.field.width / 2")
    margin_m: float = Field(
        0.6, ge=0.0, le=10.0,
        description="urgency rises from 0 at this depth inside a side line to 1 on the line")
    end_margin_m: float | None = Field(
        None, ge=0.0, le=10.0,
        description="the same inside a goal line between the posts (a ball there is kicked "
                    "from close to the line); None: margin_m")
    goal_half_width_m: float | None = Field(
        None, gt=0.0, le=50.0,
        description="where end_margin_m applies: this close to the field's long axis; default: "
                    "the composition's world.goals.width / 2")


def field_half_size(p: FieldParams, composition: object | None) -> tuple[float, float]:
    """(half length, half width) of the field (m): the params where given, else half the
    composition's ``world.field`` (read by attribute: behaviors do not import the simulator
    that owns the section's schema)."""
    world = composition.section("world") if composition is not None else None
    fs = getattr(world, "field", None)
    out = []
    for given, key in ((p.half_length_m, "length"), (p.half_width_m, "width")):
        size = getattr(fs, key, None)
        if given is None and size is None:
            raise ValueError(f"stay_in_field: no half_{key}_m param and no world.field.{key} "
                             "in the composition")
        out.append(float(given) if given is not None else 0.5 * float(size))
    return out[0], out[1]


@register_check
def field_size_known(comp: object) -> list[Issue]:
    """``jupp check``: a ``stay_in_field`` without its half sizes needs the world's field (the
    error the skill's ``setup`` would raise, at the behavior's line instead)."""
    if comp.section("world") is not None:  # type: ignore[attr-defined]
        return []
    issues = []
    stack = [(("agents", n), d) for n, d in comp.agents.items()]  # type: ignore[attr-defined]
    while stack:
        path, decl = stack.pop()
        stack += [((*path, "children", n), d) for n, d in decl.children.items()]
        for name, b in decl.behaviors.items():
            missing = [k for k in ("half_length_m", "half_width_m") if b.params.get(k) is None]
            if b.type == "stay_in_field" and b.enabled and missing:
                issues.append(comp.source.issue(  # type: ignore[attr-defined]
                    (*path, "behaviors", name, "type"),
                    f"{' and '.join(missing)} params, or a composition with a world.field",
                    "neither"))
    return issues


@register_behavior("stay_in_field")
class StayInField(_Skill):
    """Walk back toward the centre near a side or goal line.

    Activation: urgency in [0, 1] from the localised ``pose`` (0 deeper than ``margin_m``
    inside every line, 1 on a line); it inhibits the ball skills by that much (composition), so
    the walk blends from the skill's command to the return command. Writes: ``walk``.
    """

    Params = FieldParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {"pose": POSE_SPEC}

    def setup(self) -> None:
        """Once before t = 0: the walking limits and the field's size."""
        super().setup()
        comp = self.agent.runtime.composition
        self._half = field_half_size(self.params, comp)
        w = self.params.goal_half_width_m
        if w is None:
            # read by attribute like field_half_size: no goals section, no goal mouth
            goals = getattr(comp.section("world") if comp is not None else None, "goals", None)
            w = 0.5 * float(goals.width) if goals is not None else 0.0
        self._goal_half_w = w

    def desired(self) -> float:
        """Every robot tick: how close to a line the robot believes it is."""
        pose = self.sensors["pose"]
        *self._cmd, u = field_return_command(
            (float(pose[_POSE_X]), float(pose[_POSE_Y]), float(pose[_POSE_HEADING])),
            self._half[0], self._half[1], self.params.margin_m, self.lim,
            self.params.end_margin_m, self._goal_half_w)
        return u

    def execute(self) -> None:
        """Every robot tick while active: walk toward the centre spot."""
        self._walk(tuple(self._cmd))


# ----------------------------------------------------------------------------- ball skills
class SearchParams(WalkParams):
    turn_s: float = Field(
        12.0, ge=0.0, le=600.0,
        description="turning in place this long (a bit more than one full turn at 0.4 rad/s)")
    walk_s: float = Field(
        5.0, ge=0.0, le=600.0,
        description="then walking toward the field centre this long before turning again")


@register_behavior("search_ball")
class SearchBall(_Skill):
    """Find the ball: turn in place toward where it was last seen, then walk, then turn again.

    Activation: 1 while ``ball_seen`` is False. Writes: ``walk``.
    """

    Params = SearchParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        "ball_seen": SEEN, "ball": BALL_SPEC, "pose": POSE_SPEC}

    def desired(self) -> float:
        """Every robot tick: ball not seen."""
        return 0.0 if self.sensors["ball_seen"] else 1.0

    def on_activate(self) -> None:
        """Ball lost: turn toward the side it was last seen on."""
        self._t0 = self.t
        self._dir = 1.0 if self.sensors["ball"][_BALL_ANGLE] >= 0.0 else -1.0

    def execute(self) -> None:
        """Every robot tick while active: turn phase, then walk phase, repeating."""
        p = self.params
        phase = (self.t - self._t0) % (p.turn_s + p.walk_s)
        if phase < p.turn_s:
            self._walk((0.0, 0.0, self._dir * self.lim.turn_rps))
        else:
            pose = self.sensors["pose"]
            # the centre spot, field frame offset
            cx, cy = -float(pose[_POSE_X]), -float(pose[_POSE_Y])
            h = float(pose[_POSE_HEADING])
            bearing = wrap_angle(math.atan2(cy, cx) - h)
            self._walk(clip_walk((self.lim.forward_mps * max(0.0, math.cos(bearing)), 0.0,
                                  1.5 * bearing), self.lim))


class NearParams(WalkParams):
    near_m: float = Field(
        0.5, ge=0.0, le=20.0,
        description="the ball counts as near inside this distance")
    blend_m: float = Field(
        0.2, ge=0.0, le=20.0,
        description="approaching fades into positioning over this distance")


class ApproachParams(NearParams):
    back_m: float = Field(
        0.0, ge=0.0, le=5.0,
        description="distance behind the ball (on the goal->ball "
                    "line) the approach aims at; 0: at the ball itself")
    side_m: float = Field(
        0.3, ge=0.0, le=5.0,
        description="distance beside that point for a robot not yet "
                    "behind the ball")
    side_hysteresis_m: float = Field(
        0.1, ge=0.0, le=5.0,
        description="distance past the kick line before the "
                    "side to pass the ball on changes")
    view_rad: float = Field(
        0.8, ge=0.0, le=math.pi,
        description="the heading keeps the ball within this angle "
                    "(camera 56 deg)")
    # with back_m > 0 the approach stays active near the ball, down to around_min_m from it
    # (circling takes over closer), once the robot is more than around_on_rad around it from
    # straight behind, until it is within around_off_rad
    around_on_rad: float = Field(
        1.0, ge=0.0, le=math.pi,
        description="with back_m > 0: active near the ball once "
                    "this far around it from straight behind")
    around_off_rad: float = Field(
        0.6, ge=0.0, le=math.pi,
        description="with back_m > 0: active near the ball until "
                    "within this angle of straight behind")
    around_min_m: float = Field(
        0.3, ge=0.0, le=5.0,
        description="with back_m > 0: active near the ball down to "
                    "this distance (circling takes over closer)")


@register_behavior("approach_ball")
class ApproachBall(_Skill):
    """Walk to the ball, turning to face it, or (``back_m`` > 0) to the point behind it on the
    goal->ball line, passing beside the ball if the robot is in front of it.

    Activation: ball seen, rising from 0 at ``near_m`` to 1 at ``near_m + blend_m`` (below it
    the positioning skills take over smoothly); with ``back_m`` > 0 also near the ball while
    the robot is not yet behind it (``around_*``): walking forward around the ball is three
    times faster than circling it sideways. Writes: ``walk``.
    """

    Params = ApproachParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        **NEAR_READS, "ball_angle_rad": ANGLE, "ball": BALL_SPEC, "goal": GOAL_SPEC}

    def setup(self) -> None:
        """Once before t = 0: no side to pass the ball on chosen yet."""
        super().setup()
        self._side = 0.0
        self._wp = (0.0, 0.0)
        self._around = False

    def desired(self) -> float:
        """Every robot tick: ball seen and not yet near (or not yet behind it)."""
        if not self.sensors["ball_seen"]:
            return 0.0
        p = self.params
        d = float(self.sensors["ball_distance_m"])
        far = clip((d - p.near_m) / p.blend_m, 0.0, 1.0)
        if p.back_m <= 0.0:
            return far
        ball = self._ball_xy()
        wx, wy, self._side, around = behind_ball_waypoint(
            ball, self._goal_xy(), p.back_m, p.side_m, self._side, p.side_hysteresis_m)
        self._wp = (wx, wy)
        # a Schmitt trigger on the angle around the ball, like circle_ball's
        if around >= p.around_on_rad:
            self._around = True
        elif around <= p.around_off_rad:
            self._around = False
        close = clip((d - p.around_min_m) / p.blend_m, 0.0, 1.0)
        return max(far, close) if self._around else far

    def execute(self) -> None:
        """Every robot tick while active: approach command."""
        p = self.params
        if p.back_m <= 0.0:
            self._walk(approach_command(float(self.sensors["ball_angle_rad"]),
                                        float(self.sensors["ball_distance_m"]), self.lim,
                                        stop_m=0.0, slow_m=p.near_m))
            return
        self._walk(waypoint_command(self._wp, self._ball_xy(), p.view_rad, self.lim))


def _near(b: Behavior) -> float:
    """Shared by the near-ball skills: 1 inside near_m, fading out over blend_m beyond it."""
    if not b.sensors["ball_seen"]:
        return 0.0
    d = float(b.sensors["ball_distance_m"])
    return clip((b.params.near_m + b.params.blend_m - d) / b.params.blend_m, 0.0, 1.0)


class DribbleParams(NearParams):
    align_tol_rad: float = Field(
        0.35, ge=0.0, le=math.pi,
        description="dribble while the goal lies this close to the line through the ball")
    min_goal_m: float = Field(
        0.0, ge=0.0, le=100.0,
        description="dribble only farther than this from the goal (kick when nearer)")
    speed_mps: float = Field(
        0.10, ge=0.0, le=1.0,
        description="forward walking speed while dribbling")


@register_behavior("dribble")
class Dribble(_Skill):
    """Walk through the ball toward the goal, keeping it between the feet.

    Activation: ball near and aligned with the goal (``align_tol_rad``), goal farther than
    ``min_goal_m``. Writes: ``walk``.
    """

    Params = DribbleParams
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        **NEAR_READS, "ball_angle_rad": ANGLE, "ball": BALL_SPEC, "goal": GOAL_SPEC,
        "alignment_rad": ANGLE}

    def desired(self) -> float:
        """Every robot tick: ball near, goal behind it."""
        s, p = self.sensors, self.params
        if float(s["goal"][_GOAL_DISTANCE]) < p.min_goal_m:
            return 0.0
        a = abs(float(s["alignment_rad"]))
        return _near(self) * clip((p.align_tol_rad - a) / (0.5 * p.align_tol_rad), 0.0, 1.0)

    def execute(self) -> None:
        """Every robot tick while active: forward into the ball, steering it at the goal."""
        _bx, by = self._ball_xy()
        align = float(self.sensors["alignment_rad"])
        turn = 1.2 * float(self.sensors["ball_angle_rad"]) + 0.8 * align
        self._walk(clip_walk((self.params.speed_mps, 0.8 * by, turn), self.lim))


# ----------------------------------------------------------------------------- scripted
class ScriptParams(BehaviorParams):
    #: [t_s, forward m/s, left m/s, turn ccw rad/s]: from t_s on, write that ``walk`` command
    #: (the actuator's own order and signs)
    script: list[_ScriptRow] = Field(
        min_length=1, description="rows [t s, forward m/s, left m/s, ccw rad/s]: from t on, "
        "write that walk command (REP-103, the actuator's order)")


@register_behavior("walk_script")
class WalkScript(Behavior):
    """Scripted walking directions (omni_walk demo): piecewise constant commands in time.

    Activation: always 1. Writes: ``walk`` (the gait ramps between the pieces) and
    ``gait_enable`` = True (the robot agent starts with the gait off, standing).
    """

    Params = ScriptParams
    writes: ClassVar[tuple[str, ...]] = ("walk", "gait_enable")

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
        self._v[:] = cur[1:]
        self.write("walk", self._v)
        self.write("gait_enable", True)
