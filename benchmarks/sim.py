"""``jupp bench sim [--json] [--duration S] [--repeat N] [--robot FILE] [--composition FILE]
[--layers]``.

Simulation speed, in two parts.

Simulated seconds per wall second of robots/jupp.yaml (900 Hz physics) at four levels, each
measured with ``time.perf_counter`` as the best of ``--repeat`` runs of ``--duration`` simulated
seconds from the same initial state:

1. ``bare_mj_step``: ``mujoco.mj_step(model, data, nstep=900)`` only, the actuator torques held at
   the values the servos produce while standing (so the robot stands and the contact load is
   the one of the other rows); what MuJoCo alone costs for this model.
2. ``servos``: plus the servo bank (:mod:`sim.servo`): the 300 Hz controller of all 19 servos as
   numpy, ``mj_step(nstep=3)`` between controller ticks.
3. ``servos_sensors``: :class:`sim.physics.MujocoWorld` with every sensor model (joints,
   accelerometer, gyros, compass, camera) sampled on its own period, plus ``backend.read()`` at
   180 Hz, which is how the control hierarchy drives it.
4. ``full_hierarchy``: the robot file's whole agent hierarchy (framework Runtime, joint agents,
   sensor agents and whatever behaviors the file declares) on the MuJoCo backend.

The machine is shared: the variants are run interleaved (one of each per round, ``--repeat``
rounds) so that a load change hits all of them alike, and each row reports the best round by wall
time and by process CPU time (``time.process_time``, less sensitive to other processes on a
shared machine). ``sim_s_per_cpu_s`` is the figure to compare between machines states.

The second part, ``composition``, is a whole soccer composition (``--composition``, default
demos/striker.yaml: perception, skills, gait, joints, sensor and servo models; no recording) on
the MuJoCo backend beside bare ``mj_step`` of the same world (its model with ball and field, the
same number of physics steps per simulated second, torques of a settled stand). The two are run
interleaved ``--repeat`` times; both the best and the median run are reported, and
``cpu_cost_ratio`` = CPU time of the composition / CPU time of bare physics (median runs). CPU
time, not wall time, because the machine may be shared: another process taking the core
lengthens the wall time of whichever variant it hits, not the CPU time.

``--layers`` adds one more run of the composition with ``Runtime(timing=True)``: per layer its
tick rate and the wall time of its ticks (sense + act, :attr:`framework.snapshot.LayerView.cost_s`)
per tick and per simulated second, and what the run spent outside the layers (physics, the
servo and sensor models, scheduler). The timer's own calls add a few per cent, and the figures
are wall time, so on a shared machine compare their proportions rather than their sums.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

from framework import argtypes
from framework.errors import ConfigError
from jupp.progress import track

ROOT = Path(__file__).resolve().parents[1]


def _timed(fn) -> tuple[float, float]:
    """(wall s, cpu s) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w0, time.process_time() - c0


def measure(robot: str, duration_s: float, repeat: int) -> dict:
    from framework.runtime import Runtime
    from sim.loader import load_sim

    sim = load_sim(robot)
    world, backend = sim.world, sim.backend()
    model, data = world.model, world.data
    rate = world.rate
    n_steps = round(duration_s * rate)

    # torques of a settled stand, for the bare row
    world.reset(0)
    world.advance_to(1.0)
    ctrl_stand = data.ctrl.copy()

    def bare() -> None:
        left = n_steps
        while left > 0:
            k = min(left, int(rate))
            mujoco.mj_step(model, data, nstep=k)
            left -= k

    def bare_setup() -> None:
        world.reset(0)
        data.ctrl[:] = ctrl_stand

    servos = world.servos
    period = servos.groups[0].period_steps

    def with_servos() -> None:
        step = 0
        while step < n_steps:
            servos.update(data, step)
            mujoco.mj_step(model, data, nstep=period)
            step += period

    ticks = np.arange(1, round(duration_s * 180) + 1) / 180.0

    def with_sensors() -> None:
        for t in ticks:
            backend.advance_to(t)
            backend.read()

    rt = Runtime(sim.composition, backend, on_error="raise")

    def full() -> None:
        rt.run(duration_s)

    variants = (("bare_mj_step", bare_setup, bare), ("servos", lambda: world.reset(0), with_servos),
                ("servos_sensors", lambda: world.reset(0), with_sensors),
                ("full_hierarchy", lambda: rt.reset(0), full))
    best = {name: [float("inf"), float("inf")] for name, _, _ in variants}
    for _ in track(range(repeat), "jupp bench sim: robot", unit="rounds"):
        for name, setup, fn in variants:
            setup()
            wall, cpu = _timed(fn)
            best[name][0] = min(best[name][0], wall)
            best[name][1] = min(best[name][1], cpu)
    rows = {}
    for name, (wall, cpu) in best.items():
        rows[name] = {
            "sim_s_per_wall_s": round(duration_s / wall, 2),
            "wall_ms_per_sim_s": round(1000.0 * wall / duration_s, 3),
            "sim_s_per_cpu_s": round(duration_s / cpu, 2) if cpu > 0 else None,
            "cpu_ms_per_sim_s": round(1000.0 * cpu / duration_s, 3),
        }
    base = rows["bare_mj_step"]["cpu_ms_per_sim_s"]
    for r in rows.values():
        r["cpu_cost_vs_bare"] = round(r["cpu_ms_per_sim_s"] / base, 2) if base else None
    truth = backend.read().truth
    return {
        "robot": str(robot),
        "physics_rate_hz": rate,
        "nq": model.nq, "nv": model.nv, "nbody": model.nbody, "ngeom": model.ngeom,
        "duration_s": duration_s,
        "repeat": repeat,
        "rows": rows,
        "base_height_after_full_run_m": round(float(truth["base_pos"][2]), 4),
    }


def layer_costs(path: str, duration_s: float) -> dict:
    """Per-layer tick cost of one timed run of the composition (see the module docstring)."""
    from framework.runtime import Runtime
    from sim.loader import load_sim

    sim = load_sim(path)
    rt = Runtime(sim.composition, sim.backend(), on_error="raise", timing=True)
    cost: dict[str, float] = {ly.name: 0.0 for ly in rt.layers}
    ticks: dict[str, int] = dict.fromkeys(cost, 0)

    def observe(inst) -> None:
        for v in inst.layers:
            cost[v.agent] += v.cost_s
            ticks[v.agent] += 1

    rt.add_observer(observe)
    wall, cpu = _timed(lambda: rt.run(duration_s))
    layers = {
        name: {
            "rate_hz": round(ticks[name] / duration_s, 1),
            "us_per_tick": round(1e6 * c / ticks[name], 1) if ticks[name] else 0.0,
            "ms_per_sim_s": round(1e3 * c / duration_s, 3),
        }
        for name, c in sorted(cost.items(), key=lambda kv: -kv[1])
    }
    return {
        "wall_ms_per_sim_s": round(1e3 * wall / duration_s, 3),
        "cpu_ms_per_sim_s": round(1e3 * cpu / duration_s, 3),
        "layers_ms_per_sim_s": round(1e3 * sum(cost.values()) / duration_s, 3),
        "outside_layers_ms_per_sim_s": round(1e3 * (wall - sum(cost.values())) / duration_s, 3),
        "layers": layers,
    }


def measure_composition(path: str, duration_s: float, repeat: int) -> dict:
    """Whole composition against bare ``mj_step`` of its world (see the module docstring)."""
    from framework.runtime import Runtime
    from sim.loader import load_sim

    sim = load_sim(path)
    world, backend = sim.world, sim.backend()
    model, data = world.model, world.data
    n_steps = round(duration_s * world.rate)
    world.reset(0)
    world.advance_to(1.0)
    ctrl_stand = data.ctrl.copy()

    def bare_setup() -> None:
        world.reset(0)
        data.ctrl[:] = ctrl_stand

    def bare() -> None:
        mujoco.mj_step(model, data, nstep=n_steps)

    rt = Runtime(sim.composition, backend, on_error="raise")
    variants = (("bare_mj_step", bare_setup, bare),
                ("composition", lambda: rt.reset(sim.composition.run.seed),
                 lambda: rt.run(duration_s)))
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name, _, _ in variants}
    for _ in track(range(repeat), "jupp bench sim: composition", unit="rounds"):
        for name, setup, fn in variants:
            setup()
            runs[name].append(_timed(fn))
    rows = {}
    for name, rs in runs.items():
        walls, cpus = [w for w, _ in rs], [c for _, c in rs]
        rows[name] = {
            "sim_s_per_wall_s": round(duration_s / min(walls), 2),
            "sim_s_per_cpu_s": round(duration_s / min(cpus), 2),
            "median_sim_s_per_wall_s": round(duration_s / statistics.median(walls), 2),
            "median_sim_s_per_cpu_s": round(duration_s / statistics.median(cpus), 2),
            "cpu_s": [round(c, 4) for c in cpus],
        }
    med = {name: statistics.median(c for _, c in rs) for name, rs in runs.items()}
    best = {name: min(c for _, c in rs) for name, rs in runs.items()}
    return {
        "composition": str(path),
        "duration_s": duration_s,
        "repeat": repeat,
        "rows": rows,
        "cpu_cost_ratio": round(med["composition"] / med["bare_mj_step"], 3),
        "cpu_cost_ratio_best": round(best["composition"] / best["bare_mj_step"], 3),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench sim", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--duration", type=argtypes.seconds, default=10.0,
                    help="simulated seconds per run (> 0)")
    ap.add_argument("--repeat", type=argtypes.count, default=3,
                    help="runs per row, best is reported (>= 1)")
    ap.add_argument("--robot", default=str(ROOT / "robots" / "jupp.yaml"),
                    help="robot file of the bare-physics rows")
    ap.add_argument("--composition", default=str(ROOT / "demos" / "striker.yaml"),
                    help="composition of the whole-composition rows ('' to skip them)")
    ap.add_argument("--layers", action="store_true",
                    help="add a timed run of the composition: tick cost per layer")
    args = ap.parse_args(argv)
    try:
        res = measure(args.robot, args.duration, args.repeat)
    except ConfigError as exc:
        print(f"jupp bench sim: {args.robot} is invalid:\n{exc}", file=sys.stderr)
        return 1
    if args.composition:
        try:
            res["composition"] = measure_composition(args.composition, args.duration,
                                                     args.repeat)
        except ConfigError as exc:
            print(f"jupp bench sim: {args.composition} is invalid:\n{exc}", file=sys.stderr)
            return 1
        if args.layers:
            res["composition"]["layer_costs"] = layer_costs(args.composition, args.duration)
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    print(f"jupp bench sim: {res['robot']} (nv {res['nv']}, {res['nbody']} bodies, "
          f"{res['physics_rate_hz']:g} Hz physics), {res['duration_s']:g} s simulated, "
          f"best of {res['repeat']}")
    print(f"  {'level':<16} {'sim s/wall s':>13} {'wall ms/sim s':>14} {'sim s/cpu s':>12} "
          f"{'cpu ms/sim s':>13} {'cpu x bare':>11}")
    for name, r in res["rows"].items():
        print(f"  {name:<16} {r['sim_s_per_wall_s']:>13.1f} {r['wall_ms_per_sim_s']:>14.2f} "
              f"{r['sim_s_per_cpu_s']:>12.1f} {r['cpu_ms_per_sim_s']:>13.2f} "
              f"{r['cpu_cost_vs_bare']:>11.2f}")
    c = res.get("composition")
    if c:
        print(f"\n{c['composition']} against bare mj_step of its world, {c['duration_s']:g} s "
              f"simulated, {c['repeat']} interleaved runs (best / median)")
        print(f"  {'level':<16} {'sim s/wall s':>15} {'sim s/cpu s':>15}")
        for name, r in c["rows"].items():
            print(f"  {name:<16} {r['sim_s_per_wall_s']:>7.1f} /"
                  f"{r['median_sim_s_per_wall_s']:>6.1f} {r['sim_s_per_cpu_s']:>7.1f} /"
                  f"{r['median_sim_s_per_cpu_s']:>6.1f}")
        print(f"  CPU cost composition / bare physics: {c['cpu_cost_ratio']:.2f} (median runs), "
              f"{c['cpu_cost_ratio_best']:.2f} (best runs); CPU time, since the machine may "
              "be shared")
    lc = c.get("layer_costs") if c else None
    if lc:
        print(f"\n  timed run: {lc['wall_ms_per_sim_s']:.1f} wall ms per sim s, of which layer "
              f"ticks {lc['layers_ms_per_sim_s']:.1f}, outside the layers (physics, servo and "
              f"sensor models, scheduler) {lc['outside_layers_ms_per_sim_s']:.1f}")
        print(f"  {'layer':<16} {'rate Hz':>8} {'us/tick':>8} {'ms/sim s':>9}")
        for name, r in lc["layers"].items():
            print(f"  {name:<16} {r['rate_hz']:>8.1f} {r['us_per_tick']:>8.1f} "
                  f"{r['ms_per_sim_s']:>9.2f}")
    return 0
