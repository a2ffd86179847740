"""Typed, named values: the sensors and actuators of a layer.

A value is declared by a :class:`ValueSpec` (shape, dtype, initial value, unit). Storage is a
plain ``dict`` per layer, chosen for the hot path: a behavior reads ``self.sensors["x"]`` with
one dict lookup. Scalars are stored as Python ``float``/``int``/``bool`` (replaced on write,
cheap arithmetic in behaviors); arrays are preallocated ``float64``/``int64``/``bool`` numpy
arrays that are **updated in place** (``arr[...] = v``) and never replaced, so views handed out
at build time (snapshots, a child's view of a parent's per-child actuator, a group member's row)
stay valid for the whole run.

In an :class:`framework.agent.AgentGroup` every value is stacked over the members: shape
``(n_members, *spec.shape)``, always an array.

:class:`ReadOnlyValues` is the read-only mapping the introspection snapshots expose: it reads
through to the live dict, arrays come back as non-writeable views; creating it costs nothing
per tick.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

DType = Literal["float", "int", "bool"]
_NP = {"float": np.float64, "int": np.int64, "bool": np.bool_}
_PY = {"float": float, "int": int, "bool": bool}


class ValueSpec(BaseModel):
    """Declaration of one sensor or actuator value (also a YAML mapping, keys as below)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    shape: tuple[int, ...] = Field(default=(), description="array shape; [] for a scalar")
    dtype: DType = Field(default="float", description="element type")
    initial: Any = Field(default=None, description="value before the first write (default 0)")
    unit: str = Field(default="", description="SI unit, for documentation and plots")
    doc: str = Field(default="", description="one-line description")

    @field_validator("shape")
    @classmethod
    def _shape_ok(cls, v: tuple[int, ...]) -> tuple[int, ...]:
        if any(d < 1 for d in v):
            raise ValueError("every dimension must be >= 1")
        return v

    def allocate(self, batch: int | None = None) -> Any:
        """Initial storage: a Python scalar, or an array (stacked if ``batch`` is given)."""
        init = 0 if self.initial is None else self.initial
        if batch is None and not self.shape:
            return _PY[self.dtype](init)
        shape = ((batch,) if batch is not None else ()) + self.shape
        arr = np.zeros(shape, dtype=_NP[self.dtype])
        arr[...] = np.asarray(init, dtype=_NP[self.dtype])
        return arr

    @property
    def np_dtype(self) -> Any:
        return _NP[self.dtype]


Arbitration = Literal["weighted", "priority"]


class ActuatorSpec(ValueSpec):
    """An actuator: a value written by behaviors and combined by ``arbitration``.

    ``weighted`` (default for float): the activation-weighted mean of this tick's writes.
    ``priority`` (default for int/bool): the write of the behavior with the highest activation;
    ties go to the higher declared behavior ``priority``, then to the earlier behavior in
    execution order. Nobody writing keeps the previous value.

    ``per_child``: the value is stacked over the agent's children (shape
    ``(n_children, *shape)``, children in YAML order); each child sees its own row as
    ``self.config[name]``. This is how a body part hands each joint its target.
    """

    arbitration: Arbitration | None = Field(default=None, description="weighted | priority")
    per_child: bool = Field(default=False, description="one row per child agent")

    def resolved_arbitration(self) -> Arbitration:
        if self.arbitration is not None:
            return self.arbitration
        return "weighted" if self.dtype == "float" else "priority"


# Short aliases for kind declarations: ``sensors = {"pos_rad": Sensor(unit="rad")}``.
Sensor = ValueSpec
Actuator = ActuatorSpec


class ReadOnlyValues(Mapping[str, Any]):
    """Read-only live mapping over a layer's value dict; arrays are returned non-writeable."""

    __slots__ = ("_live", "_ro")

    def __init__(self, live: dict[str, Any]):
        self._live = live
        self._ro: dict[str, np.ndarray] = {}
        for k, v in live.items():
            if isinstance(v, np.ndarray):
                view = v.view()
                view.flags.writeable = False
                self._ro[k] = view

    def __getitem__(self, key: str) -> Any:
        v = self._ro.get(key)
        return v if v is not None else self._live[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._live)

    def __len__(self) -> int:
        return len(self._live)

    def __repr__(self) -> str:
        return f"ReadOnlyValues({dict(self.items())!r})"

    def copy(self) -> dict[str, Any]:
        """A detached copy (arrays copied) to keep beyond the current tick."""
        return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in self._live.items()}


def store(values: dict[str, Any], name: str, value: Any) -> None:
    """Write ``value`` into ``values[name]`` honouring the storage rule (arrays in place)."""
    cur = values[name]
    if isinstance(cur, np.ndarray):
        cur[...] = value
    else:
        values[name] = type(cur)(value)
