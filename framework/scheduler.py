"""The deterministic multi-rate scheduler: exact simulated time, one process.

Semantics (tested in tests/framework/test_fw_scheduler.py):

* **Exact time.** Each layer's period ``P`` is a ``fractions.Fraction`` of seconds taken from
  the YAML decimal as written (``rate_hz: 83.3`` means exactly 833/10 Hz, ``period_s: 0.012``
  exactly 3/250 s). The scheduler counts in integer units of ``1/L`` s, ``L`` being the least
  common multiple of all period denominators, so every period is an integer number of units
  and tick ``k`` of a layer falls at exactly ``k * P``. Nothing accumulates: 83.3 Hz beside
  180 Hz never drifts, after an hour or a year. Floats appear only as ``t_s = units / L``
  (one correctly rounded division per instant).
* **First tick** of every layer at t = 0; then at ``k * P``, k = 1, 2, ...
* **Instants.** The scheduler visits the union of all layers' tick times in increasing order.
  At each instant, the due layers **sense bottom-up** (a child layer before its parent, in a
  fixed topological order of the agent tree) and then **act top-down** (parents before
  children), so a decision taken at t reaches the joint targets written at the same t.
* **What a slow layer sees** of faster children: every sample in ``(t_prev, t]`` through its
  aggregated sensors (:mod:`framework.sensors`).
* **What a fast layer sees** of a slower parent: ``self.config`` reads the parent's actuators,
  which change only in the parent's act phase: the value written at the parent's last tick
  (held), fresh at instants where both tick. Which parent tick that was is integer arithmetic
  on the units: ``Agent.parent_tick = units // parent_period_units`` (and ``parent_ticked``),
  never a float guess from ``t``.
* The runner alternates ``backend.advance_to(t_next)`` and firing the instant.

Which layers are due at an instant is a bit mask over the distinct periods; the ordered
sense/act lists per mask are computed once and cached, so an instant costs a ``min`` over the
distinct periods and one dict lookup. When the pattern of instants repeats within a short cycle
(the least common multiple of the periods; Jupp's 180/83.3/41.7/25/15 Hz repeat every 0.6 s in
164 instants), the whole cycle is tabulated once and an instant is one table lookup.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

_MAX_TABLE = 1 << 14  # instants per cycle beyond which pop() computes each instant


def exact_period(rate_hz: float | None = None, period_s: float | None = None) -> Fraction:
    """The exact period of a YAML ``rate_hz`` or ``period_s`` decimal (as written)."""
    if (rate_hz is None) == (period_s is None):
        raise ValueError("exactly one of rate_hz or period_s")
    if rate_hz is not None:
        return 1 / Fraction(repr(float(rate_hz)))
    return Fraction(repr(float(period_s)))


class Scheduler:
    """Orders the ticks of a set of layers; ``layers`` in sense (children-first) order."""

    def __init__(self, layers: Sequence[Any], periods: Sequence[Fraction]):
        if len(layers) != len(periods):
            raise ValueError("one period per layer")
        self.layers = list(layers)
        dens = [p.denominator for p in periods] or [1]
        self.units_per_s = math.lcm(*dens)  # L
        ints = [int(p * self.units_per_s) for p in periods]
        self.distinct: list[int] = sorted(set(ints))
        self.group_of = [self.distinct.index(i) for i in ints]
        self.period_units = ints
        self._plans: dict[int, tuple[list[Any], list[Any]]] = {}
        self._table: list[tuple[int, list[Any], list[Any]]] = []
        self._cycle = 0
        if self.distinct:
            cycle = math.lcm(*self.distinct)
            if sum(cycle // p for p in self.distinct) <= _MAX_TABLE:
                self._tabulate(cycle)
        self.reset()  # units of the last fired instant

    def _tabulate(self, cycle: int) -> None:
        """One cycle of (offset units, sense, act) instants, by the general pop() itself."""
        self.reset()
        table = []
        while self.next_units < cycle:
            table.append(self._pop_general())
        self._table, self._cycle = table, cycle

    def reset(self) -> None:
        self._next = [0] * len(self.distinct)
        self.next_units = 0 if self._next else math.inf  # the next instant, kept by pop()
        self.tick = -1
        self._j = 0  # index into the cycle table
        self._base = 0  # units at which the current cycle started

    def seconds(self, tick: int) -> float:
        return tick / self.units_per_s

    def exact(self, tick: int) -> Fraction:
        return Fraction(tick, self.units_per_s)

    def peek(self) -> int:
        """Units of the next instant (without consuming it)."""
        return self.next_units  # type: ignore[return-value]

    def pop(self) -> tuple[int, list[Any], list[Any]]:
        """Consume the next instant: (units, layers to sense in order, layers to act in order)."""
        table = self._table
        if not table:
            return self._pop_general()
        j = self._j
        off, sense, act = table[j]
        t = self._base + off
        j += 1
        if j == len(table):
            j = 0
            self._base += self._cycle
        self._j = j
        self.next_units = self._base + table[j][0]
        self.tick = t
        return t, sense, act

    def _pop_general(self) -> tuple[int, list[Any], list[Any]]:
        nxt = self._next
        t = self.next_units
        mask = 0
        for i, v in enumerate(nxt):
            if v == t:
                mask |= 1 << i
                nxt[i] = v + self.distinct[i]
        self.next_units = min(nxt)
        plan = self._plans.get(mask)
        if plan is None:
            plan = self._plan(mask)
        self.tick = t  # type: ignore[assignment]
        return t, plan[0], plan[1]  # type: ignore[return-value]

    def _plan(self, mask: int) -> tuple[list[Any], list[Any]]:
        sense = [ly for ly, g in zip(self.layers, self.group_of, strict=True) if mask >> g & 1]
        plan = (sense, sense[::-1])
        self._plans[mask] = plan
        return plan

    def due_count(self, t0_units: int, t1_units: int, layer_index: int) -> int:
        """Number of ticks of a layer in [t0, t1) (tests and benchmarks)."""
        p = self.period_units[layer_index]
        return -(-t1_units // p) - -(-t0_units // p)
