"""Where a recording goes: an .rrd file, a native viewer, a localhost web viewer, or several.

Decisions:

- ``--serve`` must listen on localhost only. The SDK's own ``serve_grpc``/``serve_web_viewer``
  bind 0.0.0.0 in rerun-sdk 0.41 with no way to choose the address, so we start the Rerun CLI
  (the binary shipped inside the rerun-sdk wheel) with
  ``--serve-web --bind 127.0.0.1`` and stream to it over gRPC. Its address is printed; the
  server keeps the whole recording in memory so a browser that connects late sees everything.
- ``--viewer`` spawns the native viewer, which needs a display. On Linux without ``DISPLAY`` or
  ``WAYLAND_DISPLAY`` the spawn would fail later and obscurely, so we refuse up front with a
  message that names the alternatives (``--rrd`` then open the file elsewhere, or ``--serve``).
  A set ``DISPLAY`` is not enough (SSH without X forwarding, a stale ``DISPLAY``): the X server
  socket is connected to first (``display_problem``). The viewer is started by us, not by
  ``rr.spawn``, for three reasons: it then listens on 127.0.0.1 only (``--bind``; ``rr.spawn``
  binds 0.0.0.0), we hold its process, so a viewer that dies (no X connection after all) is
  noticed while waiting for it to listen and reported with its own last error line, and its
  stderr goes to a file instead of the terminal. The final flush has a timeout
  (``FLUSH_TIMEOUT_S``): Rerun's default is 1e38 s, i.e. a dead viewer hangs the run forever.
- No ``--serve`` server outlives its ``jupp`` process. It runs in its own process group
  (``start_new_session``: the terminal's Ctrl-C reaches jupp only, which stops the run
  gracefully and then the server) and ``WebServer.stop`` kills that whole group; jupp calls it
  however the run ends (``finally``; SIGINT and SIGTERM end the run normally). Against a
  SIGKILL of jupp, which runs no code, the server is tied to it on Linux by a parent-death
  signal (:mod:`framework.recording.child_process`). Elsewhere (macOS, Windows) there is none:
  every exit jupp sees stops the server, a SIGKILL of jupp leaves it running.
- The native viewer (``--viewer``) is meant to outlive the run, the user keeps looking at the
  recording: it gets its own session and no parent-death signal, and jupp never stops it.
- Several sinks at once (``--rrd`` with ``--serve``) use ``RecordingStream.set_sinks`` so one
  stream feeds all of them; the blueprint is sent to the stream, so the file and the live viewer
  both open on it.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import rerun as rr
import rerun.blueprint as rrb

from framework.recording.child_process import tied_to_parent

LOCALHOST = "127.0.0.1"


# Wall seconds the final flush may take before the sinks are given up (chosen: a live viewer
# on this machine takes well under a second for a demo; a file sink never waits on a peer).
FLUSH_TIMEOUT_S = 10.0
# Wall seconds a spawned native viewer gets to open its window and listen (chosen: cold start
# with shader compilation takes a few seconds on a slow machine).
VIEWER_START_S = 20.0


class NoDisplayError(RuntimeError):
    """``--viewer`` was asked for on a machine where no native window can open."""


class ViewerError(RuntimeError):
    """The native viewer was spawned but died or never listened."""


class SinkError(RuntimeError):
    """A sink could not be opened (the message is one line, naming what and why)."""


def display_available() -> bool:
    """True when a native viewer window can open (always on macOS/Windows)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _x_display_reachable(display: str, timeout_s: float = 2.0) -> bool:
    """Whether something accepts connections on the X server socket of ``display``.

    ``[host]:N[.screen]``: no host (or ``unix``) is the local socket ``/tmp/.X11-unix/XN``
    (also tried in the abstract namespace, where Xorg and Xwayland listen too), any other host
    is TCP port 6000 + N. Connecting is all we check (no X protocol, no authorization): it is
    what fails in the cases that matter (no server, dead forwarding), in milliseconds.
    """
    host, sep, rest = display.rpartition(":")
    number = rest.split(".")[0]
    if not sep or not number.isdigit():
        return False
    if host in ("", "unix"):
        path = f"/tmp/.X11-unix/X{number}"
        for addr in (path, "\0" + path):  # file socket, then the abstract namespace
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
                s.settimeout(timeout_s)
                try:
                    s.connect(addr)
                except OSError:
                    continue
                return True
        return False
    try:
        with socket.create_connection((host, 6000 + int(number)), timeout=timeout_s):
            return True
    except OSError:
        return False


def display_problem() -> str | None:
    """Why the native viewer cannot open here (``None``: a display answers)."""
    if not display_available():
        return no_display_message()
    if not sys.platform.startswith("linux"):
        return None
    wayland = os.environ.get("WAYLAND_DISPLAY")
    if wayland:
        sock = Path(wayland) if wayland.startswith("/") else (
            Path(os.environ.get("XDG_RUNTIME_DIR", "/nonexistent")) / wayland)
        if sock.exists():
            return None
    display = os.environ.get("DISPLAY")
    if display and _x_display_reachable(display):
        return None
    which = f"DISPLAY={display!r}" if display else f"WAYLAND_DISPLAY={wayland!r}"
    return (
        f"--viewer: {which} is set but no display server answers there (SSH without X "
        "forwarding, or a stale DISPLAY?), so the native Rerun viewer cannot open. Record with "
        "--rrd FILE and open it where a display exists (`rerun FILE`), or use --serve to watch "
        "in a browser on this machine."
    )


def no_display_message() -> str:
    return (
        "--viewer: no display on this machine (neither DISPLAY nor WAYLAND_DISPLAY is set), so "
        "the native Rerun viewer cannot open. Record with --rrd FILE and open it where a display "
        "exists (`rerun FILE`), or use --serve to watch in a browser on this machine."
    )


def _free_port(preferred: int) -> int:
    """``preferred`` if nothing listens on it on localhost, else a free port from the OS."""
    for port in (preferred, 0):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            try:
                s.bind((LOCALHOST, port))
            except OSError:
                continue
            return int(s.getsockname()[1])
    raise RuntimeError("no free localhost port")


def rerun_executable() -> str:
    """The Rerun CLI binary shipped in the rerun-sdk wheel (package ``rerun_cli``).

    Started directly, not through ``python -m rerun_cli``: that wrapper runs the binary as its
    own child, so stopping the wrapper would leave the server running.
    """
    import rerun_cli

    suffix = ".exe" if sys.platform.startswith("win") else ""
    path = Path(rerun_cli.__file__).parent / f"rerun{suffix}"
    if not path.exists():
        raise RuntimeError(f"the Rerun CLI binary is missing at {path} (reinstall rerun-sdk)")
    return str(path)


def _rerun_command() -> str:
    """How the user starts the viewer: the venv's ``rerun`` script if it is not on PATH."""
    import shutil

    script = Path(sys.executable).parent / "rerun"
    if shutil.which("rerun") == str(script) or not script.exists():
        return "rerun"
    return str(script)


def _wait_listening(port: int, proc: subprocess.Popen[bytes], timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"the Rerun server exited early (code {proc.returncode})")
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            if s.connect_ex((LOCALHOST, port)) == 0:
                return
        time.sleep(0.05)
    raise RuntimeError(f"the Rerun server did not listen on {LOCALHOST}:{port} within {timeout_s}s")


@dataclass
class WebServer:
    """A localhost-only Rerun gRPC + web viewer server (a child process we own)."""

    grpc_port: int
    web_port: int
    proc: subprocess.Popen[bytes]

    @property
    def grpc_url(self) -> str:
        return f"rerun+http://{LOCALHOST}:{self.grpc_port}/proxy"

    @property
    def web_url(self) -> str:
        return f"http://{LOCALHOST}:{self.web_port}/?url=rerun%2Bhttp%3A%2F%2F{LOCALHOST}%3A{self.grpc_port}%2Fproxy"

    def stop(self) -> None:
        """Stop the server: its process group (its own, see ``start_web_server``)."""
        if self.proc.poll() is None:
            self._signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._signal(signal.SIGKILL)
                self.proc.wait()

    def _signal(self, sig: int) -> None:
        try:
            if hasattr(os, "killpg"):
                os.killpg(self.proc.pid, sig)  # group id = its pid (start_new_session)
            else:
                self.proc.send_signal(sig)
        except ProcessLookupError:
            pass


def start_web_server(
    grpc_port: int = 9876, web_port: int = 9090, timeout_s: float = 20.0
) -> WebServer:
    """Start ``rerun --serve-web`` bound to 127.0.0.1; ports fall back to free ones if taken."""
    grpc_port = _free_port(grpc_port)
    web_port = _free_port(web_port)
    cmd = [
        rerun_executable(), "--serve-web", "--bind", LOCALHOST,
        "--port", str(grpc_port), "--web-viewer-port", str(web_port),
    ]
    proc = subprocess.Popen(
        tied_to_parent(cmd), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, start_new_session=True,
    )
    server = WebServer(grpc_port, web_port, proc)
    try:
        _wait_listening(grpc_port, proc, timeout_s)
        _wait_listening(web_port, proc, timeout_s)
    except RuntimeError as exc:
        server.stop()
        raise SinkError(f"--serve: {exc}") from None
    except BaseException:
        server.stop()
        raise
    return server


@dataclass
class Sinks:
    """What ``open_recording`` connected; ``messages`` tell the user how to look at it."""

    rrd: Path | None = None
    server: WebServer | None = None
    viewer: bool = False
    messages: list[str] = field(default_factory=list)
    viewer_proc: subprocess.Popen[bytes] | None = None
    #: the final flush failed (a full disk, say): the .rrd file is incomplete
    incomplete: bool = False

    def close(self) -> None:
        if self.server is not None:
            self.server.stop()


def open_recording(
    rec: rr.RecordingStream,
    blueprint: rrb.Blueprint | None,
    *,
    rrd: str | Path | None = None,
    viewer: bool = False,
    serve: bool = False,
) -> Sinks:
    """Connect ``rec`` to the requested sinks and send the blueprint.

    Raises ``NoDisplayError`` for ``viewer=True`` without a display (before anything starts).
    """
    if viewer:
        problem = display_problem()
        if problem is not None:
            raise NoDisplayError(problem)
    sinks = Sinks()
    targets: list[object] = []
    if rrd is not None:
        path = Path(rrd)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SinkError(f"--rrd {path}: cannot create its directory: {exc.strerror}") \
                from None
        targets.append(rr.FileSink(str(path)))
        sinks.rrd = path
        rerun = _rerun_command()
        sinks.messages.append(
            f"recording saved to {path}\n  open it with: {rerun} {path}\n"
            f"  or, without a display, in a browser on this machine: "
            f"{rerun} --serve-web --bind {LOCALHOST} {path}"
        )
    if serve:
        sinks.server = start_web_server()
        targets.append(rr.GrpcSink(sinks.server.grpc_url))
        sinks.messages.append(
            f"web viewer (localhost only): {sinks.server.web_url}  "
            f"(native viewer: rerun --connect {sinks.server.grpc_url})"
        )
    if viewer:
        sinks.viewer_proc, port = spawn_viewer()
        targets.append(rr.GrpcSink(f"rerun+http://{LOCALHOST}:{port}/proxy"))
        sinks.viewer = True
        sinks.messages.append(f"native viewer spawned, listening on {LOCALHOST}:{port}")
    if not targets:
        raise ValueError("open_recording needs at least one of rrd, viewer, serve")
    try:
        rec.set_sinks(*targets)
        if blueprint is not None:
            rec.send_blueprint(blueprint)
    except Exception as exc:  # Rerun's bindings raise RuntimeError (a file that went bad)
        sinks.close()
        raise SinkError(f"the recording cannot be written: {' '.join(str(exc).split())}") \
            from None
    except BaseException:
        sinks.close()
        raise
    return sinks


def _last_line(log: Any) -> str:
    log.seek(0)
    lines = [ln.strip() for ln in log.read().decode(errors="replace").splitlines() if ln.strip()]
    return lines[-1] if lines else "no output"


def spawn_viewer(timeout_s: float = VIEWER_START_S) -> tuple[subprocess.Popen[bytes], int]:
    """Start the native viewer on 127.0.0.1 and wait until it listens; (process, port).

    Raises ``ViewerError`` with the viewer's own last error line if it exits first (e.g.
    "Failed to open connection to X server") or does not listen within ``timeout_s``. The
    viewer runs in its own session, so it outlives ``jupp run`` (the user keeps looking) and
    Ctrl-C in the terminal does not close it.
    """
    port = _free_port(9876)
    cmd = [rerun_executable(), "--port", str(port), "--bind", LOCALHOST, "--expect-data-soon",
           "--memory-limit", "75%"]
    # the viewer's stderr, read only to explain a failure (the child keeps its own descriptor)
    with tempfile.TemporaryFile() as log:
        proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=log, start_new_session=True)
        try:
            _wait_listening(port, proc, timeout_s)
        except RuntimeError:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
                why = f"did not listen on {LOCALHOST}:{port} within {timeout_s:g} s"
            else:
                why = f"exited (code {proc.returncode}): {_last_line(log)}"
            raise ViewerError(
                f"--viewer: the native Rerun viewer {why}. Record with --rrd FILE and open it "
                "elsewhere, or use --serve to watch in a browser."
            ) from None
    return proc, port


def close_recording(
    rec: rr.RecordingStream, sinks: Sinks | None = None, timeout_s: float = FLUSH_TIMEOUT_S
) -> str | None:
    """Flush everything to the sinks (the .rrd footer is written on disconnect).

    The flush waits at most ``timeout_s``, so a viewer that died or hangs cannot block the end
    of a run; returns what went wrong with a live viewer (``None`` if nothing did).
    """
    problem = None
    try:
        rec.flush(timeout_sec=timeout_s)
    except Exception as exc:  # reported; the file sink is still closed below
        problem = f"flushing the recording failed: {exc}"
        if sinks is not None:
            sinks.incomplete = True
    viewer = sinks.viewer_proc if sinks is not None else None
    if viewer is not None and viewer.poll() is not None:
        problem = (f"the native viewer exited during the run (code {viewer.returncode}); the "
                   "live view is incomplete" + (", the .rrd file is complete" if sinks.rrd
                                                 else ""))
    rec.disconnect()
    return problem
