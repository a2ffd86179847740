"""Actuator ports: collect a tick's writes and arbitrate them.

Each actuator of a layer that at least one behavior may write gets a port. ``write(value,
activation, priority)`` is called from ``Behavior.write`` during ``execute``; after all executes
the layer calls ``resolve()``, which stores the arbitrated value into the layer's actuator dict
and clears the port. A port nobody wrote leaves the value unchanged (an actuator keeps its last
value), unless the actuator is declared ``hold: false``: then it returns to its ``initial``
(safe) value. That variant is a subclass chosen at build time, so held actuators pay nothing.

Writes made with activation 0 (from ``on_deactivate``) weigh nothing in a weighted mean; if
every write of a tick has weight 0, the first one is taken.

Non-finite writes. ``write`` returns False, and stores nothing, when a float value (or any
element of a float array) is NaN or infinite: that write takes no part in the tick's
arbitration, so an actuator nobody else wrote keeps its previous value and one bad behavior
cannot poison what the layers below receive. The behavior logs it (one warning per behavior and
actuator until it writes finite values again, :meth:`framework.behavior.Behavior.write`). The
check is one sum over the written value (NaN or inf anywhere makes it non-finite; a finite sum
that overflows to inf, |values| ~ 1e308, counts as non-finite too); for an array actuator
the sum is a dot product with ones over a flat view of the staging buffer (a stacked actuator
the same as a vector), which costs half of ``np.add.reduce`` on a few elements.
Integer and boolean actuators need no check.

Exactness: a single write is stored as written (no ``a * v / a`` rounding), so a layer with one
writer per actuator passes values through bit for bit. The hot path allocates nothing: scalars
are accumulated as Python floats, arrays in preallocated buffers.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from framework.values import ActuatorSpec

_sum = np.add.reduce  # ufunc reduce: no Python wrapper, works on lists and arrays alike


def _check_shape(port: WeightedArrayPort | PriorityArrayPort, value: Any) -> None:
    """Refuse a write whose shape is not the actuator's: numpy would broadcast a scalar (or a
    (1,) array) into every element, a silent walk command [v, v, v] from a behavior that meant
    one number. Stacked storage (a per-child actuator, an agent group's member rows) also takes
    one row, meant for every child or member (``row``). The ports call it only for a value
    whose ``shape`` is not the actuator's (a row, a list, a wrong shape): the usual ndarray
    write costs one attribute read and a tuple compare in the port itself, no call."""
    shape = port.target.shape
    got = getattr(value, "shape", None)
    if got is None:
        got = np.shape(value)
    if got == shape or (port.row is not None and got == port.row):
        return
    rows = f" or one row of shape {port.row}" if port.row is not None else ""
    raise ValueError(f"actuator {port.label!r} takes a value of shape {shape}{rows}, "
                     f"not {got} (no broadcasting)")


class WeightedScalarPort:
    """Activation-weighted mean of scalar writes."""

    __slots__ = ("first", "n", "name", "sw", "swv", "values")

    def __init__(self, values: dict[str, Any], name: str):
        self.values, self.name = values, name
        self.n, self.sw, self.swv, self.first = 0, 0.0, 0.0, 0.0

    def write(self, value: Any, a: float, priority: int) -> bool:
        v = float(value)
        if v - v != 0.0:  # NaN or inf
            return False
        if self.n == 0:
            self.first, self.sw, self.swv = v, a, a * v
        else:
            self.sw += a
            self.swv += a * v
        self.n += 1
        return True

    def resolve(self) -> None:
        n = self.n
        if n:
            # all writers at activation 0 (writes from on_deactivate): the first write
            self.values[self.name] = self.first if n == 1 or self.sw <= 0.0 else self.swv / self.sw
            self.n = 0


class WeightedArrayPort:
    """Activation-weighted mean of array writes (preallocated buffers)."""

    __slots__ = ("a0", "acc", "first", "first_flat", "label", "n", "ones", "row", "shape", "sw",
                 "target", "tmp", "tmp_flat")

    def __init__(self, target: np.ndarray, label: str = "?", row: tuple[int, ...] | None = None):
        self.target, self.label, self.row = target, label, row
        self.shape = target.shape  # ndarray.shape builds a new tuple at every read
        # C order whatever the target's layout, so that the flat views below are views
        self.first = np.zeros(target.shape, target.dtype)
        self.acc = np.zeros_like(target)
        self.tmp = np.zeros(target.shape, target.dtype)
        self.n, self.sw, self.a0 = 0, 0.0, 0.0
        # flat views of the staging buffers, so that a stacked (per-child) actuator's check is
        # the same dot product as a vector's: 0.64 us -> 0.29 us for a (2, 6) leg_command
        # (CPU time, one process, np.add.reduce against the dot product); with the shape
        # check inline, a leg_command write and its resolve 1.23 us -> 0.77 us, a walk
        # command's 0.78 us -> 0.70 us (CPU time, one process, before / after)
        self.first_flat, self.tmp_flat = self.first.reshape(-1), self.tmp.reshape(-1)
        self.ones = np.ones(target.size)

    def _finite(self, buf: np.ndarray) -> bool:
        # a Python float / math.isfinite: inf - inf warns nothing
        return math.isfinite(buf.dot(self.ones))

    def write(self, value: Any, a: float, priority: int) -> bool:
        if getattr(value, "shape", None) != self.shape:
            _check_shape(self, value)
        if self.n == 0:  # the tick's first write: `first` holds nothing yet, no staging copy
            self.first[...] = value
            if not math.isfinite(self.first_flat.dot(self.ones)):
                return False
            self.a0 = self.sw = a
            self.n = 1
            return True
        tmp = self.tmp
        tmp[...] = value  # into the buffer first: a rejected write must leave `first` intact
        if not self._finite(self.tmp_flat):
            return False
        if self.n == 1:
            np.multiply(self.first, self.a0, out=self.acc)
        tmp *= a
        self.acc += tmp
        self.sw += a
        self.n += 1
        return True

    def resolve(self) -> None:
        n = self.n
        if n:
            if n == 1 or self.sw <= 0.0:
                self.target[...] = self.first
            else:
                np.divide(self.acc, self.sw, out=self.target)
            self.n = 0


class PriorityScalarPort:
    """Highest activation wins; ties by higher declared priority, then earlier writer."""

    __slots__ = ("best", "best_a", "best_p", "kind", "n", "name", "values")

    def __init__(self, values: dict[str, Any], name: str):
        self.values, self.name = values, name
        self.kind = type(values[name])
        self.n, self.best, self.best_a, self.best_p = 0, None, -1.0, 0

    def write(self, value: Any, a: float, priority: int) -> bool:
        if self.kind is float:
            v = float(value)
            if v - v != 0.0:
                return False
        if self.n == 0 or a > self.best_a or (a == self.best_a and priority > self.best_p):
            self.best, self.best_a, self.best_p = value, a, priority
        self.n += 1
        return True

    def resolve(self) -> None:
        if self.n:
            self.values[self.name] = self.kind(self.best)
            self.n = 0


class PriorityArrayPort:
    """Priority arbitration for array actuators (the winning write is copied)."""

    __slots__ = ("best", "best_a", "best_p", "check", "label", "n", "row", "shape", "target")

    def __init__(self, target: np.ndarray, label: str = "?", row: tuple[int, ...] | None = None):
        self.target, self.label, self.row = target, label, row
        self.shape = target.shape
        self.best = np.zeros_like(target)
        self.check = target.dtype.kind == "f"
        self.n, self.best_a, self.best_p = 0, -1.0, 0

    def write(self, value: Any, a: float, priority: int) -> bool:
        if getattr(value, "shape", None) != self.shape:
            _check_shape(self, value)
        if self.check:
            total = float(_sum(value, None))
            if total - total != 0.0:
                return False
        if self.n == 0 or a > self.best_a or (a == self.best_a and priority > self.best_p):
            self.best[...] = value
            self.best_a, self.best_p = a, priority
        self.n += 1
        return True

    def resolve(self) -> None:
        if self.n:
            self.target[...] = self.best
            self.n = 0


class _ReleaseWeightedScalar(WeightedScalarPort):
    __slots__ = ("safe",)

    def resolve(self) -> None:
        if self.n:
            WeightedScalarPort.resolve(self)
        else:
            self.values[self.name] = self.safe


class _ReleasePriorityScalar(PriorityScalarPort):
    __slots__ = ("safe",)

    def resolve(self) -> None:
        if self.n:
            PriorityScalarPort.resolve(self)
        else:
            self.values[self.name] = self.safe


class _ReleaseWeightedArray(WeightedArrayPort):
    __slots__ = ("safe",)

    def resolve(self) -> None:
        if self.n:
            WeightedArrayPort.resolve(self)
        else:
            self.target[...] = self.safe


class _ReleasePriorityArray(PriorityArrayPort):
    __slots__ = ("safe",)

    def resolve(self) -> None:
        if self.n:
            PriorityArrayPort.resolve(self)
        else:
            self.target[...] = self.safe


def make_port(values: dict[str, Any], name: str, spec: ActuatorSpec) -> Any:
    """The port for one actuator of a layer (storage ``values[name]`` already allocated)."""
    cur = values[name]
    weighted = spec.resolved_arbitration() == "weighted"
    hold = spec.hold
    port: Any
    if isinstance(cur, np.ndarray):
        # stacked storage (a per-child actuator, a group's member rows) also takes one row,
        # the value for every child or member
        row = spec.shape if cur.shape != spec.shape else None
        if hold:
            return (WeightedArrayPort if weighted else PriorityArrayPort)(cur, name, row)
        port = (_ReleaseWeightedArray if weighted else _ReleasePriorityArray)(cur, name, row)
        port.safe = cur.copy()  # the initial value, allocated before any write
        return port
    if hold:
        return WeightedScalarPort(values, name) if weighted else PriorityScalarPort(values, name)
    cls = _ReleaseWeightedScalar if weighted else _ReleasePriorityScalar
    port = cls(values, name)
    port.safe = cur
    return port
