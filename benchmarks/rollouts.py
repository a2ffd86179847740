"""``jupp bench rollouts [--json]``: evaluations per hour of the rollout runner, 1 and 2 workers.

The same batch of walking rollouts (robots/jupp.yaml forward at a_p = 0.25, ``--sim-s`` each,
a seed per job) runs through framework/rollouts.py four ways, side by side: local worker
processes and a local Ray runtime, each with 1 and 2 workers. Per way: the batch's wall time,
evaluations per hour, and the speed-up of 2 workers over 1 (a ratio of two runs of this one
bench, so the machine's other load affects both alike as far as it is steady), the CPU time per
job, and the **utilisation**: job CPU time / (wall time x workers), near 1 when the workers have
the cores to themselves; on a machine busy with other work it drops, and the speed-up with it,
which tells the runner's overhead apart from the machine's load. Every way must
return the same results (checked). The first Ray batch, which starts the runtime and its worker
processes, is a warm-up and not timed; local pools start their workers in every batch, and that
cost is in their figures.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent


def timed(**kwargs: Any) -> dict[str, Any]:
    """One walking rollout (benchmarks/tune_write.py ``sustain``) and the CPU time it took."""
    from benchmarks.tune_write import sustain

    t0 = time.process_time()
    result = sustain(**kwargs)
    return {"result": result, "cpu_s": time.process_time() - t0}


def _jobs(n: int, sim_s: float, base: int = 0) -> list[Job]:
    return [Job(f"walk {i}", "benchmarks.rollouts:timed",
                {"robot": str(ROOT / "robots" / "jupp.yaml"), "params": {},
                 "a": [0.0, 0.25, 0.0], "seed": base + i, "duration_s": sim_s})
            for i in range(n)]


def measure(n: int, sim_s: float, ray: bool) -> dict[str, Any]:
    address = "local" if ray else None
    if ray:
        run_jobs(_jobs(2, 1.0, base=10_000), workers=2, ray_address=address)  # warm-up
    out: dict[str, Any] = {"runner": "ray (local)" if ray else "local pool"}
    results = {}
    for w in (1, 2):
        t0 = time.perf_counter()
        rows = run_jobs(_jobs(n, sim_s), workers=w, ray_address=address)
        wall = time.perf_counter() - t0
        results[w] = [r["result"] for r in rows]
        cpu = sum(r["cpu_s"] for r in rows)
        out[f"wall_s_{w}"] = round(wall, 2)
        out[f"per_hour_{w}"] = round(n * 3600.0 / wall, 1)
        out[f"job_cpu_s_{w}"] = round(cpu / n, 3)
        # the share of the workers' wall time spent computing jobs: near 1 on an idle machine;
        # well below when other load takes the cores (then the speed-up says little)
        out[f"utilisation_{w}"] = round(cpu / (wall * w), 3)
    out["speedup"] = round(out["per_hour_2"] / out["per_hour_1"], 3)
    # compared as JSON: a NaN (a run too short to measure) equals itself there
    out["same_results"] = json.dumps(results[1]) == json.dumps(results[2])
    out["results"] = results[1]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench rollouts", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--jobs", type=int, default=8, help="rollouts per batch (default 8)")
    ap.add_argument("--sim-s", type=float, default=10.0,
                    help="simulated seconds per rollout (default 10)")
    ap.add_argument("--no-ray", action="store_true", help="only the local pool")
    args = ap.parse_args(argv)
    rows = [measure(args.jobs, args.sim_s, ray=False)]
    if not args.no_ray:
        import ray

        try:
            rows.append(measure(args.jobs, args.sim_s, ray=True))
        finally:
            ray.shutdown()
    same = all(r["same_results"] and json.dumps(r["results"]) == json.dumps(rows[0]["results"])
               for r in rows)
    report = {"jobs": args.jobs, "sim_s": args.sim_s, "same_results_everywhere": same,
              "rows": [{k: v for k, v in r.items() if k != "results"} for r in rows]}
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print(f"jupp bench rollouts: {args.jobs} rollouts of {args.sim_s:g} s walking per batch")
        print(f"{'runner':<12} {'1 worker /h':>12} {'2 workers /h':>13} {'speed-up':>9} "
              f"{'CPU s/job (1, 2)':>17} {'utilisation (1, 2)':>19}")
        for r in report["rows"]:
            print(f"{r['runner']:<12} {r['per_hour_1']:>12.0f} {r['per_hour_2']:>13.0f} "
                  f"{r['speedup']:>8.2f}x {r['job_cpu_s_1']:>8.2f} {r['job_cpu_s_2']:>7.2f} "
                  f"{r['utilisation_1']:>10.2f} {r['utilisation_2']:>7.2f}")
        print(f"same results for every runner and worker count: {'yes' if same else 'NO'}")
    if not same:
        print("jupp bench rollouts: results differ between runs", file=sys.stderr)
    return 0 if same else 1
