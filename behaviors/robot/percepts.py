"""Filters behind the robot layer's abstract sensors, as plain classes (no framework, no sim).

perception.py wraps each of these into a registered aggregator of the robot layer; keeping the
mathematics here makes each filter testable with hand-made sample streams.

- `BallFilter`: the camera sees the ball at its own rate, with noise, and loses it when it leaves
  the field of view or is occluded by the robot's own feet. The filter keeps an egocentric estimate,
  moves it with the robot's own motion (odometry) between sightings, smooths sightings with a
  first-order gain, gates outliers, and reports how long ago the ball was last seen.
- `SelfLocalizer`: Jupp has a compass, so heading is measured, not estimated. One goal seen at
  (angle, distance) then fixes the position: p = goal - d * (cos(h + a), sin(h + a)). Between goal
  sightings the pose is dead-reckoned from the gait's walking velocity; sightings pull it back with
  a gain. This is enough for "stay inside the field" and for a world-frame ball.
- `FallDetector`: the trunk's fused attitude (roll, pitch; the imu agent's filter, conventions
  in agents/attitude.py) gives the tilt of the trunk's z axis from vertical; fallen when it
  exceeds `enter_rad` for `hold_s`, upright again below `exit_rad` (hysteresis, so a wobble near
  the threshold does not toggle the get-up). The side comes from the sign of the pitch: lying face
  down the trunk's x axis points at the ground. The attitude, not the raw accelerometer, so that
  every consumer of "how tilted is the robot" agrees; the imu's filter deals with the
  accelerometer's impact spikes and free-fall dips and with the gyros' saturation in a fall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from agents.attitude import tilt_angle
from behaviors.robot.soccer_geometry import wrap_angle

UPRIGHT, FACE_DOWN, FACE_UP = 0, 1, 2


@dataclass
class BallFilter:
    """Egocentric ball estimate from camera sightings and odometry."""

    gain: float = 0.5  # weight of a new sighting (chosen: camera noise ~5 %, 25 fps)
    seen_timeout_s: float = 1.0  # `seen` holds this long after the last sighting
    forget_s: float = 4.0  # after this long the estimate is replaced by the next sighting
    gate_m: float = 0.6  # sightings farther than gate + 0.3 * d from the estimate are outliers
    x_m: float = 0.0
    y_m: float = 0.0
    last_seen_s: float = -math.inf
    rejected: int = 0

    def predict(self, d_forward_m: float, d_left_m: float, d_turn_rad: float) -> None:
        """Move the estimate by the robot's own motion since the previous call (egocentric)."""
        x, y = self.x_m - d_forward_m, self.y_m - d_left_m
        c, s = math.cos(d_turn_rad), math.sin(d_turn_rad)
        self.x_m, self.y_m = c * x + s * y, -s * x + c * y

    def observe(self, t_s: float, angle_rad: float, distance_m: float) -> None:
        zx, zy = distance_m * math.cos(angle_rad), distance_m * math.sin(angle_rad)
        if not math.isfinite(zx + zy):
            return
        age = t_s - self.last_seen_s
        if age > self.forget_s:
            self.x_m, self.y_m = zx, zy
            self.last_seen_s, self.rejected = t_s, 0
            return
        err = math.hypot(zx - self.x_m, zy - self.y_m)
        if err > self.gate_m + 0.3 * math.hypot(zx, zy) and self.rejected < 2:
            # two outliers in a row mean the ball really moved (kicked, pushed): accept the third
            self.rejected += 1
            return
        g = 1.0 if self.rejected else self.gain
        self.x_m += g * (zx - self.x_m)
        self.y_m += g * (zy - self.y_m)
        self.last_seen_s, self.rejected = t_s, 0

    def age_s(self, t_s: float) -> float:
        return t_s - self.last_seen_s

    def seen(self, t_s: float) -> bool:
        return self.age_s(t_s) <= self.seen_timeout_s

    @property
    def angle_rad(self) -> float:
        return math.atan2(self.y_m, self.x_m)

    @property
    def distance_m(self) -> float:
        return math.hypot(self.x_m, self.y_m)


@dataclass
class SelfLocalizer:
    """Field-frame pose (x_m, y_m, heading_rad) from compass, goal sightings and odometry."""

    goals: dict[str, tuple[float, float]]  # goal kind -> centre in the field frame (m)
    compass_offset_rad: float = 0.0  # compass reading when the robot faces the field's +x
    gain: float = 0.3  # weight of one goal fix (chosen: goal distance noise ~10 % at 3 m)
    gate_m: float = 0.5  # fixes farther than gate + 0.3 * distance from the estimate are doubted
    x_m: float = 0.0
    y_m: float = 0.0
    heading_rad: float = 0.0
    fixes: int = 0
    rejected: int = 0

    def set_heading(self, compass_rad: float) -> None:
        if math.isfinite(compass_rad):
            self.heading_rad = wrap_angle(compass_rad - self.compass_offset_rad)

    def predict(self, d_forward_m: float, d_left_m: float) -> None:
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        self.x_m += c * d_forward_m - s * d_left_m
        self.y_m += s * d_forward_m + c * d_left_m

    def observe_goal(self, kind: str, angle_rad: float, distance_m: float) -> None:
        if kind not in self.goals or not math.isfinite(angle_rad + distance_m):
            return
        gx, gy = self.goals[kind]
        a = self.heading_rad + angle_rad
        px, py = gx - distance_m * math.cos(a), gy - distance_m * math.sin(a)
        if self.fixes > 0 and math.hypot(px - self.x_m, py - self.y_m) > (
            self.gate_m + 0.3 * distance_m
        ) and self.rejected < 4:
            # a fix far from the estimate: a sighting from a tilted or lying robot, or the
            # other robot mistaken for a post. Five such fixes in a row are believed (the robot
            # really was displaced, e.g. pushed).
            self.rejected += 1
            return
        g = 1.0 if self.fixes == 0 else self.gain
        self.x_m += g * (px - self.x_m)
        self.y_m += g * (py - self.y_m)
        self.fixes += 1
        self.rejected = 0

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.x_m, self.y_m, self.heading_rad


@dataclass
class FallDetector:
    """Fallen state with hysteresis from the trunk's attitude (roll, pitch)."""

    enter_rad: float = 1.0  # 57 deg: beyond this the gait cannot recover (chosen)
    exit_rad: float = 0.35  # 20 deg: the get-up ends upright well inside this
    hold_s: float = 0.25  # the tilt must persist this long (a kick swings the trunk briefly)
    state: int = UPRIGHT
    _over_since_s: float | None = field(default=None, repr=False)
    pitch_rad: float = 0.0  # nose down > 0 (the latest finite input)
    roll_rad: float = 0.0  # left side up > 0

    def update(self, t_s: float, roll_rad: float, pitch_rad: float) -> int:
        """Feed one attitude reading (agents/attitude.py conventions); returns the state."""
        if not math.isfinite(roll_rad + pitch_rad):
            return self.state  # keep the last state on a sensor fault; the caller logs it
        self.roll_rad, self.pitch_rad = roll_rad, pitch_rad
        tilt = tilt_angle(roll_rad, pitch_rad)
        if self.state == UPRIGHT:
            if tilt > self.enter_rad:
                if self._over_since_s is None:
                    self._over_since_s = t_s
                if t_s - self._over_since_s >= self.hold_s:
                    self.state = FACE_DOWN if pitch_rad >= 0.0 else FACE_UP
            else:
                self._over_since_s = None
        elif tilt < self.exit_rad:
            self.state, self._over_since_s = UPRIGHT, None
        elif tilt > self.enter_rad:
            # lying: keep the side current (a get-up that rolls the robot over changes it)
            side = FACE_DOWN if pitch_rad >= 0.0 else FACE_UP
            if abs(pitch_rad) > 0.5 * self.enter_rad:
                self.state = side
        return self.state


@dataclass
class Odometry:
    """Integrates the gait's walking velocity (egocentric) into a pose in the start frame."""

    x_m: float = 0.0
    y_m: float = 0.0
    theta_rad: float = 0.0

    def step(
        self, v_forward_mps: float, v_left_mps: float, v_turn_rps: float, dt_s: float
    ) -> tuple[float, float, float]:
        """Advance by dt; returns the egocentric displacement (d_forward, d_left, d_turn)."""
        if not math.isfinite(v_forward_mps + v_left_mps + v_turn_rps):
            return 0.0, 0.0, 0.0
        df, dl, dt = v_forward_mps * dt_s, v_left_mps * dt_s, v_turn_rps * dt_s
        # midpoint heading: exact for constant velocity to second order
        h = self.theta_rad + 0.5 * dt
        c, s = math.cos(h), math.sin(h)
        self.x_m += c * df - s * dl
        self.y_m += s * df + c * dl
        self.theta_rad = wrap_angle(self.theta_rad + dt)
        return df, dl, dt
