"""The per-tick scalar gait (behaviors/gait_tick.py) equals the numpy reference."""

from __future__ import annotations

import numpy as np
import pytest

from behaviors import gait_equations as ge
from behaviors.gait_tick import body_targets

C = ge.GaitConstants()


@pytest.mark.parametrize("printed", [(), ("shift",), ("swing",), ("load",), ("foot_swing",),
                                     ("foot_short",), ("leg_bal",)])
def test_scalar_tick_equals_the_reference(printed):
    rng = np.random.default_rng(5)
    legs, arms = np.zeros((2, 6)), np.zeros((2, 3))
    ge.PRINTED.update(printed)
    try:
        for _ in range(300):
            phi = rng.uniform(-np.pi, np.pi)
            a = rng.uniform([-0.1, -0.3, -0.4], [0.1, 0.3, 0.4])
            body_targets(phi, a, C, legs, arms)
            phis = ge.leg_phases(phi)
            leg, foot, gamma = ge.leg_trajectories(phis, a, C, ge.LEG_SIGN)
            np.testing.assert_allclose(legs[:, :3], leg, atol=1e-12)
            np.testing.assert_allclose(legs[:, 3:5], foot, atol=1e-12)
            np.testing.assert_allclose(legs[:, 5], gamma, atol=1e-12)
            np.testing.assert_allclose(arms, ge.arm_trajectories(phis, a, C), atol=1e-12)
    finally:
        ge.PRINTED.clear()


def test_clock_of_the_engine_is_the_reference_clock():
    from behaviors.gait_engine import GaitEngine

    e = GaitEngine(C)
    e.start()
    for t in (0.0, 0.012, 1.0, 123.456, 3600.0):
        e.step(t, 0.012, np.zeros(3))
        assert e.phi_trunk == pytest.approx(float(ge.trunk_phase(t, C.psi)), abs=1e-9)
