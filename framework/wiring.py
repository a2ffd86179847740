"""Wiring values between layers, decided at build time (part of :mod:`framework.build`).

Two directions, both without copies where memory can be shared:

* **down (configs)**: a single agent's ``config`` is its parent's actuator dict, or a
  :class:`ConfigView` giving each child its own row of the parent's per-child actuators (a
  child without a row, one that does not read that actuator, does not see it at all); a
  group gathers its ``config_reads`` (kind and behaviors) per member, as a view of the
  group's stacked array when a parent's per-child actuator covers contiguous member rows (the
  leg -> its six joints), or by a copy after the parent's act phase otherwise;
* **up (sensor sources)**: an aggregated sensor reads its source through a getter chosen for
  the source's storage (a dict entry, a group member's scalar read with ``item``, a contiguous
  slice of a group array as a fixed view). Aggregates over rows of one group array with the
  same kind and consumer period share one :class:`framework.sensors.SharedWindow`.

Shapes of aggregated sensors come from their sources (``*.x`` stacks over the children that
have ``x``, in YAML order).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from framework import registry
from framework.agent import Agent, AgentGroup, Member, RowValues
from framework.errors import KeyPath
from framework.functions import BindError, FunctionSensor
from framework.reads import is_optional
from framework.schema import BUILTIN_AGGREGATES, SensorDecl
from framework.sensors import AggregatedSensor, SharedWindow
from framework.validate import toposort
from framework.values import ValueSpec

if TYPE_CHECKING:
    from framework.build import Node
    from framework.layer import Layer


class ConfigView(Mapping[str, Any]):
    """A child's read-only view of its parent's actuators (per-child ones: its own row; the
    per-child actuators it has no row in are hidden)."""

    __slots__ = ("_hidden", "_live", "_rows", "_scalar_rows")

    def __init__(
        self, live: Mapping[str, Any], per_child: dict[str, tuple[np.ndarray, int | None]]
    ):
        self._live = live
        self._rows: dict[str, Any] = {}
        self._scalar_rows: dict[str, tuple[np.ndarray, int]] = {}
        self._hidden = frozenset(n for n, (_, k) in per_child.items() if k is None)
        for name, (arr, k) in per_child.items():
            if k is None:
                continue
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
        if r is not None:
            return r
        if key in self._hidden:
            raise KeyError(key)
        return self._live[key]

    def __contains__(self, key: object) -> bool:
        return key in self._live and key not in self._hidden

    def __iter__(self):
        return (k for k in self._live if k not in self._hidden)

    def __len__(self) -> int:
        return len(self._live) - len(self._hidden)


_EMPTY: dict[str, Any] = {}


class Wiring:
    """Builder mixin: value specs, configs and sensor sources (see module docstring)."""

    # provided by Builder
    by_name: dict[str, Node]
    nodes: list[Node]
    groups: dict[Any, AgentGroup]
    aggregated: list[AggregatedSensor]
    pending_feeds: list[tuple[Any, list[Layer], list[Layer]]]
    windows: dict[tuple[int, str, Any], SharedWindow]

    fail: Callable[[KeyPath, str, str], None]
    comp: Any
    config_reads_of: Callable[[Node], dict[str, ValueSpec]]
    issues: list[Any]
    smap: Any

    def _source_spec(self, node: Node, ref: str, path: KeyPath) -> ValueSpec | None:
        child, sname = ref.split(".", 1)
        if child == "*":
            have = [c for c in node.children if sname in c.sensor_specs]
            if len({(c.sensor_specs[sname].shape, c.sensor_specs[sname].dtype) for c in have}) > 1:
                self.fail(
                    path,
                    f"children whose {sname!r} have one shape and dtype",
                    ", ".join(f"{c.name}: {c.sensor_specs[sname].shape}" for c in have),
                )
                return None
            s = have[0].sensor_specs[sname]
            return ValueSpec(
                shape=(len(have), *s.shape),
                dtype=s.dtype,
                unit=s.unit,
                frame=s.frame,
                fields=s.fields if s.shape else None,
            )
        c = self.by_name[child]
        return c.sensor_specs[sname]

    def _sensor_spec(self, node: Node, sname: str, s: SensorDecl) -> ValueSpec:
        keys = ("shape", "dtype", "initial", "unit", "frame", "fields", "doc")
        base = ValueSpec(**{k: getattr(s, k) for k in keys})
        if s.aggregate not in BUILTIN_AGGREGATES:
            if s.aggregate is not None:
                out, what = registry.AGGREGATORS.get(s.aggregate).output, "aggregator"
            else:
                out, what = getattr(registry.SENSOR_FUNCTIONS.get(s.function), "output", None), \
                    "sensor function"
            return base if out is None else self._produced_spec(node, sname, s, out, what)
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
            shape=sp.shape,
            dtype=dtype,
            initial=s.initial,
            unit=s.unit or sp.unit,
            frame=s.frame or sp.frame,
            fields=s.fields or sp.fields,
            doc=s.doc,
        )

    def _produced_spec(
        self, node: Node, sname: str, s: SensorDecl, out: ValueSpec, what: str
    ) -> ValueSpec:
        """The spec a registered producer declares (``Aggregator.output``, a function's
        ``output=``): the YAML may leave its keys out; a key it states must agree (a unit or
        frame only where the producer declares one, else the YAML's is taken)."""
        update = {
            "initial": s.initial if "initial" in s.model_fields_set else out.initial,
            "doc": s.doc or out.doc,
        }
        for k in ("shape", "dtype", "unit", "frame", "fields"):
            mine, theirs = getattr(s, k), getattr(out, k)
            if k in ("unit", "frame") and not theirs:
                update[k] = mine
            elif k in s.model_fields_set and mine != theirs:
                name = s.aggregate or s.function
                fmt = list if k == "shape" else repr
                self.fail(
                    (*node.path, "sensors", sname, k),
                    f"the {k} {fmt(theirs)} of {what} {name!r} (or no `{k}`: it is implied)",
                    str(fmt(mine)),
                )
        return out.model_copy(update=update)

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
            pa = p.agent
            if isinstance(pa, Member):
                a.config = pa.actuators  # type: ignore[union-attr]
                continue
            per_child = {
                n: (pa.actuators[n], pa.slots(n).get(node.name))  # type: ignore[union-attr]
                for n, s in p.actuator_specs.items()
                if s.per_child
            }
            # no per-child actuators: the parent's dict itself (one lookup per read)
            a.config = (  # type: ignore[union-attr]
                ConfigView(pa.actuators, per_child) if per_child else pa.actuators
            )

    def _group_config(self, group: AgentGroup) -> None:
        cls = type(group)
        reads = self.config_reads_of(self.by_name[group.members[0].name])
        parents = {self.by_name[m.name].parent for m in group.members} - {None}
        # an optional read none of the parents has is left out (absent, as for a single agent)
        reads = {
            k: s for k, s in reads.items()
            if not is_optional(s) or any(k in p.actuator_specs for p in parents)
        }
        group.config = {k: s.allocate(group.n) for k, s in reads.items()}
        for m in group.members:
            m.config = RowValues(group.config, m.index, reads)  # type: ignore[assignment]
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
            for cname in reads:
                if cname not in pa.actuators:  # type: ignore[union-attr]
                    continue  # an optional read this parent lacks (checked in _check_reads)
                spec = pnode.actuator_specs[cname]
                dst = group.config[cname]
                slots = pa.slots(cname)  # type: ignore[union-attr]
                child_idx = [slots.get(group.members[r].name, -1) for r in rows]
                src = pa.actuators[cname]  # type: ignore[union-attr]
                if spec.per_child:
                    if src.shape[1:] != dst.shape[1:] or src.dtype != dst.dtype:
                        want = reads[cname]
                        self.fail(
                            (*pnode.path, "actuators", cname),
                            f"per-child shape {list(want.shape)} and dtype {want.dtype} (what "
                            f"{cls.kind_name!r} reads)",
                            f"shape {list(spec.shape)} and dtype {spec.dtype}",
                        )
                        continue
                    contiguous = rows == list(range(rows[0], rows[0] + len(rows)))
                    if contiguous and child_idx == list(range(len(slots))):
                        view = dst[rows[0] : rows[0] + len(rows)]
                        view[...] = src
                        pa.actuators[cname] = view  # type: ignore[union-attr]  # zero-copy share
                        continue
                    r, c = np.array(rows), np.array(child_idx)
                    copy = _copier(dst, r, pa.actuators, cname, c)
                else:
                    if tuple(spec.shape) != dst.shape[1:]:
                        want = reads[cname]
                        self.fail(
                            (*pnode.path, "actuators", cname),
                            f"shape {list(want.shape)} (what {cls.kind_name!r} reads), or "
                            "per_child: true",
                            f"shape {list(spec.shape)}",
                        )
                        continue
                    r = np.array(rows)
                    copy = _copier(dst, r, pa.actuators, cname, None)  # type: ignore[arg-type]
                copy()  # the initial values
                pnode.post_act.append(copy)  # after every act phase of the parent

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
                params = acls.Params.model_validate(s.params)
                try:  # resolved once against the composition (e.g. the field's size)
                    params = acls.bind(params, node.sensor_specs[sname], self.comp)
                except BindError as exc:
                    self._bind_issue(node, sname, exc)
                    continue
                agg = acls(params, node.sensor_specs[sname], agent.dt)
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
                agent,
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
        for sname in toposort(
            list(fn_decls),
            {n: [i for i in s.inputs if i in fn_decls] for n, s in fn_decls.items()},
            reverse=True,
        ):
            s = fn_decls[sname]
            fn = registry.SENSOR_FUNCTIONS.get(s.function)
            model = fn.params_model
            params = model.model_validate(s.params) if model is not None else None
            bind = getattr(fn, "bind", None)
            if bind is not None:  # resolved once against the inputs' specs (e.g. a field name)
                try:
                    params = bind([node.sensor_specs[i] for i in s.inputs], params, self.comp)
                except BindError as exc:
                    self._bind_issue(node, sname, exc)
                    continue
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

    def _bind_issue(self, node: Node, sname: str, exc: BindError) -> None:
        self.issues.append(
            self.smap.issue(
                (*node.path, "sensors", sname, "params", *exc.key),
                exc.expected,
                exc.found,
                exc.suggestion,
            )
        )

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


def _member_getter(agent: Agent, sname: str, spec: ValueSpec) -> Callable[[], Any]:
    if isinstance(agent, Member):
        arr = agent.group.sensors[sname]
        if not spec.shape:
            return lambda a=arr, i=agent.index: a.item(i)  # type: ignore[misc]
        view = arr[agent.index]
        return lambda v=view: v  # type: ignore[misc]
    vals = agent.sensors
    get = lambda v=vals, n=sname: v[n]  # type: ignore[misc]  # noqa: E731
    get.dict_key = (vals, sname)  # type: ignore[attr-defined]  # for _tuple_getter
    return get


def _tuple_getter(getters: list[Callable[[], Any]]) -> Callable[[], tuple[Any, ...]]:
    # sources that are entries of agents' sensor dicts (camera, compass, trunk for the soccer
    # percepts) are read by one comprehension over (dict, name) pairs, without a call each
    keys = [getattr(g, "dict_key", None) for g in getters]
    if all(k is not None for k in keys):
        return lambda ks=keys: tuple([d[n] for d, n in ks])  # type: ignore[misc]
    return lambda gs=getters: tuple([g() for g in gs])  # type: ignore[misc]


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
