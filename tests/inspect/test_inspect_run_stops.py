"""How ``jupp run`` ends when it is stopped, when its outputs cannot be written, and when plugin
code exits: always with a message, a summary for a run that started, complete outputs and no
process left behind.

The runs are subprocesses (signals, a killed parent, a file-size limit). A small plugin
behavior on the robot's top agent does what a test needs at t >= 0.1 s of simulated time: touch
a marker file (so a signal is sent only once the run is under way, no wall-clock guess), call
``sys.exit`` or raise ``KeyboardInterrupt``; at import or in ``setup()`` it can exit too. Waits
for a process to start or stop are polls with generous timeouts, never fixed sleeps.
"""

from __future__ import annotations

import os
import re
import resource
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from inspect_rrd import read_recording

from jupp.run import main as run_main

ROOT = Path(__file__).resolve().parents[2]
JUPP = ROOT / "robots" / "jupp.yaml"
START_TIMEOUT_S = 120.0  # a cold import and build on a loaded 2-core machine
STOP_TIMEOUT_S = 60.0

PLUGIN = '''
import os
import sys
from pathlib import Path

from framework import Behavior, register_behavior

MODE = os.environ.get("STOPPER_MODE", "")
if MODE == "import":
    sys.exit(5)


@register_behavior("t_stopper")
class Stopper(Behavior):
    writes = ()

    def setup(self):
        self.marked = False
        if MODE == "setup":
            sys.exit(6)

    def execute(self):
        if self.t < 0.1:
            return
        if MODE == "execute":
            sys.exit(7)
        if MODE == "interrupt":
            raise KeyboardInterrupt
        if MODE.startswith("marker:") and not self.marked:
            self.log("info", "marker reached")
            Path(MODE[len("marker:"):]).touch()
            self.marked = True
'''


def _composition(tmp_path: Path) -> Path:
    (tmp_path / "stopper_plugin.py").write_text(PLUGIN)
    path = tmp_path / "stopper.yaml"
    path.write_text(f"extends: {JUPP}\nplugins: [stopper_plugin]\n"
                    "agents:\n  jupp:\n    behaviors:\n      stopper: {type: t_stopper}\n")
    return path


def _jupp(args: list[str], mode: str, **kw) -> subprocess.Popen[str]:
    env = {**os.environ, "STOPPER_MODE": mode}
    return subprocess.Popen([sys.executable, "-m", "jupp", *args], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def _wait_for(path: Path, proc: subprocess.Popen[str]) -> None:
    deadline = time.monotonic() + START_TIMEOUT_S
    while not path.exists():
        if proc.poll() is not None:
            pytest.fail(f"jupp ended before the marker (code {proc.returncode}): "
                        f"{proc.communicate()[1][-2000:]}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail("the run did not reach t = 0.1 s in time")
        time.sleep(0.05)


def _listening(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def _wait_closed(ports: list[int]) -> None:
    deadline = time.monotonic() + STOP_TIMEOUT_S
    while any(_listening(p) for p in ports):
        assert time.monotonic() < deadline, f"a server still listens on {ports}"
        time.sleep(0.05)


def _texts(rrd: Path) -> list[str]:
    return [t[0] for t in read_recording(rrd)["log"]["TextLog:text"][1]]


@pytest.mark.parametrize(("sig", "status"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_ends_the_run_with_summary_and_complete_recording(tmp_path, sig, status):
    marker, rrd = tmp_path / "marker", tmp_path / "run.rrd"
    proc = _jupp(["run", str(_composition(tmp_path)), "--duration", "600", "--rrd", str(rrd)],
                 f"marker:{marker}")
    _wait_for(marker, proc)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=STOP_TIMEOUT_S)
    assert proc.returncode == status, err
    assert "Traceback" not in err
    name = signal.Signals(sig).name
    assert re.search(rf"jupp run: interrupted \({name}\) at t=\d+\.\d+ s", err)
    assert out.startswith("simulated ") and f"recording saved to {rrd}" in out
    texts = _texts(rrd)  # readable to the end: the footer was written
    assert any(t.endswith("stopper: marker reached") for t in texts)
    assert texts[-1] == f"jupp run: interrupted ({name})"


def _server_ports(proc: subprocess.Popen[str]) -> list[int]:
    line = proc.stdout.readline()  # type: ignore[union-attr]  # printed before the run starts
    m = re.search(r"http://127\.0\.0\.1:(\d+)/.*%3A(\d+)%2Fproxy", line)
    assert m, f"no server address in {line!r}"
    ports = [int(m.group(1)), int(m.group(2))]
    assert all(_listening(p) for p in ports)
    return ports


def _server_pids(ports: list[int]) -> list[int]:
    """Live (not zombie) processes whose command line serves on exactly these ports."""
    want = ["--port", str(ports[1]), "--web-viewer-port", str(ports[0])]
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            args = (d / "cmdline").read_bytes().decode().split("\0")
            state = (d / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and any(args[i:i + 4] == want for i in range(len(args))):
            pids.append(int(d.name))
    return pids


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="parent-death signal: Linux")
def test_a_killed_run_leaves_no_server_listening(tmp_path):
    marker = tmp_path / "marker"
    proc = _jupp(["run", str(_composition(tmp_path)), "--duration", "600", "--serve"],
                 f"marker:{marker}")
    ports = _server_ports(proc)
    _wait_for(marker, proc)
    assert len(_server_pids(ports)) == 1
    proc.kill()  # SIGKILL: jupp runs no code; the parent-death signal takes the server along
    proc.communicate(timeout=STOP_TIMEOUT_S)
    _wait_closed(ports)
    deadline = time.monotonic() + STOP_TIMEOUT_S
    while _server_pids(ports):
        assert time.monotonic() < deadline, "the server process outlived jupp"
        time.sleep(0.05)


def test_sigterm_while_serving_stops_the_server(tmp_path):
    proc = _jupp(["run", str(_composition(tmp_path)), "--duration", "0.2", "--serve"], "")
    ports = _server_ports(proc)
    deadline = time.monotonic() + START_TIMEOUT_S
    for line in proc.stdout:  # type: ignore[union-attr]
        if line.startswith("serving the recording at"):
            break
        assert time.monotonic() < deadline
    proc.terminate()
    _, err = proc.communicate(timeout=STOP_TIMEOUT_S)
    assert "Traceback" not in err
    _wait_closed(ports)


def test_negative_serve_seconds_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as ei:
        run_main([str(JUPP), "--serve", "--serve-seconds", "-5"])
    assert ei.value.code == 2
    assert "expected a finite number of seconds >= 0, found -5" in capsys.readouterr().err


def _rrd_refused(target: str, capsys) -> str:
    assert run_main([str(JUPP), "--duration", "0.1", "--rrd", target]) == 2
    out, err = capsys.readouterr()
    assert out == ""  # refused before anything was built or simulated
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"jupp run: --rrd {target}: "), err
    return lines[0]


def test_rrd_paths_that_cannot_be_written_are_refused_up_front(tmp_path, capsys):
    assert "No space left on device" in _rrd_refused("/dev/full", capsys)
    assert "is a directory" in _rrd_refused(str(tmp_path), capsys)
    (tmp_path / "file.txt").write_text("x")
    assert "Not a directory" in _rrd_refused(str(tmp_path / "file.txt" / "out.rrd"), capsys)
    _rrd_refused("/proc/jupp-test.rrd", capsys)  # wherever nothing can be created
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    assert "no reader" in _rrd_refused(str(fifo), capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "file.txt"]
    comp = tmp_path / "comp.yaml"
    comp.write_text(f"extends: {JUPP}\n")
    assert run_main([str(comp), "--rrd", str(comp)]) == 2
    assert "is the composition being run" in capsys.readouterr().err
    assert comp.read_text() == f"extends: {JUPP}\n"


def test_a_missing_rrd_directory_is_created(tmp_path, capsys):
    rrd = tmp_path / "new" / "dir" / "run.rrd"
    assert run_main([str(JUPP), "--duration", "0.1", "--rrd", str(rrd)]) == 0
    assert rrd.is_file() and _texts(rrd) is not None


def _file_size_limit() -> None:
    """In the child: files may not grow beyond 100 kB; a write beyond fails (EFBIG) as on a
    full disk, instead of the default SIGXFSZ killing the process."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))


def test_a_full_disk_during_the_run_ends_it_cleanly(tmp_path):
    rrd = tmp_path / "run.rrd"
    proc = _jupp(["run", str(JUPP), "--duration", "3", "--rrd", str(rrd)], "",
                 preexec_fn=_file_size_limit)
    out, err = proc.communicate(timeout=START_TIMEOUT_S + STOP_TIMEOUT_S)
    assert proc.returncode == 1, err
    assert "Traceback" not in err
    assert out.startswith("simulated 3.000 s")
    assert f"jupp run: the recording {rrd} is incomplete" in err
    assert "recording saved" not in out


def test_a_plugin_that_exits_at_import_is_reported_by_check_and_run(tmp_path):
    comp = _composition(tmp_path)
    for cmd in (["check", str(comp)], ["run", str(comp), "--duration", "0.2"]):
        proc = _jupp(cmd, "import")
        out, err = proc.communicate(timeout=START_TIMEOUT_S)
        assert proc.returncode == 1, (cmd, out, err)
        assert "plugins[0]: expected an importable module, found called sys.exit(5)" in \
            out + err


def test_a_plugin_that_exits_in_setup_is_named(tmp_path):
    proc = _jupp(["run", str(_composition(tmp_path)), "--duration", "0.2"], "setup")
    out, err = proc.communicate(timeout=START_TIMEOUT_S)
    assert proc.returncode == 1 and out == ""
    assert err.strip() == (f"jupp run: setting up {tmp_path / 'stopper.yaml'} failed: behavior "
                           "'stopper' (t_stopper, in module stopper_plugin) called sys.exit(6)")


@pytest.mark.parametrize(("mode", "what"), [("execute", "called sys.exit(7)"),
                                            ("interrupt", "raised KeyboardInterrupt")])
def test_a_plugin_that_exits_in_execute_gets_a_summary(tmp_path, mode, what):
    rrd = tmp_path / "run.rrd"
    proc = _jupp(["run", str(_composition(tmp_path)), "--duration", "2", "--rrd", str(rrd)],
                 mode)
    out, err = proc.communicate(timeout=START_TIMEOUT_S)
    assert proc.returncode == 1, err
    line = ("run failed at t=0.120 s: behavior 'stopper' (t_stopper, in module stopper_plugin) "
            f"{what}")
    assert err.strip() == f"jupp run: {line}"
    assert "summary up to the failure:" in out and "simulated 0.120 s" in out
    assert _texts(rrd)[-1] == f"jupp run: {line}"
