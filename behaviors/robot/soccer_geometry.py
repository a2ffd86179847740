"""Plane geometry of the soccer skills, as plain functions that the behaviors in soccer.py call.

Kept apart from the behaviors so that every decision the robot layer makes (where to stand for a
kick, which foot kicks, how to walk around the ball while looking at it, when to turn back into the
field) is a pure function of the percepts and can be unit-tested without a simulator.

Conventions (used by perception.py and soccer.py too):
- The egocentric frame has x forward, y to the left, angles counter-clockwise from x (rad).
- The field frame has its origin at the centre spot, x toward the *target* goal's side as declared
  in the composition, y to the left of that; the heading is the robot's x axis in that frame.
- A walking command is (v_forward_mps, v_left_mps, v_turn_rps) in the egocentric frame, turn
  counter-clockwise positive: exactly the robot's ``walk`` actuator (agents/robot.py). The paper's
  signs (lateral to the right, turning clockwise) exist only inside the gait engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def clip(x: float, lo: float, hi: float) -> float:
    """``float(np.clip(x, lo, hi))`` on plain floats, bit for bit: numpy keeps ``x`` unless it
    compares below ``lo`` (then above ``hi``), so NaN stays NaN (a NaN activation is reported,
    never read as 0) and a zero keeps its sign on a tie. The skills clip a few scalars every
    robot tick, where np.clip's array round trip costs some 30 times the two comparisons."""
    m = lo if x < lo else x
    return hi if m > hi else m


def wrap_angle(a_rad: float) -> float:
    """Map an angle to [-pi, pi)."""
    return (a_rad + math.pi) % (2.0 * math.pi) - math.pi


def polar_to_xy(angle_rad: float, distance_m: float) -> tuple[float, float]:
    return distance_m * math.cos(angle_rad), distance_m * math.sin(angle_rad)


def ego_to_world(pose: tuple[float, float, float], xy: tuple[float, float]) -> tuple[float, float]:
    """Egocentric point -> field frame, for a robot at pose (x_m, y_m, heading_rad)."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    return x + c * xy[0] - s * xy[1], y + s * xy[0] + c * xy[1]


def world_to_ego(pose: tuple[float, float, float], xy: tuple[float, float]) -> tuple[float, float]:
    """Field-frame point -> egocentric, for a robot at pose (x_m, y_m, heading_rad)."""
    x, y, h = pose
    dx, dy = xy[0] - x, xy[1] - y
    c, s = math.cos(h), math.sin(h)
    return c * dx + s * dy, -s * dx + c * dy


@dataclass(frozen=True)
class WalkLimits:
    """Speeds the soccer behaviors may command; the gait limits again to its own envelope."""

    forward_mps: float = 0.14
    backward_mps: float = 0.06
    sideways_mps: float = 0.04
    turn_rps: float = 0.40


def clip_walk(v: tuple[float, float, float], lim: WalkLimits) -> tuple[float, float, float]:
    """Limit a command to the envelope, scaling the translation jointly to keep its direction."""
    vx, vy, vt = v
    sx = (vx / lim.forward_mps) if vx >= 0 else (-vx / lim.backward_mps)
    sy = abs(vy) / lim.sideways_mps
    # the gait tolerates combined forward + sideways worse than either alone: use the L1 norm
    s = max(1.0, sx + sy)
    vt = max(-lim.turn_rps, min(lim.turn_rps, vt))
    return vx / s, vy / s, vt


def kick_side(ball_left_m: float) -> str:
    """The foot that kicks: the one on the side where the ball lies (left if y >= 0)."""
    return "left" if ball_left_m >= 0.0 else "right"


def goal_alignment(ball_xy: tuple[float, float], goal_xy: tuple[float, float]) -> float:
    """Angle (rad) between robot->ball and ball->goal, both egocentric; 0 = robot, ball, goal on a
    line in this order, which is when a straight kick scores. Positive: the goal lies to the left of
    the robot->ball line."""
    bx, by = ball_xy
    gx, gy = goal_xy[0] - bx, goal_xy[1] - by
    return wrap_angle(math.atan2(gy, gx) - math.atan2(by, bx))


def kick_pose(
    ball_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    behind_m: float,
    foot_offset_m: float,
    side: str,
) -> tuple[float, float, float]:
    """Egocentric pose (x_m, y_m, heading_rad) the robot should take to kick the ball at the goal.

    The robot stands `behind_m` behind the ball on the goal->ball line, facing the goal, shifted
    sideways so that the ball lies in front of the kicking foot (`foot_offset_m` from the robot's
    centre line; the left foot kicks a ball on the left).
    """
    bx, by = ball_xy
    ux, uy = goal_xy[0] - bx, goal_xy[1] - by
    n = math.hypot(ux, uy)
    if n < 1e-6:
        ux, uy = 1.0, 0.0
    else:
        ux, uy = ux / n, uy / n
    # left normal of the kick direction
    lx, ly = -uy, ux
    sign = -1.0 if side == "left" else 1.0  # left foot kicks: the robot stands right of the ball
    px = bx - behind_m * ux + sign * foot_offset_m * lx
    py = by - behind_m * uy + sign * foot_offset_m * ly
    return px, py, math.atan2(uy, ux)


def pose_command(
    target: tuple[float, float, float],
    lim: WalkLimits,
    k_lin: float = 1.2,
    k_turn: float = 1.5,
) -> tuple[float, float, float]:
    """Proportional omnidirectional walk to an egocentric target pose (x_m, y_m, heading_rad)."""
    x, y, h = target
    return clip_walk((k_lin * x, k_lin * y, k_turn * wrap_angle(h)), lim)


def approach_command(
    ball_angle_rad: float,
    ball_distance_m: float,
    lim: WalkLimits,
    stop_m: float = 0.25,
    slow_m: float = 0.6,
    k_turn: float = 1.5,
) -> tuple[float, float, float]:
    """Walk to the ball while turning toward it: forward speed falls with the bearing error (no
    fast walking past the ball) and with the distance inside `slow_m`; stops at `stop_m`."""
    turn = k_turn * ball_angle_rad
    align = max(0.0, math.cos(ball_angle_rad)) ** 4
    reach = clip((ball_distance_m - stop_m) / max(slow_m - stop_m, 1e-6), 0.0, 1.0)
    forward = lim.forward_mps * align * reach
    return clip_walk((forward, 0.0, turn), lim)


def circle_command(
    ball_angle_rad: float,
    ball_distance_m: float,
    direction: float,
    radius_m: float,
    lim: WalkLimits,
    k_radius: float = 1.0,
    k_bearing: float = 1.5,
) -> tuple[float, float, float]:
    """Walk around the ball on a circle of `radius_m` while keeping it straight ahead.

    `direction` > 0 walks to the left (counter-clockwise around the ball seen from above). The
    sideways speed v_side on a circle of radius r needs a turn rate v_side / r toward the ball to
    keep facing it; the bearing term corrects the residual, the radius term the distance.
    """
    side = math.copysign(lim.sideways_mps, direction) if direction != 0 else 0.0
    turn = -side / max(radius_m, 0.05) + k_bearing * ball_angle_rad
    forward = k_radius * (ball_distance_m - radius_m)
    return clip_walk((forward, side, turn), lim)


def field_return_command(
    pose: tuple[float, float, float],
    half_length_m: float,
    half_width_m: float,
    margin_m: float,
    lim: WalkLimits,
    end_margin_m: float | None = None,
    end_half_width_m: float = math.inf,
) -> tuple[float, float, float, float]:
    """(v_forward, v_left, v_turn, urgency in [0, 1]) that walks back toward the field centre.

    Urgency grows linearly from 0 at `margin_m` inside a line to 1 on the line; in front of a
    goal (|y| < `end_half_width_m`) the goal line's margin is `end_margin_m` (None: `margin_m`).
    The command walks toward the centre spot in the egocentric frame, turning to face it.
    """
    x, y, _ = pose
    end = margin_m if end_margin_m is None or abs(y) >= end_half_width_m else end_margin_m
    urgency = clip(max(1.0 - (half_width_m - abs(y)) / margin_m,
                       1.0 - (half_length_m - abs(x)) / end), 0.0, 1.0)
    cx, cy = world_to_ego(pose, (0.0, 0.0))
    bearing = math.atan2(cy, cx)
    v = clip_walk((1.2 * cx * max(0.0, math.cos(bearing)), 0.6 * cy, 1.5 * bearing), lim)
    return v[0], v[1], v[2], urgency


def in_kick_box(
    ball_xy: tuple[float, float],
    side: str,
    foot_offset_m: float,
    x_range_m: tuple[float, float],
    y_tolerance_m: float,
) -> bool:
    """True if the ball lies in front of the given foot, close enough for the kick to reach it."""
    bx, by = ball_xy
    foot_y = foot_offset_m if side == "left" else -foot_offset_m
    return x_range_m[0] <= bx <= x_range_m[1] and abs(by - foot_y) <= y_tolerance_m


def ball_after(
    ball_xy: tuple[float, float],
    walk: tuple[float, float, float],
    horizon_s: float,
) -> tuple[float, float]:
    """Where an egocentric ball at rest lies ``horizon_s`` from now while the robot walks
    ``walk`` (forward m/s, left m/s, ccw rad/s), to first order: the ball moves against the
    translation and, about the robot's centre, against the turn."""
    bx, by = ball_xy
    vx, vy, w = walk
    return bx + (w * by - vx) * horizon_s, by - (vy + w * bx) * horizon_s


def behind_ball_waypoint(
    ball_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    back_m: float,
    side_m: float,
    side: float,
    side_hysteresis_m: float,
) -> tuple[float, float, float, float]:
    """Where to walk to come up behind the ball: (x_m, y_m, side, around_rad), egocentric.

    The target is the point ``back_m`` behind the ball on the goal->ball line. A robot that is
    not yet behind the ball (level with it or between it and the goal) aims at a point beside
    that one, ``side_m`` out on its own side (``side``: +1 left of the kick line seen along the
    kick, -1 right; kept until the robot is more than ``side_hysteresis_m`` on the other side,
    so a robot straight in front of the ball does not swap sides every tick), so that its path
    passes the ball instead of running into it; the offset fades out as the robot gets
    ``back_m`` behind the ball. ``around_rad`` is the angle about the ball from straight
    behind it (on the goal->ball line) to the robot: 0 behind, pi straight in front.
    """
    bx, by = ball_xy
    ux, uy = goal_xy[0] - bx, goal_xy[1] - by
    n = math.hypot(ux, uy)
    ux, uy = (1.0, 0.0) if n < 1e-6 else (ux / n, uy / n)
    nx, ny = -uy, ux
    q_u = -(bx * ux + by * uy)  # the robot (the origin) seen from the ball, along the kick
    q_n = -(bx * nx + by * ny)
    if side == 0.0 or q_n * side < -side_hysteresis_m:
        side = 1.0 if q_n >= 0.0 else -1.0
    ahead = clip((q_u + back_m) / back_m, 0.0, 1.0)
    wx = bx - back_m * ux + side * side_m * ahead * nx
    wy = by - back_m * uy + side * side_m * ahead * ny
    return wx, wy, side, math.atan2(abs(q_n), -q_u)


def waypoint_command(
    waypoint_xy: tuple[float, float],
    ball_xy: tuple[float, float],
    view_rad: float,
    lim: WalkLimits,
    k_lin: float = 1.2,
    k_turn: float = 1.5,
) -> tuple[float, float, float]:
    """Walk to an egocentric point, facing it as far as the ball stays within ``view_rad`` of
    the heading (the camera keeps seeing it); forward at ``k_lin`` times its distance, less
    while the waypoint lies to the side, limited to the envelope (forward is the fastest
    direction, so the turn brings the waypoint ahead)."""
    wx, wy = waypoint_xy
    d = math.hypot(wx, wy)
    ball = math.atan2(ball_xy[1], ball_xy[0])
    head = clip(math.atan2(wy, wx), ball - view_rad, ball + view_rad)
    # forward only, slowed by the angle still to turn: the translation never adds a side
    # step to forward walking and turning (the gait's hardest combination)
    speed = min(lim.forward_mps, k_lin * d) * max(0.0, math.cos(math.atan2(wy, wx))) ** 2
    return clip_walk((speed, 0.0, k_turn * head), lim)
