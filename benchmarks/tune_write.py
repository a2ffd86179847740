"""The result of a gait study as a robot file users keep: a YAML overlay of the robot file.

``jupp tune gait ROBOT --write OUT.yaml`` writes ``extends: ROBOT`` plus the best trial's gait
params, each with a comment that records the value it replaces, the objective (the best trial's
against the robot file's own values) and the study (journal file, study name, trial). The
loader reads comments as comments, so the overlay is an ordinary robot file.

The gait's limits are moved to what the tuned gait **sustains**, measured here, not assumed:
starting from the envelope the study evaluated the winner at (benchmarks/tune_objective.py
``envelope_for``), every limit alone (forward, backward, right, left, clockwise, ccw) walks
``verify_s`` seconds on ``VERIFY_SEEDS`` (seeds the study never tuned on). A limit whose run
fell is lowered by ``SHRINK`` (and never raised again); one that walks without a fall but slower
than the objective's target speed is raised in proportion (at most by ``GROW``), for up to
``ROUNDS`` rounds; the last value that walked is written. The runs go through the rollout runner
like the study's.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent

VERIFY_SEEDS = (2000,)
SHRINK = 0.93
GROW = 1.12
ROUNDS = 3
# limit -> the directions that test it: (name, sign of the limit, axis of a_Robot)
DIRECTIONS = {
    "a_p_max": (("forward", 1.0, 1),),
    "a_p_min": (("backward", 1.0, 1),),
    "a_r_max": (("right", 1.0, 0), ("left", -1.0, 0)),
    "a_y_max": (("turn cw", 1.0, 2), ("turn ccw", -1.0, 2)),
}


def sustain(robot: str, params: dict[str, float], a: list[float], seed: int,
            duration_s: float) -> dict[str, Any]:
    """Walk ``a`` (the paper's a_Robot) for ``duration_s``: falls and speeds (a rollout job)."""
    from benchmarks.walk_sim import WalkRig

    m = WalkRig(robot, gait_overrides=params).run(tuple(a), duration_s, seed=seed)
    return {"fell": m.fell, "t_fall_s": m.t_fall_s, "forward_mps": m.forward_mps,
            "left_mps": m.left_mps, "ccw_rps": m.ccw_rps}


def along(r: dict[str, Any], axis: int, a: float) -> float:
    """The measured speed (SI, REP-103) in the direction of the paper's command ``a`` on
    ``axis`` of a_Robot: a_r > 0 steps right (negative left), a_y > 0 turns clockwise."""
    measured = (r["left_mps"], r["forward_mps"], r["ccw_rps"])[axis]
    return math.copysign(1.0, a) * (measured if axis == 1 else -measured)


def sustained_limits(robot: Path, params: dict[str, float], limits: dict[str, float],
                     targets: dict[str, float], verify_s: float, workers: int | None = None,
                     ray_address: str | None = None) -> dict[str, dict[str, Any]]:
    """Each limit moved to where every direction it bounds walks ``verify_s`` without a fall
    at its target speed (``targets``: |m/s| or |rad/s| per limit): a limit whose run fell is
    lowered by ``SHRINK`` and not raised again; one that walks slower than its target is raised
    in proportion (at most ``GROW``). Per limit: its value and the slowest |speed| measured
    there (SI), or ``None`` when even the lowest value tried (``tried``) fell or walked the
    other way (the speed is taken along the command)."""
    good: dict[str, dict[str, Any]] = {}
    fell: dict[str, float] = {}  # the last value that fell, per limit
    capped: set[str] = set()
    todo = dict(limits)
    for _ in range(ROUNDS):
        if not todo:
            break
        jobs, index = [], []
        for lim, value in todo.items():
            for name, sign, axis in DIRECTIONS[lim]:
                a = [0.0, 0.0, 0.0]
                a[axis] = sign * value
                for seed in VERIFY_SEEDS:
                    jobs.append(Job(f"{lim} {name} seed {seed}", "benchmarks.tune_write:sustain",
                                    {"robot": str(robot), "params": {**params, **limits},
                                     "a": a, "seed": seed, "duration_s": verify_s}))
                    index.append((lim, axis, a[axis]))
        results = run_jobs(jobs, workers=workers, ray_address=ray_address,
                           progress="tune: verify limits")
        nxt = {}
        for lim, value in todo.items():
            rows = [(r, axis, ak) for r, (li, axis, ak) in zip(results, index, strict=True)
                    if li == lim]
            # speed along the command (a gait that walks the other way has walked nothing)
            speed = min(along(r, axis, ak) for r, axis, ak in rows)
            if any(r["fell"] for r, _, _ in rows) or speed <= 0.0:
                capped.add(lim)
                fell[lim] = value
                if lim not in good:  # nothing walked yet: lower it
                    nxt[lim] = round(value * SHRINK, 4)
                continue
            good[lim] = {"value": value, "speed": speed}
            if lim not in capped and speed < targets[lim]:
                nxt[lim] = round(value * min(GROW, targets[lim] / speed), 4)
        limits = {**limits, **nxt, **{k: v["value"] for k, v in good.items() if k not in nxt}}
        todo = nxt
    return {lim: good.get(lim, {"value": None, "speed": math.nan, "tried": fell.get(lim)})
            for lim in DIRECTIONS}


def write_overlay(study, study_path: Path, robot: Path, out: Path, verify_s: float = 60.0,
                  workers: int | None = None, ray_address: str | None = None) -> Path:
    """Write the study's best trial as an overlay of ``robot`` to ``out``; returns ``out``."""
    from benchmarks.tune_objective import TARGET, envelope_for
    from benchmarks.walk_sim import WalkRig, _gait_path
    from framework.yamlio import load_yaml

    best, base = study.best_trial, study.trials[0]
    params = {k: round(v, 4) for k, v in best.params.items()}
    c = WalkRig(robot, gait_overrides=params).constants
    own = WalkRig(robot).constants
    scale = study.user_attrs.get("target_scale", 1.0)
    targets = {"a_p_max": TARGET["forward"], "a_p_min": TARGET["backward"],
               "a_r_max": TARGET["sideways"], "a_y_max": TARGET["turning"]}
    limits = sustained_limits(robot, params, envelope_for(c.psi, c.leg_length_m, scale),
                              {k: v * scale for k, v in targets.items()}, verify_s,
                              workers=workers, ray_address=ray_address)
    data, _ = load_yaml(robot)
    path = _gait_path(data.get("agents") or {})
    if path is None:
        raise ValueError(f"{robot}: no behavior of type 'gait' in agents:")
    out = out.resolve()
    study_shown = _rel(study_path.resolve(), out.parent)
    start = study.user_attrs.get("start_file", _rel(robot, ROOT))
    record = (f"objective {best.value:.4f} (the start values, {start}'s: {base.value:.4f}), "
              f"study {study.study_name} in {study_shown}, trial {best.number}")
    short = f"study {study.study_name} trial {best.number}: objective {best.value:.4f}"
    lines = [
        f"# {robot.stem} with its gait tuned in simulation: `jupp tune gait "
        f"{_rel(robot, Path.cwd())} --write {_rel(out, Path.cwd())}` (benchmarks/tune.py).",
        "# CMA-ES over the free gait params; objective (benchmarks/tune_objective.py, lower is",
        "# better): falls, speed short of the targets, trunk sway and servo duty, mean over",
        f"# {len(best.user_attrs.get('seeds', []))} seeds. Best: {record}.",
        f"# Limits: moved to what the tuned gait walks for {verify_s:g} s without a fall (seed "
        f"{', '.join(map(str, VERIFY_SEEDS))}, each limit alone, both ways; benchmarks/"
        "tune_write.py).",
        f"extends: {_rel(robot, out.parent)}",
        "agents:",
    ]
    depth = 1
    for key in path:
        lines.append("  " * depth + f"{key}:")
        depth += 1
    lines.append("  " * depth + "params:")
    depth += 1
    pad = "  " * depth
    for k, v in params.items():
        lines.append(f"{pad}{k}: {v:g}  # tuned, was {getattr(own, k):g}; {short}")
    for lim, r in limits.items():
        if r["value"] is None:
            lines.append(f"{pad}# {lim}: not verified: the tuned gait fell or walked the other "
                         f"way at every value tried, down to {r['tried']:g}; the robot file's "
                         f"{getattr(own, lim):g} is inherited")
            continue
        unit = "deg/s" if lim == "a_y_max" else "cm/s"
        speed = math.degrees(r["speed"]) if lim == "a_y_max" else 100 * r["speed"]
        lines.append(f"{pad}{lim}: {r['value']:g}  # was {getattr(own, lim):g}; walks "
                     f"{speed:.1f} {unit} for {verify_s:g} s without a fall; {short}")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    return out


def _rel(p: Path, start: Path) -> str:
    return json.dumps(os.path.relpath(p, start)) if " " in str(p) else os.path.relpath(p, start)
