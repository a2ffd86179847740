"""Sensor functions: a layer's sensor computed from other sensors of the same layer.

``function: NAME`` with ``inputs: [a, b]`` calls the registered function
(``@register_sensor_function``) as ``fn(a, b)`` (or ``fn(a, b, params=P)`` when it declared a
params model) in the layer's sense phase, after the aggregated sensors and in dependency order
of the function sensors (a cycle is a load-time error). The closure that runs per tick is
specialised at build time for the number of inputs and the storage; a non-finite result is held
and logged like an aggregated sensor's (:mod:`framework.sensors`).

A function may carry a ``bind(input_specs, params, composition) -> params`` hook
(``register_sensor_function(name, params=Model, bind=fn)``): the builder calls it once with the
inputs' value specs and the composition, so what depends on them (a field name -> an index, a
default taken from a section) is resolved at build time, and a bad name is a :class:`BindError`
reported at its YAML line, not a fault per tick. ``output=ValueSpec(...)`` declares the result's
spec when it is fixed (the YAML then needs no shape/unit/fields; stated ones must agree).
Aggregators have the same two: ``Aggregator.output`` and the classmethod ``Aggregator.bind``.

Built-in: ``field`` picks one named component of its input (``{function: field, inputs: [ball],
params: {name: distance_m}}``, the input's spec declaring ``fields``); the result has the
input's shape without its last axis (a scalar for a vector input).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from pydantic import ConfigDict, Field

from framework.errors import closest
from framework.params import Params
from framework.registry import register_sensor_function
from framework.values import ValueSpec

_sum = np.add.reduce  # one sum tells whether any element is NaN or infinite


class FunctionSensor:
    """``function: NAME``: a value computed from sensors of the same layer.

    ``bind_update()`` returns a closure specialised for the number of inputs, params and the
    storage kind, so a tick runs one call of the user function plus one store. A non-finite
    result is held and logged like an aggregated sensor's."""

    def __init__(
        self,
        values: dict[str, Any],
        name: str,
        fn: Callable[..., Any],
        inputs: list[str],
        params: Any,
        log: Callable[[str], None] | None = None,
    ):
        self.values, self.name, self.fn, self.inputs, self.params = values, name, fn, inputs, params
        self.log = log or (lambda text: None)
        self._bad = False

    def update(self) -> None:
        self.bind_update()()

    def bind_update(self) -> Callable[[], None]:
        v, name, fn, inputs, params = self.values, self.name, self.fn, self.inputs, self.params
        cur = v[name]
        if fn is field and isinstance(params, _FieldIndex) and params.vector:
            (i0,) = inputs
            index = params.index

            # the built-in `field` of a vector, without its call: 0.52 us -> 0.16 us per
            # sensor and tick (CPU time, one process, before / after)
            def compute() -> Any:
                return v[i0].item(index)
        elif params is not None and len(inputs) == 1:
            (i0,) = inputs  # no argument list to build

            def compute() -> Any:
                return fn(v[i0], params=params)
        elif params is not None:

            def compute() -> Any:
                return fn(*[v[i] for i in inputs], params=params)
        elif len(inputs) == 1:
            (i0,) = inputs

            def compute() -> Any:
                return fn(v[i0])
        elif len(inputs) == 2:
            i0, i1 = inputs

            def compute() -> Any:
                return fn(v[i0], v[i1])
        else:

            def compute() -> Any:
                return fn(*[v[i] for i in inputs])

        if isinstance(cur, np.ndarray):
            check = cur.dtype.kind == "f"

            def update() -> None:
                out = compute()
                if check:
                    total = float(_sum(out, None)) if isinstance(out, np.ndarray) else out
                    if total - total != 0.0:
                        self._nonfinite(out)
                        return
                cur[...] = out
                if self._bad:
                    self._recovered()
        else:
            kind = type(cur)

            def update() -> None:
                out = compute()
                if type(out) is not kind:
                    out = kind(out)
                if kind is float and out - out != 0.0:
                    self._nonfinite(out)
                    return
                v[name] = out
                if self._bad:
                    self._recovered()

        return update

    def _recovered(self) -> None:
        self._bad = False
        self.log(f"sensor {self.name!r} finite again")

    def _nonfinite(self, out: Any) -> None:
        if not self._bad:
            self._bad = True
            self.log(
                f"sensor {self.name!r} = {self.fn.__name__}(...) is non-finite "
                f"({out!r}); holding {self.values[self.name]!r}"
            )


class BindError(Exception):
    """A sensor function's ``bind`` hook refuses its inputs or params (reported with a line)."""

    def __init__(
        self, key: tuple[str, ...], expected: str, found: str, suggestion: str | None = None
    ):
        super().__init__(f"expected {expected}, found {found}")
        self.key, self.expected, self.found, self.suggestion = key, expected, found, suggestion


class FieldParams(Params):
    """``field``: the name of the component to pick (one of the input's ``fields``)."""

    model_config = ConfigDict(extra="forbid")
    name: str = Field(description="the component to pick (one of the input's fields)")


class _FieldIndex:
    __slots__ = ("index", "vector")

    def __init__(self, index: int, vector: bool):
        self.index, self.vector = index, vector


def _bind_field(specs: list[ValueSpec], params: FieldParams, composition: Any) -> _FieldIndex:
    if len(specs) != 1:
        raise BindError(("name",), "exactly one input for `field`", f"{len(specs)} inputs")
    spec = specs[0]
    names = list(spec.fields or ())
    if params.name not in names:
        raise BindError(
            ("name",),
            "a field of the input (" + (", ".join(names) or "it declares no `fields`") + ")",
            repr(params.name),
            closest(params.name, names),
        )
    return _FieldIndex(names.index(params.name), len(spec.shape) == 1)


def field(v: Any, params: _FieldIndex) -> Any:
    """One named component of the input's last axis (index resolved at build time)."""
    if params.vector:
        return v.item(params.index)
    return v[..., params.index]


field.bind = _bind_field  # type: ignore[attr-defined]
register_sensor_function("field", params=FieldParams)(field)
