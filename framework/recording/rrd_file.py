"""Whether ``--rrd FILE`` can be written, decided before anything is simulated.

Rerun opens the file only when the sinks are set, after the composition is built, and reports
a bad path as a ``RuntimeError`` traceback from its bindings ("Failed to create file: Is a
directory"); a full disk shows only as a write error in its background thread. So the path is
tried the way the sink will use it, by opening it for writing, and the answer is one line.

Decisions:

- A missing parent directory is created (``--rrd out/run.rrd`` in a fresh checkout is the
  common case, and ``out/`` is what the docs suggest); when it cannot be created (a path under
  a regular file, ``/proc``) that is the error.
- Permission is never judged from mode bits: as root a read-only directory is still writable,
  and on /proc or a read-only mount the bits say nothing. Opening tells the truth.
- A file that did not exist is removed again after the probe, so a run refused later for
  another reason leaves nothing behind; an existing file is opened for appending, which does
  not change it (the sink then replaces it).
- The composition being run is never a valid target (arguments swapped by mistake would
  replace it with a recording).
- Something that is not a regular file (``/dev/null``, ``/dev/full``, a FIFO) gets one byte
  written, without blocking: ``/dev/null`` takes it, ``/dev/full`` answers "No space left on
  device" and a FIFO nobody reads refuses to open (a sink writing to it would block forever).
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path


def _why(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def problem(rrd: str | os.PathLike[str], keep: tuple[Path, ...] = ()) -> str | None:
    """Why the recording cannot be written to ``rrd`` (one line), or None when it can.

    ``keep``: files the recording must not replace (the composition being run: ``--rrd`` and
    the composition swapped on the command line would overwrite it)."""
    path = Path(rrd)
    shown = str(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        st = None
    except OSError as exc:  # e.g. a path under a regular file: "Not a directory"
        return f"--rrd {shown}: cannot write there: {_why(exc)}"
    for k in keep:
        if st is not None and k.exists() and os.path.samefile(path, k):
            return f"--rrd {shown}: is the composition being run; it would be overwritten"
    if st is not None and stat.S_ISDIR(st.st_mode):
        return f"--rrd {shown}: is a directory; give a file name, e.g. {path / 'run.rrd'}"
    if st is None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            return (f"--rrd {shown}: cannot create its directory {str(path.parent)!r}: "
                    f"{_why(exc)}")
        return _probe_new(path, shown)
    if stat.S_ISREG(st.st_mode):
        try:
            with open(path, "ab"):
                pass
        except OSError as exc:
            return f"--rrd {shown}: cannot write: {_why(exc)}"
        return None
    return _probe_special(path, shown)


def _probe_new(path: Path, shown: str) -> str | None:
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:  # created meanwhile: probe it like an existing one
        return problem(path)
    except OSError as exc:
        return f"--rrd {shown}: cannot create: {_why(exc)}"
    os.close(fd)
    path.unlink()
    return None


def _probe_special(path: Path, shown: str) -> str | None:
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        if exc.errno == errno.ENXIO:
            return f"--rrd {shown}: a FIFO with no reader (the recording would block)"
        return f"--rrd {shown}: cannot write: {_why(exc)}"
    try:
        os.write(fd, b"\0")
    except OSError as exc:
        return f"--rrd {shown}: cannot write: {_why(exc)}"
    finally:
        os.close(fd)
    return None
