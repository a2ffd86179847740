"""The gait param ``printed``: each variant computes exactly the printed form of its equation.

Each test takes the difference between the gait with one departure undone and the gait as
corrected, and compares it with the difference of the two printed/corrected terms written out
from the paper (docs/paper-notes.md gives the items). A variant that changed anything else, or
changed its own term wrongly, fails.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from behaviors.body import gait_equations as ge
from framework.errors import ConfigError

C = ge.GaitConstants()
PHI = np.linspace(-math.pi, math.pi, 721)[:-1]
A = (0.05, 0.2, -0.3)


def both(variant, a=A):
    """(ours, printed) as (N, 2 legs, 6): leg r, p, y, foot r, p, gamma."""
    out = []
    for c in (C, ge.GaitConstants(printed=frozenset({variant}))):
        leg, foot, gamma = ge.leg_trajectories(ge.leg_phases(PHI), np.array(a), c, ge.LEG_SIGN)
        out.append(np.concatenate([leg, foot, gamma[..., None]], axis=-1))
    return out


def swing_phase():
    phi = ge.leg_phases(PHI)
    lo = -math.pi / (2 * C.v_swing)
    return C.v_swing * (np.mod(phi + math.pi / 2 + C.o_swing - lo, 2 * math.pi) + lo)


def only(diff, cols):
    """The columns a variant must not touch are unchanged."""
    rest = [k for k in range(6) if k not in cols]
    np.testing.assert_array_equal(diff[..., rest], 0.0)


def test_shift_printed_sign():
    ours, printed = both("shift")
    a_shift = C.a_shift_0 + C.a_shift_speed * math.hypot(A[0], A[1]) + C.a_shift_lateral * A[0]
    shift = a_shift * np.sin(ge.leg_phases(PHI))  # printed +, ours -
    d = printed - ours
    np.testing.assert_allclose(d[..., 0], 2 * shift, atol=1e-12)
    np.testing.assert_allclose(d[..., 3], 2 * C.foot_shift * shift, atol=1e-12)
    only(d, (0, 3))


def test_swing_printed_minus_one_branch():
    ours, printed = both("swing")
    late = swing_phase() >= math.pi / 2
    d = printed - ours
    ls = ge.LEG_SIGN
    # every swing term drops by 2 * its gain on the late branch
    np.testing.assert_allclose(d[..., 1], np.where(late, -2 * A[1], 0.0), atol=1e-12)
    np.testing.assert_allclose(d[..., 2], np.where(late, -2 * ls * A[2], 0.0), atol=1e-12)
    np.testing.assert_allclose(d[..., 4], np.where(late, -2 * C.foot_swing_p * A[1], 0.0),
                               atol=1e-12)
    assert late.any() and (~late).any()


def test_load_printed_full_depth():
    ours, printed = both("load")
    a_load = C.a_load_0 + C.a_load_speed * (1 - math.cos(A[1]))
    d = printed - ours
    # gamma_Load = -a_Load * bump; the print's a_Load is 1, so d = -(1 - a_Load) * bump
    load_ours = d[..., 5] * a_load / (1.0 - a_load)
    assert load_ours.min() == pytest.approx(-a_load, abs=1e-4)
    only(d, (5,))


def test_foot_swing_printed_sign_placement():
    ours, printed = both("foot_swing")
    th = ge.swing(swing_phase(), C.v_swing)
    ls = ge.LEG_SIGN
    d = printed - ours
    np.testing.assert_allclose(d[..., 3], (1 - ls) * C.foot_swing_r * A[0] * th, atol=1e-12)
    np.testing.assert_allclose(d[..., 4], (ls - 1) * C.foot_swing_p * A[1] * th, atol=1e-12)
    only(d, (3, 4))


def test_foot_short_printed_sign_and_size():
    ours, printed = both("foot_short")
    gamma_short_free = ours[..., 5]  # bump = -gamma_Short / a_Short outside the loading window
    d = printed - ours
    a_short = C.a_short_0 + C.a_short_speed * math.hypot(A[0], A[1])
    deepest = np.argmin(gamma_short_free[:, 0])
    bump = -gamma_short_free[deepest, 0] / a_short
    assert bump == pytest.approx(1.0, abs=1e-4)
    assert d[deepest, 0, 4] == pytest.approx(A[1] * (-1.25 - C.c_foot_short) * 2 * bump, abs=1e-4)
    only(d, (4,))


def test_leg_bal_printed_signed_turn():
    ours, printed = both("leg_bal")
    d = printed - ours
    np.testing.assert_allclose(d[..., 0], C.leg_bal_r_turn * (A[2] - abs(A[2])), atol=1e-12)
    only(d, (0,))


def test_arms_follow_the_contralateral_leg_swing():
    phis = ge.leg_phases(PHI)
    arms = ge.arm_trajectories(phis, np.array(A), C)
    th = ge.swing(swing_phase(), C.v_swing)
    np.testing.assert_allclose(arms[:, 0, 1], C.arm_swing * A[1] * th[:, 1], atol=1e-12)
    np.testing.assert_allclose(arms[:, 1, 1], C.arm_swing * A[1] * th[:, 0], atol=1e-12)
    legs, tick_arms = np.zeros((2, 6)), np.zeros((2, 3))
    ge.body_targets(float(PHI[100]), np.array(A), C, legs, tick_arms)
    np.testing.assert_array_equal(tick_arms, arms[100])
    leg, foot, gamma = ge.leg_trajectories(phis[100], np.array(A), C, ge.LEG_SIGN)
    np.testing.assert_array_equal(legs, np.concatenate([leg, foot, gamma[:, None]], axis=1))


def test_clock_of_the_engine_is_the_reference_clock():
    from behaviors.body.gait_engine import GaitEngine

    e = GaitEngine(C)
    e.start()
    for t in (0.0, 0.012, 1.0, 123.456, 3600.0):
        e.step(t, 0.012, np.zeros(3))
        assert e.phi_trunk == pytest.approx(float(ge.trunk_phase(t, C.psi)), abs=1e-9)


def test_unknown_variant_is_refused_with_the_known_names(tmp_path: Path):
    with pytest.raises(ValueError, match="known: "):
        ge.GaitConstants(printed=frozenset({"shfit"}))
    from framework.composition import load_composition

    robot = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"
    f = tmp_path / "bad.yaml"
    f.write_text(f'extends: "{robot}"\nagents:\n  jupp:\n    children:\n      trunk:\n'
                 "        behaviors:\n          gait:\n            params: {printed: [shfit]}\n")
    with pytest.raises(ConfigError) as exc:
        load_composition(f)
    text = str(exc.value)
    assert "bad.yaml:8" in text and "printed" in text and "'shift'" in text
