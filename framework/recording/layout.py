"""What the recorder knows about each agent: a flat, robot-agnostic description of the hierarchy.

The recorder, the blueprint and the tests all work from ``AgentInfo`` records built once from the
framework's runtime before t = 0 (``describe`` at the end of this module). Keeping this small
description separate from the runtime's live objects means the blueprint can be built and tested
without running anything, and that the entity paths depend only on names in the composition.

Layers: the tabs are "one per layer (robot, body part, joint)", named as in
Behnke–Rojas. Depth alone does not give these layers for Jupp's tree (robot -> trunk -> legs ->
joints, with the trunk joint and the IMU one level higher than the leg joints), nor do rates
(the compass ticks at 15 Hz, slower than the robot). The rule is structural and robot-agnostic:
roots are the *robot* layer, leaves (joints and the sensor agents, the hardware-facing bottom of
the hierarchy) the *joint* layer, every agent in between the *body part* layer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from framework.agent import AgentGroup
from framework.recording.paths import (
    activation_path,
    actuator_path,
    agent_path,
    per_child_path,
    sensor_path,
)
from framework.values import component_names

LAYER_NAMES = ("robot", "body part", "joint")


def layer_of(a: AgentInfo) -> str:
    """The layer (tab) of an agent: root -> robot, leaf -> joint, otherwise body part."""
    if a.depth == 0:
        return LAYER_NAMES[0]
    return LAYER_NAMES[2] if not a.has_children else LAYER_NAMES[1]


@dataclass(frozen=True)
class ValueInfo:
    """A sensor or actuator: its name and the names of its scalar components (legend)."""

    name: str
    components: tuple[str, ...]
    per_child: bool = False  # an actuator stacked over the agent's children

    @property
    def width(self) -> int:
        return len(self.components)


@dataclass
class AgentInfo:
    """One agent as the recording sees it (names root-first in ``chain``)."""

    chain: tuple[str, ...]
    kind: str
    period_s: Fraction
    sensors: list[ValueInfo] = field(default_factory=list)
    actuators: list[ValueInfo] = field(default_factory=list)
    behaviors: list[str] = field(default_factory=list)
    inhibits: list[tuple[str, str]] = field(default_factory=list)  # (inhibitor, inhibited)
    has_children: bool = False

    @property
    def name(self) -> str:
        return self.chain[-1]

    @property
    def depth(self) -> int:
        return len(self.chain) - 1

    @property
    def layer(self) -> str:
        return layer_of(self)

    @property
    def path(self) -> str:
        return agent_path(self.chain)

    @property
    def parent_path(self) -> str | None:
        return agent_path(self.chain[:-1]) if len(self.chain) > 1 else None

    @property
    def sensor_path(self) -> str:
        return sensor_path(self.path)

    @property
    def actuator_path(self) -> str:
        return actuator_path(self.path)

    @property
    def per_child_path(self) -> str:
        return per_child_path(self.path)

    def own_actuators(self) -> list[ValueInfo]:
        """Actuators other than per-child ones (for a leg: the leg interface values)."""
        return [v for v in self.actuators if not v.per_child]

    def per_child_actuators(self) -> list[ValueInfo]:
        return [v for v in self.actuators if v.per_child]

    def sensor_series(self) -> list[str]:
        """Series names of the sensors entity, in storage order."""
        return [c for v in self.sensors for c in v.components]

    def actuator_series(self) -> list[str]:
        return [c for v in self.own_actuators() for c in v.components]

    def per_child_series(self) -> list[str]:
        return [c for v in self.per_child_actuators() for c in v.components]

    def activation_path(self, *, raw: bool = False) -> str:
        return activation_path(self.path, raw=raw)


def layers(agents: list[AgentInfo]) -> dict[str, list[AgentInfo]]:
    """Agents grouped by layer, robot layer first, agents in the order given (tree order)."""
    out: dict[str, list[AgentInfo]] = {name: [] for name in LAYER_NAMES}
    for a in agents:
        out[a.layer].append(a)
    return {k: v for k, v in out.items() if v}


# ---------------------------------------------------------------- from a built runtime

def _components(
    name: str, value: Any, child_names: list[str] | None, spec: Any = None
) -> tuple[str, ...]:
    """Series names of a value's scalar components (row-major for arrays); a per-child value
    names its rows by child, a value whose spec declares ``fields`` names the last axis by
    field with its unit (``ball/distance_m [m]``)."""
    arr = np.asarray(value)
    if arr.ndim == 0:
        return (name,)
    if child_names is not None and arr.shape[0] == len(child_names):
        rest = arr.shape[1:]
        if not rest:
            return tuple(f"{name}[{c}]" for c in child_names)
        if spec is None or spec.fields is None:
            return tuple(
                f"{name}[{c},{','.join(map(str, i))}]"
                for c in child_names
                for i in np.ndindex(*rest)
            )
        return tuple(
            f"{name}[{c}]{sub[len(name):]}"
            for c in child_names
            for sub in component_names(name, spec, rest)
        )
    return component_names(name, spec, arr.shape)


def _per_child(agent: Any, name: str) -> bool:
    spec = _specs(agent, "actuator_specs").get(name)
    return bool(spec is not None and getattr(spec, "per_child", False))


def _specs(agent: Any, which: str) -> dict[str, Any]:
    """The agent's value specs as built (kind defaults + YAML), or the kind's defaults."""
    specs = getattr(agent, which, None)
    if specs is None:
        cls = type(agent)
        specs = cls.actuators_spec if which == "actuator_specs" else cls.sensors_spec
    return specs


def describe(runtime: Any) -> list[AgentInfo]:
    """The hierarchy as ``AgentInfo`` records, tree order (parents before children)."""
    infos: dict[str, AgentInfo] = {}
    for ly in runtime.layers:
        for info in unit_infos(ly):
            infos[info.path] = info
    order = {name: i for i, name in enumerate(runtime.agents)}  # depth-first YAML order
    return sorted(infos.values(), key=lambda a: tuple(order.get(n, 0) for n in a.chain))


def unit_infos(ly: Any) -> list[AgentInfo]:
    """The agents one layer ticks: the agent itself, or every member of a batched group."""
    agent = ly.agent
    behaviors = [b.name for b in ly.behaviors]
    inhibits = [
        (inh.name, b.name)
        for b, inhs in zip(ly.behaviors, ly.inhibitors, strict=True)
        for inh in inhs
    ]
    if isinstance(agent, AgentGroup):
        members = agent.members
        stacked_s, stacked_a = agent.sensors, agent.actuators
        out = []
        ss, aspecs = _specs(agent, "sensor_specs"), _specs(agent, "actuator_specs")
        for m in members:
            sensors = [
                ValueInfo(k, _components(k, v[0], None, ss.get(k))) for k, v in stacked_s.items()
            ]
            actuators = [
                ValueInfo(k, _components(k, v[0], None, aspecs.get(k)))
                for k, v in stacked_a.items()
            ]
            out.append(_info(m, sensors, actuators, behaviors, inhibits))
        return out
    ss, aspecs = _specs(agent, "sensor_specs"), _specs(agent, "actuator_specs")
    sensors = [ValueInfo(k, _components(k, v, None, ss.get(k))) for k, v in agent.sensors.items()]
    actuators = []
    for k, v in agent.actuators.items():
        pc = _per_child(agent, k)
        kids = list(agent.slots(k)) if pc else None  # rows: the children that read it
        actuators.append(
            ValueInfo(k, _components(k, v, kids, aspecs.get(k)), per_child=pc)
        )
    return [_info(agent, sensors, actuators, behaviors, inhibits)]


def _info(agent: Any, sensors, actuators, behaviors, inhibits) -> AgentInfo:
    chain = tuple(agent.path.split("/"))
    return AgentInfo(
        chain=chain,
        kind=agent.kind_name,
        period_s=Fraction(agent.period_s),
        sensors=sensors,
        actuators=actuators,
        behaviors=list(behaviors),
        inhibits=list(inhibits),
        has_children=bool(agent.children),
    )
