"""Each item of docs/paper-notes.md, settled and pinned (see behaviors/body/gait_equations.py).

The mirror tests compare interface values directly: roll and yaw are per-leg mirrored in the leg
interface (> 0 = outward on both legs), so the mirror image of the left leg walking with
a = (a_r, a_p, a_y) is the right leg walking with (-a_r, a_p, -a_y), half a cycle later.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from behaviors.body.gait_equations import (
    LEFT,
    LEG_SIGN,
    RIGHT,
    GaitConstants,
    leg_phases,
    leg_trajectories,
    limit_amplitudes,
    pi_cut,
    swing,
    swing_amplitudes,
    trunk_phase,
    velocity_of,
)

C = GaitConstants()
PHI = np.linspace(-math.pi, math.pi, 20001)[:-1]  # one trunk cycle, endpoint excluded
COMMANDS = [
    (0.0, 0.25, 0.0), (0.0625, 0.0, 0.0), (0.0, 0.0, 0.25), (0.0, -0.2, 0.0),
    (-0.0625, 0.0, 0.0), (0.0, 0.0, -0.25), (0.05, 0.15, 0.1), (-0.04, -0.1, 0.2),
    (0.0, 0.0, 0.0),
]


def trajectories(a, phi_trunk=PHI):
    leg, foot, gamma = leg_trajectories(leg_phases(phi_trunk), np.array(a), C, LEG_SIGN)
    return np.concatenate([leg, foot, gamma[..., None]], axis=-1)  # (N, 2 legs, 6)


def mirror(a):
    return (-a[0], a[1], -a[2])


@pytest.mark.parametrize("a", COMMANDS)
def test_every_trajectory_is_continuous_over_the_cycle(a):
    x = trajectories(a)
    closed = np.concatenate([x, x[:1]], axis=0)  # includes the wrap pi -> -pi
    step = np.abs(np.diff(closed, axis=0)).max()
    # a continuous curve sampled at d phi = 2 pi / 20000 changes by O(d phi); a jump would not.
    # The steepest term is the shortening, slope <= v_short * a_Short / 2 per rad of phi_Leg.
    d_phi = 2 * math.pi / len(PHI)
    assert step < 2.0 * d_phi


@pytest.mark.parametrize("a", COMMANDS)
def test_left_and_right_legs_are_mirror_images(a):
    """Item 2: the legs are mirror images; for a mirrored command, half a cycle apart."""
    x = trajectories(a)
    y = trajectories(mirror(a), PHI + math.pi)
    np.testing.assert_allclose(x[:, LEFT], y[:, RIGHT], atol=1e-12)
    np.testing.assert_allclose(x[:, RIGHT], y[:, LEFT], atol=1e-12)


def test_walking_left_mirrors_walking_right():
    right = trajectories((0.0625, 0.0, 0.0))
    left = trajectories((-0.0625, 0.0, 0.0), PHI + math.pi)
    np.testing.assert_allclose(right[:, LEFT], left[:, RIGHT], atol=1e-12)
    # and the right leg leads (is rolled outward more) when walking right
    assert right[:, RIGHT, 0].max() > right[:, LEFT, 0].max()


def test_item1_clock_advances_pi_psi_per_second():
    psi = 1.573
    assert pi_cut(trunk_phase(1.0, psi) - trunk_phase(0.0, psi)) == pytest.approx(
        pi_cut(math.pi * psi))
    # a full 2 pi cycle takes 2 / psi seconds and holds two steps
    assert trunk_phase(2 / psi, psi) == pytest.approx(trunk_phase(0.0, psi))
    t = np.arange(0, 2 / psi, 1e-4)
    gamma = trajectories((0, 0.25, 0), trunk_phase(t, psi))[..., 5]
    t_left, t_right = t[np.argmin(gamma[:, LEFT])], t[np.argmin(gamma[:, RIGHT])]
    assert abs(t_left - t_right) == pytest.approx(1 / psi, abs=2e-4)  # one step per 1/psi s


def test_item2_left_leg_phase_is_trunk_plus_half_pi():
    np.testing.assert_allclose(leg_phases(0.0), [math.pi / 2, -math.pi / 2])
    gamma = trajectories((0, 0.25, 0))[..., 5]
    # the right leg is shortened around phi_Trunk = 0, the left around -pi
    assert abs(PHI[np.argmin(gamma[:, RIGHT])]) < 0.2
    assert abs(abs(PHI[np.argmin(gamma[:, LEFT])]) - math.pi) < 0.2


def test_item3_swing_is_continuous_and_the_print_jumps():
    v = C.v_swing
    b = -2 / (2 * math.pi * v - math.pi)
    eps = 1e-9
    for edge in (-math.pi / 2, math.pi / 2):
        assert swing(edge - eps, v) == pytest.approx(swing(edge + eps, v), abs=1e-6)
    printed_after = b * (math.pi / 2 + eps - math.pi / 2) - 1  # printed branch at +pi/2
    assert math.sin(math.pi / 2) - printed_after == pytest.approx(2.0)
    # the reverse reaches -1 exactly one cycle after the +1 at the end of the forward swing
    assert swing(math.pi / 2 + 2 * math.pi * v - math.pi, v) == pytest.approx(-1.0)
    th = swing(v * np.linspace(-math.pi / (2 * v), 2 * math.pi - math.pi / (2 * v), 1000), v)
    assert th.max() == pytest.approx(1.0, abs=1e-4) and th.min() == pytest.approx(-1.0, abs=1e-2)


def test_item4_loading_depth_is_a_load():
    a_p = 0.25
    a_load = C.a_load_0 + C.a_load_speed * (1 - math.cos(a_p))
    x = trajectories((0, a_p, 0))
    a_short = C.a_short_0 + C.a_short_speed * a_p
    # after the deep shortening (min -a_Short) comes the small loading dip of depth a_Load
    gamma = x[:, LEFT, 5]
    assert gamma.min() == pytest.approx(-a_short, abs=1e-6)
    phi_l = leg_phases(PHI)[:, LEFT]
    window = (phi_l > 0.0) & (phi_l < 1.5)  # loading window, after the shortening
    assert gamma[window].min() == pytest.approx(-a_load, abs=1e-6)
    assert a_load < 0.05  # the printed form would shorten by the full 1.0 here


def test_item5_foot_roll_carries_the_leg_sign_and_pitch_does_not():
    side = trajectories((0.0625, 0, 0))
    fwd = trajectories((0, 0.25, 0))
    # forward walking: both feet pitch alike (half a cycle apart), as the print's ls on pitch
    # would break
    half = len(PHI) // 2
    np.testing.assert_allclose(fwd[:, LEFT, 4], np.roll(fwd[:, RIGHT, 4], -half), atol=1e-9)
    # the printed (17) without ls: mirrored legs would get opposite foot-roll swings
    th = swing(C.v_swing * (leg_phases(PHI) + math.pi / 2 + C.o_swing), C.v_swing)
    printed_left = C.foot_swing_r * 0.0625 * th[:, LEFT]
    printed_right_mirrored = C.foot_swing_r * -0.0625 * th[:, LEFT]
    assert np.abs(printed_left - printed_right_mirrored).max() > 0.02
    # ours carries ls, so the mirror test above holds for sideways walking
    other = trajectories((-0.0625, 0, 0), PHI + math.pi)
    np.testing.assert_allclose(side[:, LEFT], other[:, RIGHT], atol=1e-12)


def test_item6_toe_goes_up_in_the_forward_swing():
    from dataclasses import replace

    def foot_short(a):
        with_term = trajectories(a)
        _leg, foot, _gamma = leg_trajectories(leg_phases(PHI), np.array(a),
                                            replace(C, c_foot_short=0.0), LEG_SIGN)
        return with_term[:, LEFT, 4] - foot[:, LEFT, 1], with_term[:, LEFT, 5]

    term, gamma = foot_short((0, 0.25, 0))
    i = np.argmin(gamma)  # deepest shortening: mid swing
    # foot pitch > 0 lifts the toe (agents/leg_interface.py); peak = 2 * c_FootShort * a_p
    assert term[i] == pytest.approx(2 * C.c_foot_short * 0.25)
    assert term.min() >= 0.0
    assert C.c_foot_short == 0.125  # printed 1.25: the heel strikes mid-swing (module docstring)
    term, gamma = foot_short((0, -0.2, 0))
    assert term[np.argmin(gamma)] < 0.0  # backward: heel up


def test_item7_trunk_is_shifted_over_the_stance_leg():
    x = trajectories((0, 0, 0))
    i = np.argmin(x[:, LEFT, 5])  # left leg shortened
    # swing leg rolled outward, stance leg inward: both feet move toward the swing side, the
    # trunk toward the stance side
    assert x[i, LEFT, 0] > 0.1 and x[i, RIGHT, 0] < -0.09


def test_item8_turning_left_mirrors_turning_right():
    x = trajectories((0, 0, 0.25))
    y = trajectories((0, 0, -0.25), PHI + math.pi)
    np.testing.assert_allclose(x[:, LEFT], y[:, RIGHT], atol=1e-12)
    assert x[:, :, 0].mean() > C.leg_bal_r_0  # legs spread while turning, either way


def test_item9_commands_are_limited_never_nan():
    a = swing_amplitudes(np.array([5.0, -9.0, 40.0]), C)
    assert np.isfinite(a).all()
    assert abs(a[0]) / C.a_r_max + abs(a[1]) / -C.a_p_min + abs(a[2]) / C.a_y_max <= 1 + 1e-12
    a = swing_amplitudes(np.array([0.0, 0.1, 0.0]), C)
    assert a[1] == pytest.approx(math.asin(0.1 / (C.psi * C.leg_length_m)))
    np.testing.assert_allclose(velocity_of(a, C), [0, 0.1, 0], atol=1e-12)
    assert swing_amplitudes(np.array([0, 0, 0.25 * C.psi]), C)[2] == pytest.approx(0.25)
    with pytest.raises(ValueError, match="not finite"):
        limit_amplitudes(np.array([math.nan, 0, 0]), C)


def test_paper_commands_lie_inside_the_envelope():
    for a in [(0.0625, 0, 0), (0, 0.25, 0), (0, 0, 0.25), (0, -0.25, 0)]:
        np.testing.assert_allclose(limit_amplitudes(np.array(a), C), a)


def test_envelope_exponent_draws_combinations_in_and_keeps_each_axis():
    star = dataclasses.replace(C, envelope_q=0.6)
    # each axis alone keeps its bound, as with the diamond
    for a in [(star.a_r_max, 0, 0), (0, star.a_p_max, 0), (0, star.a_p_min, 0),
              (0, 0, -star.a_y_max)]:
        np.testing.assert_allclose(limit_amplitudes(np.array(a), star), a)
    # a combination on the diamond's surface is scaled, in its direction, onto the star's
    a = np.array([0.0, 0.5 * C.a_p_max, 0.5 * C.a_y_max])
    np.testing.assert_allclose(limit_amplitudes(a, C), a)
    b = limit_amplitudes(a, star)
    assert b[1] / b[2] == pytest.approx(a[1] / a[2])
    assert (b[1] / star.a_p_max) ** 0.6 + (b[2] / star.a_y_max) ** 0.6 == pytest.approx(1.0)
    assert b[1] == pytest.approx(0.5 ** (1 / 0.6) * C.a_p_max)
    # inside the star nothing changes
    np.testing.assert_allclose(limit_amplitudes(0.2 * a, star), 0.2 * a)
