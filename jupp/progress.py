"""Progress of long commands: a bar with ETA on a terminal, plain lines elsewhere, on stderr.

Why stderr, always: ``jupp bench soccer --json > out.json`` and CI logs both want the figures
on stdout and nothing else; the progress of the same run is for the person waiting, so it goes
where the shell shows it and a pipe does not collect it.

Why two renderings: a bar (tqdm) redraws one line with ``\\r``, which is what a terminal is for
and what a CI log or a ``2> file`` turns into hundreds of fragments. When stderr is not a TTY the
same calls print a plain line at every tenth of the work (and at the end), each with the count,
the elapsed time and the ETA, so a log shows that a 600 s phase is moving without flooding.

Verbosity is one process-wide setting of the command line (``jupp -q`` / ``jupp -v``), carried
in the environment variable ``JUPP_VERBOSITY`` (-1 quiet, 0 normal, 1 verbose) rather than in a
module global: the rollout workers a benchmark starts inherit the environment, so a quiet run is
quiet in every process, and a module's ``main(argv)`` called from Python stays quiet unless asked.
Quiet prints nothing; verbose prints a plain line per step, even on a terminal.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterable, Iterator
from typing import IO, Any, TypeVar

T = TypeVar("T")

VERBOSITY_ENV = "JUPP_VERBOSITY"
QUIET, NORMAL, VERBOSE = -1, 0, 1
#: a plain line at every tenth of the work when stderr is not a terminal
PLAIN_STEPS = 10


def verbosity() -> int:
    """The command line's verbosity: -1 (``-q``), 0 (default) or 1 (``-v``)."""
    try:
        return max(QUIET, min(VERBOSE, int(os.environ.get(VERBOSITY_ENV, "0"))))
    except ValueError:
        return NORMAL


def set_verbosity(level: int) -> None:
    """Set the verbosity for this process and the processes it starts (``jupp -q``/``-v``)."""
    os.environ[VERBOSITY_ENV] = str(max(QUIET, min(VERBOSE, int(level))))


def _clock(seconds: float) -> str:
    s = round(seconds)
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def _terminal(stream: IO[str]) -> bool:
    """A terminal with a width (a pseudo-terminal of 0 columns, as some CI runners allocate,
    would get an empty bar: it gets the plain lines)."""
    if not getattr(stream, "isatty", lambda: False)():
        return False
    try:
        return os.get_terminal_size(stream.fileno()).columns > 0
    except (OSError, ValueError, AttributeError):
        return True  # a terminal-like stream without a descriptor (tests): tqdm decides


class Progress:
    """One long task of ``total`` steps (``None``: unknown) named ``desc``.

    ``update(n, note)`` advances it; ``note`` (a short text: the current scenario, the seed)
    is shown beside the count. Use as a context manager, or call ``close()``.
    """

    def __init__(self, total: float | None, desc: str, unit: str = "it",
                 stream: IO[str] | None = None, level: int | None = None,
                 step: float = 0.0) -> None:
        self.total = total
        self.step = step
        self.desc = desc
        self.unit = unit
        self.n = 0.0  # the count shown
        self.position = 0.0  # the count reached (to() moves n to it only every `step`)
        self.note = ""
        self.stream = sys.stderr if stream is None else stream
        self.level = verbosity() if level is None else level
        self._start = time.monotonic()
        self._next_plain = 1
        self._bar: Any = None
        if self.level == NORMAL and _terminal(self.stream):
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=desc, unit=unit, file=self.stream,
                             dynamic_ncols=True, leave=True)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, n: float = 1, note: str = "") -> None:
        """``n`` more steps done; ``note`` describes where the task is now."""
        self.n += n
        self.position = max(self.position, self.n)
        self.note = note or self.note
        if self.level == QUIET:
            return
        if self._bar is not None:
            if note:
                self._bar.set_postfix_str(note, refresh=False)
            self._bar.update(n)
            return
        if self.level == VERBOSE or self._due():
            self._line()

    def to(self, done: float, note: str = "") -> None:
        """Set the count to ``done`` (simulated seconds so far, say), once it has moved by
        ``step`` (so a per-tick caller costs one comparison per tick)."""
        self.position = done
        if done - self.n >= self.step:
            self.update(done - self.n, note)

    def _due(self) -> bool:
        if not self.total:
            return False
        step = int(self.n * PLAIN_STEPS // self.total)
        if step >= self._next_plain:
            self._next_plain = step + 1
            return True
        return False

    def _line(self) -> None:
        elapsed = time.monotonic() - self._start
        count = f"{self.n:g}/{self.total:g}" if self.total else f"{self.n:g}"
        count += f" {self.unit}"
        pct = f" ({self.n / self.total:.0%})" if self.total else ""
        eta = ""
        if self.total and 0 < self.n < self.total:
            eta = f", eta {_clock(elapsed * (self.total - self.n) / self.n)}"
        note = f" {self.note}" if self.note else ""
        print(f"{self.desc}:{note} {count}{pct}, {_clock(elapsed)} elapsed{eta}",
              file=self.stream, flush=True)

    def finish(self) -> None:
        """The task completed: the count goes to the total (a run's last instant is before
        its end time, so the simulated-time bar would stop short of it)."""
        if self.total and self.n < self.total:
            self.update(self.total - self.n)

    def message(self, text: str) -> None:
        """A line for the person waiting (verbose only), without breaking the bar."""
        if self.level < VERBOSE:
            return
        print(f"{self.desc}: {text}", file=self.stream, flush=True)

    def close(self) -> None:
        """End the task; a plain rendering says it is done unless its last line did."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self.level == NORMAL and self.total is None and self.n:
            self._line()


def track(items: Iterable[T], desc: str, total: int | None = None, unit: str = "it",
          note: Any = None) -> Iterator[T]:
    """Iterate ``items`` with a :class:`Progress`; ``note(item) -> str`` labels each step."""
    if total is None and hasattr(items, "__len__"):
        total = len(items)  # type: ignore[arg-type]
    with Progress(total, desc, unit) as bar:
        for item in items:
            yield item
            bar.update(1, note(item) if note is not None else "")



class SimTime:
    """A runtime observer (``Runtime.add_observer``) that moves ``bar`` to the simulated time
    (``bar.step``: how often it moves, since an observer runs every instant)."""

    def __init__(self, bar: Progress) -> None:
        self.bar = bar

    def __call__(self, inst: Any) -> None:
        self.bar.to(inst.t_s)
