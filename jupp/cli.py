"""The ``jupp`` command line.

Each subcommand lives in the module that owns the concept and exposes ``main(argv) -> int``;
this file only dispatches, so ``jupp --help`` stays fast (nothing heavy is imported until a
subcommand runs) and a newcomer finds each command next to the code it drives.
"""

from __future__ import annotations

import importlib
import sys

# name -> (module, function, one-line help)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "check": ("framework.check", "main", "validate composition or robot YAML files, no run"),
    "schema": ("framework.check", "schema_main", "print the composition format's JSON Schema"),
    "run": ("jupp.run", "main", "run a composition (demo) in simulation, optionally recording"),
    "sim": ("sim.cli", "main", "step a robot file in MuJoCo headless (or --viewer) and summarise"),
    "plot": ("behaviors.body.gait_plot", "main",
             "write figures: `jupp plot gait`, `jupp plot tune STUDY`"),
    "tune": ("benchmarks.tune", "main", "tune a robot file's gait with CMA-ES in simulation"),
}

BENCHES: dict[str, tuple[str, str]] = {
    "framework": ("benchmarks.framework", "scheduler and layers on a Jupp-shaped hierarchy"),
    "sim": ("benchmarks.sim", "bare mj_step against the full servo and sensor models"),
    "walk": ("benchmarks.walk", "the paper's walking speeds, envelope and transitions"),
    "logging": ("benchmarks.logging", "simulation speed with no, default and full Rerun logging"),
    "soccer": ("benchmarks.soccer", "soccer-skill pass rates over many seeds"),
    "faults": ("benchmarks.faults", "injected sensor and servo faults: detected, and the outcome"),
    "gaits": ("benchmarks.gaits", "the striker with the default and the tuned gait, same seeds"),
    "rollouts": ("benchmarks.rollouts", "rollout runner: evaluations per hour, 1 and 2 workers"),
}


def _usage() -> str:
    lines = ["usage: jupp COMMAND [ARGS]", "", "commands:"]
    lines += [f"  {name:<10} {help_}" for name, (_, _, help_) in COMMANDS.items()]
    lines += ["  bench      benchmarks: jupp bench NAME [--json]"]
    lines += [f"    {name:<10} {help_}" for name, (_, help_) in BENCHES.items()]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("-V", "--version"):
        from jupp import __version__

        print(f"jupp {__version__}")
        return 0
    if argv and argv[0] == "help" and len(argv) > 1:
        argv = [*argv[1:], "--help"]  # `jupp help run` == `jupp run --help`
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(_usage())
        return 0 if argv else 2
    cmd, rest = argv[0], argv[1:]
    if cmd == "bench":
        if not rest or rest[0] in ("-h", "--help"):
            print(_usage())
            return 0 if rest else 2
        if rest[0] not in BENCHES:
            print(f"jupp bench: unknown benchmark {rest[0]!r}; one of: {', '.join(BENCHES)}",
                  file=sys.stderr)
            return 2
        module = importlib.import_module(BENCHES[rest[0]][0])
        return _call(module.main, rest[1:])
    if cmd not in COMMANDS:
        print(f"jupp: unknown command {cmd!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    module_name, func, _ = COMMANDS[cmd]
    return _call(getattr(importlib.import_module(module_name), func), rest)


def _call(func, argv: list[str]) -> int:
    """Run a subcommand; Ctrl-C ends it with the conventional status 130, not a traceback."""
    try:
        return int(func(argv) or 0)
    except KeyboardInterrupt:
        print("jupp: interrupted", file=sys.stderr)
        return 130
