"""Sequences in a reactive layer: "do A for 5 s, then B until a sensor says so, then C".

A behavior-tree library (py_trees, BehaviorTree.CPP) answers "then" with a Sequence node
ticked from a root and "for N seconds" with a Timeout decorator. The Behnke-Rojas layer has
no tick root and no return status: every behavior computes an activation from the layer's
sensors each tick, inhibition and arbitration decide what acts. So a sequence here is not a
new control flow around the layer but **one more behavior in it**, whose state is made of
abstract signals the framework computes exactly:

* **timers**: the time a step has been *active*, counted in the agent's ticks and compared
  with ``for_s`` / ``timeout_s`` converted once to a tick count from the exact decimal written
  in YAML (``Fraction``), so ``for_s: 5`` at 41.7 Hz is exactly ``ceil(5 / P)`` ticks and
  nothing accumulates float error. Time the sequence spends inhibited does not count;
* **completion**: ``until: {completed: kick}`` holds on the tick the named behavior of the
  same layer is seen stopped after it ran (one activation episode) within the step, the "done"
  flag of a step that delegates to a skill; ``min_s`` counts only an episode that lasted
  that long (ticks seen running), e.g. a kick that played its motion rather than one aborted
  before it. It is an edge: beside a predicate (``until: [{completed: kick}, {sensor:
  ball_distance_m, above: 0.3}]``) it asks for the sensor's state at the episode's end, and
  an episode that does not qualify lets the step wait for the next one;
* **sensor predicates**: ``until: {sensor: heading_rad, change: true, wrap: true, above:
  1.5708}`` on any sensor of the layer (a named ``field`` of a vector sensor), compared with its
  value when the step began where ``change`` is set (``wrap``: an angle, the change wrapped to
  [-pi, pi)). A list is a conjunction.

A step ends when ``for_s`` has passed or its ``until`` holds; ``timeout_s`` bounds an
``until`` step, and ``on_timeout`` says whether the sequence then goes on (``next``) or fails
(``fail``, the py_trees/BT default). Each step either acts itself (a subclass's actions, e.g.
the robot layer's ``walk`` command) or **releases** other behaviors of its layer
(``release: [approach_ball, kick]``): behaviors named by any step are *gated* (their
activation is 0 unless the current step releases them), the others are untouched, so safety
behaviors (getting up, staying in the field) keep acting on their own and released skills
keep their own activations, inhibitions and arbitration. Gating is by the sequence's state of
the tick; a gated behavior that comes before the sequence in the layer's order sees the gate
of the previous tick (one tick later, like any value crossing behaviors).

Reactivity: the sequence is an ordinary behavior, so it can be inhibited (the soccer layer's
``get_up`` inhibits it). While inhibited its gates are closed and its timers stand still;
when it is active again, ``on_interrupt`` decides: ``resume`` the step where it was (its time
and its ``change`` references kept), ``restart_step`` (time and references anew) or
``restart`` (from the first step). After the last step (or a failure), ``after: stop`` keeps
the sequence active doing its subclass's idle action with every gate closed, ``after:
release`` deactivates it and opens every gate, handing the layer back to its skills.

A sequence that raises is disabled like any behavior (framework/layer.py): its gates stay as
they were, so the skills of the step it was in go on, and its own actuators return to their
initial values where no other behavior writes them.

What the sequence did is public state: ``step`` (index of the active step, -1 before the
start), ``status`` (``idle``, ``running``, ``done``, ``failed``) and ``history`` (one
:class:`StepRecord` per step entered), and every edge is an ``info`` event ("step 2/4 'turn'
started"); a subclass writes the step number to an actuator for the recording.

Validation (the YAML models, framework/sequence_model.py): the step models refuse unknown
keys, non-positive durations and steps without an end;
:func:`framework.sequence_model.check_sequences` (a composition check, so ``jupp check`` and
every run report it)
refuses predicates on sensors the agent does not have and ``release`` / ``completed`` names
that are no enabled behavior of its layer, each at its own YAML line with the closest name.
A runtime built without the composition checks (a framework test) gets the same errors from
``setup``. Declared reads: :meth:`Sequence.sensor_reads_for` declares the sensors the
predicates name, so strict runs accept exactly those.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, ClassVar

from framework.behavior import Behavior
from framework.errors import ConfigError
from framework.sequence_model import Condition, SequenceParams, Step, closest
from framework.values import ValueSpec

__all__ = ["Condition", "Sequence", "SequenceParams", "Step", "StepRecord", "ticks_for"]

_TWO_PI = 2.0 * math.pi


@dataclass
class StepRecord:
    """One step as it ran: when it began and ended (s, simulated) and how."""

    name: str
    start_s: float
    end_s: float | None = None
    outcome: str = ""  # "done", "timeout", or "" while running


def ticks_for(duration_s: float, period_s: Fraction) -> int:
    """The number of ticks of period ``period_s`` that makes ``duration_s`` (exact decimal)."""
    return math.ceil(Fraction(repr(duration_s)) / period_s)


class _Check:
    """A bound predicate: reads its sensor and compares, no allocation per tick."""

    __slots__ = ("cmp", "index", "limit", "p", "ref", "sensor", "sensors")

    def __init__(self, p: Condition, sensors: Mapping[str, Any], index: int | None):
        self.p, self.sensors, self.sensor, self.index = p, sensors, p.sensor, index
        self.ref = 0.0
        if p.above is not None:
            self.cmp, self.limit = "above", float(p.above)
        elif p.below is not None:
            self.cmp, self.limit = "below", float(p.below)
        else:
            self.cmp, self.limit = "equals", float(p.equals)  # type: ignore[arg-type]

    def value(self) -> float:
        v = self.sensors[self.sensor]
        return float(v if self.index is None else v[self.index])

    def begin(self) -> None:
        self.ref = self.value() if self.p.change else 0.0

    def holds(self) -> bool:
        v = self.value()
        if self.p.change:
            v -= self.ref
            if self.p.wrap:
                v = (v + math.pi) % _TWO_PI - math.pi
        if self.cmp == "above":
            return v > self.limit
        if self.cmp == "below":
            return v < self.limit
        return v == self.limit


class _Done:
    """A bound completion: true on the one tick the sequence sees the behavior stopped after
    it ran (``running``) for at least ``need`` of its ticks within the step; an edge, not a
    state, so that ``until: [{completed: kick}, {sensor: ...}]`` asks for the sensor's state
    at the end of that episode, and an episode too short (a kick aborted before it played)
    lets the step wait for the next one."""

    __slots__ = ("b", "need", "seen")

    def __init__(self, b: Behavior, need: int):
        self.b, self.need, self.seen = b, need, 0

    def begin(self) -> None:
        self.seen = 0

    def holds(self) -> bool:
        if self.b.running:
            self.seen += 1
            return False
        ended, self.seen = self.seen, 0
        return ended > 0 and ended >= self.need


class Sequence(Behavior):
    """Base of a sequencing behavior (see the module docstring); subclasses add actions.

    Hooks: ``act(step)`` every tick of a step (default: nothing, the released behaviors act),
    ``idle()`` every tick after the end with ``after: stop``, ``show(index)`` every executed
    tick with the step index (-1 before the start, ``len(steps)`` after the end)."""

    Params: ClassVar = SequenceParams

    @classmethod
    def sensor_reads_for(cls, params: Any) -> Mapping[str, ValueSpec | None]:
        """The class's reads plus every sensor a predicate names (shape checked at setup)."""
        out: dict[str, ValueSpec | None] = dict(cls.sensor_reads)
        for s in params.steps:
            for c in s.conditions():
                if c.sensor is not None:
                    out.setdefault(c.sensor, None)
        return out

    def setup(self) -> None:
        """Once before t = 0: bind predicates and completions, tick counts, gates."""
        p = self.params
        period = self.agent.period_s
        layer = {b.name: b for b in self.agent.layer.behaviors}
        self._steps = p.steps
        self._for = [None if s.for_s is None else ticks_for(s.for_s, period) for s in p.steps]
        self._timeout = [None if s.timeout_s is None else ticks_for(s.timeout_s, period)
                         for s in p.steps]
        self._conds: list[list[_Check | _Done]] = []
        for i, s in enumerate(p.steps):
            bound: list[_Check | _Done] = []
            for j, c in enumerate(s.conditions()):
                if c.completed is not None:
                    need = 0 if c.min_s is None else ticks_for(c.min_s, period)
                    bound.append(_Done(layer[c.completed], need))
                else:
                    bound.append(_Check(c, self.sensors, self._field_index(c, i, j)))
            self._conds.append(bound)
        self._open_in = [frozenset(s.release) for s in p.steps]
        self._gated = frozenset().union(*self._open_in)
        self.open: frozenset[str] = frozenset()
        for name in sorted(self._gated):
            _gate(layer[name], self)
        self.agent.layer.finalize()  # the gated activations replace the bound ones
        self.step, self.status, self._ticks = -1, "idle", 0
        self.history: list[StepRecord] = []

    def _field_index(self, c: Condition, i: int, j: int) -> int | None:
        """The component a predicate reads; a shape it cannot read is a ConfigError here."""
        specs = self.agent.sensor_specs
        spec = specs.get(c.sensor)
        if spec is None:
            self._fail(i, j, "sensor", f"a sensor of agent {self.agent.name!r} "
                       f"({', '.join(sorted(specs)) or 'none'})", repr(c.sensor),
                       closest(c.sensor, list(specs)))
        shape = tuple(spec.shape)
        if c.field is None:
            if shape:
                fields = f" ({', '.join(spec.fields)})" if spec.fields else ""
                self._fail(i, j, "sensor", f"a scalar sensor, or a `field` of {c.sensor!r}"
                           f"{fields}", f"shape {shape} and no field", None)
            return None
        names = list(spec.fields or ())
        if c.field not in names or len(shape) != 1:
            self._fail(i, j, "field", f"a field of {c.sensor!r} ({', '.join(names) or 'none'})",
                       repr(c.field), closest(c.field, names))
        return names.index(c.field)

    def _fail(self, i: int, j: int, key: str, expected: str, found: str,
              suggestion: str | None) -> None:
        path = (*self.agent_path(), "behaviors", self.name, "params", "steps", i, "until", j)
        comp = self.agent.runtime.composition
        raise ConfigError([comp.source.issue((*path, key), expected, found, suggestion)])

    def agent_path(self) -> tuple:
        """The YAML key path of this behavior's agent."""
        from framework.runtime import _decl_path

        a = self.agent
        return getattr(a, "decl_path", None) or _decl_path(
            a.runtime.composition, a.name, a.runtime.roots)

    # ------------------------------------------------------------------ the tick
    def activation(self) -> float:
        """1 until the end; after it 1 with ``after: stop``, 0 with ``after: release``."""
        if self.status in ("done", "failed") and self.params.after == "release":
            return 0.0
        return 1.0

    def on_activate(self) -> None:
        """First start, or active again after an inhibition (``on_interrupt``)."""
        if self.status == "idle":
            self._enter(0)
        elif self.status == "running":
            how = self.params.on_interrupt
            self.log("info", f"sequence active again: {how} in step "
                             f"{self.step + 1}/{len(self._steps)} {self._steps[self.step].name!r}")
            if how == "restart":
                self._enter(0)
            elif how == "restart_step":
                self._enter(self.step)
            else:
                self.open = self._open_in[self.step]

    def on_deactivate(self) -> None:
        """Inhibited (or handed back): the gates close, the timers stand still."""
        if self.status == "running":
            self.log("info", f"sequence interrupted in step {self.step + 1}/"
                             f"{len(self._steps)} {self._steps[self.step].name!r}")
            self.open = frozenset()
        elif self.params.after == "release":
            self.open = self._gated

    def execute(self) -> None:
        """Every active tick: end the step if it is over (possibly several), act, count."""
        while self.status == "running":
            outcome = self._outcome()
            if outcome is None:
                break
            self._leave(outcome)
        if self.status == "running":
            self.act(self._steps[self.step])
            self._ticks += 1
        else:
            self.idle()
        self.show(self.step)

    def _outcome(self) -> str | None:
        k, n = self.step, self._ticks
        if self._for[k] is not None:
            return "done" if n >= self._for[k] else None
        ok = True
        for c in self._conds[k]:  # every one, every tick: a completion watches its behavior
            ok = c.holds() and ok
        if ok:
            return "done"
        limit = self._timeout[k]
        return "timeout" if limit is not None and n >= limit else None

    def _enter(self, k: int) -> None:
        self.step, self._ticks, self.status = k, 0, "running"
        for c in self._conds[k]:
            c.begin()
        self.open = self._open_in[k]
        self.history.append(StepRecord(self._steps[k].name, self.t))
        self.log("info", f"step {k + 1}/{len(self._steps)} {self._steps[k].name!r} started")

    def _leave(self, outcome: str) -> None:
        k, s = self.step, self._steps[self.step]
        rec = self.history[-1]
        rec.end_s, rec.outcome = self.t, outcome
        active_s = float(self._ticks * self.agent.period_s)
        if outcome == "timeout":
            self.log("warning", f"step {k + 1}/{len(self._steps)} {s.name!r} timed out after "
                                f"{active_s:.3f} s active; on_timeout: {s.on_timeout}")
            if s.on_timeout == "fail":
                self._finish("failed")
                return
        else:
            self.log("info", f"step {k + 1}/{len(self._steps)} {s.name!r} done after "
                             f"{active_s:.3f} s active")
        if k + 1 < len(self._steps):
            self._enter(k + 1)
        else:
            self._finish("done")

    def _finish(self, status: str) -> None:
        self.status = status
        self.step = len(self._steps)
        self.open = frozenset()
        self.log("info" if status == "done" else "warning", f"sequence {status}")

    def describe(self) -> str:
        """One line of what the sequence did (the run summary): status, each step entered
        with its simulated start and end and how it ended."""
        parts = []
        for i, r in enumerate(self.history):
            if r.outcome:
                how = "" if r.outcome == "done" else f" ({r.outcome})"
            elif i == len(self.history) - 1 and self.status == "running":
                how = " (running)"
            else:
                how = " (restarted)"  # on_interrupt: a record left open by a restart
            end = "" if r.end_s is None else f"{r.end_s:.2f}"
            parts.append(f"{r.name} {r.start_s:.2f}-{end} s{how}")
        done = sum(r.outcome == "done" for r in self.history)
        return (f"{self.status}, {done}/{len(self._steps)} steps done"
                + (": " + ", ".join(parts) if parts else ""))

    # ------------------------------------------------------------------ subclass hooks
    def act(self, step: Step) -> None:
        """Every tick of ``step`` while active: the step's own action (default none)."""

    def idle(self) -> None:
        """Every tick after the end with ``after: stop``."""

    def show(self, index: int) -> None:
        """Every executed tick: the active step's index, for the recording."""


def _gate(b: Behavior, seq: Sequence) -> None:
    """Make ``b``'s activation 0 unless ``seq`` has it open (its own activation otherwise)."""
    inner: Callable[[], float] = b.activation
    name = b.name

    def gated() -> float:
        return inner() if name in seq.open else 0.0

    b.activation = gated  # type: ignore[method-assign]
