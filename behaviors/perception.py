"""The robot layer's abstract sensors: registered aggregators and sensor functions.

Perceptual dynamics of the robot layer (Behnke–Rojas): each percept aggregates the faster
sensors of the agents below over time into a slower, more abstract value. The filters
themselves are plain classes in percepts.py; here they become registered aggregators that a
composition declares on the robot agent, e.g.::

    ball: {aggregate: ball_filter, shape: [6],
           source: [camera.ball_seen, camera.ball_angle_rad, camera.ball_distance_m,
                    camera.ball_t_s, trunk.gait_velocity]}
    ball_distance_m: {function: pick, inputs: [ball], params: {index: 2}}

Aggregators (all sampled at the first source's ticks; ``value()`` runs every robot tick):

- ``ball_filter`` -> (seen 0/1, angle rad, distance m, age s, x m, y m), egocentric, x forward,
  y left; odometry from the gait's velocity moves the estimate between sightings.
- ``self_localization`` -> (x m, y m, heading rad, fixes) in the field frame (x toward the
  yellow goal): compass heading, goal sightings, odometry (percepts.SelfLocalizer).
- ``odometry`` -> (x m, y m, theta rad) of the gait's velocity integrated in the start frame.
- ``fall_state`` -> 0 upright, 1 face down, 2 face up, with hysteresis (percepts.FallDetector),
  from the trunk's fused attitude (``trunk.attitude_rad``, the imu agent's filter).

Sensor functions: ``pick`` (one element of an array sensor), ``goal_ego`` (the target goal's
(angle, distance) egocentric from the pose), ``ball_goal_alignment`` (percepts' alignment angle).

The gait's velocity (``trunk.gait_velocity``) is already egocentric, (forward m/s, left m/s,
ccw rad/s) like every interface (agents/trunk.py), so the filters take it as it is.

Each aggregator keeps its own clock: ``value()`` is called exactly once per consumer tick from
t = 0, so the consumer time is ``k * dt_s`` without being passed in (deterministic, exact).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict

from behaviors.percepts import BallFilter, FallDetector, Odometry, SelfLocalizer
from behaviors.soccer_geometry import goal_alignment, world_to_ego
from framework import Aggregator, register_aggregator, register_sensor_function


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Clocked(Aggregator):
    def reset(self) -> None:
        self._t_add = None

    def _dt_add(self, t_s: float) -> float:
        dt = 0.0 if self._t_add is None else t_s - self._t_add
        self._t_add = t_s
        return dt


@register_aggregator("ball_filter")
class BallFilterAggregator(_Clocked):
    """Ball percept: sources (seen, angle, distance, image time, gait velocity)."""

    class Params(_P):
        gain: float = 0.5
        seen_timeout_s: float = 1.0
        forget_s: float = 4.0
        gate_m: float = 0.6

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.f = BallFilter(gain=p.gain, seen_timeout_s=p.seen_timeout_s, forget_s=p.forget_s,
                            gate_m=p.gate_m)
        self._last_image = -math.inf
        self._out = np.zeros(6)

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
        o[0] = 1.0 if f.seen(t) else 0.0
        o[1], o[2] = f.angle_rad, f.distance_m
        o[3] = min(f.age_s(t), 1e3)  # "never seen" reads as a large, finite age
        o[4], o[5] = f.x_m, f.y_m
        return o


@register_aggregator("self_localization")
class SelfLocalizationAggregator(_Clocked):
    """Pose in the field frame: sources (yellow seen, angle, distance, t; blue seen, angle,
    distance, t; compass heading; gait velocity)."""

    class Params(_P):
        goal_x_m: float = 3.0  # yellow goal centre at (+goal_x, 0), blue at (-goal_x, 0)
        compass_offset_rad: float = 0.0  # compass reading when facing the field's +x
        gain: float = 0.3
        initial_x_m: float = 0.0  # where the robot is put on the field (kick-off position)
        initial_y_m: float = 0.0

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.loc = SelfLocalizer(goals={"goal_yellow": (p.goal_x_m, 0.0),
                                        "goal_blue": (-p.goal_x_m, 0.0)},
                                 compass_offset_rad=p.compass_offset_rad, gain=p.gain,
                                 x_m=p.initial_x_m, y_m=p.initial_y_m)
        self.loc.fixes = 1  # the kick-off position counts as a first fix: sightings are filtered
        self._last = {"goal_yellow": -math.inf, "goal_blue": -math.inf}
        self._out = np.zeros(4)

    def add(self, sample: Any, t_s: float) -> None:
        ys, ya, yd, yt, bs, ba, bd, bt, heading, vel = sample
        dt = self._dt_add(t_s)
        fwd, left, _ = vel.tolist()
        self.loc.predict(fwd * dt, left * dt)
        self.loc.set_heading(float(heading))
        goals = (("goal_yellow", ys, ya, yd, yt), ("goal_blue", bs, ba, bd, bt))
        for kind, seen, a, d, ti in goals:
            if seen and ti != self._last[kind]:
                self._last[kind] = ti
                self.loc.observe_goal(kind, float(a), float(d))

    def value(self, t_s: float) -> np.ndarray:
        o = self._out
        o[0], o[1], o[2] = self.loc.pose
        o[3] = self.loc.fixes
        return o


@register_aggregator("odometry")
class OdometryAggregator(_Clocked):
    """Dead reckoning of the gait's velocity (source: trunk.gait_velocity)."""

    def reset(self) -> None:
        super().reset()
        self.od = Odometry()
        self._out = np.zeros(3)

    def add(self, sample: Any, t_s: float) -> None:
        dt = self._dt_add(t_s)
        self.od.step(*sample.tolist(), dt)

    def value(self, t_s: float) -> np.ndarray:
        self._out[:] = (self.od.x_m, self.od.y_m, self.od.theta_rad)
        return self._out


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

    class Params(_P):
        enter_rad: float = 1.0
        exit_rad: float = 0.35
        hold_s: float = 0.25

    def reset(self) -> None:
        super().reset()
        p = self.params
        self.fd = FallDetector(enter_rad=p.enter_rad, exit_rad=p.exit_rad, hold_s=p.hold_s)
        self._att = np.zeros(2)
        self._fresh = False
        self._last_pitch = 0.0  # the horizon's latest pitch (fallback: which side)

    def add(self, sample: Any, t_s: float) -> None:
        if isinstance(sample, tuple):
            att, att_valid, horizon, horizon_seen, cam_valid = sample
            if not att_valid:
                self._fallback(horizon, bool(horizon_seen), bool(cam_valid))
                return
            sample = att
        if np.isfinite(sample[0]) and np.isfinite(sample[1]):
            self._att[:] = sample[:2]
            self._fresh = True

    def _fallback(self, horizon: np.ndarray, seen: bool, cam_valid: bool) -> None:
        if not cam_valid:
            return
        if seen:
            self._att[:] = horizon
            self._last_pitch = float(horizon[1])
        else:  # the horizon left the image: lying on the side it left by
            self._att[0] = 0.0
            self._att[1] = math.copysign(math.pi / 2, self._last_pitch)
        self._fresh = True

    def value(self, t_s: float) -> int:
        if self._fresh:
            self.fd.update(t_s, float(self._att[0]), float(self._att[1]))
            self._fresh = False
        return self.fd.state


class PickParams(_P):
    index: int


@register_sensor_function("pick", params=PickParams)
def pick(v: np.ndarray, params: PickParams) -> float:
    """One element of an array sensor (``ball`` -> ``ball_distance_m``)."""
    return float(v[params.index])


class GoalParams(_P):
    goal_x_m: float = 3.0  # the target goal's centre, field frame
    goal_y_m: float = 0.0


@register_sensor_function("goal_ego", params=GoalParams)
def goal_ego(pose: np.ndarray, params: GoalParams) -> np.ndarray:
    """(angle rad, distance m) of the target goal's centre, egocentric, from the pose."""
    gx, gy = world_to_ego((float(pose[0]), float(pose[1]), float(pose[2])),
                          (params.goal_x_m, params.goal_y_m))
    _GOAL[0], _GOAL[1] = math.atan2(gy, gx), math.hypot(gx, gy)
    return _GOAL  # copied into the sensor by the framework right away


_GOAL = np.zeros(2)


@register_sensor_function("ball_goal_alignment")
def ball_goal_alignment(ball: np.ndarray, goal: np.ndarray) -> float:
    """Angle between robot->ball and ball->goal (rad; 0 = a straight kick scores)."""
    gx, gy = goal[1] * math.cos(goal[0]), goal[1] * math.sin(goal[0])
    return goal_alignment((float(ball[4]), float(ball[5])), (gx, gy))
