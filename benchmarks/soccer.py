"""``jupp bench soccer [--json] [--seeds N]``: soccer-skill pass rates over many seeds.

Rows: getting up from face down and from face up (tests/soccer/lying*.yaml, seeded joint
perturbations, success = standing after 9 s), penalty (demos/penalty.yaml, success = the ball
crosses the yellow goal line between the posts within 60 s, the robot never leaving the field).
Each row prints successes / seeds and the wall time.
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
    ap = argparse.ArgumentParser(prog="jupp bench soccer")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args(argv)
    import sys

    sys.path.insert(0, str(ROOT))
    from tests.soccer.test_soccer_getup import get_up_trial

    rows = []
    for name, fn in (
        ("get up, face down", lambda k: get_up_trial(ROOT / "tests/soccer/lying.yaml", k)[0]),
        ("get up, face up", lambda k: get_up_trial(ROOT / "tests/soccer/lying_up.yaml", k)[0]),
        ("penalty within 60 s", penalty_trial),
    ):
        n = args.seeds if "get up" in name else max(1, args.seeds // 4)
        t0 = time.perf_counter()
        ok = sum(bool(fn(100 + k)) for k in range(n))
        rows.append({"row": name, "passed": ok, "seeds": n, "rate": ok / n,
                     "wall_s": round(time.perf_counter() - t0, 1)})
    if args.json:
        print(json.dumps({"bench": "soccer", "rows": rows}, indent=2))
    else:
        print(f"{'scenario':<24} {'passed':>8} {'rate':>6} {'wall s':>8}")
        for r in rows:
            print(f"{r['row']:<24} {r['passed']:>4}/{r['seeds']:<3} {r['rate']:>6.0%} "
                  f"{r['wall_s']:>8}")
    return 0
