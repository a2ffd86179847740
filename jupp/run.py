"""``jupp run COMPOSITION [--duration S] [--seed N] [--rrd FILE] [--viewer] [--serve]
[--detail default|full]``: run a composition in simulation, optionally recording it to Rerun.

Wiring, in order: load and validate the composition and build the MuJoCo world and one backend
per robot from its ``robot:``/``world:`` sections (``sim.session.Session``, which also gives each
robot its agent hierarchy as a framework ``Runtime``); if any of ``--rrd``/``--viewer``/
``--serve`` is given, record with ``sim.rerun_session``: a ``framework.recording.Recorder`` per
robot's runtime (several robots: each under its own name, with a team view and a tab per
robot), the first with the 3D world of ``sim.rerun_world`` in team colours, and the world-level
agents (``world_agents:``, the session's ``world_runtime``) under ``world/agents/``
(``sim.rerun_world_agents``) with their events in the shared text log; run; print a summary
and how to open the recording.

Checks come before any work: a missing composition file (with the repo-relative path suggested
when the demo was named from another directory), a directory, a non-finite or non-positive
``--duration``, ``--viewer`` where no display answers (``DISPLAY`` unset, or set with no X
server behind it) and an invalid composition each stop with a clear message and exit status 2
(1 for an invalid file, as ``jupp check``), before anything is simulated.

A fault during the run (the physics diverging, ``sim.backend.SimulationError``, or any other
exception) does not escape as a traceback: it becomes one line on stderr ("jupp run: physics
diverged at t=... s: ..."), an ``error`` event (so it is in the recording's text log, which is
flushed with everything buffered before the fault), the summary up to that moment and exit
status 1. MuJoCo's warnings are taken by a
handler for the duration of the run, so MuJoCo writes no MUJOCO_LOG.TXT into the current
directory. The summary (``jupp.run_summary``) says what happened: seed, falls and get-ups,
goals, the last distinct warnings and errors.

Stops. SIGINT (Ctrl-C) and SIGTERM end the run the same way: the first one sets the session's
``stop_requested``, which ends the run at the next instant (between instants, never inside
one), then the summary prints, the text log reaches the recording with an ``interrupted
(SIGTERM)`` row and the file is closed whole; the exit status is 128 + the signal number (130,
143). A second signal, or one while building or serving, stops at once (``KeyboardInterrupt``),
so a behavior stuck in a loop cannot hold the process.

Plugin code that calls ``sys.exit()`` or raises ``KeyboardInterrupt`` (no signal came) asked
for the process to end, so the layers never contain it (whatever ``run.on_error`` says): it
ends the run as a fault, named by the behavior or agent found innermost in the traceback. At
import it is a composition error (exit 1, as ``jupp check``), in ``setup()`` one line and exit
1 (any other exception there too), during the run the failure line, the summary and the
recording as for a fault.

Outputs. ``--rrd FILE`` is probed by opening it for writing before the composition is built
(:mod:`framework.recording.rrd_file`: a directory, ``/dev/full``, a path under a regular file,
``/proc``: one line, exit 2; a missing parent directory is created). A disk that fills during
the run ends it normally, with the summary and "the recording ... is incomplete", exit 1.

With ``--serve`` the recording streams to a web viewer served on 127.0.0.1 only; after the run
the server keeps the recording until Ctrl-C (or ``--serve-seconds`` elapse, a number >= 0), so
a browser that connects late still sees everything. The server never outlives jupp, not even a
SIGKILL of it (see :mod:`framework.recording.sinks`); the native viewer of ``--viewer`` does, on
purpose: the user keeps looking at the recording after the run.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.errors import ConfigError
from jupp.run_stops import Stops, culprit
from jupp.run_summary import GoalWatch, print_summary


def _parser() -> argparse.ArgumentParser:
    ap = argtypes.command_parser("jupp run", __doc__)
    ap.add_argument("composition", help="composition or robot file (e.g. demos/striker.yaml)")
    ap.add_argument("--duration", type=argtypes.seconds, default=None,
                    help="simulated seconds (default: the composition's run.duration_s)")
    ap.add_argument("--seed", type=argtypes.seed, default=None,
                    help="random seed (default: run.seed)")
    ap.add_argument("--rrd", default=None, metavar="FILE",
                    help="save a Rerun recording to FILE (default: none)")
    ap.add_argument("--viewer", action="store_true",
                    help="stream to a native Rerun viewer (needs a display)")
    ap.add_argument("--serve", action="store_true",
                    help="serve a Rerun web viewer on localhost and print its address")
    ap.add_argument("--serve-seconds", type=argtypes.seconds_or_zero, default=None, metavar="S",
                    help="with --serve: keep serving S seconds after the run (default: until "
                    "Ctrl-C)")
    ap.add_argument("--detail", choices=("default", "full"), default="default",
                    help="recording detail: default (small file) or full (every tick)")
    return ap


ROOT = Path(__file__).resolve().parent.parent  # the repo root (demos/, robots/)


def _fail(msg: str, code: int = 2) -> int:
    print(f"jupp run: {msg}", file=sys.stderr)
    return code


def _path_problem(path: Path) -> str | None:
    """Why ``path`` cannot be a composition (``None`` if it can), with the likely fix."""
    if path.is_file():
        return None
    if path.is_dir():
        files = sorted(p.name for p in path.glob("*.yaml"))[:8]
        hint = f"; it holds e.g. {', '.join(files)}" if files else ""
        return f"{str(path)!r} is a directory, not a composition file{hint}"
    if path.exists():  # a device, a FIFO: reading it could block or never end
        return f"{str(path)!r} is not a regular file, not a composition file"
    msg = f"composition file {str(path)!r} does not exist"
    if not path.is_absolute() and (ROOT / path).is_file():
        # a demo path from the README, run outside the repo root
        rel = ROOT / path
        return f"{msg} (relative to {Path.cwd()}); did you mean {rel}?"
    return msg


@contextlib.contextmanager
def _mujoco_warnings(sink: list[str]):
    """Collect MuJoCo's warnings instead of letting it write MUJOCO_LOG.TXT into the cwd.

    MuJoCo's default warning handler appends to ``MUJOCO_LOG.TXT`` in the current directory;
    with a user handler installed it calls that instead. The handler is process-global, so the
    previous one is restored afterwards. The warnings that matter (divergence) also stop the
    run with ``SimulationError``, whose message goes to the terminal and the text log.
    """
    import mujoco

    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda msg: sink.append(str(msg).strip()))
    try:
        yield sink
    finally:
        mujoco.set_mju_user_warning(previous)


def _error_message(exc: BaseException, t_s: float) -> str:
    """One line for a fault that stopped the run."""
    from sim.backend import SimulationError

    text = " ".join(str(exc).split())
    if isinstance(exc, SimulationError):
        detail = text.split(": ", 1)[1] if text.startswith("physics diverged") else text
        return f"physics diverged at t={t_s:.3f} s: {detail}"
    return f"run failed at t={t_s:.3f} s: {type(exc).__name__}: {text}"


def main(argv: list[str] | None = None) -> int:
    with Stops() as stops:
        try:
            return _main(argv, stops)
        except KeyboardInterrupt:
            if stops.signum is None:
                raise  # not from a signal we took: the CLI's own handling
            print(f"jupp run: interrupted ({stops.name})", file=sys.stderr)
            return stops.status


def _main(argv: list[str] | None, stops: Stops) -> int:
    args = _parser().parse_args(argv)
    path = Path(args.composition)
    problem = _path_problem(path)
    if problem is not None:
        return _fail(problem)
    recording = bool(args.rrd or args.viewer or args.serve)

    from framework.recording import rrd_file, sinks

    if args.rrd is not None:
        problem = rrd_file.problem(args.rrd, keep=(path,))
        if problem is not None:
            return _fail(problem)
    if args.viewer:
        problem = sinks.display_problem()
        if problem is not None:
            return _fail(problem)
    from sim.session import Session

    try:
        session = Session(path, seed=args.seed)
    except ConfigError as exc:
        return _fail(f"{path} is invalid:\n{exc}", 1)
    except (Exception, SystemExit, KeyboardInterrupt) as exc:
        if isinstance(exc, KeyboardInterrupt) and stops.signum is not None:
            raise
        from framework.registry import exit_text

        return _fail(f"setting up {path} failed: {culprit(exc)} {exit_text(exc)}", 1)
    if not session.runtimes:
        return _fail(f"{path} has no agents to run (no `agents:` section)")
    for rt in session.runtimes:
        rt.timing = recording  # per-layer tick cost is part of the recording
    duration = session.sim.composition.run.duration_s if args.duration is None else args.duration

    recorder = rec = opened = None
    try:
        if recording:
            try:
                recorder, rec, opened = _start_recording(session, args)
            except (sinks.NoDisplayError, sinks.ViewerError, sinks.SinkError) as exc:
                return _fail(str(exc))
            for msg in opened.messages:
                if not msg.startswith("recording saved"):
                    print(msg, flush=True)
        return _run(session, args, stops, duration, recorder, rec, opened)
    finally:
        if opened is not None:
            opened.close()  # the web server never outlives the run, however it ends


def _run(session: Any, args: argparse.Namespace, stops: Stops, duration: float,
         recorder: Any, rec: Any, opened: Any) -> int:
    from framework.recording import sinks
    from framework.registry import exit_text
    from jupp.progress import Progress, SimTime
    from sim.world_match import MatchWatch

    goals = GoalWatch(session, session.runtimes[0])
    if goals.active:
        session.runtimes[0].add_observer(goals)
    match = MatchWatch(session)  # observes the world runtime; reports only with a game controller
    status, failure = 0, None
    t0 = time.perf_counter()
    # not "jupp run:", the prefix of this command's error lines
    bar = Progress(duration, "simulating", unit="sim s", step=0.1)
    session.runtimes[0].add_observer(SimTime(bar))
    with _mujoco_warnings([]), bar:
        stops.session = session
        try:
            if not session.run(duration):
                print(f"jupp run: interrupted ({stops.name}) at "
                      f"t={session.sim.world.time_s:.3f} s", file=sys.stderr)
                status = stops.status
            else:
                bar.finish()
        except KeyboardInterrupt as exc:
            if stops.signum is None:  # no signal came: plugin code raised it
                failure = (f"run failed at t={session.sim.world.time_s:.3f} s: "
                           f"{culprit(exc)} {exit_text(exc)}")
                status = 1
            else:  # a second signal: stopped inside an instant
                print(f"jupp run: interrupted ({stops.name})", file=sys.stderr)
                status = stops.status
        except SystemExit as exc:
            failure = (f"run failed at t={session.sim.world.time_s:.3f} s: "
                       f"{culprit(exc)} {exit_text(exc)}")
            status = 1
        except Exception as exc:  # any fault ends the run cleanly, logged and summarised
            failure = _error_message(exc, session.sim.world.time_s)
            status = 1
    wall = time.perf_counter() - t0
    lost = failure is not None and failure.startswith("physics diverged")
    if status and not lost:
        session._finish()  # end positions of an interrupted run (the state is still valid)
    if failure is not None:
        session.runtimes[0].events.add(session.sim.world.time_s, "error", "jupp run", failure)
    elif status:  # stopped by a signal: the recording says so at the instant it ended
        session.runtimes[0].events.add(session.sim.world.time_s, "info", "jupp run",
                                       f"interrupted ({stops.name})")
    if recorder is not None:
        _log_ground_truth_falls(session, recorder)
        recorder.detach()  # sends everything buffered, the text log with the failure included
        # the layout again, now with every plot's y range from the data: each legend gets a
        # band of its own above the lines (framework/recording/axes.py)
        rec.send_blueprint(recorder.final_blueprint(), make_active=True)
        problem = sinks.close_recording(rec, opened)
        if problem:
            print(f"jupp run: {problem}", file=sys.stderr)
        if opened.incomplete and opened.rrd is not None:
            print(f"jupp run: the recording {opened.rrd} is incomplete (disk full?)",
                  file=sys.stderr)
            status = status or 1
    if failure is not None:
        print(f"jupp run: {failure}", file=sys.stderr)
        print("summary up to the failure:")
    print_summary(session, wall, session.sim.world.time_s, recorder, goals, end_known=not lost,
                  match=match if match.active else None)
    if opened is not None:
        for msg in opened.messages:
            if msg.startswith("recording saved") and not opened.incomplete:
                print(msg)
        # a signal during the flush and the summary was only noted (the outputs are whole);
        # from here on one ends the serving at once
        stops.session = None
        if opened.server is not None and stops.signum is None:  # a failed run is worth a look
            _keep_serving(opened, args.serve_seconds)
    stops.session = None
    return status


def _start_recording(session: Any, args: argparse.Namespace) -> tuple[Any, Any, Any]:
    import rerun as rr

    from framework.recording import sinks
    from sim.rerun_session import SessionRecording

    rt = session.runtimes[0]
    rec = rr.RecordingStream("jupp", recording_id=f"{Path(args.composition).stem}-{rt.seed}")
    recorder = SessionRecording(session, rec, detail=args.detail,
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
                              "fell (ground truth: trunk tilt > 60 deg or base height halved)",
                              robot=st.name)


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
