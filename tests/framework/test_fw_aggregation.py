"""Aggregated sensors see every child sample in (t_prev, t]; functions; NaN handling."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import ClassVar

import numpy as np
import pytest
from fw_helpers import compose, runtime
from pydantic import BaseModel, ConfigDict

from framework import Aggregator, register_aggregator, register_sensor_function

P_CHILD = Fraction(1, 180)
P_PARENT = Fraction(3, 250)  # 12 ms: not a multiple of 1/180 s


def child_samples(t_prev: Fraction | None, t: Fraction) -> list[float]:
    """Times of child ticks in (t_prev, t] (at t = 0: [0])."""
    k0 = 0 if t_prev is None else t_prev // P_CHILD + 1
    return [float(k * P_CHILD) for k in range(int(k0), int(t // P_CHILD) + 1)]


@register_aggregator("t_count")
class Count(Aggregator):
    """How many samples the window held (tests the registered-aggregator protocol)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        scale: float = 1.0

    def reset(self) -> None:
        self.n = 0

    def add(self, sample, t_s):
        self.n += 1

    def value(self, t_s):
        n, self.n = self.n, 0
        return n * self.params.scale


@register_sensor_function("t_sum")
def t_sum(a, b):
    return a + b


class _Gain(BaseModel):
    model_config = ConfigDict(extra="forbid")
    k: float


@register_sensor_function("t_gain", params=_Gain)
def t_gain(a, params):
    return params.k * a


COMP = """
agents:
  part:
    kind: t_node
    period_s: 0.012
    params: {signal: const}
    sensors:
      x_last: {aggregate: last, source: knee.x}
      x_mean: {aggregate: mean, source: knee.x}
      x_min: {aggregate: min, source: knee.x}
      x_max: {aggregate: max, source: knee.x}
      v_mean: {aggregate: mean, source: knee.v}
      xs_max: {aggregate: max, source: "*.x"}
      count: {aggregate: t_count, source: knee.x, params: {scale: 2.0}}
      both: {function: t_sum, inputs: [x_min, x_max]}
      scaled: {function: t_gain, inputs: [both], params: {k: 0.5}}
    children:
      knee: {kind: t_node, rate_hz: 180, params: {signal: ramp}}
      hip: {kind: t_node, rate_hz: 180, params: {signal: const, value: 0.5}}
"""


def test_windows_cover_every_child_sample(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    views = []
    rt.add_observer(lambda i: views.extend(v.record() for v in i.layers if v.agent == "part"))
    rt.run(0.2)
    assert len(views) == 17
    t_prev = None
    for rec in views:
        t = Fraction(repr(rec["t_s"]))
        samples = child_samples(t_prev, t)
        s = rec["sensors"]
        assert s["x_last"] == samples[-1]
        assert s["x_mean"] == pytest.approx(sum(samples) / len(samples), abs=1e-15)
        assert s["x_min"] == samples[0]
        assert s["x_max"] == samples[-1]
        np.testing.assert_allclose(s["v_mean"], np.array([1, 2, -1]) * s["x_mean"], atol=1e-15)
        np.testing.assert_array_equal(s["xs_max"], [samples[-1], 0.5])
        assert s["count"] == 2.0 * len(samples)
        assert s["both"] == s["x_min"] + s["x_max"]
        assert s["scaled"] == 0.5 * s["both"]
        t_prev = t


def test_aggregate_shapes_follow_source(tmp_path):
    rt = runtime(compose(tmp_path, COMP))
    s = rt.agents["part"].sensors
    assert isinstance(s["x_mean"], float)
    assert s["v_mean"].shape == (3,)
    assert s["xs_max"].shape == (2,)


def test_empty_window_holds_value(tmp_path):
    """A child slower than its parent: windows without a sample keep the value."""
    rt = runtime(compose(tmp_path, """
        agents:
          fast:
            kind: t_node
            rate_hz: 100
            sensors:
              slow_mean: {aggregate: mean, source: slow.x}
            children:
              slow: {kind: t_node, rate_hz: 25, params: {signal: ramp}}
    """))
    vals = []
    rt.add_observer(lambda i: vals.extend((v.t_s, v.sensors["slow_mean"]) for v in i.layers
                                          if v.agent == "fast"))
    rt.run(0.1)
    for t, v in vals:
        assert v == pytest.approx((t // 0.04) * 0.04, abs=1e-12)


def test_nan_is_held_and_logged_not_propagated(tmp_path):
    rt = runtime(compose(tmp_path, """
        agents:
          part:
            kind: t_node
            period_s: 0.01
            params: {signal: const}
            sensors:
              m: {aggregate: mean, source: knee.x}
              l: {aggregate: last, source: knee.v}
            children:
              knee:
                kind: t_node
                period_s: 0.005
                params: {signal: ramp, nan_from_s: 0.05, nan_until_s: 0.08}
    """))
    vals = []
    rt.add_observer(lambda i: vals.extend((v.t_s, v.sensors["m"], v.sensors["l"].copy())
                                          for v in i.layers if v.agent == "part"))
    rt.run(0.12)
    assert all(math.isfinite(m) and np.isfinite(lv).all() for _, m, lv in vals)
    held = [m for t, m, _ in vals if 0.05 <= t < 0.08]
    assert len(set(held)) == 1  # the value before the NaN episode
    warnings = rt.events.of(level="warning")
    assert any("non-finite" in e.text and e.source == "part.m" for e in warnings)
    assert any("finite again" in e.text and e.source == "part.m" for e in warnings)
    assert vals[-1][1] == pytest.approx(0.1075)  # recovered: window (0.10, 0.11]


class _Window(BaseModel):
    model_config = ConfigDict(extra="forbid")


@register_aggregator("t_pair")
class Pair(Aggregator):
    """Two sources: keeps the last (x, n) tuple seen (tests list sources)."""

    Params = _Window
    seen: ClassVar[list] = []

    def add(self, sample, t_s):
        self.last = (float(sample[0]), int(sample[1]))
        Pair.seen.append((t_s, self.last))

    def value(self, t_s):
        return self.last[0] * 10 + self.last[1]


def test_registered_aggregator_with_two_sources(tmp_path):
    Pair.seen.clear()
    rt = runtime(compose(tmp_path, """
        agents:
          part:
            kind: t_node
            period_s: 0.01
            sensors:
              p: {aggregate: t_pair, source: [a.x, b.n]}
            children:
              a: {kind: t_node, period_s: 0.005, params: {signal: const, value: 2.0}}
              b: {kind: t_node, period_s: 0.005}
    """))
    rt.run(0.02)
    assert [t for t, _ in Pair.seen] == pytest.approx([0.0, 0.005, 0.01, 0.015])
    assert rt.agents["part"].sensors["p"] == 2.0 * 10 + 3  # part ticked last at 0.01: n = 3
