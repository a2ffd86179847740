"""``jupp bench framework``: the scheduler and layers alone on a Jupp-shaped hierarchy.

The hierarchy (:mod:`benchmarks.framework_hierarchy`) has Jupp's shape and rates: a robot at
41.7 Hz, five body parts at 83.3 Hz, 19 joints at 180 Hz in one group, two or three trivial
behaviors per layer with inhibitions, aggregated sensors and per-child actuators. The backend
is :class:`framework.backend.KinematicBackend` (no physics), so the figure is the framework's
own cost.

Figures: simulated seconds per wall second (target >= 160 on one core), wall microseconds per
simulated second and per layer tick, measured with ``time.perf_counter`` over the best of
``--repeat`` runs; once plain, once with an observer attached (what the Rerun logger adds at
minimum), once with per-layer timing on and once with every behavior a no-op.
"""

from __future__ import annotations

import json
import time
from typing import Any

from benchmarks.framework_hierarchy import JOINTS, build
from framework import argtypes
from jupp.progress import track

__all__ = ["JOINTS", "build", "main", "measure", "run_once"]

VARIANTS = {
    "plain": {},
    "observer": {"observer": True},
    "timing": {"timing": True},
    "noop": {"noop": True},
}


def run_once(
    sim_s: float, observer: bool = False, timing: bool = False, noop: bool = False
) -> tuple[float, float, Any]:
    """One run; returns (wall s, cpu s, runtime)."""
    rt = build(timing=timing, noop=noop)
    if observer:
        seen = [0]

        def obs(inst, seen=seen) -> None:  # touches every view, as a logger would
            for v in inst.layers:
                seen[0] += len(v.behaviors)

        rt.add_observer(obs)
    c0, t0 = time.process_time(), time.perf_counter()
    rt.run(sim_s)
    return time.perf_counter() - t0, time.process_time() - c0, rt


def measure(sim_s: float, repeat: int) -> dict[str, dict]:
    """Best of ``repeat`` runs per variant, variants interleaved so that load from other
    processes on a shared machine hits all of them alike. Wall time is time.perf_counter;
    cpu time (time.process_time) is reported beside it."""
    from framework.runtime import tick_counts

    best = {k: [float("inf"), float("inf"), None] for k in VARIANTS}
    for _ in track(range(repeat), "jupp bench framework", unit="rounds"):
        for name, kw in VARIANTS.items():
            wall, cpu, rt = run_once(sim_s, **kw)
            b = best[name]
            b[0], b[1], b[2] = min(b[0], wall), min(b[1], cpu), rt
    rows = {}
    for name, (wall, cpu, rt) in best.items():
        ticks = tick_counts(rt)
        n_layer_ticks = sum(ticks.values())
        rows[name] = {
            "sim_s": sim_s,
            "wall_s": wall,
            "cpu_s": cpu,
            "sim_s_per_wall_s": sim_s / wall,
            "sim_s_per_cpu_s": sim_s / cpu,
            "wall_ms_per_sim_s": 1e3 * wall / sim_s,
            "layer_ticks": n_layer_ticks,
            "instants": _instants(rt),
            "us_per_layer_tick": 1e6 * wall / n_layer_ticks,
            "ticks": ticks,
        }
    return rows


def _instants(rt: Any) -> int:
    s = rt.scheduler
    upto = s.tick + 1
    times = set()
    for p in s.distinct:
        times.update(range(0, upto, p))
    return len(times)


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench framework", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--sim-s", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=12, help="runs per variant (best is reported)")
    args = ap.parse_args(argv)
    if not args.sim_s > 0 or args.sim_s == float("inf"):
        ap.error(f"--sim-s must be a positive number of seconds, got {args.sim_s:g}")
    if args.repeat < 1:
        ap.error(f"--repeat must be at least 1, got {args.repeat}")
    rows = measure(args.sim_s, args.repeat)
    target = 160.0  # the typed interface must cost nothing per tick (it was ~164 before)
    result = {
        "hierarchy": "robot 41.7 Hz, 5 body parts 83.3 Hz, 19 joints 180 Hz (one group); "
        "3/3/2 behaviors per layer",
        "target_sim_s_per_wall_s": target,
        "pass": rows["plain"]["sim_s_per_wall_s"] >= target,
        "variants": rows,
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"jupp bench framework: {result['hierarchy']}")
    print(
        f"best of {args.repeat} runs of {args.sim_s:g} simulated s, KinematicBackend (no physics)"
    )
    head = (
        "variant",
        "sim s/wall s",
        "sim s/cpu s",
        "wall ms/sim s",
        "us/layer tick",
        "layer ticks",
        "instants",
    )
    print(f"{head[0]:<10}" + "".join(f"{h:>15}" for h in head[1:]))
    for name, r in rows.items():
        cells = (
            f"{r['sim_s_per_wall_s']:.1f}",
            f"{r['sim_s_per_cpu_s']:.1f}",
            f"{r['wall_ms_per_sim_s']:.2f}",
            f"{r['us_per_layer_tick']:.2f}",
            str(r["layer_ticks"]),
            str(r["instants"]),
        )
        print(f"{name:<10}" + "".join(f"{c:>15}" for c in cells))
    ticks = ", ".join(f"{k} {v}" for k, v in rows["plain"]["ticks"].items())
    print(f"ticks per run: {ticks}")
    plain = rows["plain"]
    if plain["wall_s"] > 1.25 * plain["cpu_s"]:
        print(
            f"note: wall time was {plain['wall_s'] / plain['cpu_s']:.1f}x cpu time: other "
            "processes competed for the core; sim s/cpu s is the framework's one-core cost"
        )
    verdict = "PASS" if result["pass"] else "FAIL"
    print(f"target >= {target:g} simulated s per wall s (plain): {verdict}")
    return 0
