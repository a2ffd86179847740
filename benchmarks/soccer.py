"""``jupp bench soccer [--json] [--seeds N]``: soccer-skill pass rates over many seeds.

Rows: getting up from face down and from face up (tests/soccer/lying*.yaml, seeded joint
perturbations, success = standing after 9 s); pushed over twice while walking (demos/get_up.yaml,
seeded push directions, success = each fall got up from in one attempt, standing at 25 s);
penalty (demos/penalty.yaml) and striker (demos/striker.yaml, seeded random ball position),
success = the whole ball behind the yellow
goal line between the posts within 60 s / 120 s while the robot never leaves the field. Each row
prints successes / seeds, the mean time to success and the wall time. The tests run seeds 0-9
(fewer for the striker); the benchmark runs seeds 100 and up.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BALL_R = 0.033  # m, robots/jupp.yaml world.ball.radius


def scoring_trial(path: Path, seed: int, duration_s: float) -> tuple[bool, float, str]:
    """Run until the ball is in the yellow goal; (scored, time s, why it ended)."""
    from sim.session import Session

    s = Session(path, seed=seed, on_error="log")
    b = s.controlled[0]
    t = 0.0
    while t < duration_s:
        s.run(0.5)
        t += 0.5
        bx, by = b.frame.truth["ball_pos"][:2]
        rx, ry = b.frame.truth["base_pos"][:2]
        if abs(rx) > 3.0 or abs(ry) > 2.0:
            return False, t, "robot left the field"
        # the whole ball behind the goal line between the posts (0.75 m either side) scores
        if bx > 3.0 + BALL_R and abs(by) < 0.75:
            return True, t, "goal"
        if (abs(bx) > 3.0 and abs(by) >= 0.75) or bx < -3.0 - BALL_R or abs(by) > 2.0 + BALL_R:
            return False, t, "ball out"
    return False, t, "time"


def penalty_trial(seed: int, duration_s: float = 60.0) -> bool:
    return scoring_trial(ROOT / "demos/penalty.yaml", seed, duration_s)[0]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="jupp bench soccer", description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per scenario (default 20)")
    args = ap.parse_args(argv)
    import sys

    sys.path.insert(0, str(ROOT))
    from tests.soccer.test_soccer_getup import get_up_trial, push_trial

    def getup(fixture: str):
        def trial(seed: int) -> tuple[bool, float]:
            return get_up_trial(ROOT / "tests/soccer" / fixture, seed)[0], 9.0
        return trial

    def pushed(seed: int) -> tuple[bool, float]:
        standing, falls, _ = push_trial(seed)
        return standing and falls == ["getup_front", "getup_back"], 25.0

    def scoring(demo: str, limit_s: float):
        def trial(seed: int) -> tuple[bool, float]:
            ok, t, _ = scoring_trial(ROOT / "demos" / demo, seed, limit_s)
            return ok, t
        return trial

    rows = []
    # seeds from 100 on: the tests use 0-9, the benchmark checks that the rates generalise
    for name, fn in (
        ("get up, face down", getup("lying.yaml")),
        ("get up, face up", getup("lying_up.yaml")),
        ("pushed twice, gets up", pushed),
        ("penalty within 60 s", scoring("penalty.yaml", 60.0)),
        ("striker within 120 s", scoring("striker.yaml", 120.0)),
    ):
        t0 = time.perf_counter()
        res = [fn(100 + k) for k in range(args.seeds)]
        ok = [t for good, t in res if good]
        rows.append({"scenario": name, "passed": len(ok), "seeds": args.seeds,
                     "rate": len(ok) / args.seeds,
                     "mean_time_s": round(sum(ok) / len(ok), 1) if ok else None,
                     "wall_s": round(time.perf_counter() - t0, 1)})
    if args.json:
        print(json.dumps({"bench": "soccer", "rows": rows}, indent=2))
    else:
        print(f"{'scenario':<24} {'passed':>8} {'rate':>6} {'mean t s':>9} {'wall s':>8}")
        for r in rows:
            mt = "-" if r["mean_time_s"] is None else f"{r['mean_time_s']:.1f}"
            print(f"{r['scenario']:<24} {r['passed']:>4}/{r['seeds']:<3} {r['rate']:>6.0%} "
                  f"{mt:>9} {r['wall_s']:>8}")
    return 0
