"""``jupp list`` and ``jupp describe NAME``: what is registered, and what one name takes.

A newcomer writing a composition needs, for every name a YAML file may use, its params (type,
unit, range, default, description: :func:`framework.params.param_rows`), what it reads (its
declared ``config_reads`` and ``sensor_reads``) and writes, and the layer it belongs in.

The layer of a behavior is not declared; it follows from the typed interface: a behavior
writes actuators of the layer it sits in, and the agent kinds declare their actuators
(``actuators_spec``), so its home is the kind (or kinds) whose actuators hold the most of what
it writes (``gait`` writes ``leg_command``, ``arm_command``, ``trunk_pitch``, ... : only
``trunk`` has them all). An actuator no kind declares (``motion``) is added by the composition
(``actuators:`` of the layer); a behavior that writes nothing (a monitor) fits any layer.
:func:`behavior_home` is also what the loader's hints use ("`gait` is a trunk-layer
behavior").
"""

from __future__ import annotations

import json
import sys
import textwrap
from typing import Any

from framework import argtypes, registry

KINDS = (("behavior", registry.BEHAVIORS), ("agent kind", registry.AGENT_KINDS),
         ("aggregator", registry.AGGREGATORS), ("sensor function", registry.SENSOR_FUNCTIONS))


def behavior_home(cls: Any) -> list[str]:
    """The agent kinds whose declared actuators hold the most of what ``cls`` writes ([]: it
    writes nothing, or nothing any kind declares)."""
    writes = set(getattr(cls, "writes", ()))
    if not writes:
        return []
    overlap = {name: len(writes & set(k.actuators_spec))
               for name, k in registry.AGENT_KINDS.items()}
    best = max(overlap.values(), default=0)
    return sorted(n for n, c in overlap.items() if c == best) if best else []


def _doc(obj: Any) -> str:
    lines = (obj.__doc__ or "").strip().splitlines()
    return argtypes.plain(lines[0]) if lines else ""


def _params_model(what: str, obj: Any) -> Any:
    return getattr(obj, "params_model", None) if what == "sensor function" else obj.Params


def _spec_text(spec: Any) -> str:
    """``(3,) float [forward m/s, left m/s, ccw rad/s]``: shape, dtype, unit or fields."""
    shape = getattr(spec, "shape", ())
    parts = [f"{tuple(shape)}" if shape else "scalar", str(getattr(spec, "dtype", ""))]
    fields = getattr(spec, "fields", None)
    if fields:
        parts.append("[" + ", ".join(f"{k} {u}".strip() for k, u in dict(fields).items()) + "]")
    elif getattr(spec, "unit", ""):
        parts.append(spec.unit)
    if getattr(spec, "optional", False):
        parts.append("(optional)")
    doc = getattr(spec, "doc", "")
    return " ".join(p for p in parts if p) + (f": {doc}" if doc else "")


def describe(name: str) -> list[dict[str, Any]]:
    """Everything registered under ``name`` (a name may be a behavior and a kind at once)."""
    from framework.params import param_rows

    out = []
    for what, reg in KINDS:
        if name not in reg:
            continue
        obj = reg.get(name)
        model = _params_model(what, obj)
        entry: dict[str, Any] = {
            "name": name, "what": what, "summary": _doc(obj),
            "module": getattr(obj, "__module__", "?"),
            "params": param_rows(model) if model is not None else [],
        }
        reads = {}
        for attr in ("config_reads", "sensor_reads"):
            decl = getattr(obj, attr, None)
            if isinstance(decl, dict) and decl:
                reads[attr] = {k: _spec_text(v) for k, v in decl.items()}
        entry.update(reads)
        if what == "behavior":
            entry["writes"] = list(getattr(obj, "writes", ()))
            home = behavior_home(obj)
            entry["layer"] = (", ".join(home) if home else
                              "any (it writes no actuator an agent kind declares)")
        elif what == "agent kind":
            entry["layer"] = "world (under world_agents:)" if obj.world_level else name
            entry["actuators"] = {k: _spec_text(v) for k, v in obj.actuators_spec.items()}
            entry["sensors"] = {k: _spec_text(v) for k, v in obj.sensors_spec.items()}
        else:
            out_spec = getattr(obj, "output", None)
            entry["layer"] = "any (a sensor of the layer that declares it)"
            if out_spec is not None:
                entry["output"] = _spec_text(out_spec)
        caps = getattr(obj, "requires_capabilities", ())
        if isinstance(caps, tuple) and caps:
            entry["needs"] = list(caps)
        out.append(entry)
    return out


def _fmt_default(v: Any) -> str:
    if v is None:
        return "-"
    text = json.dumps(v) if not isinstance(v, str) else v
    return text if len(text) <= 24 else text[:21] + "..."


def print_entry(e: dict[str, Any], width: int = 100) -> None:
    print(f"{e['name']}: {e['what']} ({e['module']})")
    print(f"  layer: {e['layer']}")
    if e["summary"]:
        print(f"  {e['summary']}")
    for key, title in (("config_reads", "reads from the parent's actuators"),
                       ("sensor_reads", "reads sensors of its layer"),
                       ("sensors", "sensors"), ("actuators", "actuators")):
        if e.get(key):
            print(f"  {title}:")
            for k, v in e[key].items():
                for line in textwrap.wrap(f"{k}: {v}", width - 4, subsequent_indent="    "):
                    print(f"    {line}")
    if e.get("writes"):
        print(f"  writes: {', '.join(e['writes'])}")
    if e.get("output"):
        for line in textwrap.wrap(f"output: {e['output']}", width - 2, subsequent_indent="    "):
            print(f"  {line}")
    if e.get("needs"):
        print(f"  needs backend capabilities: {', '.join(e['needs'])}")
    rows = e["params"]
    if not rows:
        print("  params: none")
        return
    print(f"  params ({len(rows)}):")
    name_w = max(len(r["name"]) for r in rows)
    for r in rows:
        unit = r["unit"] or "-"
        default = "(required)" if r["required"] else _fmt_default(r["default"])
        head = f"{r['name']:<{name_w}}  {r['type']}, {unit}, {r['range']}, default {default}"
        for line in textwrap.wrap(head, width - 4, subsequent_indent=" " * (name_w + 4)):
            print(f"    {line}")
        if r["description"]:
            for line in textwrap.wrap(r["description"], width - 8):
                print(f"        {line}")


def _fit(text: str, width: int = 100) -> str:
    return text if len(text) <= width else text[: width - 3].rstrip() + "..."


def print_list() -> None:
    """Every registered name, grouped by the layer it belongs in (lines of <= 100 columns)."""
    print = _print_fit
    kinds = registry.AGENT_KINDS
    print("agent kinds (each agent of a kind owns one layer):")
    for name, k in kinds.items():
        where = " (world level: under world_agents:)" if k.world_level else ""
        print(f"  {name:<20} {_doc(k)}{where}")
    by_home: dict[str, list[str]] = {}
    for name, cls in registry.BEHAVIORS.items():
        home = behavior_home(cls)
        by_home.setdefault(" or ".join(home) if home else "", []).append(name)
    print("\nbehaviors, by the layer whose actuators they write:")
    for home in sorted(by_home, key=lambda h: (h == "", h)):
        label = f"{home} layer" if home else "any layer (writes no declared actuator)"
        print(f"  {label}:")
        for name in by_home[home]:
            print(f"    {name:<18} {_doc(registry.BEHAVIORS.get(name))}")
    for title, reg in (("aggregators (aggregate: NAME, any layer)", registry.AGGREGATORS),
                       ("sensor functions (function: NAME, any layer)",
                        registry.SENSOR_FUNCTIONS),
                       ("sections (top-level keys)", registry.SECTIONS)):
        print(f"\n{title}:")
        for name, obj in reg.items():
            print(f"  {name:<20} {_doc(obj)}")
    print("\njupp describe NAME: params, reads, writes and layer of one name")


def _print_fit(text: str = "") -> None:
    sys.stdout.write(_fit(text) + "\n")


def list_main(argv: list[str]) -> int:
    ap = argtypes.command_parser("jupp list", "List every registered agent kind, behavior, "
                                 "aggregator, sensor function and section, by layer.")
    ap.add_argument("--no-entry-points", action="store_true",
                    help="do not import the jupp.plugins entry points")
    ap.add_argument("--plugin", action="append", default=[], metavar="MODULE",
                    help="also import this plugin module (repeatable)")
    args = ap.parse_args(argv)
    _load(args)
    print_list()
    return 0


def describe_main(argv: list[str]) -> int:
    ap = argtypes.command_parser(
        "jupp describe", "Describe a behavior, sensor function, aggregator or agent kind: its "
        "params (type, unit, range, default, description), what it reads and writes, its layer.")
    ap.add_argument("name", help="a registered name (jupp list shows them all)")
    ap.add_argument("--json", action="store_true", help="print the description as JSON")
    ap.add_argument("--no-entry-points", action="store_true",
                    help="do not import the jupp.plugins entry points")
    ap.add_argument("--plugin", action="append", default=[], metavar="MODULE",
                    help="also import this plugin module (repeatable)")
    args = ap.parse_args(argv)
    _load(args)
    entries = describe(args.name)
    if not entries:
        from framework.errors import closest

        names = sorted({n for _, reg in KINDS for n in reg.names()})
        near = closest(args.name, names)
        hint = f" (did you mean {near!r}?)" if near else ""
        print(f"jupp describe: {args.name!r} is not registered{hint}; jupp list shows every name",
              file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(entries, indent=2, default=str))
        return 0
    for i, e in enumerate(entries):
        if i:
            print()
        print_entry(e)
    return 0


def _load(args: Any) -> None:
    if not args.no_entry_points:
        registry.load_entry_point_plugins()
    for mod in args.plugin:
        registry.load_module(mod)
