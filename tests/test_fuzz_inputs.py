"""Seeded random mutations of robots/jupp.yaml: whatever they break is a ConfigError, never a crash.

Each mutant replaces a few random values of the shipped robot file (scalars, lists, whole
subtrees) with junk of another type (booleans, None, huge and non-finite numbers, strings that
look like quantities or references, empty and nested containers), deletes random keys, or
plants a deep nesting. ``jupp check``'s whole path (load, robot-less build, checks, the full
MuJoCo build with every runtime's ``setup()``) may only raise ConfigError on it; the full
build is called directly, not through the command's catch-all, so a crash that only the
catch-all would hide fails here. On a sample of mutants, ``jupp check`` and ``jupp run``
agree: a file check refuses, run refuses; a file check accepts, run does not call invalid.
The mutants are seeded: a failure names the seed, and the same seed rebuilds the same file.
"""

from __future__ import annotations

import contextlib
import copy
import io
import random
from pathlib import Path
from typing import Any

import pytest
import yaml

from framework import check as jupp_check
from framework.build import check_build
from framework.composition import load_composition
from framework.errors import ConfigError
from jupp import run as jupp_run
from sim.loader import full_build

ROOT = Path(__file__).resolve().parents[1]
BASE = yaml.safe_load((ROOT / "robots" / "jupp.yaml").read_text())

JUNK: list[Any] = [
    True, False, None, 0, -1, 3.5, 10**30, 1e308, -1e308, float("inf"), float("-inf"),
    float("nan"), "", "*", "a.b", "x/y", "abc", "1e999 m", "-5 kg", "nan m", "0 0 0 m",
    "1e9 Hz", "-0 deg", "1e6 s", "360 deg", "*.fallen", [], {}, [1, 2, 3], [[[[1]]]],
    {"x": 1}, {"kind": "robot"}, [None], ["left_knee"] * 3,
]
DEEP = "deep-nesting-marker"
N_CHECK = 120
N_AGREE = 10


def _paths(node: Any, path: tuple = ()) -> list[tuple]:
    out = [path]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*path, i))
    return out


def _nested(depth: int) -> dict:
    root = node = {}
    for _ in range(depth):
        node["n"] = {}
        node = node["n"]
    return root


def mutant(seed: int) -> dict:
    """The mutated robot file for ``seed``."""
    rng = random.Random(seed)
    data = copy.deepcopy(BASE)
    for _ in range(rng.randint(1, 3)):
        path = rng.choice(_paths(data)[1:])
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        op = rng.random()
        if op < 0.6:
            parent[path[-1]] = copy.deepcopy(rng.choice(JUNK))
        elif op < 0.9:
            del parent[path[-1]]
        elif op < 0.95:
            parent[path[-1]] = _nested(rng.choice((20, 90, 150)))
        else:
            parent[path[-1]] = DEEP  # 400 levels, written as text (the dumper recurses too)
    return data


def _write(tmp_path: Path, seed: int) -> Path:
    f = tmp_path / f"mutant_{seed}.yaml"
    text = yaml.safe_dump(mutant(seed), sort_keys=False)
    f.write_text(text.replace(DEEP, "[" * 400 + "]" * 400))
    return f


def test_mutants_differ_and_are_reproducible():
    assert mutant(1) == mutant(1)
    assert len({yaml.safe_dump(mutant(s)) for s in range(20)}) == 20
    assert all(mutant(s) != BASE for s in range(20))


def test_check_raises_only_config_errors(tmp_path):
    refused = 0
    for seed in range(N_CHECK):
        f = _write(tmp_path, seed)
        try:
            comp = load_composition(f)
            check_build(comp)
            full_build(comp)
        except ConfigError as exc:
            refused += 1
            assert exc.issues and all(str(i) for i in exc.issues), seed
        except BaseException as exc:  # the point: name the seed of any crash
            pytest.fail(f"seed {seed}: {type(exc).__name__}: {exc}")
    # most mutants break something; a few (a deleted optional key) are still valid
    assert N_CHECK // 2 < refused <= N_CHECK


@pytest.mark.parametrize("seed", range(1000, 1000 + N_AGREE))
def test_check_and_run_agree(tmp_path, seed):
    f = _write(tmp_path, seed)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        checked = jupp_check.main([str(f)])
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        ran = jupp_run.main([str(f), "--duration", "0.05"])
    if checked == 1:
        assert ran == 1 and "is invalid" in err.getvalue(), (seed, out.getvalue(), err.getvalue())
    else:
        assert "is invalid" not in err.getvalue(), (seed, err.getvalue())
