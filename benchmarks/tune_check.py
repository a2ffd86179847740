"""``jupp tune check ROBOT``: what a (tuned) robot file sustains, on seeds the study never saw.

The two sections of ``jupp bench walk`` that judge a tuned gait, in parallel through the rollout
runner: the robot file's own limits, each alone and both ways, for ``--limit-s`` (60 s) on the
first seed, and ``--transition-s`` (600 s) of abrupt random commands inside its envelope
(changed every 1-3 s; after a fall the robot is set up anew and the sequence continues) on every
seed. The defaults, seeds 0, 1, 2, make 30 simulated minutes of transitions; the study tunes on
seeds from 1000 (benchmarks/tune.py ``TUNING_SEEDS``).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.rollouts import Job, run_jobs


def limits_job(robot: str, seed: int, duration_s: float) -> list[dict[str, Any]]:
    from benchmarks.walk import limits
    from benchmarks.walk_sim import WalkRig

    return limits(WalkRig(robot), duration_s, seed, lambda msg: None)


def transitions_job(robot: str, seed: int, duration_s: float) -> dict[str, Any]:
    from benchmarks.walk import transitions
    from benchmarks.walk_sim import WalkRig

    return transitions(WalkRig(robot), duration_s, seed, lambda msg: None)


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp tune check", __doc__)
    ap.add_argument("robot", type=Path, help="robot file (e.g. robots/jupp_fast.yaml)")
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated seeds (default 0,1,2)")
    ap.add_argument("--limit-s", type=float, default=60.0,
                    help="seconds at each limit (default 60)")
    ap.add_argument("--transition-s", type=float, default=600.0,
                    help="seconds of random commands per seed (default 600)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes (default one per core)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="run on a Ray cluster ('local': a local Ray runtime)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    robot = str(args.robot.resolve())
    jobs = [Job("limits", "benchmarks.tune_check:limits_job",
                {"robot": robot, "seed": seeds[0], "duration_s": args.limit_s})]
    jobs += [Job(f"transitions seed {s}", "benchmarks.tune_check:transitions_job",
                 {"robot": robot, "seed": s, "duration_s": args.transition_s}) for s in seeds]
    res = run_jobs(jobs, workers=args.workers, ray_address=args.ray, progress="tune check")
    lim, trans = res[0], res[1:]
    falls = sum(t["falls"] for t in trans)
    report = {"robot": str(args.robot), "limit_s": args.limit_s, "limits": lim,
              "limit_falls": sum(d["falls"] for d in lim), "transitions": trans,
              "transition_total_s": args.transition_s * len(seeds), "transition_falls": falls}
    if args.json:
        print(json.dumps(report, indent=1, default=float))
        return 0
    print(f"{args.robot}: the robot file's limits, each alone for {args.limit_s:g} s "
          f"(seed {seeds[0]})")
    for d in lim:
        a = "(" + ", ".join(f"{x:.3f}" for x in d["a"]) + ")"
        print(f"  {d['row']:<9} a = {a:<24} fwd {d['forward_cm_s']:6.1f} cm/s, left "
              f"{d['left_cm_s']:6.1f} cm/s, ccw {d['turn_ccw_deg_s']:6.1f} deg/s, "
              f"falls {d['falls']}")
    for t in trans:
        at = f" at {t['fall_times_s']} s" if t["falls"] else ""
        roll = "nan" if math.isnan(t["roll_rms_deg"]) else f"{t['roll_rms_deg']:.2f}"
        print(f"transitions seed {t['seed']}: {t['commands']} commands in {t['duration_s']:g} s, "
              f"{t['falls']} falls{at}; roll RMS {roll} deg")
    print(f"transitions: {falls} falls in {report['transition_total_s'] / 60:g} simulated minutes")
    if report["limit_falls"] or falls:
        print("jupp tune check: falls", file=sys.stderr)
        return 1
    return 0
