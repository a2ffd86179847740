"""Gait engine state: command ramp, envelope, fade-in, continuity across starts, NaN handling,
and the one place where the REP-103 command meets the paper's signs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from behaviors.body.gait_engine import GaitEngine, RampLimits, paper_to_rep103, rep103_to_paper
from behaviors.body.gait_equations import GaitConstants, velocity_of

C = GaitConstants()
DT = 0.012


def walk_of(a) -> np.ndarray:
    """The REP-103 ``walk`` command that asks for the paper's amplitudes ``a``."""
    return paper_to_rep103(velocity_of(np.array(a, float), C), np.zeros(3))


def run(engine, v_of_t, t0=0.0, t1=5.0):
    out = []
    for k in range(round((t1 - t0) / DT)):
        t = t0 + k * DT
        engine.step(t, DT, np.asarray(v_of_t(t), float))
        out.append(np.concatenate([engine.legs.ravel(), engine.arms.ravel(), engine.a,
                                   [engine.trunk_pitch, engine.fade]]))
    return np.array(out)


def test_ramp_limits_the_rate_of_change_of_a():
    e = GaitEngine(C, RampLimits(ramp_r=0.1, ramp_p=0.25, ramp_y=0.4))
    e.start()
    v = walk_of([0.0, 0.25, 0.0])
    x = run(e, lambda t: v if t < 3 else -v, t1=6.0)
    a_p = x[:, 18 + 1]
    assert np.abs(np.diff(a_p)).max() <= 0.25 * DT + 1e-12
    assert a_p[round(1.5 / DT)] == pytest.approx(0.25, abs=1e-9)   # reached after 1 s
    assert a_p[-1] == pytest.approx(-0.25, abs=1e-9)               # reversed without a stop


def test_commands_outside_the_envelope_are_limited():
    e = GaitEngine(C)
    e.start()
    x = run(e, lambda t: (3.0, 3.0, 30.0), t1=4.0)
    a = x[-1, 18:21]
    assert np.isfinite(x).all()
    assert abs(a[0]) / C.a_r_max + abs(a[1]) / C.a_p_max + abs(a[2]) / C.a_y_max <= 1 + 1e-9


def test_fade_in_starts_at_the_given_pose_and_is_smooth():
    e = GaitEngine(C, RampLimits(fade_s=1.0))
    pose = np.tile([0.02, 0.0, 0.0, 0.0, 0.05, -0.3], (2, 1))
    e.start(legs=pose)
    e.step(0.0, DT, np.zeros(3))
    np.testing.assert_allclose(e.legs, pose)  # fade weight 0 at the first tick
    x = run(e, lambda t: walk_of([0.0, 0.2, 0.1]), t0=DT, t1=4.0)
    # steps of the trajectories stay small everywhere (no jump when the gait takes over)
    assert np.abs(np.diff(x[:, :18], axis=0)).max() < 0.06
    assert x[-1, -1] == 1.0


def test_clock_is_a_function_of_time_and_survives_restart():
    e = GaitEngine(C)
    e.start()
    e.step(2.5, DT, np.zeros(3))
    phi = e.phi_trunk
    e.start()
    e.step(2.5, DT, np.zeros(3))
    assert e.phi_trunk == phi == pytest.approx(
        (math.pi * C.psi * 2.5 + math.pi) % (2 * math.pi) - math.pi)


def test_nan_command_raises_instead_of_walking():
    e = GaitEngine(C)
    e.start()
    with pytest.raises(ValueError):
        e.step(0.0, DT, np.array([math.nan, 0.0, 0.0]))


def test_rep103_command_meets_the_paper_signs_only_inside():
    # forward, left and ccw (REP-103) are a_p > 0, a_r < 0 and a_y < 0 in the paper's signs
    # (a_r to the right, a_y clockwise), and the reported velocity is REP-103 again
    walk = np.array([0.05, 0.02, 0.1])
    np.testing.assert_array_equal(rep103_to_paper(walk, np.zeros(3)), [-0.02, 0.05, -0.1])
    np.testing.assert_array_equal(paper_to_rep103(rep103_to_paper(walk, np.zeros(3)),
                                                  np.zeros(3)), walk)
    e = GaitEngine(C, RampLimits(fade_s=0.5))
    e.start()
    run(e, lambda t: walk, t1=3.0)
    assert e.a[0] < 0 and e.a[1] > 0 and e.a[2] < 0
    np.testing.assert_allclose(e.velocity, walk, rtol=1e-12)
