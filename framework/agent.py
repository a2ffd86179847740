"""Agents: the nodes of the control hierarchy, each owning one layer.

An agent kind is a class registered with ``@register_agent_kind(name)``. It declares default
sensors and actuators (``sensors``/``actuators`` class dicts of :class:`ValueSpec`), typed
``Params`` validated from YAML, and two optional hooks around its layer:

``sense()``
    sense phase, first thing of every tick: fill the kind's own sensors, e.g. from
    ``self.frame`` (the backend's :class:`SensorFrame`) or from children's values.
``actuate()``
    act phase, last thing of every tick, after arbitration: the kinematic interface, e.g. a leg
    turns its leg-interface actuators into its joints' per-child targets, a joint group writes
    ``self.backend.write_joint_targets``.
``setup()``
    once, after the composition is built and the backend reset, before t = 0.

A YAML composition adds sensors, actuators and behaviors to any agent; kinds provide defaults.

Batching. A kind that subclasses :class:`AgentGroup` is written for many members at once: every
value of the group is stacked over its members (shape ``(n, *spec.shape)``), and ``sense`` /
``actuate`` / behaviors run once per group tick on whole arrays (e.g. all 19 joints in one numpy
call). All YAML agents of such a kind with equal period and depth form one group, members in
depth-first YAML order. Each member stays addressable as an agent (:class:`Member`: name,
parent, params, row views of the group's values) so the architecture stays visible; the
group's ``config`` gathers, per member, the parent's actuators named in ``config_reads``
(zero-copy when a parent's per-child actuator maps onto contiguous members).

Declared reads. A kind (and a behavior, :mod:`framework.behavior`) declares what it reads:
``config_reads`` (the parent's actuators, held, ``self.config[name]``) and ``sensor_reads``
(its own layer's sensors: the kind's defaults or YAML-declared aggregated/function sensors,
which is how children's values reach a layer). Each is a :class:`ValueSpec` (shape, dtype,
unit, frame, fields) or a :class:`framework.values.ReadSpec` with ``optional=True``. The
builder resolves every declared read once at build time (``jupp check`` too) and reports a
missing or mismatched one as a ConfigError at the YAML declaration of the reader; nothing is
checked per tick. ``per_child`` actuators of a parent have rows only for the children that
read them; :meth:`Agent.slot_index` / :meth:`Agent.slots` give a parent its children's rows.

Time. ``self.t`` is the float time of the tick; ``parent_tick`` is the exact index of the
parent's latest tick at this instant (from the scheduler's integer units, no float rounding),
``parent_ticked`` whether the parent ticked since this agent's previous tick (a new config).

Backend. What a kind needs beyond the :class:`framework.backend.Backend` contract it names in
``requires_capabilities``; the builder checks the backend's ``capabilities`` at build.

World level. A kind with ``world_level = True`` acts on the world, not on a robot (a demo's
referee placing the ball and pushing robots, a game controller): its agents are declared under
the composition's top-level ``world_agents:`` and run in a runtime of their own on a world-level
backend (no joints), beside the robots' runtimes. Validation keeps the two apart: a world-level
kind inside a robot's tree, or a robot kind under ``world_agents:``, is a ConfigError at its
``kind:`` line. The flag is what makes the difference, so a plugin's game controller needs no
framework change.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from fractions import Fraction
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from framework.params import Params
from framework.values import ActuatorSpec, ValueSpec

_NO_SLOTS: dict[str, int] = {}

if TYPE_CHECKING:
    from framework.backend import Backend, SensorFrame
    from framework.layer import Layer
    from framework.runtime import Runtime


class AgentParams(Params):
    """Base of an agent kind's ``Params``: unknown keys are errors, and NaN/inf are rejected
    (``psi: .nan`` is a load error with its line, not a fault at run time); a model that needs
    an infinite value sets ``model_config = ConfigDict(extra="forbid", allow_inf_nan=True)``."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Agent:
    """One agent of the hierarchy (non-batched). Subclass and register to define a kind."""

    Params: ClassVar[type[BaseModel]] = AgentParams
    #: default sensors every agent of this kind has (filled by ``sense()``)
    sensors_spec: ClassVar[dict[str, ValueSpec]] = {}
    #: default actuators every agent of this kind has
    actuators_spec: ClassVar[dict[str, ActuatorSpec]] = {}
    #: parent actuators this kind reads as ``self.config[name]`` (checked at build)
    config_reads: ClassVar[dict[str, ValueSpec]] = {}
    #: sensors of its own layer this kind reads (defaults or YAML-declared; checked at build)
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {}
    #: optional backend capabilities this kind uses (checked against ``Backend.capabilities``)
    requires_capabilities: ClassVar[tuple[str, ...]] = ()
    #: True for kinds that act on the world (declared under ``world_agents:``, see above)
    world_level: ClassVar[bool] = False
    kind_name: ClassVar[str] = ""

    # ---- set by the framework at build (read-only for subclasses) ----
    name: str
    parent: Agent | None
    children: list[Agent]
    params: Any
    period_s: Fraction
    dt: float
    t: float
    sensors: dict[str, Any]
    actuators: dict[str, Any]
    config: Mapping[str, Any]
    layer: Layer
    runtime: Runtime
    backend: Backend
    frame: SensorFrame
    depth: int
    #: specs of this agent's layer values as built (kind defaults + YAML), by name
    sensor_specs: dict[str, ValueSpec]
    actuator_specs: dict[str, ActuatorSpec]
    #: this agent's and its parent's period in scheduler units (parent: None for a root)
    period_units: int = 0
    parent_period_units: int | None = None

    def __init__(self) -> None:
        self.t = 0.0
        self._slots: dict[str, dict[str, int]] = {}

    # ---- hooks ----
    def setup(self) -> None:
        """Once after build and backend reset, before t = 0."""

    def sense(self) -> None:
        """Sense phase, first step of every tick: fill the kind's own sensors."""

    def actuate(self) -> None:
        """Act phase, last step of every tick (after arbitration): kinematic interface."""

    # ---- per-child rows ----
    def slots(self, actuator: str) -> dict[str, int]:
        """Child name -> row of the per-child ``actuator`` (only children that read it, in
        YAML order); empty for an actuator that is not per-child."""
        return self._slots.get(actuator, _NO_SLOTS)

    def slot_index(self, actuator: str, child_name: str) -> int:
        """Row of ``child_name`` in the per-child ``actuator`` (KeyError names who has one)."""
        rows = self._slots.get(actuator, _NO_SLOTS)
        try:
            return rows[child_name]
        except KeyError:
            raise KeyError(
                f"agent {self.name!r} has no row for child {child_name!r} in {actuator!r} "
                f"(rows: {', '.join(rows) or 'none; not a per-child actuator'})"
            ) from None

    # ---- exact time ----
    @property
    def tick_units(self) -> int:
        """The current instant in the scheduler's integer units (exact)."""
        return self.runtime.scheduler.tick

    @property
    def parent_tick(self) -> int:
        """Index k of the parent's latest tick (at k * parent period) at this instant, exact."""
        return self.runtime.scheduler.tick // self.parent_period_units  # type: ignore[operator]

    @property
    def parent_ticked(self) -> bool:
        """True when the parent ticked since this agent's previous tick, i.e. in
        ``(t - dt, t]`` (always at t = 0): its config holds values new to this tick."""
        u, p = self.runtime.scheduler.tick, self.parent_period_units
        return u == 0 or u // p != (u - self.period_units) // p  # type: ignore[operator]

    # ---- services ----
    def log(self, level: str, text: str, source: str | None = None) -> None:
        """Append to the runtime's text event log at the current simulated time."""
        self.runtime.events.add(self.t, level, source or self.name, text)

    @property
    def path(self) -> str:
        """``robot/leg_left/l_knee``: the agent's place in the tree."""
        parts = []
        a: Agent | None = self
        while a is not None:
            parts.append(a.name)
            a = a.parent
        return "/".join(reversed(parts))

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} kind={self.kind_name}>"


class RowValues(Mapping[str, Any]):
    """A member's view of its group's stacked values: row ``i`` of each array."""

    __slots__ = ("_i", "_scalar", "_stack")

    def __init__(self, stack: dict[str, np.ndarray], i: int, specs: Mapping[str, ValueSpec]):
        self._stack, self._i = stack, i
        self._scalar = {k: not specs[k].shape for k in stack if k in specs}

    def __getitem__(self, key: str) -> Any:
        row = self._stack[key][self._i]
        return row.item() if self._scalar.get(key, False) else row

    def __iter__(self) -> Iterator[str]:
        return iter(self._stack)

    def __len__(self) -> int:
        return len(self._stack)


class Member(Agent):
    """One member of an :class:`AgentGroup`: an agent in the tree whose layer is the group's.

    ``sensors``/``actuators``/``config`` are row views of the group's stacked values.
    """

    def __init__(self, group: AgentGroup, index: int):
        super().__init__()
        self.group = group
        self.index = index

    @property
    def t(self) -> float:  # type: ignore[override]
        return self.group.t

    @t.setter
    def t(self, value: float) -> None:  # members share the group's clock
        pass

    @property
    def kind_name(self) -> str:  # type: ignore[override]
        return self.group.kind_name

    def __repr__(self) -> str:
        return f"<Member {self.name!r} of group {self.group.name!r}[{self.index}]>"


class AgentGroup(Agent):
    """A batched agent kind: one instance ticks all members in one call.

    Subclass like :class:`Agent`; ``Params`` validates each member's YAML ``params`` and
    ``member_params`` holds them in member order. ``config_reads`` (of the kind and of the
    group layer's behaviors) names the parent actuators the group reads, per member:
    ``self.config[name]`` is stacked ``(n, *shape)``; a parent actuator declared ``per_child``
    gives each member its own row, any other is broadcast. An optional read is in
    ``self.config`` when at least one member's parent has it; members whose parent lacks it
    read the read's ``initial`` value.

    ``parent_period_units`` is the members' common parent period (None when they differ or a
    member is a root); ``member_parent_period_units`` has it per member (0 for a root), so
    ``tick_units // member_parent_period_units`` is each member's parent tick index.
    """

    members: list[Member]
    member_names: tuple[str, ...]
    member_params: list[Any]
    member_parent_period_units: np.ndarray
    n: int
