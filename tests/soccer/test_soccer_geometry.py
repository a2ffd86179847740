"""Unit tests of the soccer skills' plane geometry (behaviors/robot/soccer_geometry.py)."""

import math

import numpy as np
import pytest

from behaviors.robot import soccer_geometry as g

LIM = g.WalkLimits()


def test_wrap_angle():
    assert g.wrap_angle(3 * math.pi) == pytest.approx(-math.pi)
    assert g.wrap_angle(-0.5) == pytest.approx(-0.5)
    assert g.wrap_angle(2 * math.pi + 0.25) == pytest.approx(0.25)


def test_clip_is_np_clip_bit_for_bit():
    # the skills' scalar clip replaces np.clip: same value, same zero sign, NaN stays NaN
    rng = np.random.default_rng(0)
    special = [0.0, -0.0, 1.0, -1.0, math.inf, -math.inf, math.nan, 0.5, 1e-300]
    xs = special + rng.normal(0.0, 2.0, 200).tolist()
    bounds = [(0.0, 1.0), (-0.0, 1.0), (-1.0, 0.0), (-1.0, -0.0), (-0.25, 0.35)]
    for x in xs:
        for lo, hi in bounds:
            want, got = float(np.clip(x, lo, hi)), g.clip(x, lo, hi)
            assert np.array_equal(np.float64(got), np.float64(want), equal_nan=True), (x, lo, hi)
            assert math.copysign(1.0, got) == math.copysign(1.0, want), (x, lo, hi)


def test_ego_world_round_trip():
    pose = (1.0, -2.0, 0.7)
    p = (0.3, 0.4)
    w = g.ego_to_world(pose, p)
    assert g.world_to_ego(pose, w) == pytest.approx(p)
    # facing +y, a point 1 m ahead lies at +y in the world
    assert g.ego_to_world((0, 0, math.pi / 2), (1, 0)) == pytest.approx((0, 1))


def test_kick_side_follows_ball():
    assert g.kick_side(0.05) == "left"
    assert g.kick_side(-0.05) == "right"


def test_goal_alignment_zero_when_collinear():
    assert g.goal_alignment((0.5, 0.0), (3.0, 0.0)) == pytest.approx(0.0)
    # goal to the left of the robot->ball line
    assert g.goal_alignment((0.5, 0.0), (3.0, 1.0)) > 0
    assert g.goal_alignment((0.5, 0.0), (3.0, -1.0)) < 0


def test_kick_pose_left_foot_stands_right_of_ball():
    x, y, h = g.kick_pose((1.0, 0.0), (4.0, 0.0), behind_m=0.15, foot_offset_m=0.05, side="left")
    assert (x, y, h) == pytest.approx((0.85, -0.05, 0.0))
    x, y, h = g.kick_pose((1.0, 0.0), (4.0, 0.0), behind_m=0.15, foot_offset_m=0.05, side="right")
    assert (x, y) == pytest.approx((0.85, 0.05))
    # goal to the left: the pose faces it and lies on the goal->ball line behind the ball
    x, y, h = g.kick_pose((0.0, 0.0), (0.0, 2.0), behind_m=0.2, foot_offset_m=0.0, side="left")
    assert (x, y, h) == pytest.approx((0.0, -0.2, math.pi / 2))


def test_clip_walk_keeps_direction_and_limits():
    vx, vy, vt = g.clip_walk((1.0, 1.0, 5.0), LIM)
    assert vt == LIM.turn_rps
    assert vx / LIM.forward_mps + abs(vy) / LIM.sideways_mps == pytest.approx(1.0)
    assert vy / vx == pytest.approx(1.0)
    assert g.clip_walk((0.01, 0.0, 0.1), LIM) == (0.01, 0.0, 0.1)
    bx, _, _ = g.clip_walk((-1.0, 0.0, 0.0), LIM)
    assert bx == pytest.approx(-LIM.backward_mps)


def test_approach_turns_first_then_walks():
    vx, _, vt = g.approach_command(math.radians(90), 2.0, LIM)
    assert vx == pytest.approx(0.0, abs=1e-9) and vt > 0
    vx, _, vt = g.approach_command(0.0, 2.0, LIM)
    assert vx == pytest.approx(LIM.forward_mps) and vt == 0
    vx, _, _ = g.approach_command(0.0, 0.2, LIM)
    assert vx == 0.0


def test_circle_keeps_ball_ahead():
    vx, vy, vt = g.circle_command(0.0, 0.4, +1.0, 0.4, LIM)
    assert vx == pytest.approx(0.0)
    assert vy > 0 and vt < 0  # walk left, turn right to keep facing the ball
    assert vt == pytest.approx(-vy / 0.4)
    vx, _, _ = g.circle_command(0.0, 0.8, +1.0, 0.4, LIM)
    assert vx > 0  # too far: close in


def test_field_return_urgency():
    *_, u = g.field_return_command((0.0, 0.0, 0.0), 3.0, 2.0, 0.5, LIM)
    assert u == 0.0
    vx, _vy, vt, u = g.field_return_command((2.9, 0.0, 0.0), 3.0, 2.0, 0.5, LIM)
    assert u == pytest.approx(0.8)
    assert abs(vt) > 0.1 or vx < 0  # faces or walks back toward the centre
    *_, u = g.field_return_command((0.0, -2.2, 0.0), 3.0, 2.0, 0.5, LIM)
    assert u == 1.0


def test_in_kick_box():
    assert g.in_kick_box((0.12, 0.05), "left", 0.05, (0.05, 0.2), 0.03)
    assert not g.in_kick_box((0.12, -0.05), "left", 0.05, (0.05, 0.2), 0.03)
    assert g.in_kick_box((0.12, -0.05), "right", 0.05, (0.05, 0.2), 0.03)
    assert not g.in_kick_box((0.3, 0.05), "left", 0.05, (0.05, 0.2), 0.03)


def test_behind_ball_waypoint_from_behind_is_the_point_behind_the_ball():
    # ball 1 m ahead, goal straight on: the robot is behind it, the waypoint 0.35 m before it
    wx, wy, _, around = g.behind_ball_waypoint((1.0, 0.0), (3.0, 0.0), 0.35, 0.3, 0.0, 0.1)
    assert (wx, wy) == pytest.approx((0.65, 0.0))
    assert around == pytest.approx(0.0)


def test_behind_ball_waypoint_from_in_front_passes_beside_the_ball():
    # ball 1 m ahead, the goal behind the robot: the robot stands in front of the ball and
    # must walk around it; the waypoint lies beside the ball on the robot's side
    wx, wy, side, around = g.behind_ball_waypoint((1.0, 0.05), (-3.0, 0.0), 0.35, 0.3, 0.0, 0.1)
    assert around > 2.5  # almost straight in front
    assert wx == pytest.approx(1.35, abs=0.02)  # beyond the ball, seen from the robot
    assert abs(wy - 0.05) == pytest.approx(0.3, abs=0.02)  # 0.3 m beside it
    # the side is kept while the robot drifts a little across the kick line
    _, wy2, side2, _ = g.behind_ball_waypoint((1.0, -0.03 * side), (-3.0, 0.0), 0.35, 0.3, side,
                                              0.1)
    assert side2 == side and np.sign(wy2) == np.sign(wy)


def test_waypoint_command_keeps_the_ball_in_view():
    # waypoint straight to the left, ball straight ahead: turn left at most view_rad
    vx, vy, vt = g.waypoint_command((0.0, 1.0), (1.0, 0.0), 0.5, LIM)
    assert vt == pytest.approx(1.5 * 0.5) or vt == pytest.approx(LIM.turn_rps)
    assert vx == pytest.approx(0.0) and vy == 0.0  # turn first, never side-step
    # waypoint ahead: full speed forward, no turn
    vx, vy, vt = g.waypoint_command((2.0, 0.0), (1.0, 0.0), 0.5, LIM)
    assert (vx, vy, vt) == pytest.approx((LIM.forward_mps, 0.0, 0.0))


def test_field_return_goal_line_margin():
    # a goal line of its own margin (0.2 m): half the urgency 0.1 m inside it, none 0.2 m
    # inside it, where the side lines' 0.5 m would already push back
    *_, u = g.field_return_command((2.9, 0.0, 0.0), 3.0, 2.0, 0.5, LIM, end_margin_m=0.2)
    assert u == pytest.approx(0.5)
    *_, u = g.field_return_command((-2.8, 0.0, 0.0), 3.0, 2.0, 0.5, LIM, end_margin_m=0.2)
    assert u == pytest.approx(0.0)
    # the side lines keep theirs
    *_, u = g.field_return_command((0.0, 1.75, 0.0), 3.0, 2.0, 0.5, LIM, end_margin_m=0.2)
    assert u == pytest.approx(0.5)
    # beside the goal the goal line keeps the side lines' margin
    *_, u = g.field_return_command((2.9, 1.0, 0.0), 3.0, 2.0, 0.5, LIM, end_margin_m=0.2,
                                   end_half_width_m=0.75)
    assert u == pytest.approx(0.8)
    *_, u = g.field_return_command((2.9, 0.5, 0.0), 3.0, 2.0, 0.5, LIM, end_margin_m=0.2,
                                   end_half_width_m=0.75)
    assert u == pytest.approx(0.5)


def test_ball_after_moves_against_the_walk():
    assert g.ball_after((0.1, 0.07), (0.0, 0.0, 0.0), 1.2) == (0.1, 0.07)
    # walking left 0.04 m/s for 1 s: the ball 4 cm further right
    assert g.ball_after((0.1, 0.07), (0.0, 0.04, 0.0), 1.0) == pytest.approx((0.1, 0.03))
    # turning left: a ball ahead moves to the right, one on the left moves forward
    bx, by = g.ball_after((0.1, 0.0), (0.0, 0.0, 0.5), 0.2)
    assert by == pytest.approx(-0.01) and bx == pytest.approx(0.1)
    bx, by = g.ball_after((0.0, 0.1), (0.0, 0.0, 0.5), 0.2)
    assert bx == pytest.approx(0.01)
