"""The behavior base class: activation dynamics and target dynamics of one layer.

A behavior lives in one agent's layer. Every tick of that agent (act phase, see
:mod:`framework.layer`) the framework asks it for its ``activation()`` in [0, 1], applies
hysteresis and the inhibitions declared in YAML, keeps a running non-interruptible behavior
active, fires ``on_activate``/``on_deactivate`` on edges and calls ``execute()`` while the final
activation is > 0. ``execute`` writes actuators with ``self.write(name, value)``; the layer then
arbitrates all writes of the tick per actuator (:mod:`framework.actuators`).

Lifecycle, and when each hook runs:

``setup()``
    once, after the whole composition is built and the backend reset, before t = 0.
``activation() -> float``
    every tick of the agent, act phase; preconditions on ``self.sensors`` / ``self.config``.
    Values outside [0, 1] are clamped, NaN counts as 0 (one warning per episode).
``on_activate()``
    on the tick the final activation becomes > 0, before that tick's ``execute``.
``execute()``
    every tick while the final activation is > 0.
``on_deactivate()``
    on the tick the final activation becomes 0 (``execute`` is not called on that tick).
``done() -> bool``
    non-interruptible behaviors only (``interruptible = False``): asked at the start of each
    tick while running; True releases the behavior: from this tick on its own (inhibited)
    activation counts again. If that is still > 0 it keeps running (no new ``on_activate``);
    if it is 0, ``on_deactivate`` runs on this tick.

What a behavior sees: ``self.t`` (s), ``self.dt`` (s, the agent's period), ``self.sensors``
(its layer's sensors, live), ``self.config`` (the parent agent's actuators, held: the values the
parent wrote at its last tick), ``self.actuators`` (its own layer's actuators as arbitrated at
the previous tick, i.e. current values), ``self.agent``, ``self.params`` (validated ``Params``)
and ``self.log(level, text)`` for the text event log.

Declarations checked at build (never per tick): ``writes`` (actuators of its layer),
``config_reads`` (the parent's actuators it reads, :class:`framework.values.ValueSpec` or an
optional :class:`framework.values.ReadSpec`), ``sensor_reads`` (its layer's sensors) and
``requires_capabilities`` (optional backend capabilities); a behavior whose sensor reads
depend on its params declares them in the classmethod ``sensor_reads_for(params)``. A
per-child actuator of the parent named in ``config_reads`` gets a row for this behavior's
agent. The parent's row of a child is
``self.agent.slot_index(actuator, child)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar

from pydantic import BaseModel, ConfigDict

from framework.params import Params
from framework.values import ValueSpec

if TYPE_CHECKING:
    from framework.agent import Agent


class BehaviorParams(Params):
    """Base of a behavior's ``Params``: unknown keys are errors, values are type-checked, NaN
    and inf are rejected (a model that needs inf sets ``allow_inf_nan=True`` in its config)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Behavior:
    """Base class; subclass, declare ``Params`` and ``writes``, register with a decorator."""

    Params: ClassVar[type[BaseModel]] = BehaviorParams
    #: False: once active, the behavior stays active until ``done()`` returns True.
    interruptible: ClassVar[bool] = True
    #: actuator names this behavior may write (checked against the layer at load time).
    writes: ClassVar[tuple[str, ...]] = ()
    #: the parent agent's actuators it reads as ``self.config[name]`` (checked at build)
    config_reads: ClassVar[dict[str, ValueSpec]] = {}
    #: sensors of its layer it reads as ``self.sensors[name]`` (checked at build)
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {}
    #: optional backend capabilities it uses (checked against ``Backend.capabilities``)
    requires_capabilities: ClassVar[tuple[str, ...]] = ()
    #: set by @register_behavior
    type_name: ClassVar[str] = ""

    # ---- set by the framework when the layer is built (do not assign in subclasses) ----
    name: str
    agent: Agent
    params: Any
    priority: int
    sensors: dict[str, Any]
    actuators: dict[str, Any]
    config: Mapping[str, Any]
    dt: float

    def __init__(self) -> None:
        # Plain attributes read by the layer's hot loop; kept here so a subclass need not call
        # super().__init__() with arguments (the framework constructs behaviors itself).
        self.activation_raw = 0.0  # after clamp and hysteresis, before inhibition
        self.a = 0.0  # final activation after inhibition and latching
        self.running = False  # final activation > 0 at the last tick
        self.executed = False  # execute() ran at the last tick
        self._ports: dict[str, Any] = {}
        self._nonfinite_writes: set[str] = set()  # actuators last written with NaN/inf
        self._nan_activations = 0  # ticks whose activation() was NaN (warned on the first)

    @classmethod
    def sensor_reads_for(cls, params: Any) -> Mapping[str, ValueSpec | None]:
        """The sensors this behavior reads with ``params`` (validated): ``sensor_reads``, unless
        what it reads depends on its params (a sequence's predicates name sensors). ``None``
        declares a read that the behavior checks itself in ``setup`` (that the sensor exists,
        its shape), reporting a ConfigError at the YAML line that names it."""
        return cls.sensor_reads

    # ---- lifecycle hooks (override) ----
    def setup(self) -> None:
        """Once after build and backend reset, before t = 0."""

    def activation(self) -> float:
        """Every tick (act phase): desired activation in [0, 1]. Default: always fully active."""
        return 1.0

    def on_activate(self) -> None:
        """On the tick the final activation becomes > 0, before ``execute``."""

    def execute(self) -> None:
        """Every tick while active: compute targets and ``self.write`` actuators."""

    def on_deactivate(self) -> None:
        """On the tick the final activation becomes 0."""

    def done(self) -> bool:
        """Non-interruptible behaviors: True when the motion is finished (releases it)."""
        return True

    # ---- services ----
    @property
    def t(self) -> float:
        """Simulated time of the current tick, s."""
        return self.agent.t

    def write(self, name: str, value: Any) -> None:
        """Propose ``value`` for the layer actuator ``name`` (arbitrated after all executes).

        A NaN/inf value (any element of an array) is not stored: the write is dropped, the
        actuator keeps its previous value unless another behavior writes it this tick, and one
        warning event is logged per actuator until this behavior writes it finitely again."""
        try:
            port = self._ports[name]
        except KeyError:
            raise KeyError(
                f"behavior {self.name!r} ({self.type_name}) writes {name!r}, which is not in its "
                f"`writes` {self.writes!r} or not an actuator of agent {self.agent.name!r}"
            ) from None
        if port.write(value, self.a, self.priority):
            if self._nonfinite_writes:
                self._finite_again(name)
        else:
            self._nonfinite_write(name, value)

    def _nonfinite_write(self, name: str, value: Any) -> None:
        """A NaN/inf write was dropped by the port (the actuator keeps its previous value unless
        another behavior writes it); warn once until this behavior writes ``name`` finitely."""
        if name not in self._nonfinite_writes:
            self._nonfinite_writes.add(name)
            self.log(
                "warning",
                f"wrote a non-finite value to {name!r} ({value!r}); write dropped, the actuator "
                "keeps its previous value (warned once until the writes are finite again)",
            )

    def _finite_again(self, name: str) -> None:
        if name in self._nonfinite_writes:
            self._nonfinite_writes.discard(name)
            self.log("info", f"writes finite values to {name!r} again")

    def log(self, level: str, text: str) -> None:
        """Append to the text event log (``level``: debug|info|warning|error)."""
        self.agent.log(level, text, source=f"{self.agent.name}/{self.name}")

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {getattr(self, 'name', '?')} a={self.a:.3f}>"
