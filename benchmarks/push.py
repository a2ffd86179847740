"""``jupp bench push [--json] [--quick]``: the largest push the robot survives, per direction.

The paper's future work: "To prevent falls, we use attitude feedback to detect external
disturbances." This bench measures what that buys. For each gait (standing, walking forward at
the paper's a_p = 0.25, walking sideways at its a_r = 0.0625 to the right) and each of 8
directions (every 45 deg, REP-103: 0 = a push toward the robot's front, i.e. from behind, 90 =
toward its left), it bisects over the impulse of a short push for the largest impulse (N s) the
robot survives on every seed of a small fixed set, once open loop (the gait's attitude feedback
off) and once with feedback, side by side.

The push: fixed duration ``PUSH_S``, force = impulse / duration, horizontal, at the trunk
segment, through the backend's ``push`` capability, the one the ``scenario`` world agent
(behaviors/world/scenario.py) uses. The scenario's rows push the root body (the pelvis, at hip
height), which tips the legs rather than the trunk, so the bench calls the capability itself.

One trial: the robot file with the gait's ``feedback.enabled`` param set, the robot layer's
``walk`` command held (no skills run, as in benchmarks/walk_sim.py); the push comes after
``SETTLE_S`` (walking: fade-in and ramp done) plus a seeded fraction of one step, so the seeds
sample the gait phase; a fall is the session's ground-truth test (tilt beyond 60 deg or the
pelvis below half its start height) within ``WATCH_S`` after the push. A trial is a pure
function of its arguments (:func:`trial`), so the bisection is reproducible bit for bit.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from framework import argtypes

ROOT = Path(__file__).resolve().parent.parent
JUPP = ROOT / "robots" / "jupp.yaml"

PUSH_S = 0.1          # s: a short shove, shorter than a step (0.64 s)
SETTLE_S = 3.0        # s: the gait's 1 s fade-in and its ramp to a_p = 0.25 are over by then
WATCH_S = 3.0         # s after the push: a fall after that is no longer the push's
IMPULSE_MAX = 4.0     # N s: the bisection's upper end (1.7 m/s on 2.3 kg, far beyond a step)
DIRECTIONS_DEG = tuple(range(0, 360, 45))
#: gait -> the paper's a_Robot (a_r right, a_p forward, a_y clockwise) or None to stand
GAITS: dict[str, tuple[float, float, float] | None] = {
    "standing": None,
    "forward": (0.0, 0.25, 0.0),
    "sideways": (0.0625, 0.0, 0.0),
}
SEEDS = (11, 12)
TARGET_RATIO = 2.0    # the target: feedback survives twice the open-loop impulse
QUICK_SEEDS = (11,)


def _composition(robot: Path, feedback: bool, gains: dict[str, Any] | None = None,
                 stand_gains: dict[str, Any] | None = None) -> Path:
    """A temporary composition: the robot file with the feedback of the gait and of the stand
    switched (and, for tuning, other feedback params of either)."""
    doc = {
        "extends": str(robot),
        "world": {"ball": None},
        "agents": {"jupp": {"children": {"trunk": {"behaviors": {
            "gait": {"params": {"feedback": {**(gains or {}), "enabled": feedback}}},
            "stand": {"params": {"feedback": {**(stand_gains or {}), "enabled": feedback}}},
        }}}}},
    }
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", prefix="jupp_push_",
                                     delete=False) as fh:
        yaml.safe_dump(doc, fh, sort_keys=False)
    return Path(fh.name)


def trial(gait: str, direction_deg: float, impulse_ns: float, feedback: bool, seed: int,
          robot: str = str(JUPP), gains: dict[str, Any] | None = None,
          stand_gains: dict[str, Any] | None = None) -> bool:
    """One push: True if the robot is still up ``WATCH_S`` after it (``gains``,
    ``stand_gains``: feedback params of the gait, of the stand, that replace the robot
    file's, for tuning)."""
    return time_up(gait, direction_deg, impulse_ns, feedback, seed, robot, gains,
                   stand_gains) is None


def time_up(gait: str, direction_deg: float, impulse_ns: float, feedback: bool, seed: int,
            robot: str = str(JUPP), gains: dict[str, Any] | None = None,
            stand_gains: dict[str, Any] | None = None) -> float | None:
    """One push (as :func:`trial`): the seconds from the push to the fall, None if the robot
    is still up ``WATCH_S`` after it (the tuner's graded objective: a later fall is closer to
    a survived push)."""
    from behaviors.body.gait_engine import paper_to_rep103
    from behaviors.body.gait_equations import velocity_of
    from sim.session import Session

    rng = np.random.default_rng([seed, 4231])
    a = GAITS[gait]
    t_push = SETTLE_S + float(rng.uniform(0.0, 0.64))  # a seeded phase within one step
    f = impulse_ns / PUSH_S
    th = math.radians(direction_deg)
    path = _composition(Path(robot), feedback, gains, stand_gains)
    try:
        s = Session(path, seed=seed, on_error="raise")
    finally:
        path.unlink()
    rt = s.runtimes[0]
    robot_agent = rt.agents["jupp"]
    if a is not None:
        gait_b = next(b for ly in rt.layers if ly.agent.name == "trunk"
                      for b in ly.behaviors if b.name == "gait")
        c = gait_b.engine.c
        robot_agent.actuators["gait_enable"] = True
        robot_agent.actuators["walk"][:] = paper_to_rep103(velocity_of(np.array(a), c),
                                                           np.zeros(3))
    s.run(t_push)
    # the backend's capability "push" (the scenario world agent's, at the trunk segment)
    s.sim.backends[0].push(np.array([f * math.cos(th), f * math.sin(th), 0.0]), PUSH_S, "trunk")
    s.run(WATCH_S)
    fallen = s.stats[0].fallen_at_s
    return None if fallen is None else fallen - t_push


def largest_impulse(gait: str, direction_deg: float, feedback: bool, seeds: tuple[int, ...],
                    steps: int, robot: str = str(JUPP), gains: dict[str, Any] | None = None
                    ) -> dict[str, Any]:
    """Bisection over the impulse: the largest one survived on every seed (N s), and the
    smallest one that felled the robot on some seed (None if none did up to IMPULSE_MAX)."""
    lo, hi, fell_at = 0.0, IMPULSE_MAX, None
    if all(trial(gait, direction_deg, hi, feedback, s, robot, gains) for s in seeds):
        return {"survived_ns": hi, "fell_ns": None}
    fell_at = hi
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if all(trial(gait, direction_deg, mid, feedback, s, robot, gains) for s in seeds):
            lo = mid
        else:
            hi = fell_at = mid
    return {"survived_ns": lo, "fell_ns": fell_at}


def _job(args: tuple) -> dict[str, Any]:
    gait, direction, feedback, seeds, steps, robot = args
    return largest_impulse(gait, direction, feedback, seeds, steps, robot)


def measure(seeds: tuple[int, ...], steps: int, robot: Path = JUPP, workers: int = 1,
            log=lambda msg: None) -> list[dict[str, Any]]:
    """Every (gait, direction): the largest impulse survived open loop and with feedback."""
    keys = [(g, d) for g in GAITS for d in DIRECTIONS_DEG]
    jobs = [(g, d, fb, seeds, steps, str(robot)) for g, d in keys for fb in (False, True)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:  # each job is a pure function of its args
            results = list(pool.map(_job, jobs))
    else:
        results = []
        for i, job in enumerate(jobs):
            results.append(_job(job))
            log(f"  push {i + 1}/{len(jobs)}: {job[0]} {job[1]} deg "
                f"{'feedback' if job[2] else 'open loop'}: {results[-1]['survived_ns']:g} N s")
    return [compare(g, d, results[2 * i], results[2 * i + 1]) for i, (g, d) in enumerate(keys)]


def compare(gait: str, direction_deg: float, op: dict[str, Any], fb: dict[str, Any]
            ) -> dict[str, Any]:
    """One row of the table from the open-loop and the feedback bisection."""
    if op["survived_ns"] > 0:
        ratio = fb["survived_ns"] / op["survived_ns"]
    else:  # open loop fell to the smallest probe: any survival with feedback is a gain
        ratio = None if fb["survived_ns"] > 0 else 1.0  # None: unbounded (JSON has no inf)
    return {"gait": gait, "direction_deg": direction_deg, "open_loop_ns": op["survived_ns"],
            "open_loop_fell_ns": op["fell_ns"], "feedback_ns": fb["survived_ns"],
            "feedback_fell_ns": fb["fell_ns"], "ratio": ratio,
            "target_met": ratio is None or ratio >= TARGET_RATIO}


def print_report(r: dict[str, Any]) -> None:
    print(f"jupp bench push: {r['robot']}, pushes of {r['push_s']:g} s at the trunk, "
          f"seeds {r['seeds']}, {r['steps']} bisection steps over 0-{r['impulse_max_ns']:g} N s")
    print("direction: where the push points, REP-103 (0 = forward, i.e. pushed from behind, "
          "90 = to the robot's left)")
    print()
    head = f"{'gait':<9} {'dir deg':>7} {'open loop N s':>13} {'feedback N s':>12} {'ratio':>6}"
    print(head)
    print("-" * len(head))
    for d in r["rows"]:
        ratio = "inf" if d["ratio"] is None else f"{d['ratio']:.2f}"
        short = "" if d["target_met"] else f"  < {TARGET_RATIO:g}x"
        print(f"{d['gait']:<9} {d['direction_deg']:>7} {d['open_loop_ns']:>13.3f} "
              f"{d['feedback_ns']:>12.3f} {ratio:>6}{short}")
    s = r["summary"]
    print()
    print(f"feedback >= {TARGET_RATIO:g}x open loop in {s['target_met']} of {s['rows']} "
          "(gait, direction); "
          f"mean ratio {s['mean_ratio'] if s['mean_ratio'] is None else round(s['mean_ratio'], 2)}"
          " (over the finite ones)")
    print(f"cpu time {r['cpu_s']:.0f} s")


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench push", __doc__)
    ap.add_argument("--json", action="store_true", help="print the same figures as JSON "
                    "(default: a table)")
    ap.add_argument("--quick", action="store_true", help="one seed, 3 bisection steps "
                    "(smoke test; default: 2 seeds, 5 steps)")
    ap.add_argument("--seeds", type=lambda v: tuple(int(x) for x in v.split(",")), default=None,
                    help="comma-separated seeds (default: 11,12; --quick: 11)")
    ap.add_argument("--steps", type=int, default=None,
                    help="bisection steps over 0-4 N s (default 5; --quick: 3)")
    ap.add_argument("--workers", type=int, default=1, help="processes (default 1; results "
                    "are the same for any number)")
    ap.add_argument("--robot", type=Path, default=JUPP, help="robot file (default "
                    "robots/jupp.yaml)")
    args = ap.parse_args(argv)
    seeds, steps = (QUICK_SEEDS, 3) if args.quick else (SEEDS, 5)
    seeds, steps = args.seeds or seeds, args.steps or steps

    def log(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    t0 = time.process_time()
    rows = measure(seeds, steps, args.robot.resolve(), args.workers, log)
    finite = [d["ratio"] for d in rows if d["ratio"] is not None]
    robot = args.robot.resolve()
    report = {
        "robot": str(robot.relative_to(ROOT) if robot.is_relative_to(ROOT) else robot),
        "push_s": PUSH_S, "settle_s": SETTLE_S, "watch_s": WATCH_S,
        "impulse_max_ns": IMPULSE_MAX, "seeds": list(seeds), "steps": steps,
        "gaits": {g: (None if a is None else list(a)) for g, a in GAITS.items()},
        "rows": rows,
        "summary": {"rows": len(rows), "target_met": sum(d["target_met"] for d in rows),
                    "mean_ratio": float(np.mean(finite)) if finite else None},
        # the parent's CPU time; with --workers the children's is not in it
        "cpu_s": time.process_time() - t0,
    }
    if args.json:
        print(json.dumps(report, indent=2, default=float, allow_nan=False))
    else:
        print_report(report)
    return 0
