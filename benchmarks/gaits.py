"""``jupp bench gaits [--json]``: the striker with the default and the tuned gait, same seeds.

Rows: demos/striker.yaml (robots/jupp.yaml, the paper's gait constants) and
demos/striker_fast.yaml (robots/jupp_fast.yaml, the gait ``jupp tune gait`` found, with the
walking skills' speeds raised to its limits), each on the same seeds (from 100 on, like
``jupp bench soccer``); success = the whole ball behind the yellow goal line between the posts
within 120 s, the robot never leaving the field (benchmarks/soccer_trials.py). Per row: goals /
seeds and the mean time to goal over the scored trials, and over the seeds both scored on (the
fair comparison of speed). The trials run through the rollout runner.
"""

from __future__ import annotations

import json
from typing import Any

from benchmarks.soccer_trials import ROOT
from framework import argtypes
from framework.rollouts import Job, run_jobs

DEMOS = (("default gait", "striker.yaml"), ("tuned gait", "striker_fast.yaml"))
LIMIT_S = 120.0


def trial(demo: str, seed: int, limit_s: float) -> dict[str, Any]:
    """One striker run (a rollout job): scored, time, why it ended."""
    from benchmarks.soccer_trials import scoring_trial

    ok, t, why = scoring_trial(ROOT / "demos" / demo, seed, limit_s)
    return {"scored": bool(ok), "t_s": float(t), "why": why}


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench gaits", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--seeds", type=int, default=10, help="seeds per demo (default 10)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes (default one per core)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="run on a Ray cluster ('local': a local Ray runtime; default: local "
                         "worker processes)")
    args = ap.parse_args(argv)
    seeds = list(range(100, 100 + args.seeds))
    jobs = [Job(f"{demo} seed {s}", "benchmarks.gaits:trial",
                {"demo": demo, "seed": s, "limit_s": LIMIT_S})
            for _, demo in DEMOS for s in seeds]
    res = run_jobs(jobs, workers=args.workers, ray_address=args.ray, progress="bench gaits")
    per = {name: res[k * len(seeds):(k + 1) * len(seeds)] for k, (name, _) in enumerate(DEMOS)}
    both = [i for i in range(len(seeds)) if all(per[n][i]["scored"] for n, _ in DEMOS)]
    rows = []
    for name, demo in DEMOS:
        r = per[name]
        times = [x["t_s"] for x in r if x["scored"]]
        rows.append({"gait": name, "demo": f"demos/{demo}", "goals": len(times),
                     "seeds": len(seeds),
                     "mean_time_s": round(sum(times) / len(times), 1) if times else None,
                     "mean_time_both_scored_s": round(
                         sum(r[i]["t_s"] for i in both) / len(both), 1) if both else None,
                     "trials": r})
    if args.json:
        print(json.dumps({"bench": "gaits", "seeds": seeds, "both_scored": len(both),
                          "rows": rows}, indent=1))
    else:
        print(f"striker within {LIMIT_S:g} s, seeds {seeds[0]}-{seeds[-1]}")
        both_head = f"mean t s (both scored, {len(both)})"
        print(f"{'gait':<14} {'goals':>7} {'mean t s':>9} {both_head:>28}")
        for r in rows:
            mt, mb = (("-" if x is None else f"{x:.1f}")
                      for x in (r["mean_time_s"], r["mean_time_both_scored_s"]))
            print(f"{r['gait']:<14} {r['goals']:>3}/{r['seeds']:<3} {mt:>9} {mb:>28}")
    return 0
