"""The robot layer's abstract sensors: registered aggregators and sensor functions.

Perceptual dynamics of the robot layer (Behnke–Rojas): each percept aggregates the faster
sensors of the agents below over time into a slower, more abstract value. The filters
themselves are plain classes in percepts.py; here they become registered aggregators that a
composition declares on the robot agent, e.g.::

    ball: {aggregate: ball_filter,
           source: [camera.ball_seen, camera.ball_angle_rad, camera.ball_distance_m,
                    camera.ball_t_s, trunk.gait_velocity]}
    ball_distance_m: {function: field, unit: m, inputs: [ball], params: {name: distance_m}}

The structured percepts' components are named once, here (:class:`framework.Fields`, with
units): each aggregator and function declares its ``output`` spec from them, so the YAML states
no shape or fields (a stated one must agree: a load error otherwise), the skills index by name
(``ball[BALL.distance_m]``) and declare their reads with the same specs, and recordings name
the series ``ball/distance_m [m]``.

- ``BALL`` (seen, angle_rad, distance_m, age_s, x_m, y_m), egocentric (x forward, y left):
  aggregator ``ball_filter``; odometry from the gait's velocity moves the estimate between
  sightings; an age of 1000 s stands for "never seen".
- ``POSE`` (x_m, y_m, heading_rad, fixes) in the field frame (x toward the yellow goal):
  aggregator ``self_localization``: compass heading, goal sightings, odometry
  (percepts.SelfLocalizer).
- ``ODOMETRY`` (x_m, y_m, theta_rad): aggregator ``odometry``, the gait's velocity integrated
  in the start frame.
- ``GOAL`` (angle_rad, distance_m) of the target goal's centre, egocentric: function
  ``goal_ego`` of the pose.
- ``fall_state`` -> int 0 upright, 1 face down, 2 face up, with hysteresis
  (percepts.FallDetector), from the trunk's fused attitude (``trunk.attitude_rad``).
- ``ball_goal_alignment`` -> rad, the angle between robot->ball and ball->goal.

The goal's position (``goal_x_m`` of ``self_localization`` and ``goal_ego``) defaults to half
the composition's ``world.field.length``, resolved once at build time by the producers' ``bind``
hooks, so a demo on another field needs no edit; an explicit value overrides it.

The gait's velocity (``trunk.gait_velocity``) is already egocentric, (forward m/s, left m/s,
ccw rad/s) like every interface (agents/trunk.py), so the filters take it as it is.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from behaviors.robot.percepts import BallFilter, FallDetector, Odometry, SelfLocalizer
from behaviors.robot.soccer_geometry import goal_alignment, world_to_ego
from framework import Aggregator, Fields, ValueSpec, register_aggregator, register_sensor_function
from framework.functions import BindError
from framework.params import unit
from framework.sensors import AggregatorParams

BALL = Fields(seen="1", angle_rad="rad", distance_m="m", age_s="s", x_m="m", y_m="m")
POSE = Fields(x_m="m", y_m="m", heading_rad="rad", fixes="count")
ODOMETRY = Fields(x_m="m", y_m="m", theta_rad="rad")
GOAL = Fields(angle_rad="rad", distance_m="m")

BALL_SPEC = BALL.spec(frame="robot", doc="ball percept, egocentric, filtered with odometry")
POSE_SPEC = POSE.spec(frame="field", doc="self-localisation, field frame")
ODOMETRY_SPEC = ODOMETRY.spec(frame="odom", doc="gait velocity integrated in the start frame")
GOAL_SPEC = GOAL.spec(frame="robot", doc="the target goal's centre, egocentric")
FALLEN_SPEC = ValueSpec(dtype="int", doc="0 upright, 1 face down, 2 face up")
ALIGNMENT_SPEC = ValueSpec(unit="rad", doc="angle between robot->ball and ball->goal")

# the field indices of the per-tick code, looked up once (a Fields attribute is a dictionary
# look-up behind __getattr__)
_B_SEEN, _B_ANGLE, _B_DIST, _B_AGE, _B_X, _B_Y = (
    BALL.seen, BALL.angle_rad, BALL.distance_m, BALL.age_s, BALL.x_m, BALL.y_m)
_P_X, _P_Y, _P_HEADING, _P_FIXES = POSE.x_m, POSE.y_m, POSE.heading_rad, POSE.fixes
_O_X, _O_Y, _O_THETA = ODOMETRY.x_m, ODOMETRY.y_m, ODOMETRY.theta_rad
_G_ANGLE, _G_DIST = GOAL.angle_rad, GOAL.distance_m


def field_goal_x(goal_x_m: float | None, composition: Any) -> float:
    """The target goal's x (field frame): ``goal_x_m`` if given, else half the composition's
    ``world.field.length``. The world section is read by attribute, so that behaviors need
    not import the simulator that owns its schema."""
    if goal_x_m is not None:
        return float(goal_x_m)
    world = composition.section("world") if composition is not None else None
    length = getattr(getattr(world, "field", None), "length", None)
    if length is None:
        raise BindError(("goal_x_m",), "a goal_x_m, or a composition with world.field.length",
                        "neither")
    return 0.5 * float(length)


class _P(AggregatorParams):  # unknown keys and NaN/inf are load errors
    pass


class _Clocked(Aggregator):
    def reset(self) -> None:
        self._t_add = None

    def _dt_add(self, t_s: float) -> float:
        dt = 0.0 if self._t_add is None else t_s - self._t_add
        self._t_add = t_s
        return dt


@register_aggregator("ball_filter")
class BallFilterAggregator(_Clocked):
    """Ball percept (``BALL``): sources (seen, angle, distance, image time, gait velocity)."""

    output = BALL_SPEC

    class Params(_P):
        gain: float = Field(
            0.5, ge=0.0, le=1.0, **unit("1"),
            description="weight of a new sighting (camera "
                        "noise ~5 %, 25 fps)")
        seen_timeout_s: float = Field(
            1.0, gt=0.0, le=60.0,
            description="seen holds this long after the last sighting")
        forget_s: float = Field(
            4.0, gt=0.0, le=600.0,
            description="after this long the estimate is replaced by the next "
                        "sighting")
        gate_m: float = Field(
            0.6, gt=0.0, le=20.0,
            description="sightings farther than gate + 0.3 d from the estimate are "
                        "outliers")

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.f = BallFilter(gain=p.gain, seen_timeout_s=p.seen_timeout_s, forget_s=p.forget_s,
                            gate_m=p.gate_m)
        self._last_image = -math.inf
        self._out = np.zeros(len(BALL))

    def add(self, sample: Any, t_s: float) -> None:
        seen, angle, dist, t_img, vel = sample
        dt = self._dt_add(t_s)
        fwd, left, turn = vel.tolist()
        self.f.predict(fwd * dt, left * dt, turn * dt)
        if seen and t_img != self._last_image:
            self._last_image = t_img
            self.f.observe(float(t_img), float(angle), float(dist))

    def value(self, t_s: float) -> np.ndarray:
        t = t_s
        f, o = self.f, self._out
        o[_B_SEEN] = 1.0 if f.seen(t) else 0.0
        o[_B_ANGLE], o[_B_DIST] = f.angle_rad, f.distance_m
        o[_B_AGE] = min(f.age_s(t), 1e3)  # "never seen" reads as a large, finite age
        o[_B_X], o[_B_Y] = f.x_m, f.y_m
        return o


@register_aggregator("self_localization")
class SelfLocalizationAggregator(_Clocked):
    """Pose in the field frame (``POSE``): sources (yellow seen, angle, distance, t; blue seen,
    angle, distance, t; compass heading; gait velocity)."""

    output = POSE_SPEC

    class Params(_P):
        # yellow goal centre at (+goal_x, 0), blue at (-goal_x, 0); None: world.field.length / 2
        goal_x_m: float | None = Field(
            None, gt=0.0, le=100.0,
            description="goal centres at (+-goal_x, 0); "
                        "default: world.field.length / 2")
        compass_offset_rad: float = Field(
            0.0, ge=-math.pi, le=math.pi,
            description="compass reading when facing the field's +x")
        gain: float = Field(
            0.3, ge=0.0, le=1.0, **unit("1"),
            description="weight of one goal fix (goal "
                        "distance noise ~10 % at 3 m)")
        initial_x_m: float = Field(
            0.0, ge=-100.0, le=100.0,
            description="where the robot starts on the field, x (kick-off position)")
        initial_y_m: float = Field(
            0.0, ge=-100.0, le=100.0,
            description="where the robot starts on the field, y")

    @classmethod
    def bind(cls, params: Any, spec: ValueSpec, composition: Any) -> Any:
        """The goal position from the composition's field unless the YAML gives it."""
        return params.model_copy(update={"goal_x_m": field_goal_x(params.goal_x_m, composition)})

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.loc = SelfLocalizer(goals={"goal_yellow": (p.goal_x_m, 0.0),
                                        "goal_blue": (-p.goal_x_m, 0.0)},
                                 compass_offset_rad=p.compass_offset_rad, gain=p.gain,
                                 x_m=p.initial_x_m, y_m=p.initial_y_m)
        self.loc.fixes = 1  # the kick-off position counts as a first fix: sightings are filtered
        self._last_yellow = self._last_blue = -math.inf  # image times of the last fixes
        self._out = np.zeros(len(POSE))

    def add(self, sample: Any, t_s: float) -> None:
        ys, ya, yd, yt, bs, ba, bd, bt, heading, vel = sample
        dt = self._dt_add(t_s)
        fwd, left, _ = vel.tolist()
        self.loc.predict(fwd * dt, left * dt)
        self.loc.set_heading(float(heading))
        # yellow, then blue, without a per-tick tuple of both: a push 1.5 us -> 1.3 us (CPU
        # time, one process, before / after)
        if ys and yt != self._last_yellow:
            self._last_yellow = yt
            self.loc.observe_goal("goal_yellow", float(ya), float(yd))
        if bs and bt != self._last_blue:
            self._last_blue = bt
            self.loc.observe_goal("goal_blue", float(ba), float(bd))

    def value(self, t_s: float) -> np.ndarray:
        o = self._out
        o[_P_X], o[_P_Y], o[_P_HEADING] = self.loc.pose
        o[_P_FIXES] = self.loc.fixes
        return o


@register_aggregator("odometry")
class OdometryAggregator(_Clocked):
    """Dead reckoning of the gait's velocity (``ODOMETRY``; source: trunk.gait_velocity)."""

    output = ODOMETRY_SPEC

    def reset(self) -> None:
        super().reset()
        self.od = Odometry()
        self._out = np.zeros(len(ODOMETRY))

    def add(self, sample: Any, t_s: float) -> None:
        dt = self._dt_add(t_s)
        self.od.step(*sample.tolist(), dt)

    def value(self, t_s: float) -> np.ndarray:
        o = self._out
        o[_O_X], o[_O_Y], o[_O_THETA] = (
            self.od.x_m, self.od.y_m, self.od.theta_rad)
        return o


@register_aggregator("fall_state")
class FallStateAggregator(_Clocked):
    """Fallen state from the trunk's fused attitude (source: trunk.attitude_rad, roll, pitch).

    The latest finite sample of the window enters the detector: the attitude is already
    filtered, so averaging the window again would only add latency.

    With five sources (attitude, attitude valid, camera horizon (roll, pitch), horizon seen,
    camera valid)
    a failed imu falls back on the camera: while the attitude is invalid the horizon's tilt
    enters the detector, and a valid camera that does not see the horizon looks at the floor or
    the ceiling, beyond 60 deg of tilt (its field of view): lying, on the side the horizon left
    the image (the latest pitch seen). With neither source the state is held.
    """

    output = FALLEN_SPEC

    class Params(_P):
        enter_rad: float = Field(
            1.0, gt=0.0, le=math.pi,
            description="fallen when the tilt exceeds this for hold_s (57 deg: the gait cannot "
                        "recover)")
        exit_rad: float = Field(
            0.35, ge=0.0, le=math.pi,
            description="upright again below this tilt (20 deg; hysteresis)")
        hold_s: float = Field(
            0.25, ge=0.0, le=10.0,
            description="the tilt must persist this long (a kick swings the trunk briefly)")

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.fd = FallDetector(enter_rad=p.enter_rad, exit_rad=p.exit_rad, hold_s=p.hold_s)
        # the latest roll, pitch as plain floats (they only enter the detector's arithmetic):
        # a push 0.93 us -> 0.65 us (CPU time, one process, before / after)
        self._roll = self._pitch = 0.0
        self._fresh = False
        self._last_pitch = 0.0  # the horizon's latest pitch (fallback: which side)

    def add(self, sample: Any, t_s: float) -> None:
        if isinstance(sample, tuple):
            att, att_valid, horizon, horizon_seen, cam_valid = sample
            if not att_valid:
                self._fallback(horizon, bool(horizon_seen), bool(cam_valid))
                return
            sample = att
        roll, pitch = sample.item(0), sample.item(1)
        if math.isfinite(roll) and math.isfinite(pitch):
            self._roll, self._pitch = roll, pitch
            self._fresh = True

    def _fallback(self, horizon: np.ndarray, seen: bool, cam_valid: bool) -> None:
        if not cam_valid:
            return
        if seen:
            self._roll, self._pitch = horizon.item(0), horizon.item(1)
            self._last_pitch = self._pitch
        else:  # the horizon left the image: lying on the side it left by
            self._roll, self._pitch = 0.0, math.copysign(math.pi / 2, self._last_pitch)
        self._fresh = True

    def value(self, t_s: float) -> int:
        if self._fresh:
            self.fd.update(t_s, self._roll, self._pitch)
            self._fresh = False
        return self.fd.state


class GoalParams(_P):
    goal_x_m: float | None = Field(
        None, gt=0.0, le=100.0,
        description="the target goal's centre, x in the field "
                    "frame; default: world.field.length / 2")
    goal_y_m: float = Field(
        0.0, ge=-100.0, le=100.0,
        description="the target goal's centre, y in the field frame")
    attacks: Literal["yellow", "blue"] = Field(
        "yellow", description="the goal the robot scores in: blue puts the default goal_x_m at "
        "-length / 2 (the same robot file plays for either side of a match, world.teams)")


def _bind_goal(specs: list[ValueSpec], params: GoalParams, composition: Any) -> GoalParams:
    if specs[0].fields != POSE_SPEC.fields:
        raise BindError((), f"an input with the pose's fields {list(POSE.names)}",
                        str(list(specs[0].fields or ())))
    x = params.goal_x_m
    if x is None:
        x = field_goal_x(None, composition) * (1.0 if params.attacks == "yellow" else -1.0)
    return params.model_copy(update={"goal_x_m": x})


@register_sensor_function("goal_ego", params=GoalParams, bind=_bind_goal, output=GOAL_SPEC)
def goal_ego(pose: np.ndarray, params: GoalParams) -> np.ndarray:
    """``GOAL`` (angle rad, distance m) of the target goal's centre, egocentric, from the pose."""
    gx, gy = world_to_ego(
        (float(pose[_P_X]), float(pose[_P_Y]), float(pose[_P_HEADING])),
        (params.goal_x_m, params.goal_y_m))
    _GOAL[_G_ANGLE], _GOAL[_G_DIST] = math.atan2(gy, gx), math.hypot(gx, gy)
    return _GOAL  # copied into the sensor by the framework right away


_GOAL = np.zeros(len(GOAL))


def _bind_alignment(specs: list[ValueSpec], params: None, composition: Any) -> None:
    for i, (spec, want) in enumerate(((specs[0], BALL_SPEC), (specs[1], GOAL_SPEC))):
        if spec.fields != want.fields:
            raise BindError((), f"input {i} with the fields {list(want.fields or ())}",
                            str(list(spec.fields or ())))


@register_sensor_function("ball_goal_alignment", bind=_bind_alignment, output=ALIGNMENT_SPEC)
def ball_goal_alignment(ball: np.ndarray, goal: np.ndarray) -> float:
    """Angle between robot->ball and ball->goal (rad; 0 = a straight kick scores).

    Inputs: ``ball`` (``BALL``) and ``goal`` (``GOAL``), checked by the bind hook."""
    a, d = float(goal[_G_ANGLE]), float(goal[_G_DIST])
    return goal_alignment((float(ball[_B_X]), float(ball[_B_Y])),
                          (d * math.cos(a), d * math.sin(a)))
