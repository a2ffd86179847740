"""Scheduling semantics: first tick, tick order, exact non-multiple rates, held values."""

from __future__ import annotations

from fractions import Fraction

import pytest
from fw_helpers import Node, compose, runtime

from framework.scheduler import Scheduler, exact_period

TREE = """
agents:
  robot:
    kind: t_node
    period_s: 0.024
    children:
      leg:
        kind: t_node
        rate_hz: 83.3
        children:
          knee: {kind: t_node, rate_hz: 180}
          hip: {kind: t_node, rate_hz: 180}
"""


def test_exact_period_reads_decimals_as_written():
    assert exact_period(rate_hz=83.3) == Fraction(10, 833)
    assert exact_period(period_s=0.012) == Fraction(3, 250)
    assert exact_period(rate_hz=180) == Fraction(1, 180)
    with pytest.raises(ValueError):
        exact_period()


def test_first_tick_at_zero_and_sense_bottom_up_act_top_down(tmp_path):
    rt = runtime(compose(tmp_path, TREE))
    Node.trace.clear()
    t = rt.step()
    assert t == 0.0
    assert Node.trace == [
        ("sense", "knee", 0.0), ("sense", "hip", 0.0), ("sense", "leg", 0.0),
        ("sense", "robot", 0.0),
        ("act", "robot", 0.0), ("act", "leg", 0.0), ("act", "hip", 0.0), ("act", "knee", 0.0),
    ]
    Node.trace.clear()
    assert rt.step() == pytest.approx(1 / 180)
    assert [n for _, n, _ in Node.trace] == ["knee", "hip", "hip", "knee"]


def test_instants_are_the_union_of_tick_times(tmp_path):
    rt = runtime(compose(tmp_path, TREE))
    seen = []
    rt.add_observer(lambda inst: seen.append((inst.tick, tuple(v.agent for v in inst.layers))))
    rt.run(0.05)
    L = rt.scheduler.units_per_s
    expected = sorted(
        {Fraction(k, 180) for k in range(10)}
        | {Fraction(10 * k, 833) for k in range(5)}
        | {Fraction(24 * k, 1000) for k in range(3)}
    )
    expected = [t for t in expected if t < Fraction(1, 20)]
    assert [Fraction(u, L) for u, _ in seen] == expected
    for u, layers in seen:
        t = Fraction(u, L)
        assert ("robot" in layers) == ((t / Fraction(24, 1000)).denominator == 1)
        assert ("leg" in layers) == ((t / Fraction(10, 833)).denominator == 1)


def test_one_simulated_hour_of_non_multiple_rates_does_not_drift():
    """180 Hz, 83.3 Hz (10/833 s) and 41.7 Hz over 3600 s: exact counts, exact last times."""
    periods = [Fraction(1, 180), Fraction(10, 833), Fraction(10, 417)]
    layers = ["joint", "part", "robot"]
    s = Scheduler(layers, periods)
    L = s.units_per_s
    end = 3600 * L
    counts = dict.fromkeys(layers, 0)
    last = dict.fromkeys(layers, -1)
    prev = -1
    while s.peek() < end:
        units, sense, act = s.pop()
        assert units > prev
        prev = units
        for name in sense:
            counts[name] += 1
            last[name] = units
        assert act == sense[::-1]
    # tick k of a layer falls at exactly k * P: the count in [0, 3600) is ceil(3600 / P)
    for name, p in zip(layers, periods, strict=True):
        n = -(-Fraction(3600) // p)
        assert counts[name] == n
        assert Fraction(last[name], L) == (n - 1) * p  # the last tick is exactly (n-1)*P
    assert counts["joint"] == 648000
    assert counts["part"] == 299880
    # float time is a correctly rounded division, never an accumulated sum
    assert s.seconds(last["part"]) == float(Fraction(last["part"], L))


def test_held_values_faster_child_sees_parent_last_write(tmp_path):
    """The joint (180 Hz) reads the leg's (83.3 Hz) actuator as it was at the leg's last tick."""
    comp = compose(tmp_path, """
        agents:
          leg:
            kind: t_node
            period_s: 0.012
            behaviors:
              ramp: {type: t_ramp_out}
            children:
              knee: {kind: t_node, rate_hz: 180, behaviors: {read: {type: t_read_config}}}
    """)
    rt = runtime(comp)
    rt.run(0.1)
    seen = rt.agents["knee"].layer.behaviors[0].seen
    for t, v in seen:
        leg_tick = (Fraction(repr(t)) // Fraction(3, 250)) * Fraction(3, 250)
        assert v == pytest.approx(float(leg_tick), abs=1e-12)


def test_run_pieces_equal_one_run(tmp_path):
    comp = compose(tmp_path, TREE)
    a, b = runtime(comp), runtime(comp)
    ta, tb = [], []
    a.add_observer(lambda i: ta.append(i.tick))
    b.add_observer(lambda i: tb.append(i.tick))
    a.run(0.3)
    for _ in range(3):
        b.run(0.1)
    assert ta == tb
    assert a.backend.frame.t_s == pytest.approx(0.3)


# behaviors used above -------------------------------------------------------------------
from typing import ClassVar  # noqa: E402

from framework import Behavior, ValueSpec, register_behavior  # noqa: E402


@register_behavior("t_ramp_out")
class RampOut(Behavior):
    writes = ("out",)

    def execute(self) -> None:
        self.write("out", self.t)


@register_behavior("t_read_config")
class ReadConfig(Behavior):
    config_reads: ClassVar = {"out": ValueSpec()}

    def setup(self) -> None:
        self.seen = []

    def execute(self) -> None:
        self.seen.append((self.t, self.config["out"]))


def test_run_after_steps_continues_from_the_last_instant(tmp_path):
    comp = compose(tmp_path, TREE)
    a, b = runtime(comp), runtime(comp)
    ta, tb = [], []
    a.add_observer(lambda i: ta.append(i.tick))
    b.add_observer(lambda i: tb.append(i.tick))
    for _ in range(3):
        a.step()
    a.run(0.1)  # instants in (2/180 s, 2/180 s + 0.1 s)
    b.run(0.2)
    end = (Fraction(2, 180) + Fraction(1, 10)) * b.scheduler.units_per_s
    assert ta == [u for u in tb if u < end]


def test_tabulated_cycle_fires_the_instants_of_the_general_rule():
    """Jupp's rates repeat every 0.6 s: the cycle table gives the instants, layer lists and
    next_units of the instant-by-instant computation, across many cycles."""
    periods = [Fraction(1, 180), Fraction(12, 1000), Fraction(24, 1000), Fraction(1, 25),
               Fraction(1, 15)]
    layers = ["joint", "part", "robot", "camera", "compass"]
    table, general = Scheduler(layers, periods), Scheduler(layers, periods)
    general._table = []  # the instant-by-instant rule
    assert len(table._table) == 164
    for _ in range(5000):  # 30 cycles
        assert table.pop() == general.pop()
        assert table.next_units == general.next_units and table.tick == general.tick
    table.reset()
    general.reset()
    assert table.pop() == general.pop() and table.next_units == general.next_units
