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
tuple of samples. A sample is taken right after the source layer that senses last at an
instant (for a stack ``*.x`` over siblings of one rate: after all of them), at its ticks.

Non-finite results (a NaN from a broken sensor) never propagate silently: the previous value is
held and a warning is logged once per episode (again after the value recovers).

Sensor functions (``function: NAME`` with ``inputs``) live in :mod:`framework.functions`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from framework.params import Params
from framework.values import ValueSpec

# ndarray.sum() goes through a Python wrapper; the ufunc reduce does not. One sum tells
# whether any element is NaN or infinite (both make the sum non-finite); for a vector, a dot
# product with ones is that sum at half the cost of the reduce.
_sum = np.add.reduce


class AggregatorParams(Params):
    """Base of an aggregator's ``Params``: unknown keys are errors, NaN/inf rejected."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Aggregator:
    """Base of a registered aggregator (``@register_aggregator("name")``).

    The framework constructs it with the validated ``params``, the consumer sensor's ``spec``
    and the consumer's period ``dt_s``. ``reset()`` runs before t = 0; ``add(sample, t_s)`` at
    every source tick, ``t_s`` the source's tick time (``sample`` is live storage: copy it if
    you keep it); ``value(t_s)`` at every consumer tick, ``t_s`` the consumer's tick time,
    returning the aggregated value for the window that just closed (and starting the next
    window).
    """

    Params: ClassVar[type[BaseModel]] = AggregatorParams
    #: the spec of the value it produces (shape, dtype, unit, fields), when it is fixed: a YAML
    #: sensor then needs none of these keys, and one it states must agree (a load error)
    output: ClassVar[ValueSpec | None] = None

    def __init__(self, params: Any, spec: ValueSpec, dt_s: float):
        self.params, self.spec, self.dt_s = params, spec, dt_s

    @classmethod
    def bind(cls, params: Any, spec: ValueSpec, composition: Any) -> Any:
        """Once at build time, before construction: the params with what depends on the
        composition resolved (a default taken from a section, e.g. the field's size). May raise
        :class:`framework.functions.BindError`, reported at the sensor's ``params`` line."""
        return params

    def reset(self) -> None:
        """Before t = 0."""

    def add(self, sample: Any, t_s: float) -> None:
        """Every tick of the source agent (after it sensed)."""
        raise NotImplementedError

    def value(self, t_s: float) -> Any:
        """Every tick of the consumer agent (at ``t_s``): the window's result (then a new
        window starts)."""
        raise NotImplementedError


class AggregatedSensor:
    """Consumer-side binding: one sensor of a layer fed by a source over time.

    ``bind_push()`` and ``bind_update()`` return the one method matching the aggregate kind and
    the storage (Python scalar or array), chosen at build time so the tick runs no dispatch.
    """

    __slots__ = (
        "_bad",
        "acc",
        "agg",
        "clock",
        "cur",
        "get",
        "kind",
        "log",
        "n",
        "name",
        "ones",
        "owner",
        "scalar_t",
        "shared",
        "shared_view",
        "src_arr",
        "src_i",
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
        owner: Any = None,
    ):
        self.values, self.name, self.kind, self.get, self.agg = values, name, kind, get, agg
        self.log, self.clock = log, clock
        self.owner = owner  # the consumer agent: ``owner.t`` is the time passed to value()
        self.n = 0
        self._bad = False
        cur = values[name]
        self.cur = cur if isinstance(cur, np.ndarray) else None  # array storage, else scalar
        self.scalar_t = type(cur)
        self.acc: Any = np.zeros(cur.shape) if self.cur is not None else 0.0
        # finiteness of a float vector result of the storage's shape: one dot product
        self.ones = (np.ones(cur.size) if self.cur is not None and cur.ndim == 1
                     and cur.dtype.kind == "f" else None)
        self.src_arr: np.ndarray | None = None  # set by from_member: a group member's scalar
        self.src_i = 0
        self.shared: SharedWindow | None = None  # set by share: window shared with siblings
        self.shared_view: Any = None

    def from_member(self, arr: np.ndarray, i: int) -> None:
        """The source is the scalar row ``i`` of a group array: read it without a getter."""
        self.src_arr, self.src_i = arr, i

    def share(self, window: SharedWindow, rows: slice | int) -> None:
        """Take this sensor's window from ``window`` (rows of one group array)."""
        self.shared = window
        self.shared_view = window.result[rows]

    # ---- per source sample (bound by bind_push) ----
    def push_mean_m(self) -> None:
        self.acc += self.src_arr.item(self.src_i)  # type: ignore[union-attr]
        self.n += 1

    def push_min_m(self) -> None:
        x = self.src_arr.item(self.src_i)  # type: ignore[union-attr]
        if self.n == 0 or x < self.acc:
            self.acc = x
        self.n += 1

    def push_max_m(self) -> None:
        x = self.src_arr.item(self.src_i)  # type: ignore[union-attr]
        if self.n == 0 or x > self.acc:
            self.acc = x
        self.n += 1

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
        if self.kind == "last" or self.shared is not None:
            return None
        if self.agg is not None:
            return self.push_custom
        if self.src_arr is not None:
            return getattr(self, f"push_{self.kind}_m")
        return getattr(self, f"push_{self.kind}_{'a' if self.cur is not None else 's'}")

    # ---- per consumer tick (bound by bind_update) ----
    def update_last_s(self) -> None:
        self._store_s(self.get())

    def update_last_m(self) -> None:
        v = self.src_arr.item(self.src_i)  # type: ignore[union-attr]
        if v - v != 0.0:
            self._nonfinite(v)
            return
        self.values[self.name] = v if type(v) is self.scalar_t else self.scalar_t(v)
        if self._bad:
            self._recovered()

    def update_shared(self) -> None:
        w = self.shared
        if w.close(self.clock()):  # type: ignore[union-attr]
            if w.finite:  # type: ignore[union-attr]  # checked once for all consumers
                self.cur[...] = self.shared_view  # type: ignore[index]
                if self._bad:
                    self._recovered()
            else:
                self._store_a(self.shared_view)

    def update_last_a(self) -> None:
        self._store_a(self.get())

    def update_custom(self) -> None:
        v = self.agg.value(self.owner.t)  # type: ignore[union-attr]
        if self.cur is not None:
            self._store_a(v)
        else:
            self._store_s(v)

    def update_mean_s(self) -> None:
        n = self.n
        if n:
            v = self.acc / n
            self.n, self.acc = 0, 0.0
            if v - v != 0.0:
                self._nonfinite(v)
                return
            self.values[self.name] = v
            if self._bad:
                self._recovered()

    def update_minmax_s(self) -> None:
        if self.n:
            self.n = 0
            self._store_s(self.acc)

    def update_mean_a(self) -> None:
        if self.n:
            np.divide(self.acc, self.n, out=self.acc)
            self.n = 0
            self._store_a(self.acc)

    def update_minmax_a(self) -> None:
        if self.n:
            self.n = 0
            self._store_a(self.acc)

    def bind_update(self) -> Callable[[], None]:
        if self.agg is not None:
            return self.update_custom
        if self.shared is not None:
            return self.update_shared
        if self.kind == "last" and self.src_arr is not None:
            return self.update_last_m
        kind = "minmax" if self.kind in ("min", "max") else self.kind
        return getattr(self, f"update_{kind}_{'a' if self.cur is not None else 's'}")

    def _store_s(self, v: Any) -> None:
        # v != v is the NaN test; inf - inf is NaN too, so one comparison catches both
        if isinstance(v, float) and (v - v) != 0.0:
            self._nonfinite(v)
            return
        cur = self.values[self.name]
        self.values[self.name] = v if type(v) is type(cur) else type(cur)(v)
        if self._bad:
            self._recovered()

    def _store_a(self, v: Any) -> None:
        cur = self.cur
        ones = self.ones
        if ones is not None and type(v) is np.ndarray and v.shape == cur.shape:  # type: ignore[union-attr]
            if not math.isfinite(v.dot(ones)):
                self._nonfinite(v)
                return
        elif cur.dtype.kind == "f":  # type: ignore[union-attr]
            total = float(_sum(v, None)) if isinstance(v, np.ndarray) else v  # inf-inf: no warning
            if total - total != 0.0:
                self._nonfinite(v)
                return
        cur[...] = v  # type: ignore[index]
        if self._bad:
            self._recovered()

    def _recovered(self) -> None:
        self._bad = False
        self.log(f"sensor {self.name!r} finite again")

    def _nonfinite(self, v: Any) -> None:
        if not self._bad:
            self._bad = True
            self.log(
                f"sensor {self.name!r} got a non-finite value {v!r}; "
                f"holding {self.values[self.name]!r}"
            )


class SharedWindow:
    """One time window over a whole group array, shared by every consumer that aggregates
    rows of it with the same kind and period (e.g. five body parts taking the max of their
    joints' errors): one numpy call per source tick instead of one per consumer.

    Consumers with equal periods tick at the same instants, so the window closes once per
    instant: the first consumer to call ``close(t)`` computes the result and restarts the
    window; the others at the same ``t`` read the same result."""

    __slots__ = ("acc", "closed_t", "finite", "kind", "n", "ones", "result", "src", "valid")

    def __init__(self, src: np.ndarray, kind: str):
        self.src, self.kind = src, kind
        self.acc = np.zeros(src.shape)
        self.result = np.zeros(src.shape)
        self.n = 0
        self.closed_t = -1.0
        self.valid = False
        self.finite = True  # the whole result is finite (consumers then skip their own check)
        self.ones = np.ones(src.size) if src.ndim == 1 else None

    def push(self) -> None:
        if self.n == 0:
            self.acc[...] = self.src
        elif self.kind == "max":
            np.maximum(self.acc, self.src, out=self.acc)
        elif self.kind == "min":
            np.minimum(self.acc, self.src, out=self.acc)
        else:
            self.acc += self.src
        self.n += 1

    def close(self, t_s: float) -> bool:
        """Close the window at consumer time ``t_s``; False if it held no sample (hold)."""
        if t_s != self.closed_t:
            self.closed_t = t_s
            n = self.n
            self.valid = n > 0
            if n:
                if self.kind == "mean":
                    np.divide(self.acc, n, out=self.result)
                else:
                    self.result[...] = self.acc
                self.n = 0
                res = self.result
                self.finite = math.isfinite(  # False for NaN and inf
                    res.dot(self.ones) if self.ones is not None else float(_sum(res, None)))
        return self.valid
