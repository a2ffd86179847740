"""Progress: plain lines off a terminal, a bar on one, nothing on stdout, -q silent."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

from jupp.progress import NORMAL, QUIET, VERBOSE, VERBOSITY_ENV, Progress, SimTime, track


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_plain_lines_at_every_tenth_when_not_a_terminal():
    out = io.StringIO()
    with Progress(40, "jupp bench x", unit="trials", stream=out, level=NORMAL) as bar:
        for k in range(40):
            bar.update(1, f"seed {k}")
    lines = out.getvalue().splitlines()
    assert len(lines) == 10
    assert lines[0].startswith("jupp bench x: seed 3 4/40 trials (10%), 0:0")
    assert "eta" in lines[0] and "\r" not in out.getvalue()
    assert lines[-1].startswith("jupp bench x: seed 39 40/40 trials (100%)")
    assert "eta" not in lines[-1]


def test_quiet_prints_nothing_and_verbose_a_line_per_step():
    out = io.StringIO()
    with Progress(5, "x", stream=out, level=QUIET) as bar:
        for _ in range(5):
            bar.update()
        bar.message("hello")
    assert out.getvalue() == ""
    out = io.StringIO()
    with Progress(5, "x", stream=_Tty(), level=VERBOSE) as bar:
        bar.stream = out
        for _ in range(5):
            bar.update()
        bar.message("phase 2")
    assert len(out.getvalue().splitlines()) == 6 and "x: phase 2" in out.getvalue()


def test_a_terminal_gets_a_bar_with_an_eta():
    tty = _Tty()
    with Progress(4, "jupp run", unit="sim s", stream=tty, level=NORMAL) as bar:
        for _ in range(4):
            bar.update(1, "note")
    text = tty.getvalue()
    assert "\r" in text and "jupp run" in text and "4/4" in text and "note" in text


def test_unknown_total_and_track():
    out = io.StringIO()
    bar = Progress(None, "y", stream=out, level=NORMAL)
    bar.update(3)
    assert out.getvalue() == ""  # no tenths without a total: one line at the end
    bar.close()
    assert out.getvalue().splitlines() == [out.getvalue().splitlines()[0]]
    assert out.getvalue().startswith("y: 3 it, 0:0")
    assert list(track(range(3), "z")) == [0, 1, 2]


def test_sim_time_observer_moves_the_bar_in_steps():
    out = io.StringIO()
    bar = Progress(1.0, "run", unit="sim s", stream=out, level=NORMAL, step=0.1)
    watch = SimTime(bar)

    class Inst:
        t_s = 0.0

    for k in range(1, 101):
        Inst.t_s = k * 0.01
        watch(Inst)
    # moved every 0.1 s (+- a float's rounding), never per instant
    assert 0.9 - 1e-9 <= bar.n <= 1.0 and len(out.getvalue().splitlines()) in (9, 10)
    Inst.t_s = 0.05 + bar.n
    before = bar.n
    watch(Inst)
    assert bar.n == before


def test_bench_json_stdout_stays_json_and_progress_goes_to_stderr():
    # a pipe (not a terminal): plain progress lines on stderr, pure JSON on stdout; the
    # default verbosity (the suite runs quiet, tests/conftest.py)
    env = {k: v for k, v in os.environ.items() if k != VERBOSITY_ENV}
    proc = subprocess.run(
        [sys.executable, "-m", "jupp", "bench", "framework", "--sim-s", "0.2", "--repeat", "2",
         "--json"], capture_output=True, text=True, check=True, env=env)
    assert json.loads(proc.stdout)["variants"]
    assert "jupp bench framework: 1/2 rounds (50%)" in proc.stderr
    assert "jupp bench framework: 2/2 rounds (100%)" in proc.stderr
    quiet = subprocess.run(
        [sys.executable, "-m", "jupp", "-q", "bench", "framework", "--sim-s", "0.2",
         "--repeat", "2", "--json"], capture_output=True, text=True, check=True, env=env)
    assert json.loads(quiet.stdout)["variants"] and quiet.stderr == ""


def test_jupp_run_reports_simulated_time_on_stderr(capsys, monkeypatch):
    from pathlib import Path

    from jupp import cli

    monkeypatch.setenv(VERBOSITY_ENV, "0")
    robot = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"
    assert cli.main(["run", str(robot), "--duration", "0.5"]) == 0
    captured = capsys.readouterr()
    lines = [ln for ln in captured.err.splitlines() if ln.startswith("simulating: ")]
    assert len(lines) >= 4 and lines[-1].startswith("simulating: 0.5/0.5 sim s (100%)")
    assert not any(ln.startswith("jupp run: ") for ln in captured.err.splitlines())
    assert "sim s" not in captured.out  # the summary is on stdout, the progress is not
