"""``jupp bench logging [--json] [--composition FILE] [--duration S] [--repeat N]``.

What Rerun logging costs: the same simulated run (MuJoCo physics, servo and sensor models, the
whole agent hierarchy of the composition: by default the quick-start demo demos/striker.yaml,
the robot file robots/jupp.yaml if the demo is missing; ``--composition
benchmarks/scenarios/match_vs_baseline.yaml`` measures a 4-robot match) is timed with no
recording, with the ``default`` detail level and with ``full`` detail, each written to an .rrd
file as ``jupp run --rrd`` does (every robot through ``sim.rerun_session.SessionRecording``,
per-layer timing, the 3D world, the file sink: everything on the measured path).

Figures:

- simulated seconds per CPU second for each mode (``time.process_time``: the machine is
  shared, so CPU time, not wall time; it includes the CPU of Rerun's own threads, which encode
  and write the chunks), best of ``--repeat`` runs, modes interleaved so that load from other
  processes hits all of them alike; the slowdown of each logging mode against no logging (the
  budget: full logging may slow a run by at most 2x) and what recording adds in CPU ms per
  simulated second, of it on Rerun's threads (process minus main-thread CPU);
- file size per simulated minute for default and full: (size after the run - size of the same
  recording with nothing run) / simulated minutes, i.e. the growth rate without the fixed part
  (blueprint, shapes, series names), which is reported separately.

Each run builds a fresh session (not timed), so every mode simulates exactly the same thing.

Measured 2026-12-15 (``--duration 40 --repeat 3``, loaded machine): the default detail adds
8.1 ms of CPU per simulated second to the quick-start demo (1.14x) and 26.7 ms to a 4-robot
match (1.10x; 74.7 ms, 1.31x, before the recorder's per-instant plans and 60 s blocks); the
table is in docs/results.md ("Rerun logging").
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from framework import argtypes
from jupp.progress import track

MODES = ("none", "default", "full")


def _session(composition: str, seed: int, timing: bool) -> Any:
    from sim.session import Session

    session = Session(composition, seed=seed)
    if not session.runtimes:
        raise SystemExit(f"jupp bench logging: {composition} has no agents to run")
    for rt in session.runtimes:
        rt.timing = timing
    return session


def _recorded(session: Any, detail: str, path: Path) -> tuple[Any, Any]:
    import rerun as rr

    from framework.recording import open_recording
    from sim.rerun_session import SessionRecording

    rec = rr.RecordingStream("jupp_bench_logging")
    recorder = SessionRecording(session, rec, detail=detail)
    open_recording(rec, recorder.blueprint, rrd=path)
    recorder.attach()
    return recorder, rec


def run_once(composition: str, mode: str, duration_s: float, seed: int, out: Path) -> dict:
    """One timed run (CPU s of the process and of this thread); for logging modes also the
    file size."""
    from framework.recording import close_recording

    session = _session(composition, seed, timing=mode != "none")
    recorder = rec = None
    path = out / f"{mode}.rrd"
    c0, m0 = time.process_time(), time.thread_time()
    if mode != "none":
        recorder, rec = _recorded(session, mode, path)
    session.run(duration_s)
    if recorder is not None:
        recorder.detach()
        close_recording(rec)
    cpu, main = time.process_time() - c0, time.thread_time() - m0
    res: dict[str, Any] = {"cpu_s": cpu, "main_cpu_s": main, "sim_per_cpu": duration_s / cpu}
    if mode != "none":
        res["bytes"] = path.stat().st_size
        res["rows"] = recorder.rows_logged()
    return res


def static_bytes(composition: str, mode: str, seed: int, out: Path) -> int:
    """Size of a recording with nothing run: blueprint, shapes, names (the fixed part)."""
    from framework.recording import close_recording

    session = _session(composition, seed, timing=True)
    path = out / f"static_{mode}.rrd"
    recorder, rec = _recorded(session, mode, path)
    recorder.detach()
    close_recording(rec)
    return path.stat().st_size


def measure(composition: str, duration_s: float, repeat: int, seed: int) -> dict:
    best: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="jupp_bench_logging_") as tmp:
        out = Path(tmp)
        for _ in track(range(repeat), "jupp bench logging", unit="rounds"):
            for mode in MODES:
                r = run_once(composition, mode, duration_s, seed, out)
                if mode not in best or r["cpu_s"] < best[mode]["cpu_s"]:
                    best[mode] = r
        fixed = {m: static_bytes(composition, m, seed, out) for m in MODES[1:]}
    base = best["none"]
    res: dict[str, Any] = {
        "composition": composition,
        "duration_s": duration_s,
        "repeat": repeat,
        "sim_s_per_cpu_s": {m: round(best[m]["sim_per_cpu"], 2) for m in MODES},
        "slowdown_vs_none": {m: round(best[m]["cpu_s"] / base["cpu_s"], 3) for m in MODES[1:]},
        # what recording adds, per simulated second, and the part of it on Rerun's threads
        "recording_cpu_ms_per_sim_s": {
            m: round(1e3 * (best[m]["cpu_s"] - base["cpu_s"]) / duration_s, 2)
            for m in MODES[1:]},
        "rerun_threads_cpu_ms_per_sim_s": {
            m: round(1e3 * (best[m]["cpu_s"] - best[m]["main_cpu_s"]) / duration_s, 2)
            for m in MODES[1:]},
        "file_mb_per_sim_minute": {},
        "file_fixed_mb": {m: round(fixed[m] / 1e6, 3) for m in fixed},
        "file_mb": {m: round(best[m]["bytes"] / 1e6, 3) for m in MODES[1:]},
        "agent_rows_per_sim_s": {m: round(best[m]["rows"] / duration_s, 1) for m in MODES[1:]},
    }
    for m in MODES[1:]:
        growth = (best[m]["bytes"] - fixed[m]) / (duration_s / 60.0)
        res["file_mb_per_sim_minute"][m] = round(growth / 1e6, 2)
    res["full_within_2x"] = res["slowdown_vs_none"]["full"] <= 2.0
    return res


def _default_composition() -> str:
    """The quick-start demo (what a user records first), else the robot file itself."""
    root = Path(__file__).resolve().parent.parent
    for rel in ("demos/striker.yaml", "robots/jupp.yaml"):
        if (root / rel).is_file():
            return os.path.relpath(root / rel)
    raise SystemExit("jupp bench logging: neither demos/striker.yaml nor robots/jupp.yaml found")


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench logging", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--composition", default=None,
                    help="composition to run (default demos/striker.yaml)")
    ap.add_argument("--duration", type=argtypes.seconds, default=30.0,
                    help="simulated seconds per run (finite, > 0)")
    ap.add_argument("--repeat", type=argtypes.count, default=3,
                    help="runs per mode; the best counts")
    ap.add_argument("--seed", type=int, default=0, help="seed of every run")
    args = ap.parse_args(argv)
    comp = args.composition or _default_composition()
    res = measure(comp, args.duration, args.repeat, args.seed)
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    sp, sl = res["sim_s_per_cpu_s"], res["slowdown_vs_none"]
    add, thr = res["recording_cpu_ms_per_sim_s"], res["rerun_threads_cpu_ms_per_sim_s"]
    print(f"jupp bench logging: {comp}, {args.duration:g} s simulated, best of {res['repeat']} "
          "(CPU time)")
    print(f"  no logging      {sp['none']:7.2f} sim s / CPU s")
    for m in MODES[1:]:
        print(f"  {m:<8} detail {sp[m]:7.2f} sim s / CPU s  ({sl[m]:.2f}x the CPU; recording "
              f"adds {add[m]:.1f} ms per sim s, {thr[m]:.1f} of it on Rerun's threads), "
              f"{res['file_mb_per_sim_minute'][m]:.2f} MB per simulated minute "
              f"(+{res['file_fixed_mb'][m]:.2f} MB fixed), "
              f"{res['agent_rows_per_sim_s'][m]:.0f} agent rows / sim s")
    verdict = "within" if res["full_within_2x"] else "NOT within"
    print(f"  full logging is {verdict} the 2x budget ({sl['full']:.2f}x)")
    return 0
