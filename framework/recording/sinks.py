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
- Several sinks at once (``--rrd`` with ``--serve``) use ``RecordingStream.set_sinks`` so one
  stream feeds all of them; the blueprint is sent to the stream, so the file and the live viewer
  both open on it.
"""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import rerun as rr
import rerun.blueprint as rrb

LOCALHOST = "127.0.0.1"


class NoDisplayError(RuntimeError):
    """``--viewer`` was asked for on a machine where no native window can open."""


def display_available() -> bool:
    """True when a native viewer window can open (always on macOS/Windows)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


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
        """Stop the server process (and only it)."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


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
        cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    server = WebServer(grpc_port, web_port, proc)
    try:
        _wait_listening(grpc_port, proc, timeout_s)
        _wait_listening(web_port, proc, timeout_s)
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
    if viewer and not display_available():
        raise NoDisplayError(no_display_message())
    sinks = Sinks()
    targets: list[object] = []
    if rrd is not None:
        path = Path(rrd)
        path.parent.mkdir(parents=True, exist_ok=True)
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
        port = _free_port(9876)
        # the wheel's own binary: the venv's bin/ need not be on PATH
        rr.spawn(port=port, connect=False, recording=rec, executable_path=rerun_executable())
        targets.append(rr.GrpcSink(f"rerun+http://{LOCALHOST}:{port}/proxy"))
        sinks.viewer = True
        sinks.messages.append(f"native viewer spawned on port {port}")
    if not targets:
        raise ValueError("open_recording needs at least one of rrd, viewer, serve")
    try:
        rec.set_sinks(*targets)
        if blueprint is not None:
            rec.send_blueprint(blueprint)
    except BaseException:
        sinks.close()
        raise
    return sinks


def close_recording(rec: rr.RecordingStream) -> None:
    """Flush everything to the sinks (the .rrd footer is written on disconnect)."""
    with contextlib.suppress(Exception):
        rec.flush()
    rec.disconnect()
