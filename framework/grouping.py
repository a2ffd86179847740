"""Batching agents into groups, decided at build time (part of :mod:`framework.build`).

Agents of an :class:`~framework.agent.AgentGroup` kind with equal period and depth become
members of one group, rows in depth-first YAML order, so each parent's children are contiguous
rows (which lets :mod:`framework.wiring` hand a parent's per-child actuator to its children as a
zero-copy view). Leaves (no children) of one kind and period form one group whatever their
depth: no leaf is another member's ancestor, so such a group always orders children-first
(before every member's parent in the sense phase, after them in the act phase), and the joints
of a robot tick in one numpy call even when one of them (Jupp's trunk joint) hangs a level
above the others -- each group costs a fixed ~10-20 us per tick, so fewer groups is faster.

Members of one group share one layer, so their YAML ``sensors``/``actuators``/``behaviors``
must be identical (a build error otherwise). A kind with a single group names it
``<kind>_group``; several groups of one kind are told apart by rate (and depth).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from framework import registry
from framework.agent import Agent, AgentGroup, Member
from framework.errors import KeyPath
from framework.scheduler import exact_period

if TYPE_CHECKING:
    from framework.build import Node
    from framework.runtime import Runtime


class Grouping:
    """Builder mixin: agent instances, batched groups and their members."""

    # provided by Builder
    nodes: list[Node]
    by_name: dict[str, Node]
    groups: dict[tuple[str, Any, int], AgentGroup]
    rt: Runtime
    fail: Callable[[KeyPath, str, str], None]

    def _make_agents(self) -> None:
        members: dict[tuple[str, Any, int], list[Node]] = {}
        for node in self.nodes:
            d = node.decl
            cls = registry.AGENT_KINDS.get(d.kind)
            period = exact_period(d.rate_hz, d.period_s)
            if issubclass(cls, AgentGroup):
                members.setdefault((d.kind, period, node.depth), []).append(node)
                continue
            agent = cls()
            self._init_agent(agent, node, cls, period)
        # groups: one instance per (kind, period, depth); leaf-only buckets of one kind and
        # period merge into one (depth -1 in the key), rows again in depth-first YAML order
        order = {id(n): i for i, n in enumerate(self.nodes)}
        merged: dict[tuple[str, Any, int], list[Node]] = {}
        for (kind, period, depth), nodes in members.items():
            leaf = all(not n.children for n in nodes)
            merged.setdefault((kind, period, -1 if leaf else depth), []).extend(nodes)
        for nodes in merged.values():
            nodes.sort(key=lambda n: order[id(n)])
        members = merged
        names_per_kind: dict[str, int] = {}
        for key in members:
            names_per_kind[key[0]] = names_per_kind.get(key[0], 0) + 1
        for key, nodes in members.items():
            kind, period, depth = key
            cls = registry.AGENT_KINDS.get(kind)
            group = cls()
            first = nodes[0]
            for other in nodes[1:]:
                for part in ("sensors", "actuators", "behaviors"):
                    if getattr(other.decl, part) != getattr(first.decl, part):
                        self.fail(
                            (*other.path, part),
                            f"the same {part} as {first.name!r} (members of "
                            f"one batched {kind!r} group share one layer)",
                            "different ones",
                        )
                if other.decl.sensors and any(s.aggregate for s in other.decl.sensors.values()):
                    self.fail(
                        (*other.path, "sensors"),
                        "no aggregated sensors in a batched group",
                        "an aggregate",
                    )
            group.name = (
                f"{kind}_group"
                if names_per_kind[kind] == 1
                else f"{kind}_group_{float(1 / period):g}hz"
                + (f"_d{depth}" if depth >= 0 else "")
            )
            group.parent = None
            group.children = []
            group.period_s = period
            group.dt = float(period)
            group.t = 0.0
            group.depth = min(n.depth for n in nodes)
            group.runtime = self.rt
            group.backend = self.rt.backend
            group.frame = self.rt.backend.frame
            group.n = len(nodes)
            group.member_names = tuple(n.name for n in nodes)
            group.member_params = [self._params(cls, n) for n in nodes]
            group.params = None
            group.members = []
            self.groups[key] = group
            for i, n in enumerate(nodes):
                m = Member(group, i)
                m.name = n.name
                m.params = group.member_params[i]
                m.period_s, m.dt, m.depth = period, float(period), n.depth
                m.runtime, m.backend, m.frame = self.rt, self.rt.backend, self.rt.backend.frame
                m.children = []
                group.members.append(m)
                n.agent = m
        for node in self.nodes:
            a = node.agent
            a.parent = node.parent.agent if node.parent else None  # type: ignore[union-attr]
            a.children = [c.agent for c in node.children]  # type: ignore[misc]

    def _params(self, cls: type[Agent], node: Node) -> Any:
        return cls.Params.model_validate(node.decl.params)

    def _init_agent(self, agent: Agent, node: Node, cls: type[Agent], period: Any) -> None:
        agent.name = node.name
        agent.params = self._params(cls, node)
        agent.period_s = period
        agent.dt = float(period)
        agent.t = 0.0
        agent.depth = node.depth
        agent.runtime = self.rt
        agent.backend = self.rt.backend
        agent.frame = self.rt.backend.frame
        agent._slots = {}  # per-child rows, filled by the builder (also if __init__ was overridden)
        node.agent = agent

    def _group_of(self, node: Node) -> AgentGroup | None:
        a = node.agent
        return a.group if isinstance(a, Member) else None
