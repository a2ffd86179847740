"""What the recorder knows about each agent: a flat, robot-agnostic description of the hierarchy.

The recorder, the blueprint and the tests all work from ``AgentInfo`` records built once from the
framework's runtime before t = 0 (``framework.recording.recorder.describe``). Keeping this small
description separate from the runtime's live objects means the blueprint can be built and tested
without running anything, and that the entity paths depend only on names in the composition.

Layers: the issue's tabs are "one per layer (robot, body part, joint)". An agent's layer is its
depth in the agent tree; depth 0, 1, 2 are named as in Behnke–Rojas (robot, body part, joint) and
deeper levels "layer N", so any tree gets one tab per level without robot-specific code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from framework.recording.paths import (
    activation_path,
    actuator_path,
    agent_path,
    sensor_path,
)

LAYER_NAMES = ("robot", "body part", "joint")


def layer_name(depth: int) -> str:
    """The tab name of agents at ``depth`` in the agent tree."""
    return LAYER_NAMES[depth] if depth < len(LAYER_NAMES) else f"layer {depth}"


@dataclass(frozen=True)
class ValueInfo:
    """A sensor or actuator: its name and the names of its scalar components (legend)."""

    name: str
    components: tuple[str, ...]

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

    @property
    def name(self) -> str:
        return self.chain[-1]

    @property
    def depth(self) -> int:
        return len(self.chain) - 1

    @property
    def layer(self) -> str:
        return layer_name(self.depth)

    @property
    def path(self) -> str:
        return agent_path(self.chain)

    @property
    def parent_path(self) -> str | None:
        return agent_path(self.chain[:-1]) if len(self.chain) > 1 else None

    def sensor_path(self, name: str) -> str:
        return sensor_path(self.path, name)

    def actuator_path(self, name: str) -> str:
        return actuator_path(self.path, name)

    def activation_path(self, *, raw: bool = False) -> str:
        return activation_path(self.path, raw=raw)


def layers(agents: list[AgentInfo]) -> dict[str, list[AgentInfo]]:
    """Agents grouped by layer, top layer first, agents in declaration order."""
    out: dict[str, list[AgentInfo]] = {}
    for a in sorted(agents, key=lambda a: a.depth):
        out.setdefault(a.layer, []).append(a)
    return out
