"""Semantic validation of the agent tree, with the context to suggest the right name.

Runs after the structural (pydantic) pass. Checks, for every enabled agent (path
``agents.<root>.children.<name>...`` or ``world_agents.<root>...``):

* ``kind`` is a registered agent kind; ``params`` validate against the kind's ``Params``;
* agent names are unique across the composition (agents are addressed by name; the world
  agents share the namespace, so a name in the text log or the recording is never ambiguous);
* placement: a kind with ``world_level = True`` only under ``world_agents:``, every other kind
  only under ``agents:`` (the robots' trees);
* each sensor: ``aggregate`` is built in or registered (its ``params`` validated), every
  ``source`` names an existing child and one of its sensors (``*.x``: at least one child has x);
  ``function`` is registered, its ``inputs`` are sensors of the same layer, no cycle among
  function sensors;
* actuators: ``weighted`` arbitration only for float values;
* each behavior: ``type`` registered, ``params`` valid, every name in ``inhibits`` is an enabled
  behavior of the same layer, the inhibition graph is acyclic, every actuator in the type's
  ``writes`` exists in the layer.
"""

from __future__ import annotations

import collections.abc
import heapq
import itertools
import math
import types
import typing
from typing import Any

from pydantic import ValidationError

from framework import registry
from framework.errors import Issue, KeyPath, SourceMap, closest, describe
from framework.hints import layer_note
from framework.schema import BUILTIN_AGGREGATES, NAME_PATTERN, NAME_RULE, AgentDecl


def layer_names(decl: AgentDecl) -> tuple[set[str], set[str]]:
    """(sensor names, actuator names) of an agent: kind defaults plus YAML declarations."""
    sensors: set[str] = set(decl.sensors)
    actuators: set[str] = set(decl.actuators)
    if decl.kind in registry.AGENT_KINDS:
        cls = registry.AGENT_KINDS.get(decl.kind)
        sensors |= set(cls.sensors_spec)
        actuators |= set(cls.actuators_spec)
    return sensors, actuators


def find_cycle(graph: dict[str, list[str]]) -> list[str] | None:
    """A cycle in a directed graph as a node list (first == last), or None."""
    color: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        color[n] = 1
        stack.append(n)
        for m in graph.get(n, ()):
            if color.get(m) == 1:
                return [*stack[stack.index(m) :], m]
            if color.get(m) is None:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        color[n] = 2
        return None

    for n in sorted(graph):
        if color.get(n) is None:
            found = visit(n)
            if found:
                return found
    return None


def toposort(names: list[str], edges: dict[str, list[str]], reverse: bool = False) -> list[str]:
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


def nonfinite(v: Any, sub: KeyPath = ()) -> list[tuple[KeyPath, float]]:
    """(key path, value) of every NaN/inf float in a YAML params tree."""
    if isinstance(v, float):
        return [] if math.isfinite(v) else [(sub, v)]
    if isinstance(v, dict):
        return [x for k, e in v.items() for x in nonfinite(e, (*sub, k))]
    if isinstance(v, list):
        return [x for i, e in enumerate(v) for x in nonfinite(e, (*sub, i))]
    return []


def _numeric(annotation: Any) -> bool:
    """True for a field annotated ``float``/``int`` (or ``X | None``): a bool there is a mistake
    (YAML ``true`` would be read as 1), whatever the Params model says."""
    if annotation in (float, int):
        return True
    args = getattr(annotation, "__args__", None)
    if args and type(None) in args:
        return all(a in (float, int) for a in args if a is not type(None))
    return False


def _bools_in(annotation: Any, value: Any, sub: tuple) -> list[tuple[tuple, bool]]:
    """Booleans inside ``value`` where ``annotation`` expects a number, at any depth: the
    elements of ``list[float]``, ``tuple[float, ...]``, ``dict[str, float]``, nested models and
    unions of these (a push row ``[true, 40, 0, 0, 0.15]`` must not start at t = 1 s)."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:  # a bounded item (framework.params.bounded) is its type
        return _bools_in(args[0], value, sub)
    if isinstance(value, bool):
        return [(sub, value)] if _numeric(annotation) else []
    if origin in (typing.Union, types.UnionType):
        for a in args:  # the first container reading of the value
            if a is not type(None) and (found := _bools_in(a, value, sub)):
                return found
        return []
    if isinstance(value, list) and origin in (list, tuple, collections.abc.Sequence):
        if origin is tuple and args and args[-1] is not Ellipsis:
            pairs = zip(args, value, strict=False)
        else:
            pairs = ((args[0] if args else Any, v) for v in value)
        return [x for i, (a, v) in enumerate(pairs) for x in _bools_in(a, v, (*sub, i))]
    if isinstance(value, dict):
        if origin is dict and len(args) == 2:
            return [x for k, v in value.items() for x in _bools_in(args[1], v, (*sub, k))]
        fields = getattr(annotation, "model_fields", None)
        if isinstance(annotation, type) and fields:
            return [x for k, v in value.items() if k in fields
                    for x in _bools_in(fields[k].annotation, v, (*sub, k))]
    return []


def bool_numbers(model: Any, params: Any) -> list[tuple[tuple, bool]]:
    """(key path, value) of every boolean given where a Params model expects a number."""
    if not isinstance(params, dict):
        return []
    return _bools_in(model, params, ())


def cycle_site(
    cyc: list[str], behaviors: dict[str, Any], path: KeyPath, smap: SourceMap
) -> KeyPath:
    """Key path of the ``inhibits`` entry to blame for an inhibition cycle: an edge written in
    the top-level file (the one the user is editing, typically the one that closed the cycle
    over a base) if there is one, else the first edge of the cycle."""
    sites = []
    for u, v in itertools.pairwise(cyc):
        sites.append((*path, "behaviors", u, "inhibits", behaviors[u].inhibits.index(v)))
    for site in sites:
        m = smap.marks.get(site)
        if m is not None and m.file == smap.default_file:
            return site
    return sites[0]


def validate_agents(comp: Any, smap: SourceMap) -> list[Issue]:
    issues: list[Issue] = []
    seen: dict[str, KeyPath] = {}

    def params_issues(model: Any, params: dict[str, Any], path: KeyPath) -> None:
        from framework.composition import pydantic_issues

        reported: set[KeyPath] = set()
        try:
            model.model_validate(params)
        except ValidationError as exc:
            found = pydantic_issues(exc, path, smap, model)
            issues.extend(found)
            reported = {i.path for i in found}
        for key, v in bool_numbers(model, params):
            if (*path, *key) not in reported and (*path, *key[:1]) not in reported:
                issues.append(smap.issue((*path, *key), "a number (not true/false)",
                                         f"the boolean {str(v).lower()}"))
        # the framework's Params bases forbid NaN/inf (allow_inf_nan=False); a plain pydantic
        # model (a sensor function's, an aggregator's own base) gets the same rule unless it
        # says allow_inf_nan explicitly
        if "allow_inf_nan" not in model.model_config:
            for sub, v in nonfinite(params):
                if (*path, *sub) not in reported:
                    issues.append(
                        smap.issue(
                            (*path, *sub),
                            "a finite number (the Params model does not allow NaN/inf)",
                            repr(v),
                        )
                    )

    def registered(names: list[str], value: Any, path: KeyPath, what: str) -> bool:
        """True if ``value`` is a registered name, else one issue with the closest name."""
        if value in names:
            return True
        issues.append(
            smap.issue(
                path, f"{what} (" + ", ".join(names) + ")", repr(value), closest(str(value), names)
            )
        )
        return False

    def placement_issue(kind: str, world_kind: bool, world: bool, path: KeyPath) -> None:
        if world_kind and not world:
            issues.append(smap.issue(
                (*path, "kind"), "a robot agent kind inside a robot's tree",
                f"{kind!r}, a world-level kind",
                note="world-level agents (a referee, a game controller) act on the world, not "
                "through a robot: declare them under the top-level `world_agents:`, beside the "
                "robots (e.g. `world_agents: {referee: {kind: scenario, rate_hz: 25}}`)"))
        elif world and not world_kind:
            issues.append(smap.issue(
                (*path, "kind"), "a world-level agent kind ("
                + ", ".join(k for k, c in registry.AGENT_KINDS.items()
                            if getattr(c, "world_level", False)) + ")",
                f"{kind!r}, a robot kind",
                note="`world_agents:` holds agents of the world; a robot's agents belong in its "
                "tree under `agents:`"))

    def bad_name(name: Any, path: KeyPath) -> None:
        if not (isinstance(name, str) and NAME_PATTERN.match(name)):
            issues.append(smap.issue(path, NAME_RULE, repr(name)))

    def walk(name: str, a: AgentDecl, path: KeyPath, world: bool = False) -> None:
        if not a.enabled:
            return
        bad_name(name, path)
        for table in ("sensors", "actuators", "behaviors"):
            for item in getattr(a, table):
                bad_name(item, (*path, table, item))
        if name in seen:
            issues.append(
                smap.issue(
                    path,
                    "a unique agent name",
                    f"{name!r} again (first at {'.'.join(map(str, seen[name]))})",
                )
            )
        seen[name] = path
        kinds = registry.AGENT_KINDS.names()
        if registered(kinds, a.kind, (*path, "kind"), "a registered agent kind"):
            cls = registry.AGENT_KINDS.get(a.kind)
            params_issues(cls.Params, a.params, (*path, "params"))
            placement_issue(a.kind, bool(getattr(cls, "world_level", False)), world, path)
        sensors, actuators = layer_names(a)
        children = {c: d for c, d in a.children.items() if d.enabled}

        for sname, s in a.sensors.items():
            sp = (*path, "sensors", sname)
            if s.aggregate is not None:
                aggs = [*BUILTIN_AGGREGATES, *registry.AGGREGATORS.names()]
                known = registered(aggs, s.aggregate, (*sp, "aggregate"), "an aggregate")
                if known and s.aggregate in registry.AGGREGATORS:
                    params_issues(
                        registry.AGGREGATORS.get(s.aggregate).Params, s.params, (*sp, "params")
                    )
                elif known and s.params:
                    issues.append(
                        smap.issue(
                            (*sp, "params"), f"no params for {s.aggregate!r}", describe(s.params)
                        )
                    )
                srcs = [s.source] if isinstance(s.source, str) else list(s.source or [])
                for i, ref in enumerate(srcs):
                    rp = (*sp, "source") if isinstance(s.source, str) else (*sp, "source", i)
                    check_source(ref, children, rp)
                if (
                    isinstance(s.source, list)
                    and s.aggregate in BUILTIN_AGGREGATES
                    and len(srcs) != 1
                ):
                    issues.append(
                        smap.issue(
                            (*sp, "source"),
                            f"one source for {s.aggregate!r}",
                            f"{len(srcs)} sources",
                        )
                    )
            else:
                fns = registry.SENSOR_FUNCTIONS.names()
                if registered(fns, s.function, (*sp, "function"), "a registered sensor function"):
                    model = registry.SENSOR_FUNCTIONS.get(s.function).params_model
                    if model is not None:
                        params_issues(model, s.params, (*sp, "params"))
                    elif s.params:
                        issues.append(
                            smap.issue(
                                (*sp, "params"), f"no params for {s.function!r}", describe(s.params)
                            )
                        )
                for i, inp in enumerate(s.inputs):
                    if inp not in sensors and a.kind in registry.AGENT_KINDS:
                        issues.append(
                            smap.issue(
                                (*sp, "inputs", i),
                                f"a sensor of agent {name!r}",
                                repr(inp),
                                closest(inp, sensors),
                            )
                        )
        fgraph = {
            n: [i for i in s.inputs if i in a.sensors and a.sensors[i].function]
            for n, s in a.sensors.items()
            if s.function
        }
        cyc = find_cycle(fgraph)
        if cyc:
            issues.append(
                smap.issue(
                    (*path, "sensors", cyc[0]),
                    "sensor functions without a cycle",
                    "the cycle " + " -> ".join(cyc),
                )
            )

        for aname, act in a.actuators.items():
            if act.resolved_arbitration() == "weighted" and act.dtype != "float":
                issues.append(
                    smap.issue(
                        (*path, "actuators", aname, "arbitration"),
                        "priority for a non-float actuator",
                        "weighted",
                    )
                )

        enabled = {b: d for b, d in a.behaviors.items() if d.enabled}
        graph: dict[str, list[str]] = {}
        types = registry.BEHAVIORS.names()
        for bname, b in enabled.items():
            bp = (*path, "behaviors", bname)
            graph[bname] = []
            if registered(types, b.type, (*bp, "type"), "a registered behavior"):
                cls = registry.BEHAVIORS.get(b.type)
                params_issues(cls.Params, b.params, (*bp, "params"))
                known = a.kind in registry.AGENT_KINDS  # else the kind error says it all
                missing = [w for w in cls.writes if w not in actuators] if known else []
                if missing:
                    issues.append(
                        smap.issue(
                            (*bp, "type"),
                            f"agent {name!r} to have the actuator(s) "
                            f"{', '.join(map(repr, missing))} that {b.type!r} writes",
                            "actuators " + ", ".join(sorted(actuators))
                            if actuators
                            else "no actuators",
                            closest(missing[0], actuators),
                            note=layer_note(b.type),
                        )
                    )
            for i, target in enumerate(b.inhibits):
                if target in a.behaviors and target not in enabled:
                    continue  # inhibiting a behavior an override disabled is a no-op
                if target not in enabled:
                    issues.append(
                        smap.issue(
                            (*bp, "inhibits", i),
                            f"a behavior of agent {name!r}",
                            repr(target),
                            closest(target, enabled),
                        )
                    )
                elif target == bname:
                    issues.append(smap.issue((*bp, "inhibits", i), "another behavior", "itself"))
                else:
                    graph[bname].append(target)
        cyc = find_cycle(graph)
        if cyc:
            issues.append(
                smap.issue(
                    cycle_site(cyc, enabled, path, smap),
                    "inhibitions forming a DAG",
                    "the cycle " + " -> ".join(cyc),
                )
            )

        for cname, c in a.children.items():
            walk(cname, c, (*path, "children", cname), world)

    def check_source(ref: str, children: dict[str, AgentDecl], rp: KeyPath) -> None:
        if "." not in ref:
            issues.append(smap.issue(rp, "child.sensor or *.sensor", repr(ref)))
            return
        child, sensor = ref.split(".", 1)
        if child == "*":
            have = (
                set().union(*(layer_names(c)[0] for c in children.values())) if children else set()
            )
            kinds_known = all(c.kind in registry.AGENT_KINDS for c in children.values())
            if sensor not in have and kinds_known:
                issues.append(
                    smap.issue(rp, "a sensor some child has", repr(sensor), closest(sensor, have))
                )
            return
        if child not in children:
            issues.append(
                smap.issue(
                    rp,
                    "a child agent (" + ", ".join(children) + ")"
                    if children
                    else "a child agent (this agent has none)",
                    repr(child),
                    closest(child, children),
                )
            )
            return
        have = layer_names(children[child])[0]
        if sensor not in have and children[child].kind in registry.AGENT_KINDS:
            issues.append(
                smap.issue(rp, f"a sensor of {child!r}", repr(sensor), closest(sensor, have))
            )

    for root, a in comp.agents.items():
        walk(root, a, ("agents", root))
    for root, a in comp.world_agents.items():
        walk(root, a, ("world_agents", root), world=True)
    return issues
