"""One agent's layer tick: sense phase and act phase.

Sense phase (``Layer.sense``), run bottom-up over the agents due at an instant:

1. the agent's ``sense()`` hook (only if the kind overrides it),
2. aggregated sensors: each stores its window's result (:mod:`framework.sensors`),
3. sensor functions, in dependency order,
4. feeds: push this layer's fresh values into the aggregators of slower layers above.

Act phase (``Layer.act``), run top-down:

1. for each behavior in topological order of the inhibition DAG (inhibitors first):
   non-interruptible and running -> ask ``done()``; ``activation()`` clamped to [0, 1]
   (NaN -> 0, one warning per behavior and episode), hysteresis;
   ``a = a_raw * prod(1 - a_inhibitor)`` over its inhibitors (already final, so chains are
   transitive); a latched non-interruptible behavior keeps at
   least the activation it had when it started (``max(a, a_latched)``); once ``done()``
   returns True its own (inhibited) activation counts again from that tick: if that is still
   > 0 it keeps running without a new ``on_activate`` (so a behavior can chain a new episode
   itself, as the keyframe motion does), else ``on_deactivate`` runs,
2. edges and execution, in the same order: ``on_activate`` when ``a`` becomes > 0, then
   ``execute()`` while ``a > 0``; ``on_deactivate`` when ``a`` becomes 0,
3. arbitration: every port resolves its writes (nobody wrote: value kept). A NaN/inf write
   never reaches the arbitration: ``Behavior.write`` drops it, so the actuator keeps its
   previous value (unless another behavior wrote a finite one) and the behavior logs one
   warning per actuator until it writes finite values again (:mod:`framework.actuators`),
4. the agent's ``actuate()`` hook (kinematic interface),
5. copies into children's gathered configs (group members whose parent's actuator could not be
   shared zero-copy).

Faults: with ``on_error: raise`` any exception stops the run. With ``log`` a raising behavior
is logged and disabled (what it inhibited is released), a raising agent hook is logged (first
time, then every 100th) and the tick goes on with that agent's values of the previous tick.

Everything a tick touches is precomputed at build time (lists of behaviors, ports, feeds,
bound methods); the tick itself allocates nothing beyond what behaviors do. Once the whole
build is wired, :meth:`Layer.freeze` replaces ``sense``/``act`` by the shortest variant that
does the same for what the layer has: a sensor agent's act does nothing at all, a joint
layer's act is its ``actuate()`` hook, a body part with one always-active behavior skips the
activation, inhibition and latching arithmetic (which for it always yields 1).
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from framework.behavior import Behavior
from framework.strict_reads import UndeclaredReadError

if TYPE_CHECKING:
    from framework.agent import Agent
    from framework.snapshot import LayerView


class Layer:
    """The layer of one agent (or of one batched group)."""

    def __init__(self, agent: Agent):
        self.agent = agent
        self.name = agent.name
        self.behaviors: list[Behavior] = []  # topological order (inhibitors first)
        self.inhibitors: list[tuple[Behavior, ...]] = []  # parallel to behaviors
        self.ports: list[Any] = []
        self.aggregated: list[Any] = []
        self.functions: list[Any] = []
        self.feeds: list[Callable[[], None]] = []
        self.post_act: list[Callable[[], None]] = []
        self.sense_hook: Callable[[], None] | None = None
        self.actuate_hook: Callable[[], None] | None = None
        self.on_error = "raise"
        self.cost_s = 0.0  # wall time of the last tick (sense + act), when timing is on
        # safe (initial) value of every actuator a behavior writes, and the actuators to
        # return to it after this tick's arbitration (a behavior was disabled)
        self.safe_values: dict[str, Any] = {}
        self._release: list[str] = []
        self.view: LayerView | None = None
        self._hyst: list[tuple[float, float] | None] = []
        self._resolve: list[Callable[[], None]] = []
        self._plan: list[
            tuple[Behavior, tuple[Behavior, ...], tuple[float, float] | None, bool]
        ] = []
        self.disabled: set[str] = set()
        self.hook_errors: dict[str, int] = {}
        self._frozen = False
        self._single: tuple[Behavior, Callable[[], None]] | None = None

    def finalize(self) -> None:
        """Freeze the per-tick plan (call after behaviors, ports and feeds are all added).

        Bound methods are looked up once here; a behavior that keeps the default
        ``activation()`` (always 1.0) is not called for it at all."""
        self._plan = [
            (
                b,
                None
                if type(b).activation is Behavior.activation and "activation" not in vars(b)
                else b.activation,
                b.execute,
                inh,
                hyst,
                not type(b).interruptible,
            )
            for b, inh, hyst in zip(self.behaviors, self.inhibitors, self._hyst, strict=True)
        ]
        self._resolve = [p.resolve for p in self.ports]
        if self._frozen:
            self._select()

    def freeze(self) -> None:
        """Pick the sense and act variants for what the layer has (after the build is wired:
        feeds, aggregated sensors and config copies are all bound)."""
        self._frozen = True
        self._select()

    def _select(self) -> None:
        # instance attributes shadow the general methods (which stay the reference semantics)
        for name in ("sense", "act"):
            self.__dict__.pop(name, None)
        if not (self.aggregated or self.functions or self.feeds):
            self.sense = self._sense_hook if self.sense_hook is not None else self._sense_clock  # type: ignore[method-assign]
        plan = self._plan
        self._single = None
        if not (plan or self._resolve or self.post_act):
            self.act = self._act_hook if self.actuate_hook is not None else self._act_none  # type: ignore[method-assign]
        elif len(plan) == 1:
            b, activation, execute, inhibitors, hyst, nonint = plan[0]
            if activation is None and not inhibitors and hyst is None and not nonint:
                self._single = (b, execute)
                self.act = self._act_single  # type: ignore[method-assign]

    # ------------------------------------------------------------------ sense
    def sense(self, t_s: float) -> None:
        agent = self.agent
        agent.t = t_s
        if self.sense_hook is not None:
            try:
                self.sense_hook()
            except Exception as exc:
                if self.on_error == "raise":
                    raise
                self._hook_failed("sense", exc)
        for update in self.aggregated:
            update()
        for update in self.functions:
            update()
        for push in self.feeds:
            push()

    def _sense_hook(self, t_s: float) -> None:
        """``sense`` of a layer whose only sense work is the agent's hook."""
        self.agent.t = t_s
        try:
            self.sense_hook()  # type: ignore[misc]
        except Exception as exc:
            if self.on_error == "raise":
                raise
            self._hook_failed("sense", exc)

    def _sense_clock(self, t_s: float) -> None:
        self.agent.t = t_s

    # ------------------------------------------------------------------ act
    def _act_none(self, t_s: float) -> None:
        """``act`` of a layer without behaviors, ports, hook or copies (a sensor agent)."""

    def _act_hook(self, t_s: float) -> None:
        """``act`` of a layer whose only act work is the agent's ``actuate()`` hook."""
        try:
            self.actuate_hook()  # type: ignore[misc]
        except Exception as exc:
            if self.on_error == "raise":
                raise
            self._hook_failed("actuate", exc)

    def _act_single(self, t_s: float) -> None:
        """``act`` with one behavior of the default activation (1), no inhibitors, no
        hysteresis, interruptible: ``act`` with its constant arithmetic folded."""
        b, execute = self._single  # type: ignore[misc]
        try:
            b.activation_raw = 1.0
            b.a = 1.0
            if not b.running:
                b.running = True
                b._latched_a = 1.0
                b.log("info", f"activated (a={1.0:.3g})")
                b.on_activate()
            execute()
            b.executed = True
        except Exception as exc:
            if self.on_error == "raise":
                raise
            self._disable(b, exc)
        self._after_behaviors()

    def act(self, t_s: float) -> None:
        for b, activation, execute, inhibitors, hyst, nonint in self._plan:
            # try is free in CPython 3.11 until something raises
            try:
                latched = False
                if nonint and b.running:
                    latched = not b.done()
                if activation is None:
                    a = 1.0
                else:
                    a = activation()
                    if not a > 0.0:  # also catches NaN
                        if a != a:
                            b._nan_activations += 1
                            if b._nan_activations == 1:
                                b.log(
                                    "warning",
                                    "activation() returned NaN; treated as 0 (warned once "
                                    "per episode)",
                                )
                        a = 0.0
                    elif a > 1.0:
                        a = 1.0
                if hyst is not None:
                    on, off = hyst
                    if b.activation_raw > 0.0:
                        if a <= off:
                            a = 0.0
                    elif a < on:
                        a = 0.0
                b.activation_raw = a
                for inh in inhibitors:
                    a *= 1.0 - inh.a
                if latched and a < b._latched_a:
                    a = b._latched_a
                b.a = a
                if a > 0.0:
                    if not b.running:
                        b.running = True
                        b._latched_a = a
                        b.log("info", f"activated (a={a:.3g})")
                        b.on_activate()
                    execute()
                    b.executed = True
                elif b.running:
                    b.executed = b.running = False
                    b.log("info", "deactivated")
                    b.on_deactivate()
            except Exception as exc:
                if self.on_error == "raise":
                    raise
                self._disable(b, exc)
        self._after_behaviors()

    def _after_behaviors(self) -> None:
        """The end of every act phase: arbitration, safe values of a behavior disabled at this
        tick, the agent's ``actuate()`` hook, then the copies to the children's config."""
        for resolve in self._resolve:
            resolve()
        if self._release:
            self._release_actuators()
        if self.actuate_hook is not None:
            try:
                self.actuate_hook()
            except Exception as exc:
                if self.on_error == "raise":
                    raise
                self._hook_failed("actuate", exc)
        for copy in self.post_act:
            copy()

    def _disable(self, b: Behavior, exc: Exception) -> None:
        """on_error=log: a raising behavior is logged and disabled; the run goes on.

        It counts as inactive from now on, so what it inhibited is released. The actuators it
        writes and no other enabled behavior of the layer writes return to their declared
        ``initial`` (safe) value after this tick's arbitration, its writes of this tick
        included: a crashed skill must not leave its last walking command latched. An actuator
        another behavior writes follows that behavior."""
        if isinstance(exc, UndeclaredReadError):
            raise exc  # a defect of the code (strict runs), never contained
        tb = traceback.extract_tb(exc.__traceback__)
        where = f"{tb[-1].filename}:{tb[-1].lineno}" if tb else "?"
        self.disabled.add(b.name)
        b.activation = _zero  # type: ignore[method-assign]
        b.a = b.activation_raw = 0.0
        b.running = b.executed = False
        self.finalize()  # rebind the plan to the replaced activation
        others = {w for o in self.behaviors if o is not b and o.name not in self.disabled
                  for w in o.writes}
        release = [w for w in b.writes if w not in others and w in self.safe_values]
        self._release += release
        b.log("error", f"{type(exc).__name__}: {exc} (at {where}); behavior disabled"
                       + (f"; {', '.join(release)} back to the initial value" if release else ""))

    def _release_actuators(self) -> None:
        acts = self.agent.actuators
        for w in self._release:
            safe = self.safe_values[w]
            if isinstance(safe, np.ndarray):
                acts[w][...] = safe
            else:
                acts[w] = safe
        self._release.clear()

    def _hook_failed(self, hook: str, exc: Exception) -> None:
        """on_error=log: an agent hook raised; log the first time and every 100th, go on (the
        agent's own sensors or outputs keep their previous values for this tick)."""
        if isinstance(exc, UndeclaredReadError):
            raise exc  # a defect of the code (strict runs), never contained
        n = self.hook_errors.get(hook, 0) + 1
        self.hook_errors[hook] = n
        if n == 1 or n % 100 == 0:
            tb = traceback.extract_tb(exc.__traceback__)
            where = f"{tb[-1].filename}:{tb[-1].lineno}" if tb else "?"
            self.agent.log(
                "error",
                f"{hook}() raised {type(exc).__name__}: {exc} (at {where}); {n} time(s) so far",
            )

    def tick_timed(self, t_s: float, phase: str,
                   clock: Callable[[], float] = time.perf_counter) -> None:
        """Sense or act with wall-time accounting into ``cost_s`` (introspection)."""
        t0 = clock()
        if phase == "sense":
            self.sense(t_s)
            self.cost_s = clock() - t0
        else:
            self.act(t_s)
            self.cost_s += clock() - t0


def _zero() -> float:
    return 0.0
