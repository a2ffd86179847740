"""Building the live hierarchy from a validated composition (run once per ``Runtime.reset``).

Everything the tick needs is decided here, so the tick only follows precomputed lists:

* the agent tree in depth-first YAML order; agents of an :class:`AgentGroup` kind with equal
  period and depth become members of one group (rows in depth-first order, so each parent's
  children are contiguous rows);
* value storage: kind defaults + YAML declarations; aggregated sensors take shape and dtype from
  their source (``*.x`` stacks over the children that have ``x``); per-child actuators get one
  row per child;
* configs: a single agent reads its parent's actuator dict (per-child actuators: its own row);
  a group gathers its ``config_spec`` from each member's parent, sharing memory (a view of the
  group's stacked array) where a parent's per-child actuator covers contiguous rows, copying
  after the parent's act phase otherwise;
* behaviors in topological order of the inhibition DAG (YAML order among independent ones),
  each with its tuple of inhibitors and its ports;
* aggregation feeds, bound to the source layer's sense phase;
* the sense order of layers (children first; a group after all its members' children).
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from framework import registry
from framework.actuators import make_port
from framework.agent import Agent, AgentGroup, Member, RowValues
from framework.errors import ConfigError, Issue, KeyPath
from framework.layer import Layer
from framework.scheduler import exact_period
from framework.schema import BUILTIN_AGGREGATES, AgentDecl, SensorDecl
from framework.sensors import AggregatedSensor, FunctionSensor, SharedWindow
from framework.values import ActuatorSpec, ValueSpec

if TYPE_CHECKING:
    from framework.composition import Composition
    from framework.runtime import Runtime


@dataclass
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


class ConfigView(Mapping[str, Any]):
    """A child's read-only view of its parent's actuators (per-child ones: its own row)."""

    __slots__ = ("_live", "_rows", "_scalar_rows")

    def __init__(self, live: Mapping[str, Any], per_child: dict[str, np.ndarray], k: int):
        self._live = live
        self._rows: dict[str, Any] = {}
        self._scalar_rows: dict[str, tuple[np.ndarray, int]] = {}
        for name, arr in per_child.items():
            if arr.ndim == 1:
                self._scalar_rows[name] = (arr, k)
            else:
                row = arr[k]
                row.flags.writeable = False
                self._rows[name] = row

    def __getitem__(self, key: str) -> Any:
        sr = self._scalar_rows.get(key)
        if sr is not None:
            return sr[0].item(sr[1])
        r = self._rows.get(key)
        return r if r is not None else self._live[key]

    def __iter__(self):
        return iter(self._live)

    def __len__(self) -> int:
        return len(self._live)


_EMPTY: dict[str, Any] = {}


class Builder:
    def __init__(self, comp: Composition, runtime: Runtime):
        self.comp, self.rt = comp, runtime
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
        for root, decl in self.comp.agents.items():
            self._collect(root, decl, ("agents", root), None, 0)
        self._make_agents()
        self._check()
        for node in reversed(self.nodes):  # post-order-ish: children before parents
            self._values(node)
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
        agents = {n.name: n.agent for n in self.nodes}  # type: ignore[misc]
        groups = {g.name: g for g in self.groups.values()}
        return order, agents, groups  # type: ignore[return-value]

    def _check(self) -> None:
        if self.issues:
            raise ConfigError(self.issues)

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
        # groups: one instance per (kind, period, depth)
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
                else f"{kind}_group_{float(1 / period):g}hz_d{depth}"
            )
            group.parent = None
            group.children = []
            group.period_s = period
            group.dt = float(period)
            group.t = 0.0
            group.depth = depth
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
        node.agent = agent

    # ------------------------------------------------------------------ values
    def _group_of(self, node: Node) -> AgentGroup | None:
        a = node.agent
        return a.group if isinstance(a, Member) else None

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
                return
            if hasattr(group, "sensors"):
                return
        sspecs: dict[str, ValueSpec] = dict(cls.sensors_spec)
        for sname, s in node.decl.sensors.items():
            sspecs[sname] = self._sensor_spec(node, sname, s)
        aspecs: dict[str, ActuatorSpec] = dict(cls.actuators_spec)
        aspecs.update(node.decl.actuators)
        node.sensor_specs, node.actuator_specs = sspecs, aspecs
        if group is not None:
            group.sensors = {k: s.allocate(group.n) for k, s in sspecs.items()}
            group.actuators = {k: s.allocate(group.n) for k, s in aspecs.items()}
            return
        agent = node.agent
        agent.sensors = {k: s.allocate() for k, s in sspecs.items()}  # type: ignore[union-attr]
        nchild = len(node.children)
        acts: dict[str, Any] = {}
        for k, s in aspecs.items():
            if s.per_child:
                if nchild == 0:
                    self.fail(
                        (*node.path, "actuators", k),
                        "an agent with children for a per_child actuator",
                        "no children",
                    )
                acts[k] = s.allocate(max(nchild, 1))
            else:
                acts[k] = s.allocate()
        agent.actuators = acts  # type: ignore[union-attr]

    def _source_spec(self, node: Node, ref: str, path: KeyPath) -> ValueSpec | None:
        child, sname = ref.split(".", 1)
        if child == "*":
            have = [c for c in node.children if sname in c.sensor_specs]
            specs = {c.sensor_specs[sname] for c in have}
            if len({(s.shape, s.dtype) for s in specs}) > 1:
                self.fail(
                    path,
                    f"children whose {sname!r} have one shape and dtype",
                    ", ".join(f"{c.name}: {c.sensor_specs[sname].shape}" for c in have),
                )
                return None
            s = have[0].sensor_specs[sname]
            return ValueSpec(shape=(len(have), *s.shape), dtype=s.dtype, unit=s.unit)
        c = self.by_name[child]
        return c.sensor_specs[sname]

    def _sensor_spec(self, node: Node, sname: str, s: SensorDecl) -> ValueSpec:
        base = ValueSpec(**{k: getattr(s, k) for k in ("shape", "dtype", "initial", "unit", "doc")})
        if s.aggregate not in BUILTIN_AGGREGATES:
            return base
        src = s.source if isinstance(s.source, str) else s.source[0]  # type: ignore[index]
        sp = self._source_spec(node, src, (*node.path, "sensors", sname, "source"))
        if sp is None:
            return base
        dtype = "float" if s.aggregate == "mean" else sp.dtype
        if "shape" in s.model_fields_set and tuple(s.shape) != sp.shape:
            self.fail(
                (*node.path, "sensors", sname, "shape"),
                f"the source's shape {list(sp.shape)}",
                str(list(s.shape)),
            )
        return ValueSpec(
            shape=sp.shape, dtype=dtype, initial=s.initial, unit=s.unit or sp.unit, doc=s.doc
        )

    # ------------------------------------------------------------------ configs
    def _configs(self) -> None:
        # groups first: sharing a parent's per-child actuator replaces its storage by a view,
        # which the children's ConfigViews below must capture
        for group in self.groups.values():
            self._group_config(group)
        for node in self.nodes:
            a = node.agent
            if isinstance(a, Member):
                g = a.group
                a.sensors = RowValues(g.sensors, a.index, node.sensor_specs)  # type: ignore[assignment]
                a.actuators = RowValues(g.actuators, a.index, node.actuator_specs)  # type: ignore[assignment]
                continue
            p = node.parent
            if p is None:
                a.config = _EMPTY  # type: ignore[union-attr]
                continue
            k = p.children.index(node)
            pa = p.agent
            if isinstance(pa, Member):
                a.config = pa.actuators  # type: ignore[union-attr]
                continue
            per_child = {n: pa.actuators[n] for n, s in p.actuator_specs.items() if s.per_child}
            # no per-child actuators: the parent's dict itself (one lookup per read)
            a.config = (  # type: ignore[union-attr]
                ConfigView(pa.actuators, per_child, k) if per_child else pa.actuators
            )

    def _group_config(self, group: AgentGroup) -> None:
        cls = type(group)
        group.config = {k: s.allocate(group.n) for k, s in cls.config_spec.items()}
        for m in group.members:
            m.config = RowValues(group.config, m.index, cls.config_spec)  # type: ignore[assignment]
        by_parent: dict[str, list[int]] = {}
        for m in group.members:
            node = self.by_name[m.name]
            if node.parent is None:
                continue
            by_parent.setdefault(node.parent.name, []).append(m.index)
        for pname, rows in by_parent.items():
            pnode = self.by_name[pname]
            pa = pnode.agent
            if isinstance(pa, Member):
                self.fail(
                    pnode.path, "a non-batched parent for batched members", "a batched parent"
                )
                continue
            for cname in cls.config_spec:
                if cname not in pa.actuators:  # type: ignore[union-attr]
                    self.fail(
                        (*pnode.path, "actuators"),
                        f"an actuator {cname!r} (the {cls.kind_name!r} children read it as config)",
                        "actuators " + ", ".join(sorted(pa.actuators)),
                    )  # type: ignore[union-attr]
                    continue
                spec = pnode.actuator_specs[cname]
                dst = group.config[cname]
                child_idx = [
                    pnode.children.index(self.by_name[group.members[r].name]) for r in rows
                ]
                src = pa.actuators[cname]  # type: ignore[union-attr]
                if spec.per_child:
                    if src.shape[1:] != dst.shape[1:]:
                        self.fail(
                            (*pnode.path, "actuators", cname),
                            f"per-child shape {list(dst.shape[1:])}",
                            str(list(src.shape[1:])),
                        )
                        continue
                    contiguous = rows == list(range(rows[0], rows[0] + len(rows)))
                    if contiguous and child_idx == list(range(len(pnode.children))):
                        view = dst[rows[0] : rows[0] + len(rows)]
                        view[...] = src
                        pa.actuators[cname] = view  # type: ignore[union-attr]  # zero-copy share
                        continue
                    r, c = np.array(rows), np.array(child_idx)
                    copy = _copier(dst, r, pa.actuators, cname, c)
                else:
                    r = np.array(rows)
                    copy = _copier(dst, r, pa.actuators, cname, None)  # type: ignore[arg-type]
                copy()
                pnode.layer_post_act = getattr(pnode, "layer_post_act", [])  # type: ignore[attr-defined]
                pnode.layer_post_act.append(copy)  # type: ignore[attr-defined]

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
            post = getattr(node, "layer_post_act", [])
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
        order = _toposort(list(decls), edges)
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
            for w in cls.writes:
                if w not in ports:
                    spec = node.actuator_specs[w]
                    ports[w] = make_port(agent.actuators, w, spec)
                b._ports[w] = ports[w]
            made[n] = b
            layer.behaviors.append(b)
            layer.inhibitors.append(tuple(made[i] for i in inhibitors[n]))
            layer._hyst.append((d.hysteresis.on_at, d.hysteresis.off_at) if d.hysteresis else None)
        return list(made.values())

    def _sensors(self, node: Node, agent: Agent, layer: Layer) -> None:
        fn_decls = {n: s for n, s in node.decl.sensors.items() if s.function}
        for sname, s in node.decl.sensors.items():
            if s.aggregate is None:
                continue
            refs = [s.source] if isinstance(s.source, str) else list(s.source)  # type: ignore[arg-type]
            getters, src_layers, rows = [], [], None
            for ref in refs:
                g, lys, rows = self._getter(node, ref)
                getters.append(g)
                src_layers.extend(lys)
            get = getters[0] if len(getters) == 1 else _tuple_getter(getters)
            agg = None
            if s.aggregate not in BUILTIN_AGGREGATES:
                acls = registry.AGGREGATORS.get(s.aggregate)
                agg = acls(acls.Params.model_validate(s.params), node.sensor_specs[sname], agent.dt)
                agg.reset()
            source = f"{agent.name}.{sname}"
            feed_at: list[Layer] = []  # filled in build() once the sense order is known
            sensor = AggregatedSensor(
                agent.sensors,
                sname,
                s.aggregate,
                get,
                agg,  # type: ignore[arg-type]
                lambda text, src=source, ag=agent: ag.log("warning", text, source=src),
                lambda f=feed_at: f[0].agent.t,
            )
            if agg is None and len(refs) == 1 and rows is not None:
                arr, where = rows
                if isinstance(where, int) and arr.ndim == 1:
                    sensor.from_member(arr, where)  # a member's scalar: no getter call
                elif s.aggregate != "last":
                    # rows of a group array: one window per (array, kind, consumer period)
                    key = (id(arr), s.aggregate, agent.period_s)
                    window = self.windows.get(key)
                    if window is None:
                        window = self.windows[key] = SharedWindow(arr, s.aggregate)
                        self.pending_feeds.append((window.push, src_layers, []))
                    sensor.share(window, where)
                    sensor.clock = lambda ag=agent: ag.t
            self.pending_feeds.append((sensor.bind_push(), src_layers, feed_at))
            layer.aggregated.append(sensor.bind_update())
            self.aggregated.append(sensor)
        for sname in _toposort(
            list(fn_decls),
            {n: [i for i in s.inputs if i in fn_decls] for n, s in fn_decls.items()},
            reverse=True,
        ):
            s = fn_decls[sname]
            fn = registry.SENSOR_FUNCTIONS.get(s.function)
            model = fn.params_model
            params = model.model_validate(s.params) if model is not None else None
            source = f"{agent.name}.{sname}"
            fs = FunctionSensor(
                agent.sensors,
                sname,
                fn,
                list(s.inputs),
                params,
                lambda text, src=source, ag=agent: ag.log("warning", text, source=src),
            )
            layer.functions.append(fs.bind_update())

    def _getter(self, node: Node, ref: str) -> tuple[Callable[[], Any], list[Layer], Any]:
        """(getter, source layers, rows) for a source reference. ``rows`` is, when the source
        lies in one group array, ``(array, index or slice)`` so the aggregation can read or
        share it without a getter; else None."""
        child, sname = ref.split(".", 1)
        if child != "*":
            c = self.by_name[child]
            a = c.agent
            rows = (a.group.sensors[sname], a.index) if isinstance(a, Member) else None
            return _member_getter(a, sname, c.sensor_specs[sname]), [c.layer], rows  # type: ignore[arg-type,list-item]
        have = [c for c in node.children if sname in c.sensor_specs]
        agents = [c.agent for c in have]
        layers = [c.layer for c in have]
        members = [a for a in agents if isinstance(a, Member)]
        if len(members) == len(agents) and len({id(a.group) for a in members}) == 1:
            g = members[0].group
            idx = [a.index for a in members]
            arr = g.sensors[sname]
            if idx == list(range(idx[0], idx[0] + len(idx))):
                sl = slice(idx[0], idx[0] + len(idx))
                view = arr[sl]
                return (lambda v=view: v), layers, (arr, sl)  # type: ignore[return-value]
            ia = np.array(idx)
            buf = arr[ia].copy()
            take = lambda a=arr, i=ia, b=buf: np.take(a, i, axis=0, out=b)  # noqa: E731
            return take, layers, None  # type: ignore[return-value]
        spec = have[0].sensor_specs[sname]
        buf = np.zeros((len(have), *spec.shape), dtype=spec.np_dtype)
        parts = [_member_getter(a, sname, spec) for a in agents]

        def stack(b: np.ndarray = buf, ps: list[Callable[[], Any]] = parts) -> np.ndarray:
            for i, p in enumerate(ps):
                b[i] = p()
            return b

        return stack, layers, None  # type: ignore[return-value]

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


def _toposort(names: list[str], edges: dict[str, list[str]], reverse: bool = False) -> list[str]:
    """Kahn order of ``names`` where ``a -> b`` in edges puts a before b (reverse: b before a);
    YAML order among independent names. The graph is acyclic (validated)."""
    succ = {n: list(edges.get(n, ())) for n in names}
    if reverse:
        succ = {n: [m for m in names if n in edges.get(m, ())] for n in names}
    indeg = {n: 0 for n in names}
    for n in names:
        for m in succ[n]:
            indeg[m] += 1
    pos = {n: i for i, n in enumerate(names)}
    heap = [(pos[n], n) for n in names if indeg[n] == 0]
    heapq.heapify(heap)
    out = []
    while heap:
        _, n = heapq.heappop(heap)
        out.append(n)
        for m in succ[n]:
            indeg[m] -= 1
            if indeg[m] == 0:
                heapq.heappush(heap, (pos[m], m))
    return out


def _member_getter(agent: Agent, sname: str, spec: ValueSpec) -> Callable[[], Any]:
    if isinstance(agent, Member):
        arr = agent.group.sensors[sname]
        if not spec.shape:
            return lambda a=arr, i=agent.index: a.item(i)  # type: ignore[misc]
        view = arr[agent.index]
        return lambda v=view: v  # type: ignore[misc]
    vals = agent.sensors
    return lambda v=vals, n=sname: v[n]  # type: ignore[misc]


def _tuple_getter(getters: list[Callable[[], Any]]) -> Callable[[], tuple[Any, ...]]:
    return lambda gs=getters: tuple(g() for g in gs)  # type: ignore[misc]


def _copier(
    dst: np.ndarray,
    rows: np.ndarray,
    src_vals: dict[str, Any],
    name: str,
    child_idx: np.ndarray | None,
) -> Callable[[], None]:
    if child_idx is None:

        def copy() -> None:
            dst[rows] = src_vals[name]
    else:

        def copy() -> None:
            dst[rows] = src_vals[name][child_idx]

    return copy


def check_build(comp: Composition) -> None:
    """Build the hierarchy without a robot (no setup, no run) to surface build-time errors:
    shapes of stacked sources, per-child actuators, group configs. Raises ConfigError."""
    from types import SimpleNamespace

    from framework.backend import KinematicBackend
    from framework.events import EventLog

    stub = SimpleNamespace(backend=KinematicBackend(()), on_error="raise", events=EventLog())
    Builder(comp, stub).build()  # type: ignore[arg-type]
