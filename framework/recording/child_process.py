"""Children that die with their parent: the ``--serve`` web server and a SIGKILL of jupp.

A process killed with SIGKILL runs no code, so no ``finally`` or ``atexit`` can stop its
children. On Linux the kernel can: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` in the child asks for
SIGKILL when the parent dies, and the setting survives ``exec``. The child is therefore started
through a tiny Python launcher (``sys.executable -I -c``) that makes that call and then
``exec``s the real program, which keeps the launcher's pid, so the parent's ``Popen`` holds the
program itself. A launcher and not a ``preexec_fn``: by the time the server starts, Rerun's
threads are running, and Python code between ``fork`` and ``exec`` in a threaded process can
deadlock on a lock another thread held at the fork. The launcher also checks that its parent is
still the process that started it, for a parent that died before the ``prctl``. The kernel
sends the signal when the *thread* that started the child ends, so start it from the main
thread (jupp does).

Elsewhere (macOS, Windows) there is no parent-death signal and the command is left as it is:
the parent stops its children on every exit it sees, a SIGKILL leaves them running.
"""

from __future__ import annotations

import os
import sys

# Run by ``sys.executable -I -c`` with (parent pid, program, args...): die with the parent, then
# become the program. PR_SET_PDEATHSIG is 1 (linux/prctl.h). The parent check closes the race
# of a parent that died before prctl ran (the launcher would then be an orphan already).
_TIED_LAUNCHER = (
    "import ctypes, os, signal, sys\n"
    "if ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0) != 0:\n"
    "    sys.exit('prctl(PR_SET_PDEATHSIG) failed: ' + os.strerror(ctypes.get_errno()))\n"
    "if os.getppid() != int(sys.argv[1]):\n"
    "    sys.exit(0)\n"
    "os.execv(sys.argv[2], sys.argv[2:])\n"
)


def tied_to_parent(cmd: list[str]) -> list[str]:
    """``cmd`` so that it dies with this process (Linux; unchanged elsewhere): see the module
    docstring."""
    if not sys.platform.startswith("linux"):
        return cmd
    return [sys.executable, "-I", "-c", _TIED_LAUNCHER, str(os.getpid()), *cmd]
