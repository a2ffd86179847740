"""The ``jupp`` command line.

Each subcommand lives in the module that owns the concept and exposes ``main(argv) -> int``;
this file only dispatches, so ``jupp --help`` stays fast (nothing heavy is imported until a
subcommand runs) and a newcomer finds each command next to the code it drives.

The dispatch is argparse's subparsers (the standard library: no dependency for a table of
names), built from the two tables below, which are the one place a command is registered: a
new command or benchmark is one entry there. ``-q`` / ``-v`` set the progress verbosity
(jupp/progress.py) for the command and every process it starts.
"""

from __future__ import annotations

import argparse
import importlib
import sys

# not framework.argtypes' formatter: importing the framework package costs half a second,
# and `jupp --help` imports nothing heavy
from jupp.progress import QUIET, VERBOSE, set_verbosity

# name -> (module, function, one-line help)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "check": ("framework.check", "main", "validate composition or robot YAML files, no run"),
    "schema": ("framework.check", "schema_main", "print the composition format's JSON Schema"),
    "list": ("framework.describe", "list_main",
             "every registered behavior, sensor and agent kind, by layer"),
    "describe": ("framework.describe", "describe_main",
                 "params (unit, range, default), reads, writes and layer of one name"),
    "merged": ("framework.merged", "main",
               "a composition after extends:, each value with the file:line it came from"),
    "run": ("jupp.run", "main", "run a composition (demo) in simulation, optionally recording"),
    "sim": ("sim.cli", "main", "step a robot file in MuJoCo headless (or --viewer) and summarise"),
    "plot": ("behaviors.body.gait_plot", "main",
             "write figures: `jupp plot gait|walk|all` (the paper's Fig. 3-8), `jupp plot tune "
             "STUDY`"),
    "tune": ("benchmarks.tune", "main", "tune a robot file's gait with CMA-ES in simulation"),
}

BENCHES: dict[str, tuple[str, str]] = {
    "framework": ("benchmarks.framework", "scheduler and layers on a Jupp-shaped hierarchy"),
    "sim": ("benchmarks.sim", "bare mj_step against the full servo and sensor models"),
    "walk": ("benchmarks.walk", "the paper's walking speeds, envelope and transitions"),
    "logging": ("benchmarks.logging", "simulation speed with no, default and full Rerun logging"),
    "soccer": ("benchmarks.soccer", "soccer-skill pass rates over many seeds"),
    "faults": ("benchmarks.faults", "injected sensor and servo faults: detected, and the outcome"),
    "push": ("benchmarks.push", "largest push survived per direction, open loop and with "
             "attitude feedback"),
    "match": ("benchmarks.match", "2 vs 2 matches: the team layer against a baseline team"),
    "gaits": ("benchmarks.gaits", "the striker with the default and the tuned gait, same seeds"),
    "rollouts": ("benchmarks.rollouts", "rollout runner: evaluations per hour, 1 and 2 workers"),
}


def build_parser() -> argparse.ArgumentParser:
    """``jupp``'s parser: one subparser per COMMANDS entry, ``bench`` with one per BENCHES entry.

    A subcommand's own options belong to its module's parser (``main(argv)``): the subparsers
    here declare none and have no ``-h``, so ``parse_known_args`` hands the rest of the command
    line to the module untouched, in order (``jupp run --help`` is the run module's help)."""
    ap = argparse.ArgumentParser(
        prog="jupp",
        description="The jupp command line: run, check and inspect compositions, benchmarks.",
        epilog="-q/-v also work after the command. Help on one command: jupp COMMAND --help",
    )
    ap.add_argument("-V", "--version", action="store_true", help="print the version and exit")
    level = ap.add_mutually_exclusive_group()
    level.add_argument("-q", "--quiet", action="store_true",
                       help="no progress output (stderr keeps errors)")
    level.add_argument("-v", "--verbose", action="store_true",
                       help="a progress line per step, also on a terminal")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", title="commands")
    for name, (_, _, help_) in COMMANDS.items():
        sub.add_parser(name, help=help_, add_help=False)
    bench = sub.add_parser(
        "bench", help="benchmarks: jupp bench NAME [--json]",
        description="Benchmarks; each prints a table, or its figures as JSON with --json.",
        epilog="Options of one benchmark: jupp bench NAME --help")
    bench.set_defaults(bench_parser=bench)
    benches = bench.add_subparsers(dest="bench", metavar="NAME", title="benchmarks")
    for name, (_, help_) in BENCHES.items():
        benches.add_parser(name, help=help_, add_help=False)
    sub.add_parser("help", help="help on a command: jupp help COMMAND", add_help=False)
    return ap


_LEVEL_FLAGS = {"-q": QUIET, "--quiet": QUIET, "-v": VERBOSE, "--verbose": VERBOSE}


def _take_level(argv: list[str]) -> tuple[list[str], int | None]:
    """-q/-v anywhere before ``--`` (no subcommand uses them for anything else)."""
    level, rest = None, []
    for i, a in enumerate(argv):
        if a == "--":
            rest += argv[i:]
            break
        if a in _LEVEL_FLAGS:
            level = _LEVEL_FLAGS[a]
        else:
            rest.append(a)
    return rest, level


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    argv, level = _take_level(argv)
    if level is not None:
        set_verbosity(level)
    ap = build_parser()
    if not argv:
        ap.print_help()
        return 2
    args, rest = ap.parse_known_args(argv)
    if args.version:
        from jupp import __version__

        print(f"jupp {__version__}")
        return 0
    if args.command is None:
        ap.error(f"unrecognized arguments: {' '.join(rest)}; give a COMMAND")
    if args.command == "help":  # `jupp help run` == `jupp run --help`
        if not rest:
            ap.print_help()
            return 0
        return main([*rest, "--help"])
    if args.command == "bench":
        if args.bench is None:  # `jupp bench`, `jupp bench --help`: the list of benchmarks
            args.bench_parser.print_help()
            return 0 if {"-h", "--help"} & set(rest) else 2
        module = importlib.import_module(BENCHES[args.bench][0])
        return _call(module.main, rest)
    module_name, func, _ = COMMANDS[args.command]
    return _call(getattr(importlib.import_module(module_name), func), rest)


def _call(func, argv: list[str]) -> int:
    """Run a subcommand; Ctrl-C ends it with the conventional status 130, not a traceback."""
    try:
        return int(func(argv) or 0)
    except BrokenPipeError:  # `jupp describe gait | head`: the reader has all it wanted
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("jupp: interrupted", file=sys.stderr)
        return 130
