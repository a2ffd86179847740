"""``jupp run`` when the run itself fails or the viewer cannot open, and what the summary says.

A physics divergence (a 10^7 N push makes MuJoCo's accelerations explode) must end the run with
one line, exit status 1, the summary up to then and a complete recording whose text log holds
the error; MuJoCo must not drop MUJOCO_LOG.TXT into the current directory. ``--viewer`` with a
``DISPLAY`` nobody answers on must fail in seconds, not hang in the final flush.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from inspect_rrd import read_recording

from framework.events import EventLog
from jupp.run import main as run_main
from jupp.run_summary import problem_kinds

ROOT = Path(__file__).resolve().parents[2]
JUPP = str(ROOT / "robots" / "jupp.yaml")


def _huge_push(tmp_path: Path) -> Path:
    path = tmp_path / "huge_push.yaml"
    path.write_text(
        f"extends: [{JUPP}]\n"
        "world_agents:\n"
        "  referee: {kind: scenario, rate_hz: 83.333333333333,\n"
        "            params: {pushes: [[0.2, 1.0e7, 0.0, 1.0e7, 0.05]]}}\n"
    )
    return path


def test_divergence_ends_cleanly_with_summary_and_log(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rrd = tmp_path / "huge.rrd"
    assert run_main([str(_huge_push(tmp_path)), "--duration", "2", "--rrd", str(rrd)]) == 1
    out, err = capsys.readouterr()
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("jupp run: physics diverged at t=0.2")
    assert "Traceback" not in err
    assert "summary up to the failure" in out and "end pose lost" in out
    assert f"recording saved to {rrd}" in out
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    texts = [t[0] for t in read_recording(rrd)["log"]["TextLog:text"][1]]
    assert any("referee: push" in t for t in texts)  # events from before the fault are kept
    assert texts[-1].startswith("jupp run: physics diverged at t=0.2")


def test_unreachable_display_fails_fast(monkeypatch, capsys):
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("DISPLAY", "127.0.0.1:93")  # TCP 6093: nothing listens there
    assert run_main([JUPP, "--viewer", "--duration", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "DISPLAY='127.0.0.1:93' is set but no display server answers" in err


def test_viewer_that_dies_is_reported(monkeypatch, capsys, tmp_path):
    """The check passes (as for a display that answers but refuses us): the spawned viewer
    exits, and the run says so with the viewer's own error instead of hanging.

    The viewer is a stand-in that fails the way rerun does without an X server: the real
    binary binds its port before it opens the window, so whether it dies before or after
    `jupp run` sees it listen depends on machine load; the stand-in never listens."""
    import sys

    from framework.recording import sinks

    fake = tmp_path / "rerun"
    fake.write_text(f"#!{sys.executable}\nimport sys\n"
                    "sys.stderr.write('Error: Failed to open connection to X server\\n')\n"
                    "sys.exit(1)\n")
    fake.chmod(0o755)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("DISPLAY", "127.0.0.1:93")
    monkeypatch.setattr(sinks, "display_problem", lambda: None)
    monkeypatch.setattr(sinks, "rerun_executable", lambda: str(fake))
    assert run_main([JUPP, "--viewer", "--duration", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "the native Rerun viewer exited (code 1)" in err and "X server" in err


def test_problem_kinds_deduplicate_by_text_without_numbers():
    log = EventLog()
    for i in range(5):
        log.add(i, "warning", "joint_group", f"tracking error: knee target {i}.5 rad")
    log.add(6, "error", "gait", "command is not finite")
    log.add(7, "warning", "joint_group", "tracking error: knee target -1.25 rad")
    log.add(8, "info", "x", "not a problem")

    class Rt:
        events = log

    kinds = problem_kinds(Rt(), limit=5)
    assert [(e.text, n) for e, n in kinds] == [
        ("command is not finite", 1), ("tracking error: knee target -1.25 rad", 6)]
    assert len(problem_kinds(Rt(), limit=1)) == 1


@pytest.mark.parametrize("demo", ["get_up"])
def test_summary_counts_falls_and_get_ups(demo, capsys):
    assert run_main([str(ROOT / "demos" / f"{demo}.yaml"), "--seed", "0"]) == 0
    out = capsys.readouterr().out
    assert "seed 0" in out
    assert "falls detected: 2 (" in out and "got up: 2 (" in out
    assert "warnings, 0 errors (last distinct ones, with counts):" in out


def test_goal_watch_logs_a_goal_once_per_entry():
    import numpy as np

    from jupp.run_summary import GoalWatch
    from sim.session import Session

    session = Session(ROOT / "demos" / "penalty.yaml", seed=0)
    rt = session.runtimes[0]
    watch = GoalWatch(session, rt)
    rt.add_observer(watch)
    session.run(0.2)
    assert watch.goals_scored == []
    session.sim.world.set_ball(np.array([3.2, 0.1]))  # behind the yellow goal line
    session.run(0.3)
    assert len(watch.goals_scored) == 1 and watch.goals_scored[0][1] == "yellow"
    assert 0.2 <= watch.goals_scored[0][0] <= 0.26
    assert [e.text for e in rt.events.of(source="sim/goal_watch")] == ["goal: ball in the "
                                                                        "yellow goal"]


def test_close_recording_reports_a_viewer_that_died(tmp_path):
    import subprocess
    import sys

    import rerun as rr

    from framework.recording.sinks import Sinks, close_recording

    dead = subprocess.Popen([sys.executable, "-c", "raise SystemExit(3)"])
    dead.wait()
    rec = rr.RecordingStream("jupp_test_dead_viewer")
    rec.set_sinks(rr.FileSink(str(tmp_path / "x.rrd")))
    rec.log("x", rr.TextLog("kept"))
    problem = close_recording(rec, Sinks(rrd=tmp_path / "x.rrd", viewer_proc=dead), timeout_s=5)
    assert problem is not None and "viewer exited during the run (code 3)" in problem
    assert "the .rrd file is complete" in problem
    assert read_recording(tmp_path / "x.rrd")["x"]["TextLog:text"][1] == [["kept"]]
