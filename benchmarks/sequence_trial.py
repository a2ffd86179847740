"""Seeded trial of demos/sequence.yaml, shared by its scenario test and by hand measurements.

Success is judged on what the sequence did and on ground truth: its four steps each ended by
their own condition (not a timeout) in order, the turn turned the robot's true yaw by 90 deg
+- 20 deg, and the kick moved the ball (at least 0.3 m from where the approach found it).
``python -m benchmarks.sequence_trial 0 1 2`` prints one line per seed.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "demos" / "sequence.yaml"
STEPS = ("walk_forward", "turn_left", "approach_ball", "kick")


def _yaw(quat: object) -> float:
    w, x, y, z = (float(q) for q in quat)  # MuJoCo order
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def sequence_trial(seed: int, duration_s: float = 240.0, path: Path = DEMO) -> dict:
    """Run the demo until the sequence ends (or ``duration_s``); what happened, as a dict."""
    from framework.sequence import Sequence
    from sim.session import Session

    s = Session(path, seed=seed, on_error="log")
    rt, body = s.runtimes[0], s.controlled[0]
    seq = next(b for ly in rt.layers for b in ly.behaviors if isinstance(b, Sequence))
    yaw: dict[str, float] = {}
    ball_at_kick = None
    t = 0.0
    while t < duration_s and seq.status in ("idle", "running"):
        s.run(0.25)
        t += 0.25
        truth = body.frame.truth
        k = seq.history[-1].name if seq.history else ""
        yaw.setdefault(k, _yaw(truth["base_quat"]))
        if k == "kick" and ball_at_kick is None:
            ball_at_kick = truth["ball_pos"][:2].copy()
    truth = body.frame.truth
    turned = math.degrees((yaw.get("approach_ball", math.nan) - yaw.get("turn_left", math.nan)
                           + math.pi) % (2 * math.pi) - math.pi)
    moved = (math.dist(truth["ball_pos"][:2], ball_at_kick) if ball_at_kick is not None
             else 0.0)
    steps = [(r.name, r.outcome, round(r.start_s, 3), None if r.end_s is None else
              round(r.end_s, 3)) for r in seq.history]
    in_order = [r[0] for r in steps] == list(STEPS) and all(r[1] == "done" for r in steps)
    ok = bool(in_order and seq.status == "done" and abs(turned - 90.0) <= 20.0
              and moved >= 0.3)
    return {"seed": seed, "ok": ok, "status": seq.status, "steps": steps,
            "turned_deg": round(turned, 1), "ball_moved_m": round(moved, 2), "t_s": t}


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        print(sequence_trial(int(arg)), flush=True)
