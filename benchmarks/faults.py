"""``jupp bench faults [--json]``: every injected fault detected, and what the robot did.

Each row injects one fault (the composition's ``faults:`` section, sim/fault_schema.py) at
t = 2 s, to the end of a short run, into one of two activities: walking forward at 0.1 m/s
(robots/jupp.yaml with a ``walk_script`` and the fall guard) and playing (demos/striker.yaml).
The ``imu nan + push`` row also pushes the robot over at 3 s, so that the fall must be detected
without the imu (from the camera's horizon).

Per row: **detected** (a warning from the hierarchy after the onset: a sensor agent's validity
check, agents/health.py, or the joint group's tracking and saturation monitors; the onset's own
log line from the simulator does not count), the **time to detection** from the onset, the
warning's text, and the **outcome** from ground truth: ``walked on`` (upright, the trunk moved
more than 0.1 m after the onset), ``stood`` (upright, moved less), ``fell and got up``,
``fell and stayed``, and when the hierarchy detected a fall (``fall_detected_s``). The runs
use seed 0; rows run in parallel through the rollout runner (framework/rollouts.py).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent
ONSET_S = 2.0
DURATION_S = 8.0
PUSH = (3.0, (40.0, 0.0, 0.0), 0.1)  # t (s), world force (N), duration (s)
# words of the hierarchy's fault warnings (sensor checks, joint monitors)
DETECTORS = ("invalid", "tracking error", "saturated", "non-finite")

FAULTS: list[tuple[str, dict[str, Any]]] = [
    *[(f"joints {k}", {"sensor": "joints", "kind": k, **x}) for k, x in (
        ("nan", {}), ("freeze", {}), ("dropout", {}), ("bias", {"value": 0.3}),
        ("noise", {"std": 0.2}), ("latency", {"delay_s": 0.1}))],
    ("left_knee sensor nan", {"sensor": "joints", "joint": "left_knee", "kind": "nan"}),
    ("left_knee sensor freeze", {"sensor": "joints", "joint": "left_knee", "kind": "freeze"}),
    *[(f"{s} {k}", {"sensor": s, "kind": k, **x}) for s, bias, noise, delay in (
        ("accelerometer", 4.0, 25.0, 0.1), ("gyro", 0.5, 2.0, 0.1))
      for k, x in (("nan", {}), ("freeze", {}), ("dropout", {}), ("bias", {"value": bias}),
                   ("noise", {"std": noise}), ("latency", {"delay_s": delay}))],
    *[(f"compass {k}", {"sensor": "compass", "kind": k, **x}) for k, x in (
        ("nan", {}), ("freeze", {}), ("dropout", {}), ("bias", {"value": 1.0}),
        ("noise", {"std": 0.5}), ("latency", {"delay_s": 0.5}))],
    *[(f"camera {k}", {"sensor": "camera", "kind": k, **x}) for k, x in (
        ("nan", {}), ("freeze", {}), ("dropout", {}), ("blind", {}), ("bias", {"value": 1.0}),
        ("noise", {"std": 0.5}), ("latency", {"delay_s": 0.5}))],
    *[(f"left_knee servo {k}", {"servo": "left_knee", "kind": k, **x}) for k, x in (
        ("stuck", {}), ("limp", {}), ("weak", {"scale": 0.2}))],
]
IMU_PUSH = ("imu nan + push", None)

WALK = {
    "extends": str(ROOT / "robots" / "jupp.yaml"),
    "plugins": ["behaviors.robot.soccer"],
    "agents": {"jupp": {"behaviors": {
        "walk": {"type": "walk_script", "params": {"script": [[0.0, 0.1, 0.0, 0.0]]}},
        "fall_guard": {"inhibits": ["walk"]}}}},
    "world": {"ball": None},
}


def _faults(name: str, spec: dict | None) -> dict:
    if spec is None:  # the whole imu
        return {k: {"sensor": k, "kind": "nan", "start_s": ONSET_S}
                for k in ("accelerometer", "gyro")}
    return {name.replace(" ", "_"): {**spec, "start_s": ONSET_S}}


def run_row(activity: str, name: str, spec: dict | None, tmp: str) -> dict[str, Any]:
    """One fault in one activity (see the module docstring)."""
    from sim.session import Session

    base = WALK if activity == "walking" else {"extends": str(ROOT / "demos" / "striker.yaml")}
    path = Path(tmp) / f"{activity}_{name.replace(' ', '_').replace('+', 'p')}.yaml"
    path.write_text(yaml.safe_dump({**base, "faults": _faults(name, spec)}))
    t0 = time.perf_counter()
    s = Session(path, seed=0)
    b, rt = s.sim.backends[0], s.runtimes[0]
    s.run(ONSET_S)
    xy0 = np.array(b.frame.truth["base_pos"][:2])
    if spec is None:
        s.run(PUSH[0] - ONSET_S)
        b.push(np.array(PUSH[1]), PUSH[2])
        s.run(DURATION_S - PUSH[0])
    else:
        s.run(DURATION_S - ONSET_S)
    hits = [e for e in rt.events if e.level in ("warning", "error") and e.t_s >= ONSET_S
            and e.source != "sim/faults" and any(w in e.text for w in DETECTORS)]
    falls = [e for e in rt.events if e.t_s >= ONSET_S and e.source.startswith("jupp/")
             and ("fall detected" in e.text or "fallen" in e.text)]
    st = s.stats[0]
    return {"activity": activity, "fault": name, "detected": bool(hits),
            "detection_s": round(hits[0].t_s - ONSET_S, 4) if hits else None,
            "by": f"{hits[0].source}: {hits[0].text}" if hits else None,
            "outcome": _outcome(st, xy0),
            "fall_detected_s": round(falls[0].t_s, 3) if falls else None,
            "wall_s": round(time.perf_counter() - t0, 1)}


def _outcome(st, xy0: np.ndarray) -> str:
    if st.fallen_at_s is not None:
        return "fell and got up" if st.upright_at_end else "fell and stayed"
    return "walked on" if float(np.hypot(*(st.end_xy - xy0))) > 0.1 else "stood"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="jupp bench faults", description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    ap.add_argument("--only", default="", help="run the rows whose fault name contains this")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes (default: one per core)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="run the rows on a Ray cluster ('local': a local Ray runtime)")
    args = ap.parse_args(argv)
    rows_in = [("walking", n, sp) for n, sp in [*FAULTS, IMU_PUSH]]
    rows_in += [("playing", n, sp) for n, sp in FAULTS]
    rows_in = [r for r in rows_in if args.only in r[1]]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [Job(f"{a}: {n}", "benchmarks.faults:run_row",
                    {"activity": a, "name": n, "spec": sp, "tmp": tmp}) for a, n, sp in rows_in]
        rows = run_jobs(jobs, workers=args.workers, ray_address=args.ray, progress="faults")
    undetected = [f"{r['activity']}: {r['fault']}" for r in rows if not r["detected"]]
    out = {"onset_s": ONSET_S, "duration_s": DURATION_S, "rows": rows,
           "undetected": undetected, "wall_s": round(time.perf_counter() - t0, 1)}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"{'activity':9} {'fault':26} {'detected':>8} {'after s':>8}  outcome")
        for r in rows:
            d = "yes" if r["detected"] else "NO"
            ts = "" if r["detection_s"] is None else f"{r['detection_s']:.3f}"
            print(f"{r['activity']:9} {r['fault']:26} {d:>8} {ts:>8}  {r['outcome']}")
        print(f"undetected: {len(undetected)} of {len(rows)}; wall {out['wall_s']} s")
    return 0 if not undetected else 1


if __name__ == "__main__":
    raise SystemExit(main())
