"""The runtime: a built hierarchy driven by the scheduler against a backend.

``Runtime(composition, backend)`` builds the agents, groups and layers
(:mod:`framework.build`), resets the backend with the seed, runs every agent's and behavior's
``setup()`` (agents children-first, then behaviors in the same layer order) and is then ready
at t = 0. ``run(duration_s)`` fires every instant in ``[t, t + duration)`` and leaves the
backend at ``t + duration``, ``t`` being where the last ``run`` ended or the last ``step``
fired; ``step()`` fires exactly one instant. Per instant:
``backend.advance_to(t)``, ``backend.read()``, sense bottom-up, act top-down, observers.

``roots`` picks the composition's agent set: ``"agents"`` (the robot's trees, the default) or
``"world_agents"`` (the world-level agents, which a simulator runs in a runtime of their own on
a world backend beside the robots' runtimes; see :mod:`framework.agent`, "World level").

``reset(seed)`` rebuilds everything from the composition, so a reset run is bit-for-bit the
same as a fresh one (same composition, robot and seed). Observers and event subscribers stay
attached across resets.

Run-scoped resources. What agents share within one run (e.g. the full joint-target vector that
joint groups of different rates write together) is ``runtime.resource(key, factory)``: one
object per build, created on first use, dropped by ``reset``. A module global keyed by the
backend would outlive the run and tie two runtimes on one backend together.

Real-time budget. The control (sense and act of the layers, not the backend's physics) must
keep up with simulated time, or the hierarchy cannot keep real time on a robot. Every instant
is timed as a whole (two clock reads) and the times are summed over windows of ``_PROBE_S`` of
simulated time. A window whose control took more wall time than it lasted switches on
per-layer timing (``Layer.tick_timed``) for the next window; if that one overruns too, a
warning (once per episode) gives the factor and the slowest layer, otherwise it was a hiccup
(a garbage collection, another process on the core) and per-layer timing stops. A single
instant may take longer than the gap to the next one (instants of different rates can lie a
fraction of a millisecond apart): what a robot needs is the budget over a window, not per
instant. ``clock`` is the wall clock, ``time.perf_counter``; tests inject their own.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from fractions import Fraction
from typing import Any

from framework.agent import Agent, AgentGroup
from framework.backend import Backend
from framework.build import Builder
from framework.composition import Composition
from framework.errors import ConfigError, KeyPath
from framework.events import EventLog
from framework.layer import Layer
from framework.scheduler import Scheduler
from framework.snapshot import Instant, LayerView
from framework.strict_reads import restrict, strict_by_default

Observer = Callable[[Instant], None]

# simulated time (s) over which the layers are timed after an overrun
_PROBE_S = 0.25


class Runtime:
    """A composition running on a backend. See the module docstring for the cycle."""

    def __init__(
        self,
        composition: Composition,
        backend: Backend,
        *,
        seed: int | None = None,
        on_error: str | None = None,
        timing: bool = False,
        strict_reads: bool | None = None,
        roots: str = "agents",
    ):
        self.composition = composition
        self.roots = roots
        self.backend = backend
        self.on_error = on_error or composition.run.on_error
        self.timing = timing
        #: undeclared reads raise (framework.strict_reads); default: $JUPP_STRICT_READS
        self.strict_reads = strict_by_default() if strict_reads is None else strict_reads
        self.events = EventLog()
        self._observers: list[Observer] = []
        self.clock: Callable[[], float] = time.perf_counter
        self.reset(composition.run.seed if seed is None else seed)

    # ------------------------------------------------------------------ lifecycle
    def reset(self, seed: int) -> None:
        """Rebuild the hierarchy, reset the backend with ``seed``, run all ``setup()`` hooks."""
        self.seed = seed
        self.events.events.clear()
        self._resources: dict[Any, Any] = {}
        builder = Builder(self.composition, self, roots=self.roots)
        order, agents, groups = builder.build()
        self.layers: list[Layer] = order  # sense order: children first
        if self.strict_reads:
            restrict(order)
        self.agents: dict[str, Agent] = agents
        self.groups: dict[str, AgentGroup] = groups
        self.scheduler = Scheduler(order, [ly.agent.period_s for ly in order])
        self.views: dict[str, LayerView] = {}
        for ly in order:
            a = ly.agent
            members = tuple(a.member_names) if isinstance(a, AgentGroup) else ()
            path = a.name if isinstance(a, AgentGroup) else a.path
            ly.view = LayerView(ly, path, members)
            self.views[a.name] = ly.view
        self._views_of: dict[int, tuple[LayerView, ...]] = {}
        self._end_units = 0
        self.t_s = 0.0
        self._overrun = 0  # 0: watching, 1: timing per layer after an overrun, 2: reported
        self._probe_t0 = self._probe_total = 0.0
        self._watch_t0 = self._watch_took = 0.0
        self._probe_cost: dict[str, float] = {}
        self.backend.reset(seed)
        for ly in order:
            self._setup(ly.agent, ly.agent.setup, ("kind",))
        for ly in order:
            for b in ly.behaviors:
                self._setup(b, b.setup, ("behaviors", b.name, "type"))

    def _setup(self, obj: Any, fn: Callable[[], None], sub: KeyPath) -> None:
        """Run one ``setup()``; an exception there is a configuration problem of that agent or
        behavior (its parameters, the robot it met), reported at its YAML line like any other
        instead of a traceback. A setup that ends the process (SystemExit, Ctrl-C) is not
        caught here."""
        try:
            fn()
        except ConfigError:
            raise
        except Exception as exc:
            agent = getattr(obj, "agent", obj)
            node = self.composition.source
            where = getattr(agent, "decl_path", None) or _decl_path(self.composition,
                                                                   agent.name, self.roots)
            what = f"behavior {obj.name!r}" if obj is not agent else f"agent {agent.name!r}"
            article = "an agent" if obj is agent else "a behavior"
            text = " ".join(str(exc).split())
            raise ConfigError([node.issue(
                (*where, *sub), f"{article} whose setup() succeeds",
                f"{what} raised {type(exc).__name__}: {text}")]) from exc

    def close(self) -> None:
        self.backend.close()

    def add_observer(self, fn: Observer) -> None:
        """Call ``fn(instant)`` after the act phase of every instant (see framework.snapshot)."""
        self._observers.append(fn)

    def remove_observer(self, fn: Observer) -> None:
        self._observers.remove(fn)

    def resource(self, key: Any, factory: Callable[[], Any]) -> Any:
        """The object shared under ``key`` in this run: ``factory()`` on first use, then the
        same object until the next ``reset`` (agents call it from ``setup``)."""
        try:
            return self._resources[key]
        except KeyError:
            obj = self._resources[key] = factory()
            return obj

    # ------------------------------------------------------------------ running
    def step(self) -> float:
        """Fire the next instant; returns its time in s."""
        units, sense, act = self.scheduler.pop()
        t_s = units / self.scheduler.units_per_s
        backend = self.backend
        backend.advance_to(t_s)
        backend.read()
        c0 = self.clock()
        if self.timing or self._overrun == 1:
            clock = self.clock
            for ly in sense:
                ly.tick_timed(t_s, "sense", clock)
            for ly in act:
                ly.tick_timed(t_s, "act", clock)
        else:
            for ly in sense:
                ly.sense(t_s)
            for ly in act:
                ly.act(t_s)
        took = self.clock() - c0
        if self._overrun == 1:
            self._probe(t_s, took, sense)
        else:
            self._watch(t_s, took)
        self.t_s = t_s
        if units > self._end_units:  # a later run(d) covers (this instant, this instant + d)
            self._end_units = units
        if self._observers:
            views = self._views_of.get(id(sense))
            if views is None:
                views = self._views_of[id(sense)] = tuple(ly.view for ly in sense)  # type: ignore[misc]
            inst = Instant(t_s, units, views)
            for fn in self._observers:
                fn(inst)
        return t_s

    def run(self, duration_s: float) -> None:
        """Fire every instant in [t, t + duration_s), then advance the backend to the end."""
        sched = self.scheduler
        end = self._end_units + Fraction(repr(float(duration_s))) * sched.units_per_s
        end_units = math.ceil(end)
        if self.timing or self._observers:
            step = self.step
            while sched.next_units < end_units:
                step()
        else:
            # the plain loop of step(), with everything it touches bound to locals
            pop, per_s = sched.pop, sched.units_per_s
            advance_to, read = self.backend.advance_to, self.backend.read
            clock = self.clock
            t_s = self.t_s
            w_t0, w_took = self._watch_t0, self._watch_took  # the real-time watch, as locals
            while sched.next_units < end_units:
                if self._overrun == 1:  # per-layer timing until the window is judged
                    self._watch_t0, self._watch_took = w_t0, w_took
                    self.step()
                    w_t0, w_took = self._watch_t0, self._watch_took
                    continue
                units, sense, act = pop()
                t_s = units / per_s
                advance_to(t_s)
                read()
                c0 = clock()
                for ly in sense:
                    ly.sense(t_s)
                for ly in act:
                    ly.act(t_s)
                w_took += clock() - c0
                if t_s - w_t0 >= _PROBE_S:
                    if w_took > t_s - w_t0 and self._overrun == 0:
                        self._overran(t_s)
                    w_t0, w_took = t_s, 0.0
            self._watch_t0, self._watch_took = w_t0, w_took
            t_s = max(t_s, self.t_s)
            self.t_s = t_s
        self._end_units = end
        self.backend.advance_to(float(end / sched.units_per_s))

    def _watch(self, t_s: float, took_s: float) -> None:
        """The real-time watch: wall time of the control summed over windows of ``_PROBE_S``
        of simulated time; a window slower than real time starts the timed probe."""
        self._watch_took += took_s
        window = t_s - self._watch_t0
        if window >= _PROBE_S:
            if self._watch_took > window and self._overrun == 0:
                self._overran(t_s)
            self._watch_t0, self._watch_took = t_s, 0.0

    def _overran(self, t_s: float) -> None:
        """A window's control took longer than the window lasted: time the layers for the
        next window (see the module docstring)."""
        if self._overrun == 0:
            self._overrun = 1
            self._probe_t0 = t_s
            self._probe_total = 0.0
            self._probe_cost: dict[str, float] = {}

    def _probe(self, t_s: float, took_s: float, layers: list[Layer]) -> None:
        """One timed instant after an overrun; at the window's end, report or stand down."""
        self._probe_total += took_s
        cost = self._probe_cost
        for ly in layers:
            cost[ly.name] = cost.get(ly.name, 0.0) + ly.cost_s
        window = (self.scheduler.next_units / self.scheduler.units_per_s) - self._probe_t0
        if window < _PROBE_S:
            return
        if self._probe_total <= window:  # a hiccup (a collection, another process)
            self._overrun = 0
            return
        self._overrun = 2
        slow = max(cost, key=cost.__getitem__)
        self.events.add(
            t_s, "warning", "runtime",
            f"control overran its real-time budget: {self._probe_total:.4g} s of wall time "
            f"for {float(window):.4g} s from t = {self._probe_t0:.3f} s "
            f"({self._probe_total / window:.3g}x real time); slowest layer {slow} "
            f"({cost[slow] / window:.3g}x); reported once per episode")

    def peek_s(self) -> float:
        """Time of the next instant (s): lets several runtimes share one world in lockstep."""
        return self.scheduler.next_units / self.scheduler.units_per_s

    def describe(self) -> str:
        """The hierarchy as indented text: agent, kind, rate, behaviors."""
        lines = []
        for a in self.agents.values():
            if a.parent is None:
                self._describe(a, 0, lines)
        return "\n".join(lines)

    def _describe(self, a: Agent, depth: int, lines: list[str]) -> None:
        layer = a.group.layer if hasattr(a, "group") else a.layer  # type: ignore[attr-defined]
        beh = ", ".join(f"{b.name}:{b.type_name}" for b in layer.behaviors)
        lines.append(
            f"{'  ' * depth}{a.name} [{a.kind_name}, {float(1 / a.period_s):.4g} Hz]"
            + (f" behaviors: {beh}" if beh and not hasattr(a, "group") else "")
        )
        for c in a.children:
            self._describe(c, depth + 1, lines)


def _decl_path(comp: Composition, name: str, roots: str) -> KeyPath:
    """Key path of the agent declaration named ``name`` (names are unique in a composition)."""
    stack = [((roots, n), d, n) for n, d in getattr(comp.decl, roots).items()]
    while stack:
        path, decl, n = stack.pop()
        if n == name:
            return path
        stack += [((*path, "children", c), d, c) for c, d in decl.children.items()]
    return (roots,)


def tick_counts(runtime: Runtime) -> dict[str, Any]:
    """Per layer: period and count of ticks so far (bench and tests)."""
    s = runtime.scheduler
    upto = s.tick + 1 if s.tick >= 0 else 0
    return {ly.agent.name: s.due_count(0, upto, i) for i, ly in enumerate(s.layers)}
