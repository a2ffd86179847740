"""Introspection: cheap read-only views of every layer, handed to observers each instant.

A :class:`LayerView` is built once per layer at build time and reads through to the live
storage, so handing it out costs nothing per tick. An observer registered with
``Runtime.add_observer(fn)`` is called after the act phase of every instant as
``fn(instant)`` with an :class:`Instant`: the simulated time and the views of exactly the
layers that ticked at that instant (sense-order, i.e. children first).

The views are valid during the call only: values change at the layer's next tick. Copy what
you keep (``view.sensors.copy()``, ``view.record()``). Arrays come back non-writeable.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from framework.values import ReadOnlyValues

if TYPE_CHECKING:
    from framework.behavior import Behavior
    from framework.layer import Layer


class BehaviorView:
    """Read-only view of one behavior's state at the last tick of its layer."""

    __slots__ = ("_b", "name", "type")

    def __init__(self, b: Behavior):
        self._b = b
        self.name = b.name
        self.type = type(b).type_name

    @property
    def activation_raw(self) -> float:
        """Activation after clamping and hysteresis, before inhibition."""
        return self._b.activation_raw

    @property
    def activation(self) -> float:
        """Final activation: after inhibition and non-interruptible latching."""
        return self._b.a

    @property
    def executed(self) -> bool:
        """``execute()`` ran at the last tick."""
        return self._b.executed

    @property
    def interruptible(self) -> bool:
        return type(self._b).interruptible

    def __repr__(self) -> str:
        return (
            f"<{self.name} ({self.type}) raw={self.activation_raw:.3f} "
            f"a={self.activation:.3f} executed={self.executed}>"
        )


class LayerView:
    """Read-only view of one layer: ``sensors``, ``actuators``, ``behaviors``.

    For a batched group, ``members`` names the members in row order and every value is stacked
    (row i belongs to ``members[i]``).
    """

    __slots__ = (
        "_layer",
        "actuators",
        "agent",
        "behaviors",
        "kind",
        "members",
        "path",
        "period_s",
        "sensors",
    )

    def __init__(self, layer: Layer, path: str, members: tuple[str, ...] = ()):
        self._layer = layer
        agent = layer.agent
        self.agent = agent.name
        self.path = path
        self.kind = agent.kind_name
        self.period_s = float(agent.period_s)
        self.members = members
        self.sensors = ReadOnlyValues(agent.sensors)
        self.actuators = ReadOnlyValues(agent.actuators)
        self.behaviors: tuple[BehaviorView, ...] = tuple(BehaviorView(b) for b in layer.behaviors)

    @property
    def t_s(self) -> float:
        """Time of this layer's last tick, s."""
        return self._layer.agent.t

    @property
    def cost_s(self) -> float:
        """Wall time of the last tick (0 unless the runtime was built with ``timing=True``)."""
        return self._layer.cost_s

    def record(self) -> dict[str, Any]:
        """A detached deep copy of the view, for keeping (tests, logs)."""
        return {
            "t_s": self.t_s,
            "agent": self.agent,
            "sensors": self.sensors.copy(),
            "actuators": self.actuators.copy(),
            "behaviors": {
                b.name: (b.activation_raw, b.activation, b.executed) for b in self.behaviors
            },
        }

    def __repr__(self) -> str:
        return f"<LayerView {self.path} t={self.t_s:.4f}>"


@dataclass(frozen=True)
class Instant:
    """What an observer receives once per scheduler instant."""

    t_s: float
    tick: int  # the instant in scheduler time units (exact)
    layers: Sequence[LayerView]  # the layers that ticked at t_s, children first
