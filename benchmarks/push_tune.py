"""``python -m benchmarks.push_tune``: tune the gait's attitude-feedback gains on pushes (CMA-ES).

The objective is the push bench's own trial (benchmarks/push.py :func:`trial`), not a proxy:
for every (gait, direction) row a push of ``MULTIPLES`` times the row's open-loop threshold
(``OPEN_LOOP_NS``, measured by `jupp bench push` with feedback off), on the tuning seeds, and
the score is the mean over those pushes of 1 for a survived one and, for a fall, half the
fraction of the watch it stayed up (graded: a later fall is nearer). The tuning seeds are not
the bench's (11, 12), so the bench's table is measured on seeds the gains never saw. Each
candidate's trials are independent jobs of framework.rollouts.run_jobs, so the result is the
same for any number of workers. Only the step (lunge), posture and slowing gains are searched;
the reference learning, the dead bands and the slowing-down bounds stay as robots/jupp.yaml
has them.

The search runs in a normalised space (every gain in [0, 1] of its range, ``SPACE``), so one
CMA step size fits all; the best candidate so far is written after every generation.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.push import DIRECTIONS_DEG, GAITS, JUPP, WATCH_S

#: gain -> (low, high) of the search, in the gain's unit (attitude_feedback.py)
SPACE: dict[str, tuple[float, float]] = {
    "step_p": (0.0, 3.0), "step_p_d": (0.0, 0.5),
    "step_r": (0.0, 3.0), "step_r_d": (0.0, 0.5),
    "hip_p": (0.0, 1.5), "hip_p_d": (0.0, 0.3),
    "ankle_p": (0.0, 1.5), "ankle_p_d": (0.0, 0.3),
    "hip_r": (0.0, 1.5), "ankle_r": (0.0, 1.5),
    "widen": (0.0, 1.5), "slow_gain": (0.0, 3.0),
    "max_step_p": (0.05, 0.5), "max_step_r": (0.02, 0.2),
}
#: open-loop threshold per (gait, direction) in N s (`jupp bench push`, feedback off)
OPEN_LOOP_NS: dict[str, tuple[float, ...]] = {
    "standing": (0.5, 0.75, 1.5, 0.5, 0.25, 0.5, 1.5, 0.75),
    "forward": (0.5, 1.0, 0.75, 0.5, 0.25, 0.75, 1.25, 0.75),
    "sideways": (0.5, 0.75, 0.75, 0.75, 0.5, 0.75, 1.75, 0.75),
}
MULTIPLES = (1.25, 2.0)
SEEDS = (31,)


def gains_of(x: np.ndarray) -> dict[str, float]:
    """The gains of a point of the normalised space (clipped to [0, 1])."""
    x = np.clip(x, 0.0, 1.0)
    return {k: round(lo + float(v) * (hi - lo), 4)
            for v, (k, (lo, hi)) in zip(x, SPACE.items(), strict=True)}


def jobs_of(gains: dict[str, float], tag: str, gaits: tuple[str, ...], seeds: tuple[int, ...]
            ) -> list:
    from framework.rollouts import Job

    out = []
    for g in gaits:
        for d, op in zip(DIRECTIONS_DEG, OPEN_LOOP_NS[g], strict=True):
            for m in MULTIPLES:
                for s in seeds:
                    out.append(Job(f"{tag}/{g}/{d}/{m}/{s}", "benchmarks.push:time_up",
                                   {"gait": g, "direction_deg": d, "impulse_ns": m * op,
                                    "feedback": True, "seed": s, "robot": str(JUPP),
                                    "gains": gains}))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.push_tune",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=8, help="CMA generations (default 8)")
    ap.add_argument("--popsize", type=int, default=8, help="candidates per generation "
                    "(default 8)")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--gaits", default="forward,sideways", help="gaits to tune on "
                    "(default forward,sideways)")
    ap.add_argument("--out", type=Path, default=Path("out/push_tune.json"),
                    help="best gains so far (default out/push_tune.json)")
    args = ap.parse_args(argv)
    import cma

    from framework.rollouts import run_jobs

    gaits = tuple(args.gaits.split(","))
    assert all(g in GAITS for g in gaits)
    x0 = np.full(len(SPACE), 0.3)
    es = cma.CMAEvolutionStrategy(x0, 0.25, {"popsize": args.popsize, "bounds": [0, 1],
                                             "seed": 1, "verbose": -9})
    best: dict[str, Any] = {"score": -1.0}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    for gen in range(args.generations):
        xs = es.ask()
        cands = [gains_of(np.asarray(x)) for x in xs]
        jobs = [j for i, g in enumerate(cands) for j in jobs_of(g, f"{gen}.{i}", gaits, SEEDS)]
        t0 = time.process_time()
        res = run_jobs(jobs, workers=args.workers)
        n = len(jobs) // len(cands)
        # a survived push scores 1, a fall half its time up over the watch
        up = [1.0 if r is None else 0.5 * min(r / WATCH_S, 1.0) for r in res]
        scores = [float(np.mean(up[i * n:(i + 1) * n])) for i in range(len(cands))]
        es.tell(xs, [-s for s in scores])
        i = int(np.argmax(scores))
        if scores[i] > best["score"]:
            best = {"score": scores[i], "gains": cands[i], "generation": gen}
            args.out.write_text(json.dumps(best, indent=2))
        print(json.dumps({"generation": gen, "scores": scores, "best": best["score"],
                          "cpu_s": time.process_time() - t0}), file=sys.stderr, flush=True)
    print(json.dumps(best, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
