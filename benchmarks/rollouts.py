"""``jupp bench rollouts [--json]``: evaluations per hour of the rollout runner, 1 and 2 workers.

The same batch of walking rollouts (robots/jupp.yaml forward at a_p = 0.25, ``--sim-s`` each,
a seed per job) runs through framework/rollouts.py four ways, side by side: local worker
processes and a local Ray runtime, each with 1 and 2 workers, timed the same way (one
``run_jobs`` call, wall time from the call to its return). Per way: evaluations per hour and
the speed-up of 2 workers over 1 (a ratio of two runs of this one bench, so the machine's other
load affects both alike as far as it is steady), and where the CPU went:

- **job**: the CPU time of the jobs themselves (each job's own thread), per job. If it grows
  from 1 to 2 workers, the two jobs slow each other down (shared caches, memory, a machine
  busy with other work): a cost of the machine, not of the runner.
- **runner**: everything else this process tree spent during the batch, per job (sampled with
  psutil): the dispatcher, the worker processes beyond their jobs (start-up, imports, messages),
  and for Ray its runtime's own processes (raylet, GCS, agents). This is the runner's overhead.
- **utilisation**: job CPU time / (wall time x workers), near 1 when the workers have the cores
  to themselves; on a machine busy with other work it drops, and the speed-up with it.

Every way must return the same results (checked). What is **not** in the timed batches, and is
reported apart: the one-time start of the local Ray runtime (``ray.init``) with its first
batch, which also warms its worker processes (Ray keeps them for later batches, as it does
during a study). Local pools start their worker processes in every batch (``workers=1`` runs in
this process), and that cost is in their figures, under runner.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent
#: processes of the Ray runtime that are not workers (by the name they run under)
RAY_AGENTS = ("ray::DashboardAgent", "ray::RuntimeEnvAgent")


def timed(**kwargs: Any) -> dict[str, Any]:
    """One walking rollout (benchmarks/tune_write.py ``sustain``) and the CPU time it took."""
    from benchmarks.tune_write import sustain

    # this thread's time: a worker's other threads (Ray's, a sampler's) are the runner's cost
    t0 = time.thread_time()
    result = sustain(**kwargs)
    return {"result": result, "cpu_s": time.thread_time() - t0}


class TreeCPU:
    """CPU time of this process and all its descendants over a ``with`` block, per process: the
    dispatcher (this process, without the sampling thread), local workers (started and ended
    inside the block), the Ray runtime's processes and workers.

    A thread samples every descendant's CPU time every ``period_s`` (psutil), so a process that
    ends inside the block counts up to its last sample: it loses at most one period, and local
    workers end idle, after their last job.
    """

    def __init__(self, period_s: float = 0.1):
        self.period_s = period_s
        self.dispatcher_s = 0.0
        self.children: dict[int, dict[str, Any]] = {}  # pid -> name, cmdline, cpu_s

    def _sample(self, into: dict[int, float]) -> None:
        import psutil

        for p in psutil.Process().children(recursive=True):
            try:
                t = p.cpu_times()
                if p.pid not in self._info:
                    self._info[p.pid] = (p.name(), " ".join(p.cmdline()))
            except psutil.Error:  # ended between the listing and the read
                continue
            into[p.pid] = t.user + t.system

    def _run(self) -> None:
        while not self._stop.wait(self.period_s):
            self._sample(self._last)
        self._sample(self._last)
        self._own = time.thread_time()

    def __enter__(self) -> TreeCPU:
        self._info: dict[int, tuple[str, str]] = {}
        self._first: dict[int, float] = {}
        self._sample(self._first)
        self._last = dict(self._first)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._cpu0 = time.process_time()
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        self.dispatcher_s = time.process_time() - self._cpu0 - self._own
        self.children = {pid: {"name": self._info[pid][0], "cmdline": self._info[pid][1],
                               "cpu_s": v - self._first.get(pid, 0.0)}
                         for pid, v in self._last.items()}


def _is_ray_worker(p: dict[str, Any]) -> bool:
    return ((p["name"].startswith("ray::") and p["name"] not in RAY_AGENTS)
            or "default_worker.py" in p["cmdline"])


def split_cpu(tree: TreeCPU, job_cpu_s: float, ray: bool, in_process: bool) -> dict[str, float]:
    """The tree's CPU time beyond the jobs: dispatcher, workers (beyond their jobs), runtime."""
    workers = sum(p["cpu_s"] for p in tree.children.values() if not ray or _is_ray_worker(p))
    runtime = sum(p["cpu_s"] for p in tree.children.values() if ray and not _is_ray_worker(p))
    dispatcher = tree.dispatcher_s
    if in_process:
        dispatcher -= job_cpu_s
    else:
        workers -= job_cpu_s
    return {"dispatcher": dispatcher, "workers": workers, "runtime": runtime}


def _jobs(n: int, sim_s: float, base: int = 0) -> list[Job]:
    return [Job(f"walk {i}", "benchmarks.rollouts:timed",
                {"robot": str(ROOT / "robots" / "jupp.yaml"), "params": {},
                 "a": [0.0, 0.25, 0.0], "seed": base + i, "duration_s": sim_s})
            for i in range(n)]


def measure(n: int, sim_s: float, ray: bool) -> dict[str, Any]:
    address = "local" if ray else None
    out: dict[str, Any] = {"runner": "ray (local)" if ray else "local pool"}
    if ray:  # the runtime's start and its workers' first imports: reported, not timed
        t0 = time.perf_counter()
        with TreeCPU() as tree:
            run_jobs(_jobs(2, 1.0, base=10_000), workers=2, ray_address=address)
        out["start_wall_s"] = round(time.perf_counter() - t0, 2)
        out["start_cpu_s"] = round(tree.dispatcher_s + sum(
            p["cpu_s"] for p in tree.children.values()), 2)
    results = {}
    for w in (1, 2):
        t0 = time.perf_counter()
        with TreeCPU() as tree:
            rows = run_jobs(_jobs(n, sim_s), workers=w, ray_address=address)
        wall = time.perf_counter() - t0
        results[w] = [r["result"] for r in rows]
        cpu = sum(r["cpu_s"] for r in rows)
        out[f"wall_s_{w}"] = round(wall, 2)
        out[f"per_hour_{w}"] = round(n * 3600.0 / wall, 1)
        out[f"job_cpu_s_{w}"] = round(cpu / n, 3)
        split = split_cpu(tree, cpu, ray, in_process=not ray and w == 1)
        out[f"runner_cpu_s_{w}"] = round(sum(split.values()) / n, 3)
        out[f"runner_split_s_{w}"] = {k: round(v / n, 3) for k, v in split.items()}
        # the share of the workers' wall time spent computing jobs: near 1 on an idle machine;
        # well below when other load takes the cores (then the speed-up says little)
        out[f"utilisation_{w}"] = round(cpu / (wall * w), 3)
    out["speedup"] = round(out["per_hour_2"] / out["per_hour_1"], 3)
    # compared as JSON: a NaN (a run too short to measure) equals itself there
    out["same_results"] = json.dumps(results[1]) == json.dumps(results[2])
    out["results"] = results[1]
    return out


def _print(report: dict[str, Any]) -> None:
    print(f"jupp bench rollouts: {report['jobs']} rollouts of {report['sim_s']:g} s walking per "
          "batch; CPU s per job")
    print(f"{'runner':<12} {'1 worker /h':>11} {'2 workers /h':>12} {'speed-up':>8} "
          f"{'job (1, 2)':>12} {'runner (1, 2)':>14} {'utilisation':>12}")
    for r in report["rows"]:
        print(f"{r['runner']:<12} {r['per_hour_1']:>11.0f} {r['per_hour_2']:>12.0f} "
              f"{r['speedup']:>7.2f}x {r['job_cpu_s_1']:>6.3f} {r['job_cpu_s_2']:>5.3f} "
              f"{r['runner_cpu_s_1']:>7.3f} {r['runner_cpu_s_2']:>6.3f} "
              f"{r['utilisation_1']:>6.2f} {r['utilisation_2']:>5.2f}")
    for r in report["rows"]:
        for w in (1, 2):
            s = r[f"runner_split_s_{w}"]
            print(f"  {r['runner']}, {w} worker{'s' if w > 1 else ''}: runner CPU s per job "
                  f"{s['dispatcher']:.3f} dispatcher, {s['workers']:.3f} workers beyond their "
                  f"jobs, {s['runtime']:.3f} Ray runtime")
        if "start_wall_s" in r:
            print(f"  {r['runner']}: not timed above: the runtime's start (ray.init) and its "
                  f"workers' first imports, {r['start_wall_s']:.1f} s wall, "
                  f"{r['start_cpu_s']:.1f} CPU s")
    print("local pool: its worker processes start in every batch (in its runner CPU); "
          "1 worker runs in this process")
    print("same results for every runner and worker count: "
          f"{'yes' if report['same_results_everywhere'] else 'NO'}")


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
        _print(report)
    if not same:
        print("jupp bench rollouts: results differ between runs", file=sys.stderr)
    return 0 if same else 1
