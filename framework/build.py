"""Building the live hierarchy from a validated composition (run once per ``Runtime.reset``).

Everything the tick needs is decided here, so the tick only follows precomputed lists:

* the agent tree in depth-first YAML order; agents of an :class:`AgentGroup` kind become
  members of batched groups (:mod:`framework.grouping`: which agents share a group, its name,
  its member rows);
* value storage: kind defaults + YAML declarations; aggregated sensors take shape and dtype from
  their source (``*.x`` stacks over the children that have ``x``); per-child actuators get one
  row per child that reads them (``config_reads``), the rows named by :meth:`Agent.slots`;
* declared reads and backend capabilities (:mod:`framework.reads`), checked against those
  specs before anything is wired;
* configs and sensor sources (:mod:`framework.wiring`): a single agent reads its parent's
  actuator dict (per-child actuators: its own row); a group gathers its ``config_reads`` from
  each member's parent, sharing memory where it can; aggregated sensors get getters matched to
  their source's storage;
* behaviors in topological order of the inhibition DAG (YAML order among independent ones),
  each with its tuple of inhibitors and its ports;
* aggregation feeds, bound to the source layer's sense phase;
* the sense order of layers (children first; a group after all its members' children).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from framework import registry
from framework.actuators import make_port
from framework.agent import Agent, AgentGroup
from framework.errors import ConfigError, Issue, KeyPath
from framework.grouping import Grouping
from framework.layer import Layer
from framework.reads import Reads
from framework.schema import AGENT_ROOTS, AgentDecl
from framework.sensors import AggregatedSensor, SharedWindow
from framework.validate import toposort
from framework.values import ActuatorSpec, ValueSpec
from framework.wiring import Wiring

if TYPE_CHECKING:
    from framework.composition import Composition
    from framework.runtime import Runtime


@dataclass(eq=False)  # identity: nodes are compared and looked up as tree positions
class Node:
    """One YAML agent during the build."""

    name: str
    decl: AgentDecl
    path: KeyPath
    parent: Node | None
    depth: int
    children: list[Node] = field(default_factory=list)
    agent: Agent | None = None
    layer: Layer | None = None
    sensor_specs: dict[str, ValueSpec] = field(default_factory=dict)
    actuator_specs: dict[str, ActuatorSpec] = field(default_factory=dict)
    post_act: list[Callable[[], None]] = field(default_factory=list)  # config copies to groups


class Builder(Grouping, Reads, Wiring):
    """Builds one root set of the composition: ``roots`` names the top-level key whose agent
    trees it builds (``agents``: the robot's; ``world_agents``: the world's)."""

    def __init__(self, comp: Composition, runtime: Runtime, *, check_capabilities: bool = True,
                 roots: str = "agents"):
        self.comp, self.rt = comp, runtime
        self.roots = roots
        self.check_capabilities = check_capabilities
        self.smap = comp.source
        self.nodes: list[Node] = []  # depth-first YAML order
        self.by_name: dict[str, Node] = {}
        self.groups: dict[tuple[str, Any, int], AgentGroup] = {}
        self.layers: list[Layer] = []
        self.issues: list[Issue] = []
        self.aggregated: list[AggregatedSensor] = []
        self.pending_feeds: list[tuple[Any, list[Layer], list[Layer]]] = []
        self.windows: dict[tuple[int, str, Any], SharedWindow] = {}

    def fail(self, path: KeyPath, expected: str, found: str) -> None:
        self.issues.append(self.smap.issue(path, expected, found))

    # ------------------------------------------------------------------ tree
    def build(self) -> tuple[list[Layer], dict[str, Agent], dict[str, AgentGroup]]:
        for root, decl in getattr(self.comp.decl, self.roots).items():
            self._collect(root, decl, (self.roots, root), None, 0)
        self._make_agents()
        self._check()
        self._period_units()
        for node in reversed(self.nodes):  # post-order-ish: children before parents
            self._values(node)
        self._check()
        self._check_reads()
        self._check()
        self._configs()
        self._check()
        owners = self._layer_owners()
        for owner in owners:  # all layers exist before any feed is bound to a source layer
            self._layer(owner)
        for owner in owners:
            self._fill(owner)
        self._check()
        order = self._sense_order()
        self._check()
        # a sample is taken after the source layer that senses last at an instant, so a stack
        # over siblings (``*.x``) or a list of sources sees every source's fresh value
        pos = {id(ly): i for i, ly in enumerate(order)}
        for push, src_layers, feed_at in self.pending_feeds:
            last = max(src_layers, key=lambda ly: pos[id(ly)])
            feed_at.append(last)
            if push is not None:
                last.feeds.append(push)
        for ly in order:
            ly.freeze()
        agents = {n.name: n.agent for n in self.nodes}  # type: ignore[misc]
        groups = {g.name: g for g in self.groups.values()}
        return order, agents, groups  # type: ignore[return-value]

    def _check(self) -> None:
        if self.issues:
            raise ConfigError(self.issues)

    def _period_units(self) -> None:
        """Each agent's parent period in the scheduler's integer units (``Agent.parent_tick``);
        the unit is the one :class:`framework.scheduler.Scheduler` derives from the same
        periods (lcm of their denominators)."""
        periods = {n.agent.period_s for n in self.nodes}  # type: ignore[union-attr]
        per_s = math.lcm(*[p.denominator for p in periods]) if periods else 1
        for node in self.nodes:
            p = node.parent
            units = int(p.agent.period_s * per_s) if p is not None else None  # type: ignore[union-attr]
            node.agent.parent_period_units = units  # type: ignore[union-attr]
            node.agent.period_units = int(node.agent.period_s * per_s)  # type: ignore[union-attr]
        for g in self.groups.values():
            g.period_units = int(g.period_s * per_s)
            per = [m.parent_period_units or 0 for m in g.members]
            g.member_parent_period_units = np.array(per, dtype=np.int64)
            g.parent_period_units = per[0] if len(set(per)) == 1 and per[0] else None

    def _collect(
        self, name: str, decl: AgentDecl, path: KeyPath, parent: Node | None, depth: int
    ) -> None:
        if not decl.enabled:
            return
        node = Node(name, decl, path, parent, depth)
        self.nodes.append(node)
        self.by_name[name] = node
        if parent is not None:
            parent.children.append(node)
        for cname, c in decl.children.items():
            self._collect(cname, c, (*path, "children", cname), node, depth + 1)

    # ------------------------------------------------------------------ values
    def _values(self, node: Node) -> None:
        """Allocate a node's sensors/actuators (children already done)."""
        cls = registry.AGENT_KINDS.get(node.decl.kind)
        group = self._group_of(node)
        if group is not None:
            first = self.by_name[group.members[0].name]
            if first is not node:
                if not first.sensor_specs and not first.actuator_specs:
                    self._values(first)
                node.sensor_specs = first.sensor_specs
                node.actuator_specs = first.actuator_specs
                node.agent.sensor_specs = first.sensor_specs  # type: ignore[union-attr]
                node.agent.actuator_specs = first.actuator_specs  # type: ignore[union-attr]
                return
            if hasattr(group, "sensors"):
                return
        sspecs: dict[str, ValueSpec] = dict(cls.sensors_spec)
        for sname, s in node.decl.sensors.items():
            sspecs[sname] = self._sensor_spec(node, sname, s)
        aspecs: dict[str, ActuatorSpec] = dict(cls.actuators_spec)
        n_issues = len(self.issues)
        for aname, decl in node.decl.actuators.items():
            aspecs[aname] = self._actuator_spec(node, aname, decl, cls.actuators_spec.get(aname))
        if len(self.issues) > n_issues:
            return
        node.sensor_specs, node.actuator_specs = sspecs, aspecs
        node.agent.sensor_specs, node.agent.actuator_specs = sspecs, aspecs  # type: ignore[union-attr]
        if group is not None:
            group.sensor_specs, group.actuator_specs = sspecs, aspecs
            group.sensors = {k: s.allocate(group.n) for k, s in sspecs.items()}
            group.actuators = {k: s.allocate(group.n) for k, s in aspecs.items()}
            return
        agent = node.agent
        agent.sensors = {k: s.allocate() for k, s in sspecs.items()}  # type: ignore[union-attr]
        acts: dict[str, Any] = {}
        child_reads = [(c.name, self.config_reads_of(c)) for c in node.children]
        for k, s in aspecs.items():
            if s.per_child:
                if not node.children:
                    self.fail(
                        (*node.path, "actuators", k),
                        "an agent with children for a per_child actuator",
                        "no children",
                    )
                # rows only for the children that read it, in YAML order
                readers = [name for name, reads in child_reads if k in reads]
                agent._slots[k] = {name: i for i, name in enumerate(readers)}  # type: ignore[union-attr]
                acts[k] = s.allocate(len(readers))
            else:
                acts[k] = s.allocate()
        agent.actuators = acts  # type: ignore[union-attr]

    def _actuator_spec(
        self, node: Any, name: str, decl: ActuatorSpec, builtin: ActuatorSpec | None
    ) -> ActuatorSpec:
        """A YAML actuator declaration; over a kind's built-in one it overrides only the keys
        it writes (``walk: {initial: [0, 0.1, 0]}`` keeps the kind's shape and unit)."""
        spec = decl
        if builtin is not None:
            spec = builtin.model_copy(update={f: getattr(decl, f) for f in decl.model_fields_set})
        if spec.initial is not None:
            try:
                np.broadcast_to(np.asarray(spec.initial, dtype=spec.np_dtype), spec.shape)
            except (TypeError, ValueError):
                shape = list(spec.shape) if spec.shape else "a scalar"
                self.fail(
                    (*node.path, "actuators", name, "initial"),
                    f"an initial value of shape {shape} ({spec.dtype})",
                    repr(spec.initial),
                )
        return spec

    # ------------------------------------------------------------------ layers
    def _layer_owners(self) -> list[Any]:
        owners: list[Any] = []
        seen: set[int] = set()
        for node in self.nodes:
            g = self._group_of(node)
            if g is None:
                owners.append(node)
            elif id(g) not in seen:
                seen.add(id(g))
                owners.append(g)
        return owners

    def _layer(self, owner: Any) -> None:
        if isinstance(owner, AgentGroup):
            agent: Agent = owner
            node = self.by_name[owner.members[0].name]
            post: list[Callable[[], None]] = []
        else:
            node = owner
            agent = node.agent
            post = node.post_act
        layer = Layer(agent)
        agent.layer = layer
        layer.on_error = self.rt.on_error
        layer.post_act = post
        if type(agent).sense is not Agent.sense:
            layer.sense_hook = agent.sense
        if type(agent).actuate is not Agent.actuate:
            layer.actuate_hook = agent.actuate
        if isinstance(owner, AgentGroup):
            for m in owner.members:
                self.by_name[m.name].layer = layer
                m.layer = layer
        else:
            node.layer = layer
        self.layers.append(layer)

    def _fill(self, owner: Any) -> None:
        node = self.by_name[owner.members[0].name] if isinstance(owner, AgentGroup) else owner
        agent: Agent = owner if isinstance(owner, AgentGroup) else node.agent
        layer = agent.layer
        ports: dict[str, Any] = {}  # one per actuator some behavior writes
        self._behaviors(node, agent, layer, ports)
        layer.ports = list(ports.values())
        layer.finalize()
        self._sensors(node, agent, layer)

    def _behaviors(
        self, node: Node, agent: Agent, layer: Layer, ports: dict[str, Any]
    ) -> list[Any]:
        decls = {n: d for n, d in node.decl.behaviors.items() if d.enabled}
        inhibitors: dict[str, list[str]] = {n: [] for n in decls}
        edges = {n: [t for t in d.inhibits if t in decls] for n, d in decls.items()}
        for n, targets in edges.items():  # inhibiting a disabled behavior is a no-op
            for target in targets:
                inhibitors[target].append(n)
        order = toposort(list(decls), edges)
        made: dict[str, Any] = {}
        for n in order:
            d = decls[n]
            cls = registry.BEHAVIORS.get(d.type)
            b = cls()
            b.name = n
            b.agent = agent
            b.params = cls.Params.model_validate(d.params)
            b.priority = d.priority
            b.sensors = agent.sensors
            b.actuators = agent.actuators
            b.config = agent.config
            b.dt = agent.dt
            b.activation_raw = b.a = b._latched_a = 0.0
            b.running = b.executed = False
            b._ports = {}
            b._nonfinite_writes = set()
            b._nan_activations = 0
            for w in cls.writes:
                if w not in ports:
                    spec = node.actuator_specs[w]
                    ports[w] = make_port(agent.actuators, w, spec)
                    layer.safe_values[w] = spec.allocate()  # what a disabled writer leaves
                b._ports[w] = ports[w]
            made[n] = b
            layer.behaviors.append(b)
            layer.inhibitors.append(tuple(made[i] for i in inhibitors[n]))
            layer._hyst.append((d.hysteresis.on_at, d.hysteresis.off_at) if d.hysteresis else None)
        return list(made.values())

    # ------------------------------------------------------------------ order
    def _sense_order(self) -> list[Layer]:
        """Layers children-first; a cycle (possible only through grouping) is an error."""
        index = {id(ly): i for i, ly in enumerate(self.layers)}
        before: dict[int, set[int]] = {i: set() for i in range(len(self.layers))}
        for node in self.nodes:
            if node.parent is None:
                continue
            c, p = index[id(node.layer)], index[id(node.parent.layer)]
            if c != p:
                before[p].add(c)  # child layer senses before parent layer
        # depth-first post order rank as tie-break: deeper first, then YAML order
        rank = {i: (-min(self._depth(ly)), i) for i, ly in enumerate(self.layers)}
        indeg = {i: len(s) for i, s in before.items()}
        users: dict[int, list[int]] = {i: [] for i in before}
        for p, cs in before.items():
            for c in cs:
                users[c].append(p)
        heap = [rank[i] for i, d in indeg.items() if d == 0]
        heapq.heapify(heap)
        out = []
        while heap:
            _, i = heapq.heappop(heap)
            out.append(self.layers[i])
            for p in users[i]:
                indeg[p] -= 1
                if indeg[p] == 0:
                    heapq.heappush(heap, rank[p])
        if len(out) != len(self.layers):
            self.fail(
                ("agents",),
                "a hierarchy whose batched groups can be ordered children-first",
                "a cycle between groups (batched agents at one depth under different branches "
                "that depend on each other)",
            )
        return out

    def _depth(self, layer: Layer) -> list[int]:
        a = layer.agent
        if isinstance(a, AgentGroup):
            return [m.depth for m in a.members]
        return [a.depth]


def run_checks(comp: Composition) -> None:
    """Run every registered composition check (:func:`framework.registry.register_check`) and
    raise one :class:`ConfigError` with all their issues. A check that raises anything but
    ConfigError is a bug in that check and propagates."""
    issues: list[Issue] = []
    for fn in list(registry.CHECKS):
        try:
            found = fn(comp)
        except ConfigError as exc:
            issues += exc.issues
            continue
        if found:
            issues += list(found)
    if issues:
        raise ConfigError(issues)


def check_build(comp: Composition) -> None:
    """What ``jupp check`` runs after loading: build ``agents:`` and ``world_agents:`` without a
    robot (no setup, no run) to surface build-time errors (shapes of stacked sources, per-child
    actuators, group configs), then the registered composition checks (:func:`run_checks`).
    Issues of all are reported together. Raises ConfigError."""
    from types import SimpleNamespace

    from framework.backend import KinematicBackend
    from framework.events import EventLog

    issues: list[Issue] = []
    stub = SimpleNamespace(backend=KinematicBackend(()), on_error="raise", events=EventLog())
    for roots in AGENT_ROOTS:  # the robots' trees and the world agents, each its own build
        try:  # no robot: capabilities are checked when a run builds against its backend
            Builder(comp, stub, check_capabilities=False, roots=roots).build()  # type: ignore[arg-type]
        except ConfigError as exc:
            issues += exc.issues
    try:
        run_checks(comp)
    except ConfigError as exc:
        issues += exc.issues
    if issues:
        raise ConfigError(issues)


def full_build(comp: Composition) -> None:
    """Every registered full build (:func:`framework.registry.register_build`), after
    :func:`check_build` passed: what a run builds, discarded. Raises ConfigError. An exception
    other than ConfigError out of a build is a problem of the input that no check caught: it is
    reported as an issue of the file (never a traceback), naming the exception."""
    for fn in list(registry.BUILDS):
        try:
            fn(comp)
        except ConfigError:
            raise
        except (Exception, RecursionError) as exc:
            text = " ".join(str(exc).split())[:300]
            raise ConfigError([comp.source.issue(
                (), "a composition that builds", f"{type(exc).__name__}: {text}")]) from exc
