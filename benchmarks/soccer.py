"""``jupp bench soccer [--json] [--seeds N]``: soccer-skill pass rates and falls over many seeds.

Rows: getting up from face down and from face up (benchmarks/scenarios/getup_face_*.yaml,
seeded joint perturbations, success = standing after 9 s); pushed over twice while walking
(demos/get_up.yaml, seeded push directions, success = each fall got up from in one attempt,
standing at 25 s); penalty (demos/penalty.yaml) and striker (demos/striker.yaml, seeded random
ball position), success = the whole ball behind the yellow goal line between the posts within
60 s / 120 s while the robot never leaves the field. Each row prints successes / seeds, the mean
time to a goal (scoring rows; the get-up rows are judged at a fixed time), the falls (per trial
and per simulated minute; the get-up rows count falls after the lying start, the pushed row
its two induced falls) and the wall time. Every fall of a scoring row is classified
(benchmarks/soccer_falls.py: active behaviors, walking command and its change in the last
second, ball contact, kick, get-up, attitude) and listed below the rows, with the activation
edges per minute of each skill (how often it switched on: flicker shows here).
The trials are benchmarks/soccer_trials.py; the tests run seeds 0-9, the benchmark seeds 100
and up, to check that the rates generalise.
"""

from __future__ import annotations

import json
import textwrap
import time

from benchmarks.soccer_falls import FALL_HEADER, fall_lines, summarize
from framework import argtypes
from framework.rollouts import Job, run_jobs

#: (row name, trial kind, argument, time limit s)
ROWS = (
    ("get up, face down", "getup", "getup_face_down.yaml", 9.0),
    ("get up, face up", "getup", "getup_face_up.yaml", 9.0),
    ("pushed twice, gets up", "push", "", 25.0),
    ("penalty within 60 s", "score", "penalty.yaml", 60.0),
    ("striker within 120 s", "score", "striker.yaml", 120.0),
)


def run_trial(kind: str, arg: str, limit_s: float, seed: int) -> dict:
    """One seeded trial as a JSON-able dict: ``ok``, ``t_s`` (scoring rows), ``falls``
    (records for scoring rows, a count otherwise), ``minutes``, ``edges``."""
    from benchmarks.soccer_trials import (
        ROOT,
        SCENARIOS,
        get_up_run,
        push_trial,
        watched_scoring_trial,
    )

    if kind == "getup":
        r = get_up_run(SCENARIOS / arg, seed, limit_s)
        return {"seed": seed, "ok": r["standing"], "t_s": None, "falls": r["falls"],
                "minutes": r["minutes"], "edges": {}}
    if kind == "push":
        standing, falls, _ = push_trial(seed)
        return {"seed": seed, "ok": standing and falls == ["getup_front", "getup_back"],
                "t_s": None, "falls": len(falls), "minutes": limit_s / 60.0, "edges": {}}
    r = watched_scoring_trial(ROOT / "demos" / arg, seed, limit_s)
    return {"seed": seed, "ok": r["scored"], "t_s": r["t_s"], "why": r["why"],
            "falls": r["falls"], "minutes": r["minutes"], "edges": r["edges"]}


def _row(name: str, trials: list[dict], wall_s: float) -> dict:
    n = len(trials)
    ok = [t for t in trials if t["ok"]]
    times = [t["t_s"] for t in ok if t["t_s"] is not None]
    minutes = sum(t["minutes"] for t in trials)
    if trials and isinstance(trials[0]["falls"], list):
        falls = summarize([{"seed": t["seed"], "minutes": t["minutes"], "falls": t["falls"]}
                           for t in trials])
        edges: dict[str, int] = {}
        for t in trials:
            for k, v in t["edges"].items():
                edges[k] = edges.get(k, 0) + v
        falls["activations_per_min"] = {k: round(v / minutes, 2) for k, v in sorted(edges.items())}
        falls["table"] = [{"seed": t["seed"], **f} for t in trials for f in t["falls"]]
    else:
        k = sum(t["falls"] for t in trials)
        falls = {"falls": k, "trials_with_falls": sum(t["falls"] > 0 for t in trials),
                 "falls_per_trial": round(k / n, 2),
                 "falls_per_min": round(k / minutes, 3) if minutes else 0.0}
    per_trial = [{"seed": t["seed"], "ok": t["ok"], "t_s": t["t_s"], "why": t.get("why"),
                  "falls": len(t["falls"]) if isinstance(t["falls"], list) else t["falls"]}
                 for t in trials]
    return {"scenario": name, "passed": len(ok), "seeds": n, "rate": len(ok) / n,
            "mean_time_s": round(sum(times) / len(times), 1) if times else None,
            "wall_s": round(wall_s, 1), **falls, "trials": per_trial}


def print_text(rows: list[dict]) -> None:
    """The rows, the falls by cause, the activation rates and the fall table (< 100 columns)."""
    print(f"{'scenario':<24} {'passed':>8} {'rate':>6} {'mean t s':>9} {'falls':>6} "
          f"{'/trial':>7} {'/min':>6} {'wall s':>8}")
    for r in rows:
        mt = "-" if r["mean_time_s"] is None else f"{r['mean_time_s']:.1f}"
        print(f"{r['scenario']:<24} {r['passed']:>4}/{r['seeds']:<3} {r['rate']:>6.0%} "
              f"{mt:>9} {r['falls']:>6} {r['falls_per_trial']:>7.2f} {r['falls_per_min']:>6.3f} "
              f"{r['wall_s']:>8}")
    scored = [r for r in rows if "table" in r]
    for r in scored:
        causes = ", ".join(f"{c} {k}" for c, k in r["by_cause"].items()) or "none"
        print(f"\n{r['scenario']}: falls by cause: {causes}")
        act = ", ".join(f"{k} {v:g}" for k, v in r["activations_per_min"].items())
        print(textwrap.fill(f"activations per minute: {act}", 98, initial_indent="  ",
                            subsequent_indent="    "))
    lines = [ln for r in scored
             for ln in fall_lines(r["scenario"], [{"seed": f["seed"], "falls": [f]}
                                                  for f in r["table"]])]
    if lines:
        print("\nfalls (walk: forward, left m/s, ccw rad/s; B ball contact, K kick, G get-up;\n"
              "att: largest |roll|/|pitch| deg, rate: deg/s, in the second before the onset)")
        print(FALL_HEADER)
        print("\n".join(lines))


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench soccer", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per scenario")
    ap.add_argument("--first-seed", type=int, default=100,
                    help="first seed (the tests use 0-9)")
    ap.add_argument("--only", default="", help="run only the rows whose name contains one of "
                    "these comma-separated words, e.g. 'striker,penalty' (default: all rows)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes of the rollout runner (default: one per core; the "
                    "results do not depend on it)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="run the trials on a Ray cluster ('local': a local Ray runtime; "
                    "default: local worker processes)")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error(f"--seeds must be at least 1, found {args.seeds}")
    if args.workers is not None and args.workers < 1:
        ap.error(f"--workers must be at least 1, found {args.workers}")
    words = [w.strip() for w in args.only.split(",") if w.strip()]
    rows_todo = [r for r in ROWS if not words or any(w in r[0] for w in words)]
    if not rows_todo:
        ap.error(f"--only {args.only!r} matches no row ({', '.join(r[0] for r in ROWS)})")
    seeds = [args.first_seed + k for k in range(args.seeds)]
    rows = []
    for name, kind, arg, limit in rows_todo:
        t0 = time.perf_counter()
        # each trial seeds itself from its kwargs: the same results for any number of workers
        jobs = [Job(f"{name} seed {s}", "benchmarks.soccer:run_trial",
                    {"kind": kind, "arg": arg, "limit_s": limit, "seed": s}) for s in seeds]
        trials = run_jobs(jobs, workers=args.workers, ray_address=args.ray,
                          progress=f"jupp bench soccer: {name}")
        rows.append(_row(name, trials, time.perf_counter() - t0))
    if args.json:
        print(json.dumps({"bench": "soccer", "rows": rows}, indent=2))
        return 0
    print_text(rows)
    return 0
