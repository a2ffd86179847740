"""Abstract sensors: aggregation over time of lower-layer sensors, and sensor functions.

Perceptual dynamics of the Behnke–Rojas layers. A layer's sensor declared
``aggregate: KIND`` with ``source: child.sensor`` sees **every sample** the source produced in
the window ``(t_prev, t]`` between the consumer's previous tick and its current one (inclusive
of the current instant, because sensing runs bottom-up: the child has sensed at ``t`` before
the parent does). At t = 0 the window is ``[0, 0]``: the children's first sample.

Mechanics: the source agent's layer calls ``push()`` of every aggregated sensor fed by it at
the end of its own sense phase (one sample per source tick); the consumer's layer calls
``update()`` in its sense phase, which stores the window's result and opens the next window.
If the window holds no sample (the source is slower than the consumer), the value is held.

Built-ins: ``last`` (the latest sample), ``mean``, ``min``, ``max`` (elementwise for arrays).
Anything else is a registered :class:`Aggregator` subclass, e.g. a complementary filter that
fuses accelerometer and gyro samples into an attitude; with a list of sources it receives a
tuple of samples (all sources are sampled at the ticks of the first source's agent).

Non-finite results (a NaN from a broken sensor) never propagate silently: the previous value is
held and a warning is logged once per episode (again after the value recovers).

Sensor functions (``function: NAME`` with ``inputs``) compute a value from sensors of the same
layer after aggregation, in dependency order.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from framework.values import ValueSpec


class AggregatorParams(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Aggregator:
    """Base of a registered aggregator (``@register_aggregator("name")``).

    The framework constructs it with the validated ``params``, the consumer sensor's ``spec``
    and the consumer's period ``dt_s``. ``reset()`` runs before t = 0; ``add(sample, t_s)`` at
    every source tick (``sample`` is live storage: copy it if you keep it); ``value()`` at
    every consumer tick, returning the aggregated value for the window that just closed (and
    starting the next window).
    """

    Params: ClassVar[type[BaseModel]] = AggregatorParams

    def __init__(self, params: Any, spec: ValueSpec, dt_s: float):
        self.params, self.spec, self.dt_s = params, spec, dt_s

    def reset(self) -> None:
        """Before t = 0."""

    def add(self, sample: Any, t_s: float) -> None:
        """Every tick of the source agent (after it sensed)."""
        raise NotImplementedError

    def value(self) -> Any:
        """Every tick of the consumer agent: the window's result (then a new window starts)."""
        raise NotImplementedError


class AggregatedSensor:
    """Consumer-side binding: one sensor of a layer fed by a source over time."""

    __slots__ = (
        "_bad",
        "acc",
        "agg",
        "clock",
        "get",
        "kind",
        "log",
        "n",
        "name",
        "tmp",
        "values",
    )

    def __init__(
        self,
        values: dict[str, Any],
        name: str,
        kind: str,
        get: Callable[[], Any],
        agg: Aggregator | None,
        log: Callable[[str], None],
        clock: Callable[[], float],
    ):
        self.values, self.name, self.kind, self.get, self.agg = values, name, kind, get, agg
        self.log, self.clock = log, clock
        self.n = 0
        self._bad = False
        cur = values[name]
        self.acc: Any = cur.copy() if isinstance(cur, np.ndarray) else 0.0
        self.tmp: Any = cur.copy() if isinstance(cur, np.ndarray) else 0.0

    # push is bound at build time to the method matching kind and storage (see bind_push)
    def push_mean_s(self) -> None:
        self.acc += self.get()
        self.n += 1

    def push_min_s(self) -> None:
        x = self.get()
        if self.n == 0 or x < self.acc:
            self.acc = x
        self.n += 1

    def push_max_s(self) -> None:
        x = self.get()
        if self.n == 0 or x > self.acc:
            self.acc = x
        self.n += 1

    def push_mean_a(self) -> None:
        if self.n == 0:
            self.acc[...] = self.get()
        else:
            np.add(self.acc, self.get(), out=self.acc)
        self.n += 1

    def push_min_a(self) -> None:
        if self.n == 0:
            self.acc[...] = self.get()
        else:
            np.minimum(self.acc, self.get(), out=self.acc)
        self.n += 1

    def push_max_a(self) -> None:
        if self.n == 0:
            self.acc[...] = self.get()
        else:
            np.maximum(self.acc, self.get(), out=self.acc)
        self.n += 1

    def push_custom(self) -> None:
        self.agg.add(self.get(), self.clock())  # type: ignore[union-attr]

    def bind_push(self) -> Callable[[], None] | None:
        """The method the source layer calls per sample (None for ``last``)."""
        if self.kind == "last":
            return None
        if self.agg is not None:
            return self.push_custom
        arr = isinstance(self.acc, np.ndarray)
        return getattr(self, f"push_{self.kind}_{'a' if arr else 's'}")

    # consumer tick
    def update(self) -> None:
        kind = self.kind
        values, name = self.values, self.name
        if kind == "last":
            self._store(self.get())
            return
        if self.agg is not None:
            self._store(self.agg.value())
            return
        n = self.n
        if n == 0:
            return  # no sample in the window: hold
        self.n = 0
        if kind == "mean":
            if isinstance(self.acc, np.ndarray):
                np.divide(self.acc, n, out=self.tmp)
                self._store(self.tmp)
            else:
                self._store(self.acc / n)
                self.acc = 0.0
        else:
            self._store(self.acc)
            if not isinstance(self.acc, np.ndarray):
                self.acc = 0.0
        del values, name

    def _store(self, v: Any) -> None:
        cur = self.values[self.name]
        if isinstance(cur, np.ndarray):
            if not np.isfinite(np.sum(v)) and cur.dtype.kind == "f":
                self._nonfinite(v)
                return
            cur[...] = v
        else:
            if isinstance(v, float) and not math.isfinite(v):
                self._nonfinite(v)
                return
            self.values[self.name] = type(cur)(v)
        if self._bad:
            self._bad = False
            self.log(f"sensor {self.name!r} finite again")

    def _nonfinite(self, v: Any) -> None:
        if not self._bad:
            self._bad = True
            self.log(
                f"sensor {self.name!r} got a non-finite value {v!r}; "
                f"holding {self.values[self.name]!r}"
            )


class FunctionSensor:
    """``function: NAME``: a value computed from sensors of the same layer."""

    __slots__ = ("args", "fn", "inputs", "kwargs", "name", "values")

    def __init__(
        self,
        values: dict[str, Any],
        name: str,
        fn: Callable[..., Any],
        inputs: list[str],
        params: Any,
    ):
        self.values, self.name, self.fn, self.inputs = values, name, fn, inputs
        self.kwargs = {} if params is None else {"params": params}

    def update(self) -> None:
        v = self.values
        out = self.fn(*[v[i] for i in self.inputs], **self.kwargs)
        cur = v[self.name]
        if isinstance(cur, np.ndarray):
            cur[...] = out
        else:
            v[self.name] = type(cur)(out)
