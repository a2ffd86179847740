"""``jupp bench soccer [--json] [--seeds N]``: soccer-skill pass rates over many seeds.

Rows: getting up from face down and from face up (benchmarks/scenarios/getup_face_*.yaml,
seeded joint perturbations, success = standing after 9 s); pushed over twice while walking
(demos/get_up.yaml, seeded push directions, success = each fall got up from in one attempt,
standing at 25 s); penalty (demos/penalty.yaml) and striker (demos/striker.yaml, seeded random
ball position), success = the whole ball behind the yellow goal line between the posts within
60 s / 120 s while the robot never leaves the field. Each row prints successes / seeds, the mean
time to a goal (scoring rows; the get-up rows are judged at a fixed time) and the wall time.
The trials are benchmarks/soccer_trials.py; the tests run seeds 0-9, the benchmark seeds 100
and up, to check that the rates generalise.
"""

from __future__ import annotations

import json
import time

from benchmarks.soccer_trials import ROOT, SCENARIOS, get_up_trial, push_trial, scoring_trial
from framework import argtypes
from jupp.progress import Progress


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench soccer", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per scenario: 100, 101, ...")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error(f"--seeds must be at least 1, found {args.seeds}")

    def getup(fixture: str):
        def trial(seed: int) -> tuple[bool, float]:
            return get_up_trial(SCENARIOS / fixture, seed)[0], None  # judged at 9 s
        return trial

    def pushed(seed: int) -> tuple[bool, float]:
        standing, falls, _ = push_trial(seed)
        return standing and falls == ["getup_front", "getup_back"], None  # judged at 25 s

    def scoring(demo: str, limit_s: float):
        def trial(seed: int) -> tuple[bool, float]:
            ok, t, _ = scoring_trial(ROOT / "demos" / demo, seed, limit_s)
            return ok, t
        return trial

    rows = []
    scenarios = (
        ("get up, face down", getup("getup_face_down.yaml")),
        ("get up, face up", getup("getup_face_up.yaml")),
        ("pushed twice, gets up", pushed),
        ("penalty within 60 s", scoring("penalty.yaml", 60.0)),
        ("striker within 120 s", scoring("striker.yaml", 120.0)),
    )
    bar = Progress(len(scenarios) * args.seeds, "jupp bench soccer", unit="trials")
    # seeds from 100 on: the tests use 0-9, the benchmark checks that the rates generalise
    for name, fn in scenarios:
        t0 = time.perf_counter()
        res = []
        for k in range(args.seeds):
            res.append(fn(100 + k))
            bar.update(1, f"{name}, seed {100 + k}")
        ok = [t for good, t in res if good]
        times = [t for t in ok if t is not None]
        rows.append({"scenario": name, "passed": len(ok), "seeds": args.seeds,
                     "rate": len(ok) / args.seeds,
                     "mean_time_s": round(sum(times) / len(times), 1) if times else None,
                     "wall_s": round(time.perf_counter() - t0, 1)})
    bar.close()
    if args.json:
        print(json.dumps({"bench": "soccer", "rows": rows}, indent=2))
    else:
        print(f"{'scenario':<24} {'passed':>8} {'rate':>6} {'mean t s':>9} {'wall s':>8}")
        for r in rows:
            mt = "-" if r["mean_time_s"] is None else f"{r['mean_time_s']:.1f}"
            print(f"{r['scenario']:<24} {r['passed']:>4}/{r['seeds']:<3} {r['rate']:>6.0%} "
                  f"{mt:>9} {r['wall_s']:>8}")
    return 0
