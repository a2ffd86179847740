"""Sensor functions: a layer's sensor computed from other sensors of the same layer.

``function: NAME`` with ``inputs: [a, b]`` calls the registered function
(``@register_sensor_function``) as ``fn(a, b)`` (or ``fn(a, b, params=P)`` when it declared a
params model) in the layer's sense phase, after the aggregated sensors and in dependency order
of the function sensors (a cycle is a load-time error). The closure that runs per tick is
specialised at build time for the number of inputs and the storage; a non-finite result is held
and logged like an aggregated sensor's (:mod:`framework.sensors`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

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
        if params is not None:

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
