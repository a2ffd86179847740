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

Metadata that costs nothing per tick: ``unit`` and ``frame`` (documentation, plots, and
checked between a declared read and the value it reads, :mod:`framework.reads`) and ``fields``,
names (with units) of the components of the last axis. Code indexes fields through
:class:`Fields` constants (plain ints, resolved when the module loads); recordings name the
series ``value/field [unit]`` (:func:`component_names`). :class:`ReadSpec` adds ``optional`` for
declared reads.

:class:`ReadOnlyValues` is the read-only mapping the introspection snapshots expose: it reads
through to the live dict, arrays come back as non-writeable views; creating it costs nothing
per tick.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from framework.errors import invalid

DType = Literal["float", "int", "bool"]
#: a value is copied and arbitrated every tick: the largest real one (a camera's object table)
#: has tens of elements, so a shape beyond this is a typo that would allocate gigabytes
MAX_ELEMENTS = 100_000
MAX_DIMS = 4
_NP = {"float": np.float64, "int": np.int64, "bool": np.bool_}
_PY = {"float": float, "int": int, "bool": bool}


class ValueSpec(BaseModel):
    """Declaration of one sensor or actuator value (also a YAML mapping, keys as below)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    shape: tuple[int, ...] = Field(default=(), description="array shape; [] for a scalar")
    dtype: DType = Field(default="float", description="element type")
    initial: Any = Field(default=None, description="value before the first write (default 0)")
    unit: str = Field(default="", description="SI unit, for documentation and plots")
    frame: str = Field(default="", description="coordinate frame of a vector value, e.g. robot")
    fields: dict[str, str] | None = Field(
        default=None,
        description="names of the components of the last axis, each with its unit "
        "({name: unit}, or a list of names)",
    )
    doc: str = Field(default="", description="one-line description")

    @field_validator("shape")
    @classmethod
    def _shape_ok(cls, v: tuple[int, ...]) -> tuple[int, ...]:
        if any(d < 1 for d in v):
            raise ValueError("every dimension must be >= 1")
        if len(v) > MAX_DIMS or math.prod(v) > MAX_ELEMENTS:
            raise invalid(f"at most {MAX_DIMS} dimensions and {MAX_ELEMENTS:,} elements",
                          f"shape {list(v)}")
        return v

    @field_validator("fields", mode="before")
    @classmethod
    def _fields_list(cls, v: Any) -> Any:
        if isinstance(v, (list, tuple)):  # a list of names: components without units
            return {str(n): "" for n in v}
        return v

    @model_validator(mode="after")
    def _fields_fit(self) -> ValueSpec:
        f = self.fields
        if f is not None:
            if not self.shape:
                raise invalid("no `fields` on a scalar (fields name the last axis)",
                              f"fields {list(f)}", key="fields")
            if len(f) != self.shape[-1]:
                raise invalid(
                    f"one field per component of the last axis ({self.shape[-1]})",
                    f"{len(f)} fields {list(f)}", key="fields")
        return self

    def __hash__(self) -> int:  # ``fields`` is a dict: hash it as its items
        return hash(
            (type(self), self.shape, self.dtype, self.unit, self.frame, self.doc,
             tuple(self.fields.items()) if self.fields else None, repr(self.initial))
        )

    def field_index(self, name: str) -> int:
        """Index of the named component of the last axis (KeyError if there is none)."""
        if self.fields is None or name not in self.fields:
            raise KeyError(name)
        return list(self.fields).index(name)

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
    execution order. Nobody writing keeps the previous value (``hold=True``, the default) or,
    with ``hold=False``, returns the actuator to its ``initial`` value: a safe value for a
    command that must not outlive the behavior that wrote it.

    ``per_child``: the value is stacked over the agent's children that read it (one row per
    child whose kind or behaviors declare ``name`` in ``config_reads``, in YAML order: shape
    ``(n_readers, *shape)``); each of them sees its own row as ``self.config[name]``, the
    parent finds a child's row with :meth:`framework.agent.Agent.slot_index`. This is how a
    body part hands each joint its target.
    """

    arbitration: Arbitration | None = Field(default=None, description="weighted | priority")
    per_child: bool = Field(
        default=False, description="one row per child agent that reads it (config_reads)"
    )
    hold: bool = Field(
        default=True,
        description="true: a tick nobody writes keeps the last value; false: it returns to "
        "`initial` (a safe value)",
    )

    def resolved_arbitration(self) -> Arbitration:
        if self.arbitration is not None:
            return self.arbitration
        return "weighted" if self.dtype == "float" else "priority"


class ReadSpec(ValueSpec):
    """A declared read (``config_reads`` / ``sensor_reads``) that may be ``optional``.

    A required read (a plain :class:`ValueSpec`, or ``optional=False``) that the layer does not
    provide is a load error; an optional one may be absent: the code tests presence once in
    ``setup`` (``if "joint_relax" in self.config``) and must not read it otherwise. Present, it
    is checked like a required read."""

    optional: bool = Field(default=False, description="the value may be absent")


# Short aliases for kind declarations: ``sensors = {"pos_rad": Sensor(unit="rad")}``.
Sensor = ValueSpec
Actuator = ActuatorSpec
Read = ReadSpec


class Fields:
    """Named components of a vector value, for code: one declaration, zero-cost indexing.

    ``BALL = Fields(seen="1", angle_rad="rad", distance_m="m")`` (keyword order = component
    order); ``BALL.distance_m == 2`` is a plain int, so ``b[BALL.distance_m]`` costs what
    ``b[2]`` costs. ``BALL.spec(...)``, ``BALL.actuator(...)`` and ``BALL.read(...)`` declare a
    value of shape ``(len(BALL),)`` carrying these fields (extra keywords go to the spec)."""

    def __init__(self, **units: str):
        object.__setattr__(self, "_units", dict(units))
        object.__setattr__(self, "_index", {n: i for i, n in enumerate(units)})
        for i, n in enumerate(units):  # plain instance attributes: a read is a dict lookup
            if n.startswith("_") or hasattr(type(self), n):
                raise ValueError(f"field name {n!r} is reserved (Fields' own attributes)")
            object.__setattr__(self, n, i)

    def __getattr__(self, name: str) -> int:  # only for names that are not fields
        raise AttributeError(f"no field {name!r} (fields: {', '.join(self._index)})")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Fields is immutable")

    def __len__(self) -> int:
        return len(self._units)

    def __repr__(self) -> str:
        return "Fields(" + ", ".join(f"{n}={u!r}" for n, u in self._units.items()) + ")"

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._units)

    @property
    def units(self) -> tuple[str, ...]:
        return tuple(self._units.values())

    def _kw(self, kw: dict[str, Any]) -> dict[str, Any]:
        return {"shape": (len(self),), "fields": dict(self._units), **kw}

    def spec(self, **kw: Any) -> ValueSpec:
        """A :class:`ValueSpec` of shape ``(n,)`` with these fields (``doc=``, ``initial=``...)."""
        return ValueSpec(**self._kw(kw))

    def actuator(self, **kw: Any) -> ActuatorSpec:
        """An :class:`ActuatorSpec` of shape ``(n,)`` with these fields."""
        return ActuatorSpec(**self._kw(kw))

    def read(self, **kw: Any) -> ReadSpec:
        """A :class:`ReadSpec` (``config_reads``/``sensor_reads``) with these fields."""
        return ReadSpec(**self._kw(kw))


def component_names(name: str, spec: ValueSpec | None, shape: tuple[int, ...]) -> tuple[str, ...]:
    """Series names of a value's scalar components, row-major: ``name[i,j]``; where ``spec``
    names fields, the last index is the field with its unit: ``ball/distance_m [m]``."""
    if not shape:
        return (name,)
    fields = spec.fields if spec is not None else None
    if fields is None or len(fields) != shape[-1]:
        return tuple(f"{name}[{','.join(map(str, i))}]" for i in np.ndindex(*shape))
    labels = [f"{f} [{u}]" if u else f for f, u in fields.items()]
    if len(shape) == 1:
        return tuple(f"{name}/{lab}" for lab in labels)
    return tuple(
        f"{name}[{','.join(map(str, i))}]/{lab}" for i in np.ndindex(*shape[:-1]) for lab in labels
    )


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
