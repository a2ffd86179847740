"""``jupp run COMPOSITION [--duration S] [--seed N] [--rrd FILE] [--viewer] [--serve]
[--detail default|full]``: run a composition in simulation, optionally recording it to Rerun.

Wiring, in order: load and validate the composition and build the MuJoCo world and one backend
per robot from its ``robot:``/``world:`` sections (``sim.session.Session``, which also gives each
robot its agent hierarchy as a framework ``Runtime``); if any of ``--rrd``/``--viewer``/
``--serve`` is given, attach a ``framework.recording.Recorder`` to the (first) runtime with the 3D
world of ``sim.rerun_world``, and log the world-level agents (``world_agents:``, the session's
``world_runtime``) under ``world/agents/`` (``sim.rerun_world_agents``) with their events in the
same text log; run; print a summary and how to open the recording.

Checks come before any work: a missing composition file (with the repo-relative path suggested
when the demo was named from another directory), a directory, a non-finite or non-positive
``--duration``, ``--viewer`` where no display answers (``DISPLAY`` unset, or set with no X
server behind it) and an invalid composition each stop with a clear message and exit status 2
(1 for an invalid file, as ``jupp check``), before anything is simulated.

A fault during the run (the physics diverging, ``sim.backend.SimulationError``, or any other
exception) does not escape as a traceback: it becomes one line on stderr ("jupp run: physics
diverged at t=... s: ..."), an ``error`` event (so it is in the recording's text log, which is
flushed with everything buffered before the fault), the summary up to that moment and exit
status 1. Ctrl-C ends the run the same way with status 130. MuJoCo's warnings are taken by a
handler for the duration of the run, so MuJoCo writes no MUJOCO_LOG.TXT into the current
directory. The summary (``jupp.run_summary``) says what happened: seed, falls and get-ups,
goals, the last distinct warnings and errors.

With ``--serve`` the recording streams to a web viewer served on 127.0.0.1 only; after the run
the server keeps the recording until Ctrl-C (or ``--serve-seconds`` elapse), so a browser that
connects late still sees everything.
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
from jupp.run_summary import GoalWatch, print_summary


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="jupp run", description=__doc__.split("\n\n")[0])
    ap.add_argument("composition", help="composition or robot file (e.g. demos/striker.yaml)")
    ap.add_argument("--duration", type=argtypes.seconds, default=None,
                    help="simulated seconds (default: the composition's run.duration_s)")
    ap.add_argument("--seed", type=argtypes.seed, default=None,
                    help="random seed (default: run.seed)")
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
    args = _parser().parse_args(argv)
    path = Path(args.composition)
    problem = _path_problem(path)
    if problem is not None:
        return _fail(problem)
    recording = bool(args.rrd or args.viewer or args.serve)

    from framework.recording import sinks

    if args.viewer:
        problem = sinks.display_problem()
        if problem is not None:
            return _fail(problem)
    from sim.session import Session

    try:
        session = Session(path, seed=args.seed)
    except ConfigError as exc:
        return _fail(f"{path} is invalid:\n{exc}", 1)
    except (Exception, RecursionError) as exc:  # no check caught it: still one line, no trace
        text = " ".join(str(exc).split())[:300]
        return _fail(f"{path} is invalid: it does not build ({type(exc).__name__}: {text})", 1)
    if not session.runtimes:
        return _fail(f"{path} has no agents to run (no `agents:` section)")
    for rt in session.runtimes:
        rt.timing = recording  # per-layer tick cost is part of the recording
    duration = session.sim.composition.run.duration_s if args.duration is None else args.duration

    recorder = rec = opened = world_log = None
    if recording:
        try:
            recorder, rec, opened, world_log = _start_recording(session, args)
        except (sinks.NoDisplayError, sinks.ViewerError) as exc:
            return _fail(str(exc))
        for msg in opened.messages:
            if not msg.startswith("recording saved"):
                print(msg, flush=True)
    goals = GoalWatch(session, session.runtimes[0])
    if goals.active:
        session.runtimes[0].add_observer(goals)
    status, failure = 0, None
    t0 = time.perf_counter()
    with _mujoco_warnings([]):
        try:
            session.run(duration)
        except KeyboardInterrupt:
            print("jupp run: interrupted", file=sys.stderr)
            status = 130
        except Exception as exc:  # any fault ends the run cleanly, logged and summarised
            failure = _error_message(exc, session.sim.world.time_s)
            status = 1
    wall = time.perf_counter() - t0
    lost = failure is not None and failure.startswith("physics diverged")
    if status and not lost:
        session._finish()  # end positions of an interrupted run (the state is still valid)
    if failure is not None:
        session.runtimes[0].events.add(session.sim.world.time_s, "error", "jupp run", failure)
    if recorder is not None:
        _log_ground_truth_falls(session, recorder)
        if world_log is not None:
            world_log.detach()
        recorder.detach()  # sends everything buffered, the text log with the failure included
        problem = sinks.close_recording(rec, opened)
        if problem:
            print(f"jupp run: {problem}", file=sys.stderr)
    if failure is not None:
        print(f"jupp run: {failure}", file=sys.stderr)
        print("summary up to the failure:")
    print_summary(session, wall, session.sim.world.time_s, recorder, goals, end_known=not lost)
    if opened is not None:
        for msg in opened.messages:
            if msg.startswith("recording saved"):
                print(msg)
        if opened.server is not None and status != 130:  # a failed run is worth a look too
            _keep_serving(opened, args.serve_seconds)
        opened.close()
    return status

def _start_recording(session: Any, args: argparse.Namespace) -> tuple[Any, Any, Any, Any]:
    import rerun as rr

    from framework.recording import Recorder, sinks
    from sim.rerun_world import MujocoWorldLog
    from sim.rerun_world_agents import WorldAgentsLog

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
    world_log = None
    if session.world_runtime is not None:
        world_log = WorldAgentsLog(session.world_runtime, rec).attach()
        session.world_runtime.events.subscribe(recorder.on_event)
    return recorder, rec, opened, world_log


def _log_ground_truth_falls(session: Any, recorder: Any) -> None:
    """Falls seen in ground truth go to the text log too (the hierarchy may not detect them)."""
    for st in session.stats:
        if st.fallen_at_s is not None:
            recorder.log_text(st.fallen_at_s, "warning", f"sim/{st.name}",
                              "fell (ground truth: trunk tilt > 60 deg or base height halved)")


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
