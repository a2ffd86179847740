"""Unit tests of the perception filters (behaviors/robot/percepts.py) on hand-made sample
streams."""

import math

import numpy as np
import pytest

from behaviors.robot.percepts import (
    FACE_DOWN,
    FACE_UP,
    UPRIGHT,
    BallFilter,
    FallDetector,
    Odometry,
    SelfLocalizer,
)

DEG = math.pi / 180


def test_ball_filter_smooths_and_ages():
    f = BallFilter(gain=0.5, seen_timeout_s=1.0)
    assert not f.seen(0.0)
    f.observe(0.0, 0.0, 1.0)
    assert f.distance_m == pytest.approx(1.0)  # first sighting replaces the estimate
    f.observe(0.1, 0.0, 1.2)
    assert f.distance_m == pytest.approx(1.1)
    assert f.seen(1.0) and not f.seen(1.2)
    assert f.age_s(1.6) == pytest.approx(1.5)


def test_ball_filter_predicts_with_odometry():
    f = BallFilter()
    f.observe(0.0, 0.0, 1.0)
    f.predict(0.3, 0.0, 0.0)
    assert (f.x_m, f.y_m) == pytest.approx((0.7, 0.0))
    f.predict(0.0, 0.0, math.pi / 2)  # robot turned left: the ball is now on its right
    assert (f.x_m, f.y_m) == pytest.approx((0.0, -0.7), abs=1e-12)
    assert f.angle_rad == pytest.approx(-math.pi / 2)


def test_ball_filter_gates_outliers_but_follows_a_kicked_ball():
    f = BallFilter(gain=0.5)
    f.observe(0.0, 0.0, 1.0)
    f.observe(0.1, 0.0, 3.0)  # single outlier: rejected
    assert f.distance_m == pytest.approx(1.0)
    f.observe(0.2, 0.0, 3.0)
    f.observe(0.3, 0.0, 3.0)  # the ball really is there: third sighting is accepted fully
    assert f.distance_m == pytest.approx(3.0)


def test_ball_filter_ignores_nan():
    f = BallFilter()
    f.observe(0.0, float("nan"), 1.0)
    assert not f.seen(0.0)


def test_self_localizer_fixes_position_from_one_goal():
    loc = SelfLocalizer(goals={"goal_yellow": (3.0, 0.0), "goal_blue": (-3.0, 0.0)})
    loc.set_heading(math.pi / 2)  # facing +y
    # the yellow goal is seen to the right (-90 deg), 2 m away: robot at (1, 0)
    loc.observe_goal("goal_yellow", -math.pi / 2, 2.0)
    assert (loc.x_m, loc.y_m) == pytest.approx((1.0, 0.0), abs=1e-12)
    loc.predict(0.5, 0.0)
    assert (loc.x_m, loc.y_m) == pytest.approx((1.0, 0.5))
    loc.observe_goal("unknown", 0.0, 1.0)
    assert loc.fixes == 1


def test_fall_detector_hysteresis_and_side():
    fd = FallDetector(enter_rad=1.0, exit_rad=0.35, hold_s=0.25)
    assert fd.update(0.0, 0.0, 0.0) == UPRIGHT
    # lying face down: pitch +90 deg (attitude as (roll, pitch))
    assert fd.update(0.1, 0.0, 90 * DEG) == UPRIGHT  # not yet held long enough
    assert fd.update(0.4, 0.0, 90 * DEG) == FACE_DOWN
    # half-way up (40 deg): still fallen (hysteresis)
    assert fd.update(0.5, 0.0, 40 * DEG) == FACE_DOWN
    assert fd.update(0.6, 0.0, 0.2) == UPRIGHT
    # face up
    fd.update(1.0, 0.0, -90 * DEG)
    assert fd.update(1.3, 0.0, -90 * DEG) == FACE_UP
    # a brief swing past the threshold does not count
    fd2 = FallDetector()
    fd2.update(0.0, 0.0, 90 * DEG)
    assert fd2.update(0.1, 0.0, 0.0) == UPRIGHT
    assert fd2.update(0.5, 0.0, 90 * DEG) == UPRIGHT


def test_fall_detector_tilt_combines_roll_and_pitch():
    # 45 deg of roll and of pitch each stay below the 57 deg threshold, but together the trunk's
    # up axis is 90 deg from vertical (sin^2 45 + sin^2 45 = 1): fallen
    fd = FallDetector(enter_rad=1.0, exit_rad=0.35, hold_s=0.0)
    assert fd.update(0.0, 45 * DEG, 0.0) == UPRIGHT
    assert fd.update(0.1, 0.0, 45 * DEG) == UPRIGHT
    assert fd.update(0.2, 45 * DEG, 45 * DEG) == FACE_DOWN
    # lying on the right side (roll +90 deg), nose slightly up: the sign of the pitch decides
    fd = FallDetector(hold_s=0.0)
    assert fd.update(0.0, 90 * DEG, -5 * DEG) == FACE_UP
    # a get-up that rolls the robot over changes the side while it is lying
    assert fd.update(0.1, 0.0, 80 * DEG) == FACE_DOWN
    # a side fall with a small pitch keeps the side it had (|pitch| < enter / 2)
    assert fd.update(0.2, 90 * DEG, -10 * DEG) == FACE_DOWN
    assert (fd.roll_rad, fd.pitch_rad) == (90 * DEG, -10 * DEG)


def test_odometry_integrates_circle():
    od = Odometry()
    v, w, dt = 0.1, 0.5, 0.01
    for _ in range(round(2 * math.pi / w / dt)):
        od.step(v, 0.0, w, dt)
    assert math.hypot(od.x_m, od.y_m) < 1e-3  # one full circle returns to the start
    assert od.step(float("nan"), 0, 0, dt) == (0.0, 0.0, 0.0)


def test_self_localizer_doubts_a_far_fix_until_it_repeats():
    loc = SelfLocalizer(goals={"goal_yellow": (3.0, 0.0)})
    loc.observe_goal("goal_yellow", 0.0, 3.0)  # first fix: at the centre
    assert (loc.x_m, loc.y_m) == pytest.approx((0.0, 0.0))
    for _ in range(4):
        loc.observe_goal("goal_yellow", 0.0, 1.0)  # claims x = 2: doubted
    assert loc.x_m == pytest.approx(0.0)
    loc.observe_goal("goal_yellow", 0.0, 1.0)  # the fifth in a row is believed
    assert loc.x_m == pytest.approx(0.3 * 2.0)


def test_odometry_aggregator_integrates_the_gait_velocity_as_it_is():
    # trunk.gait_velocity is (forward, left, ccw) like the odometry percept: no sign flips
    from behaviors.robot.perception import OdometryAggregator

    agg = OdometryAggregator(OdometryAggregator.Params(), None, 0.024)
    agg.reset()
    for k in range(3):
        agg.add(np.array([0.1, 0.05, 0.0]), 0.012 * k)
    x, y, theta = agg.value(0.024)
    assert x == pytest.approx(0.1 * 0.024) and y == pytest.approx(0.05 * 0.024) and theta == 0
    agg.add(np.array([0.0, 0.0, 0.5]), 0.036)
    assert agg.value(0.048)[2] == pytest.approx(0.5 * 0.012)
