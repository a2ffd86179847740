"""One parameterised test over everything jupp registers (the dm_control / Bit-Bots lesson).

For every agent kind, behavior, aggregator and sensor function that jupp's own packages register:

* some composition in the repository uses it (robots/, demos/, benchmarks/scenarios/ or a
  test fixture), so nothing registered is untested dead weight;
* the first such composition builds with every declared read and write resolved
  (``check_build``: shape, dtype, unit, frame and fields of each read, each write an actuator of
  its layer), and
* it runs for ``RUN_S`` of simulated time as a **strict** run (framework/strict_reads.py): a read
  of anything the class does not declare raises, so the declarations are complete for every code
  path the run takes (the scenario tests run strict too, covering kicks, get-ups and falls).

Test-only kinds registered by other test modules are left out: only classes whose module
belongs to jupp's packages count.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from pathlib import Path

import pytest

from framework import registry
from framework.build import check_build
from framework.composition import Composition, load_composition
from framework.schema import AgentDecl

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("agents", "behaviors", "sim", "jupp")
SEARCH = ("robots", "demos", "benchmarks/scenarios", "tests")
RUN_S = 1.5

registry.load_entry_point_plugins()


def _registered() -> list[tuple[str, str]]:
    out = []
    for what, reg in (("agent kind", registry.AGENT_KINDS), ("behavior", registry.BEHAVIORS),
                      ("aggregator", registry.AGGREGATORS),
                      ("sensor function", registry.SENSOR_FUNCTIONS)):
        for name in reg.names():
            obj = reg.get(name)
            if getattr(obj, "__module__", "").split(".")[0] in PACKAGES:
                out.append((what, name))
    return sorted(out)


def _decls(agents: dict[str, AgentDecl]) -> Iterator[AgentDecl]:
    for decl in agents.values():
        if decl.enabled:
            yield decl
            yield from _decls(decl.children)


def _uses(comp: Composition) -> set[tuple[str, str]]:
    used: set[tuple[str, str]] = set()
    for d in (*_decls(comp.agents), *_decls(comp.world_agents)):
        used.add(("agent kind", d.kind))
        used.update(("behavior", b.type) for b in d.behaviors.values() if b.enabled)
        for s in d.sensors.values():
            if s.aggregate:
                used.add(("aggregator", s.aggregate))
            if s.function:
                used.add(("sensor function", s.function))
    return used


@functools.cache
def _compositions() -> list[tuple[Path, Composition]]:
    out = []
    for folder in SEARCH:
        for path in sorted((ROOT / folder).rglob("*.yaml")):
            try:
                comp = load_composition(path)
            except Exception:  # fragments and deliberately malformed fixtures
                continue
            if comp.agents and comp.section("robot") is not None:
                out.append((path, comp))
    return out


def _first_user(what: str, name: str) -> tuple[Path, Composition] | None:
    return next(((p, c) for p, c in _compositions() if (what, name) in _uses(c)), None)


@functools.cache
def _strict_run(path: Path) -> None:
    import os

    from framework.strict_reads import ENV
    from sim.session import Session

    old = os.environ.get(ENV)
    os.environ[ENV] = "1"
    try:
        session = Session(path, seed=0, on_error="raise")
        session.run(RUN_S)
    finally:
        if old is None:
            del os.environ[ENV]
        else:
            os.environ[ENV] = old


REGISTERED = _registered()


def test_jupp_registers_its_building_blocks() -> None:
    names = {n for _, n in REGISTERED}
    assert {"robot", "trunk", "leg", "arm", "joint", "imu", "gait", "stand"} <= names


@pytest.mark.parametrize(("what", "name"), REGISTERED, ids=[f"{w}:{n}" for w, n in REGISTERED])
def test_registered_item_is_used_builds_and_declares_what_it_reads(what: str, name: str) -> None:
    hit = _first_user(what, name)
    assert hit is not None, (
        f"the {what} {name!r} is registered but no composition under {', '.join(SEARCH)} uses it")
    path, comp = hit
    check_build(comp)  # every declared read and write resolves (ConfigError otherwise)
    _strict_run(path)  # and nothing undeclared is read
