"""The sensor checks' fast paths compute what their general paths compute (agents/health.py).

Seeded random streams with the cases the fast paths must hand over or get right: repeated
samples (same stamp), rows that freeze, position steps, non-finite values, and noise bursts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.health import ROUGH_N, SETTLE_S, RowsHealth, SignalHealth


class _Log:
    def __init__(self):
        self.lines: list[tuple[str, str]] = []

    def log(self, level: str, text: str) -> None:
        self.lines.append((level, text))


class _GeneralOnly(RowsHealth):
    """The reference: every update through the general path."""

    def update(self, t_s, stamp_s, values):
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        if age != self._age:
            self.age_s.fill(age)
            self._age = age
        return self._update_general(t_s, stamp_s, age, values)


def _stream(seed: int, n: int, ticks: int):
    rng = np.random.default_rng(seed)
    values = rng.normal(0.0, 0.01, (2, n))
    delivered = values.copy()
    stamp = 0.0
    for k in range(ticks):
        t = k / 180.0
        if rng.random() < 0.8:  # a new sample (else the same one again)
            stamp = t - 0.006
            new = values + rng.normal(0.0, 0.01, (2, n))
            if k % 100 < 60:  # some rows stop changing for a while (frozen after 0.1 s)
                new[:, : n // 3] = values[:, : n // 3]
            held = rng.random(n) < 0.5  # a repeated position (A/D steps) with a new duty
            new[0, held] = values[0, held]
            values = new
            delivered = values.copy()
            if rng.random() < 0.05:
                delivered[0, rng.integers(n // 3, n)] += 0.5  # an implausible step
            if rng.random() < 0.03:
                delivered[rng.integers(2), rng.integers(n)] = math.nan
            elif rng.random() < 0.02:
                delivered[0, rng.integers(n)] = math.inf
        yield t, stamp, delivered.copy()


@pytest.mark.parametrize("seed", range(6))
def test_rows_health_fast_path_equals_general(seed):
    n = 7
    bounds = (np.full(n, 0.03), np.full(n, 0.1), np.full(n, 0.15))
    la, lb = _Log(), _Log()
    fast = RowsHealth(la, [f"j{i}" for i in range(n)], *bounds)
    ref = _GeneralOnly(lb, [f"j{i}" for i in range(n)], *bounds)
    held = np.zeros((2, n))  # one array refilled in place, as the joint group's rows are
    for t, stamp, v in _stream(seed, n, 900):
        held[...] = v
        assert fast.update(t, stamp, held) == ref.update(t, stamp, v.copy())
        np.testing.assert_array_equal(fast.valid, ref.valid)
        np.testing.assert_array_equal(fast.age_s, ref.age_s)
        np.testing.assert_array_equal(fast._changed_t, ref._changed_t)
        np.testing.assert_array_equal(fast._step_t, ref._step_t)
        assert fast._oldest == float(ref._changed_t.min())
    assert la.lines == lb.lines
    for reason in ("frozen", "implausible step", "non-finite"):  # the verdicts are exercised
        assert any(f"({reason})" in text for _, text in la.lines), reason


def _median_rough(window: list[float]) -> float:
    return sorted(window)[ROUGH_N // 2]


@pytest.mark.parametrize("seed", range(4))
def test_roughness_count_is_the_median_test(seed):
    """The running count above the bound fires exactly where the window's median is above it."""
    rng = np.random.default_rng(seed)
    bound = 0.05
    h = SignalHealth(_Log(), "x", 0.03, 0.1, math.inf, max_roughness=bound)
    window = [0.0] * ROUGH_N
    d_prev = None
    prev = None
    for k in range(2000):
        t = k / 180.0
        scale = 0.2 if (k // 100) % 3 == 0 else 0.01  # bursts of noise
        v = rng.normal(0.0, scale, 2).tolist()
        h.update(t, t - 0.006, v)
        if prev is not None:
            d1 = [a - b for a, b in zip(v, prev, strict=True)]
            if d_prev is not None:
                window[(k - 2) % ROUGH_N] = max(abs(a - b) for a, b in zip(d1, d_prev,
                                                                            strict=True))
                fires = t >= SETTLE_S and _median_rough(window) > bound
                assert (h.step_t == t) == fires
            d_prev = d1
        prev = v
