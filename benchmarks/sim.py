"""``jupp bench sim [--json] [--duration S] [--repeat N] [--robot FILE]``: simulation speed.

Simulated seconds per wall second of robots/jupp.yaml (900 Hz physics) at four levels, each
measured with ``time.perf_counter`` as the best of ``--repeat`` runs of ``--duration`` simulated
seconds from the same initial state:

1. ``bare_mj_step``: ``mujoco.mj_step(model, data, nstep=900)`` only, the actuator torques held at
   the values the servos produce while standing (so the robot stands and the contact load is
   the one of the other rows); what MuJoCo alone costs for this model.
2. ``servos``: plus the servo bank (:mod:`sim.servo`): the 300 Hz controller of all 19 servos as
   numpy, ``mj_step(nstep=3)`` between controller ticks.
3. ``servos_sensors``: :class:`sim.backend.MujocoWorld` with every sensor model (joints,
   accelerometer, gyros, compass, camera) sampled on its own period, plus ``backend.read()`` at
   180 Hz, which is how the control hierarchy drives it.
4. ``full_hierarchy``: the robot file's whole agent hierarchy (framework Runtime, joint agents,
   sensor agents and whatever behaviors the file declares) on the MuJoCo backend.

The machine is shared: figures vary by some percent between runs; the best of several repeats
is the least disturbed one.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        best = min(best, fn())
    return best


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

    def bare() -> float:
        world.reset(0)
        data.ctrl[:] = ctrl_stand
        t0 = time.perf_counter()
        left = n_steps
        while left > 0:
            k = min(left, int(rate))
            mujoco.mj_step(model, data, nstep=k)
            left -= k
        return time.perf_counter() - t0

    servos = world.servos
    period = servos.groups[0].period_steps

    def with_servos() -> float:
        world.reset(0)
        t0 = time.perf_counter()
        step = 0
        while step < n_steps:
            servos.update(data, step)
            mujoco.mj_step(model, data, nstep=period)
            step += period
        return time.perf_counter() - t0

    ticks = np.arange(1, round(duration_s * 180) + 1) / 180.0

    def with_sensors() -> float:
        world.reset(0)
        t0 = time.perf_counter()
        for t in ticks:
            backend.advance_to(t)
            backend.read()
        return time.perf_counter() - t0

    rt = Runtime(sim.composition, backend, on_error="raise")

    def full() -> float:
        rt.reset(0)
        t0 = time.perf_counter()
        rt.run(duration_s)
        return time.perf_counter() - t0

    rows = {}
    for name, fn in (("bare_mj_step", bare), ("servos", with_servos),
                     ("servos_sensors", with_sensors), ("full_hierarchy", full)):
        wall = _best(fn, repeat)
        rows[name] = {
            "sim_s_per_wall_s": round(duration_s / wall, 2),
            "wall_ms_per_sim_s": round(1000.0 * wall / duration_s, 3),
        }
    base = rows["bare_mj_step"]["wall_ms_per_sim_s"]
    for r in rows.values():
        r["cost_vs_bare"] = round(r["wall_ms_per_sim_s"] / base, 2)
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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="jupp bench sim", description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3, help="runs per row, best is reported")
    ap.add_argument("--robot", default=str(ROOT / "robots" / "jupp.yaml"))
    args = ap.parse_args(argv)
    res = measure(args.robot, args.duration, args.repeat)
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    print(f"jupp bench sim: {res['robot']} (nv {res['nv']}, {res['nbody']} bodies, "
          f"{res['physics_rate_hz']:g} Hz physics), {res['duration_s']:g} s simulated, "
          f"best of {res['repeat']}")
    print(f"  {'level':<16} {'sim s / wall s':>15} {'wall ms / sim s':>16} {'x bare':>7}")
    for name, r in res["rows"].items():
        print(f"  {name:<16} {r['sim_s_per_wall_s']:>15.1f} {r['wall_ms_per_sim_s']:>16.2f} "
              f"{r['cost_vs_bare']:>7.2f}")
    return 0
