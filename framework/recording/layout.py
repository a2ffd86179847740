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
from framework.recording.families import VALUE, families_of, unit_from_name
from framework.recording.paths import (
    activation_path,
    actuator_path,
    agent_path,
    family_path,
    group_value_path,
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
    """A sensor or actuator: its name, the names of its scalar components (legend) and each
    component's quantity family (``families.py``: which plot it goes to)."""

    name: str
    components: tuple[str, ...]
    per_child: bool = False  # an actuator stacked over the agent's children
    families: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.families:
            object.__setattr__(self, "families", (VALUE,) * len(self.components))
        if len(self.families) != len(self.components):
            raise ValueError(f"{self.name}: {len(self.families)} families for "
                             f"{len(self.components)} components")

    @property
    def width(self) -> int:
        return len(self.components)


# Series per plot at most (chosen: a legend of five names covers a corner of a plot, not the
# plot; more values of one family get a second entity).
MAX_SERIES = 5


@dataclass(frozen=True)
class Entity:
    """A logged entity of an agent's section: path, family, the values it shows, and the
    indices of its components within the section (the concatenated components)."""

    path: str
    family: str
    values: tuple[str, ...]
    cols: tuple[int, ...]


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
    #: the kind of the batched group this agent is a member of (``joint``), else ``None``:
    #: a group's values are logged per quantity across the members under each parent
    group_kind: str | None = None
    #: the robot this agent belongs to when several share one recording (its paths are then
    #: under ``agents/<robot>``), else ``None``
    robot: str | None = None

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
        return agent_path(self.chain, self.robot)

    @property
    def parent_path(self) -> str | None:
        return agent_path(self.chain[:-1], self.robot) if len(self.chain) > 1 else None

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

    def entities(self, which: str) -> list[Entity]:
        """The logged entities of the ``sensors``, ``actuators`` or ``per_child`` section: one
        per quantity family, a family of more than ``MAX_SERIES`` series split between whole
        values (``sensors/angle``, ``sensors/angle_2``). The recorder's and the blueprint's one
        rule."""
        if self.group_kind is not None:
            raise ValueError(f"{self.path} is a group member: see group_value_path")
        vinfos, base = {
            "sensors": (self.sensors, self.sensor_path),
            "actuators": (self.own_actuators(), self.actuator_path),
            "per_child": (self.per_child_actuators(), self.per_child_path),
        }[which]
        fams = list(dict.fromkeys(f for v in vinfos for f in v.families))
        out = []
        for fam in fams:
            chunks: list[tuple[list[str], list[int]]] = []
            j = 0
            for v in vinfos:
                idx = [j + k for k, f in enumerate(v.families) if f == fam]
                j += v.width
                if not idx:
                    continue
                if not chunks or len(chunks[-1][1]) + len(idx) > MAX_SERIES:
                    chunks.append(([], []))
                chunks[-1][0].append(v.name)
                chunks[-1][1].extend(idx)
            for n, (values, cols) in enumerate(chunks):
                name = fam if n == 0 else f"{fam}_{n + 1}"
                out.append(Entity(family_path(base, name), fam, tuple(values), tuple(cols)))
        return out

    def group_value_path(self, value: str) -> str:
        """Entity of a group value across this member and its siblings of the same group:
        ``agents/jupp/trunk/left_leg/joints/pos_rad``."""
        if self.group_kind is None or self.parent_path is None:
            raise ValueError(f"{self.path} is not a member of a batched group")
        return group_value_path(self.parent_path, self.group_kind, value)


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
        unit = getattr(spec, "unit", "") if spec is not None else ""
        # a unit the name does not already say (``pos_rad`` does) goes into the legend
        return (f"{name} [{unit}]",) if unit and not unit_from_name(name) else (name,)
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


def describe(runtime: Any, robot: str | None = None) -> list[AgentInfo]:
    """The hierarchy as ``AgentInfo`` records, tree order (parents before children);
    ``robot``: the robot's name when several share one recording (``AgentInfo.robot``)."""
    infos: dict[str, AgentInfo] = {}
    for ly in runtime.layers:
        for info in unit_infos(ly, robot):
            infos[info.path] = info
    order = {name: i for i, name in enumerate(runtime.agents)}  # depth-first YAML order
    return sorted(infos.values(), key=lambda a: tuple(order.get(n, 0) for n in a.chain))


def unit_infos(ly: Any, robot: str | None = None) -> list[AgentInfo]:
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
            sensors = [_value(k, v[0], None, ss.get(k)) for k, v in stacked_s.items()]
            actuators = [_value(k, v[0], None, aspecs.get(k)) for k, v in stacked_a.items()]
            out.append(_info(m, sensors, actuators, behaviors, inhibits,
                             group_kind=agent.kind_name, robot=robot))
        return out
    ss, aspecs = _specs(agent, "sensor_specs"), _specs(agent, "actuator_specs")
    sensors = [_value(k, v, None, ss.get(k)) for k, v in agent.sensors.items()]
    actuators = []
    for k, v in agent.actuators.items():
        pc = _per_child(agent, k)
        kids = list(agent.slots(k)) if pc else None  # rows: the children that read it
        actuators.append(_value(k, v, kids, aspecs.get(k), per_child=pc))
    return [_info(agent, sensors, actuators, behaviors, inhibits, robot=robot)]


def _value(name: str, value: Any, kids: list[str] | None, spec: Any,
           per_child: bool = False) -> ValueInfo:
    comps = _components(name, value, kids, spec)
    return ValueInfo(name, comps, per_child=per_child,
                     families=families_of(name, spec, len(comps)))


def _info(agent: Any, sensors, actuators, behaviors, inhibits,
          group_kind: str | None = None, robot: str | None = None) -> AgentInfo:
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
        group_kind=group_kind,
        robot=robot,
    )
