"""``jupp run COMPOSITION [--duration S] [--seed N] [--rrd FILE] [--viewer] [--serve]
[--detail default|full]``: run a composition in simulation, optionally recording it to Rerun.

Wiring, in order: load and validate the composition and build the MuJoCo world and one backend
per robot from its ``robot:``/``world:`` sections (``sim.session.Session``, which also gives each
robot its agent hierarchy as a framework ``Runtime``); if any of ``--rrd``/``--viewer``/
``--serve`` is given, attach a ``framework.recording.Recorder`` to the (first) runtime with the 3D
world of ``sim.rerun_world``; run; print a summary and how to open the recording.

Checks come before any work: a missing composition file, ``--viewer`` on a machine without a
display and an invalid composition each stop with a clear message and exit status 2 (1 for an
invalid file, as ``jupp check``), before anything is simulated.

With ``--serve`` the recording streams to a web viewer served on 127.0.0.1 only; after the run
the server keeps the recording until Ctrl-C (or ``--serve-seconds`` elapse), so a browser that
connects late still sees everything.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from framework.errors import ConfigError

DEMO_HINT = {
    "demos/striker.yaml": "the striker demo is added with the soccer skills (issue 6); until then "
    "run a robot file, e.g. `jupp run robots/jupp.yaml --rrd out/jupp.rrd`",
}


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="jupp run", description=__doc__.split("\n\n")[0])
    ap.add_argument("composition", help="composition or robot file (e.g. demos/striker.yaml)")
    ap.add_argument("--duration", type=float, default=None,
                    help="simulated seconds (default: the composition's run.duration_s)")
    ap.add_argument("--seed", type=int, default=None, help="random seed (default: run.seed)")
    ap.add_argument("--rrd", default=None, metavar="FILE", help="save a Rerun recording to FILE")
    ap.add_argument("--viewer", action="store_true",
                    help="stream to a native Rerun viewer (needs a display)")
    ap.add_argument("--serve", action="store_true",
                    help="serve a Rerun web viewer on localhost and print its address")
    ap.add_argument("--serve-seconds", type=float, default=None, metavar="S",
                    help="with --serve: keep serving S seconds after the run (default: until "
                    "Ctrl-C)")
    ap.add_argument("--detail", choices=("default", "full"), default="default",
                    help="recording detail: default (small file) or full (every tick)")
    return ap


def _fail(msg: str, code: int = 2) -> int:
    print(f"jupp run: {msg}", file=sys.stderr)
    return code


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    path = Path(args.composition)
    if not path.is_file():
        hint = DEMO_HINT.get(path.as_posix())
        return _fail(f"composition file {str(path)!r} does not exist" + (f"; {hint}" if hint
                                                                          else ""))
    if args.duration is not None and not args.duration > 0:
        return _fail(f"--duration must be > 0 s, got {args.duration}")
    recording = bool(args.rrd or args.viewer or args.serve)

    from framework.recording import sinks

    if args.viewer and not sinks.display_available():
        return _fail(sinks.no_display_message())
    from sim.session import Session

    try:
        session = Session(path, seed=args.seed)
    except ConfigError as exc:
        return _fail(f"{path} is invalid:\n{exc}", 1)
    if not session.runtimes:
        return _fail(f"{path} has no agents to run (no `agents:` section)")
    for rt in session.runtimes:
        rt.timing = recording  # per-layer tick cost is part of the recording
    duration = session.sim.composition.run.duration_s if args.duration is None else args.duration

    recorder = rec = opened = None
    if recording:
        try:
            recorder, rec, opened = _start_recording(session, args)
        except sinks.NoDisplayError as exc:
            return _fail(str(exc))
        for msg in opened.messages:
            if not msg.startswith("recording saved"):
                print(msg, flush=True)
    t0 = time.perf_counter()
    try:
        session.run(duration)
    except KeyboardInterrupt:
        print("jupp run: interrupted", file=sys.stderr)
    wall = time.perf_counter() - t0
    if recorder is not None:
        _log_ground_truth_falls(session, recorder)
        recorder.detach()
        sinks.close_recording(rec)
    _print_summary(session, wall, duration, recorder)
    if opened is not None:
        for msg in opened.messages:
            if msg.startswith("recording saved"):
                print(msg)
        if opened.server is not None:
            _keep_serving(opened, args.serve_seconds)
        opened.close()
    return 0


def _start_recording(session: Any, args: argparse.Namespace) -> tuple[Any, Any, Any]:
    import rerun as rr

    from framework.recording import Recorder, sinks
    from sim.rerun_world import MujocoWorldLog

    rt = session.runtimes[0]
    if len(session.runtimes) > 1:
        print(f"jupp run: {len(session.runtimes)} controlled robots; the recording holds the "
              f"agent hierarchy of the first, every robot appears in the 3D view", flush=True)
    rec = rr.RecordingStream("jupp", recording_id=f"{Path(args.composition).stem}-{rt.seed}")
    world = MujocoWorldLog(session.sim.world.model, session.sim.world.data)
    recorder = Recorder(rt, rec, detail=args.detail, world=world,
                        live=bool(args.viewer or args.serve))
    opened = sinks.open_recording(rec, recorder.blueprint, rrd=args.rrd, viewer=args.viewer,
                                  serve=args.serve)
    recorder.attach()
    return recorder, rec, opened


def _log_ground_truth_falls(session: Any, recorder: Any) -> None:
    """Falls seen in ground truth go to the text log too (the hierarchy may not detect them)."""
    for st in session.stats:
        if st.fallen_at_s is not None:
            recorder.log_text(st.fallen_at_s, "warning", f"sim/{st.name}",
                              "fell (ground truth: trunk tilt > 60 deg or base height halved)")


def _print_summary(session: Any, wall_s: float, duration_s: float, recorder: Any) -> None:
    from sim.cli import summary

    s = summary(session, wall_s, duration_s)
    print(f"simulated {s['sim_s']:.3f} s in {s['wall_s']:.3f} s wall "
          f"({s['realtime_factor']}x real time)")
    for r in s["robots"]:
        fell = f"FELL at {r['fallen_at_s']:.2f} s" if r["fallen_at_s"] is not None else "upright"
        print(f"  {r['name']}: {fell}; moved {r['start_xy_m']} -> {r['end_xy_m']} m, "
              f"yaw {r['end_yaw_deg']:.1f} deg, max trunk tilt {r['max_tilt_deg']:.1f} deg, "
              f"{r['warnings']} warnings")
    if "ball_xy_m" in s:
        print(f"  ball at {s['ball_xy_m']} m")
    for rt in session.runtimes:
        active = [f"{v.agent}:{b.name}" for v in rt.views.values() for b in v.behaviors
                  if b.activation > 0]
        errors = rt.events.of(level="error")
        print(f"  active behaviors at the end: {', '.join(active) or 'none'}")
        if errors:
            print(f"  {len(errors)} errors, first: {errors[0]}")
    if recorder is not None:
        print(f"  recorded {recorder.rows_logged()} agent rows at detail '{recorder.detail}'")


def _keep_serving(opened: Any, seconds: float | None) -> None:
    server = opened.server
    print(f"serving the recording at {server.web_url} "
          + ("(Ctrl-C to stop)" if seconds is None else f"for {seconds:g} s"), flush=True)
    try:
        if seconds is None:
            server.proc.wait()
        else:
            time.sleep(seconds)
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    sys.exit(main())
