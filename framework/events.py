"""The text event log: activation changes, errors, falls, kicks, with simulated time.

Agents and behaviors append with ``self.log(level, text)``; the layer logs activation edges
(``info``) and contained errors (``error``). Subscribers (the Rerun logger, ``jupp run``'s
console summary) get each event as it happens; the log also keeps the last ``maxlen`` events
for tests and summaries. Events are rare compared with ticks (only edges are logged), so this
is off the hot path.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

LEVELS = ("debug", "info", "warning", "error")


@dataclass(frozen=True)
class Event:
    t_s: float
    level: str  # debug | info | warning | error
    source: str  # agent name or agent/behavior
    text: str

    def __str__(self) -> str:
        return f"[{self.t_s:10.4f} s] {self.level:<7} {self.source}: {self.text}"


class EventLog:
    """Append-only log with subscribers."""

    def __init__(self, maxlen: int = 100_000):
        self.events: deque[Event] = deque(maxlen=maxlen)
        self._subs: list[Callable[[Event], None]] = []

    def add(self, t_s: float, level: str, source: str, text: str) -> None:
        if level not in LEVELS:
            raise ValueError(f"log level must be one of {LEVELS}, got {level!r}")
        ev = Event(float(t_s), level, source, text)
        self.events.append(ev)
        for fn in self._subs:
            fn(ev)

    def subscribe(self, fn: Callable[[Event], None]) -> None:
        self._subs.append(fn)

    def of(self, level: str | None = None, source: str | None = None) -> list[Event]:
        return [
            e
            for e in self.events
            if (level is None or e.level == level) and (source is None or e.source == source)
        ]

    def __iter__(self):
        return iter(self.events)

    def __len__(self) -> int:
        return len(self.events)
