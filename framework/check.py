"""``jupp check FILE...`` and ``jupp schema``: validate compositions, publish the JSON Schema.

``check`` loads each file exactly as ``jupp run`` would (plugins, ``extends``, every section),
builds the hierarchy without a robot, runs the registered checks and then every registered full
build (:func:`framework.registry.register_build`: the simulator builds its MuJoCo model and the
runtimes, ``setup()`` included, nothing is stepped), so a file it accepts never fails ``jupp
run`` on configuration grounds; it prints every issue as
``file:line: key.path: expected ..., found ... (did you mean ...?)``. Exit status 0 when every
file is valid, 1 otherwise.

``schema`` prints the JSON Schema of the composition format (framework keys plus every
registered section and, per behavior type and agent kind, its ``params``), for editors: draft-07
by default, of files as written (framework/jsonschema.py); the committed copy
``framework/composition.schema.json`` is kept equal to it by a test
(tests/framework/test_fw_schema.py); ``jupp schema --write`` refreshes it after a package
changed a section or a ``Params`` model.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from framework import argtypes
from framework.errors import ConfigError


def main(argv: list[str]) -> int:
    ap = argtypes.command_parser("jupp check", __doc__)
    ap.add_argument("files", nargs="*", help="composition or robot YAML files")
    ap.add_argument(
        "--list",
        action="store_true",
        help="list every registered agent kind, behavior, aggregator, sensor "
        "function and section (after loading the plugins)",
    )
    ap.add_argument(
        "--no-entry-points", action="store_true", help="do not import the jupp.plugins entry points"
    )
    args = ap.parse_args(argv)
    from framework.build import check_build, full_build
    from framework.composition import load_composition

    if args.list:
        print_registries(entry_points=not args.no_entry_points)
        if not args.files:
            return 0
    elif not args.files:
        ap.error("give at least one FILE (or --list)")

    bad = 0
    for f in args.files:
        try:
            comp = load_composition(f, entry_points=not args.no_entry_points)
            check_build(comp)
            full_build(comp)
        except ConfigError as exc:
            bad += 1
            for issue in exc.issues:
                print(issue)
            print(f"{f}: {len(exc.issues)} error(s)")
            continue
        n_agents = _count(comp.agents)
        n_world = _count(comp.world_agents)
        world = f", {n_world} world agent{'s' * (n_world != 1)}" if n_world else ""
        print(f"{f}: ok ({n_agents} agents{world})")
    return 1 if bad else 0


def print_registries(entry_points: bool = True) -> None:
    """Every registered name with the first line of its docstring."""
    from framework import registry

    if entry_points:
        registry.load_entry_point_plugins()
    for title, reg in (
        ("agent kinds", registry.AGENT_KINDS),
        ("behaviors", registry.BEHAVIORS),
        ("aggregators", registry.AGGREGATORS),
        ("sensor functions", registry.SENSOR_FUNCTIONS),
        ("sections", registry.SECTIONS),
    ):
        print(f"{title}:")
        for name, obj in reg.items():
            doc = (obj.__doc__ or "").strip().splitlines()
            where = getattr(obj, "__module__", "?")
            print(f"  {name:<22} {doc[0] if doc else ''}  [{where}]")
            decl = _declared(obj)
            if decl:
                print(f"  {'':<22}   {decl}")


def _declared(obj: object) -> str:
    """``reads config: walk; reads sensors: ball, gyro?; needs: push`` (? = optional)."""
    from framework.reads import is_optional

    parts = []
    for label, attr in (("reads config", "config_reads"), ("reads sensors", "sensor_reads")):
        reads = getattr(obj, attr, None)
        if isinstance(reads, dict) and reads:
            names = [k + ("?" if is_optional(v) else "") for k, v in reads.items()]
            parts.append(f"{label}: {', '.join(names)}")
    caps = getattr(obj, "requires_capabilities", ())
    if isinstance(caps, tuple) and caps:
        parts.append(f"needs: {', '.join(caps)}")
    return "; ".join(parts)


def _count(agents: dict) -> int:
    return sum(1 + _count(a.children) for a in agents.values() if a.enabled)


SCHEMA_FILE = Path(__file__).with_name("composition.schema.json")


def schema_text(entry_points: bool = True, draft: str = "07") -> str:
    """The schema as the exact text ``jupp schema`` prints (stable: sorted keys)."""
    from framework.jsonschema import composition_schema

    schema = composition_schema(entry_points=entry_points, draft=draft)
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


def schema_main(argv: list[str]) -> int:
    ap = argtypes.command_parser("jupp schema", "print the JSON Schema of the composition format")
    ap.add_argument(
        "--no-entry-points",
        action="store_true",
        help="framework keys only, no plugin sections or params",
    )
    ap.add_argument(
        "--draft",
        choices=("07", "2020-12"),
        default="07",
        help="JSON Schema dialect: draft-07 (what editors support best) or 2020-12 "
        "(default: %(default)s)",
    )
    ap.add_argument(
        "--write",
        action="store_true",
        help=f"write the draft-07 schema to {SCHEMA_FILE.name} (the committed copy) instead",
    )
    args = ap.parse_args(argv)
    if args.write and args.draft != "07":
        ap.error("--write publishes the draft-07 schema; drop --draft")
    text = schema_text(entry_points=not args.no_entry_points, draft=args.draft)
    if args.write:
        SCHEMA_FILE.write_text(text)
        print(f"wrote {SCHEMA_FILE}")
    else:
        sys.stdout.write(text)
    return 0
