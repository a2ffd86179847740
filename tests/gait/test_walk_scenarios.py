"""Seeded simulation scenarios of the gait through the framework (robot file -> Runtime -> MuJoCo).

Short on purpose (the full figures are `jupp bench walk`): a 10 s forward walk, a turn in place,
the gait inhibited by `stand` and resumed, and bit-for-bit determinism.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.walk_sim import WalkRig


@pytest.fixture(scope="module")
def rig():
    return WalkRig("robots/jupp.yaml")


def test_walk_forward_10s(rig):
    m = rig.run((0.0, 0.25, 0.0), 10.0, seed=1)
    x, y, yaw = rig.log[-1, 1:4]
    assert not m.fell
    # ramp (1 s) and fade-in (1 s), then ~14 cm/s: about 1.1-1.3 m; paper speed 14.4 cm/s
    assert 0.9 < x < 1.6, x
    assert abs(y) < 0.2 and abs(yaw) < math.radians(20)
    assert 0.8 * 0.144 < m.forward_mps < 1.2 * 0.144


def test_turn_in_place(rig):
    m = rig.run((0.0, 0.0, 0.25), 10.0, seed=2)
    assert not m.fell
    heading = np.unwrap(rig.log[:, 3])
    turned_cw_deg = -math.degrees(heading[-1] - heading[0])
    assert 130 < turned_cw_deg < 250, turned_cw_deg  # 23.6 deg/s after start-up (paper)
    assert np.hypot(*rig.log[-1, 1:3]) < 0.15        # on the spot


def test_gait_is_a_behavior_that_stand_inhibits_and_releases(rig):
    seen = {}

    def control(rt, t):
        robot = rt.agents["jupp"]
        robot.actuators["gait_enable"] = not (3.0 <= t < 6.0)
        trunk = rt.views["trunk"]
        act = {b.name: b.activation for b in trunk.behaviors}
        seen.setdefault(round(t, 3), (act["gait"], act["stand"],
                                      np.array(trunk.actuators["leg_command"])))

    m = rig.run((0.0, 0.2, 0.0), 10.0, seed=3, control=control)
    assert not m.fell
    walking = seen[2.496]
    standing = seen[5.496]
    resumed = seen[9.996]
    assert walking[:2] == (1.0, 0.0) and standing[:2] == (0.0, 1.0) and resumed[:2] == (1.0, 0.0)
    np.testing.assert_allclose(standing[2], 0.0, atol=1e-9)  # the stand pose, after its fade
    x = rig.log[:, 1]
    t = rig.log[:, 0]
    assert x[np.searchsorted(t, 6.0)] - x[np.searchsorted(t, 4.0)] < 0.05  # stood still
    assert x[-1] - x[np.searchsorted(t, 6.0)] > 0.25  # and walked on after the release
    # no jump in the targets when the gait fades back in
    seq = np.array([v[2] for _, v in sorted(seen.items())])
    assert np.abs(np.diff(seq, axis=0)).max() < 0.08


def test_same_seed_same_walk_bit_for_bit(rig):
    rig.run((0.03, 0.1, 0.1), 2.0, seed=7)
    first = rig.log.copy()
    rig.run((0.03, 0.1, 0.1), 2.0, seed=7)
    np.testing.assert_array_equal(first, rig.log)
