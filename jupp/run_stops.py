"""How ``jupp run`` tells a stop it was asked for from a fault: the signals it takes and who
raised what.

SIGINT and SIGTERM are one thing to a user (stop, keep what you have), so both go through one
handler (:class:`Stops`) that turns the first of them into a flag the session checks between
instants. A ``SystemExit`` or ``KeyboardInterrupt`` that is not the answer to a signal came from
code, and :func:`culprit` names the behavior or agent whose method raised it, from the
traceback alone: nothing is wrapped around the hot path to find out.
"""

from __future__ import annotations

import signal
import threading
from typing import Any


class Stops:
    """SIGINT and SIGTERM during ``jupp run``: the first ends the run at the next instant, as
    Ctrl-C always did, so the summary, the recording and the text log are complete.

    While the simulation runs (``session`` set) the handler only sets the session's
    ``stop_requested``, checked between instants; a second signal, or one outside the run
    (building, serving), raises ``KeyboardInterrupt`` at once, so a behavior stuck in a loop
    can still be stopped. A ``KeyboardInterrupt`` seen before any signal came from plugin code.
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        self.session: Any = None
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> Stops:
        if threading.current_thread() is threading.main_thread():  # only there can it
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)

    def _handle(self, signum: int, frame: Any) -> None:
        first = self.signum is None
        self.signum = signum
        if first and self.session is not None:
            self.session.stop_requested = True
            return
        raise KeyboardInterrupt

    @property
    def status(self) -> int:
        """The conventional exit status of a process ended by the signal: 128 + its number."""
        return 128 + (self.signum or signal.SIGINT)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum or signal.SIGINT).name


def culprit(exc: BaseException) -> str:
    """The innermost behavior or agent in ``exc``'s traceback, as "behavior 'kick' (type, in
    module m)", or "plugin code" when none is there (an import, a helper called from elsewhere).
    """
    from framework.agent import Agent
    from framework.behavior import Behavior

    who = "plugin code"
    tb = exc.__traceback__
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if isinstance(obj, Behavior):
            who = (f"behavior {getattr(obj, 'name', '?')!r} ({obj.type_name}, in module "
                   f"{type(obj).__module__})")
        elif isinstance(obj, Agent):
            who = (f"agent {getattr(obj, 'name', '?')!r} (kind {obj.kind_name}, in module "
                   f"{type(obj).__module__})")
        tb = tb.tb_next
    return who
