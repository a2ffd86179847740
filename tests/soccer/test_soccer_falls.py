"""The fall classification of ``jupp bench soccer`` (benchmarks/soccer_falls.py) on made-up
histories: the cause is the first that holds in the second before the fall's onset."""

from __future__ import annotations

import math
from collections import deque

import numpy as np
import pytest

from benchmarks.soccer_falls import FALL_HEADER, SAMPLE_S, FallWatch, fall_lines, summarize


def _watch(samples: list[tuple]) -> FallWatch:
    w = object.__new__(FallWatch)  # the history only: no session
    w.samples = deque(samples)
    w._kick_note = (-math.inf, "")
    return w


def _history(acts, walks, tilt_from_s: float, contact_at: float | None = None) -> list[tuple]:
    """Samples over 3 s: the activations and walking commands per sample (callables of t),
    upright until tilt_from_s, then tipping over at 60 deg/s."""
    out = []
    for k in range(round(3.0 / SAMPLE_S)):
        t = k * SAMPLE_S
        tilt = 0.0 if t < tilt_from_s else math.radians(60.0) * (t - tilt_from_s)
        out.append((t, acts(t), np.array(walks(t)), np.array([tilt, 0.0]), np.zeros(2),
                    contact_at is not None and abs(t - contact_at) < 0.03, 1.0))
    return out


@pytest.mark.parametrize(("acts", "walks", "contact", "cause"), [
    (lambda t: {"approach_ball": 1.0}, lambda t: (0.12, 0.0, 0.0), None, "walk"),
    (lambda t: {"approach_ball": 1.0}, lambda t: (0.12, 0.0, 0.3 if t > 1.5 else -0.3), None,
     "command"),
    (lambda t: {"approach_ball": 1.0} if t < 1.6 else {"circle_ball": 1.0},
     lambda t: (0.1, 0.0, 0.0), None, "hand-over"),
    (lambda t: {"position_for_kick": 1.0}, lambda t: (0.05, 0.0, 0.0), 1.5, "ball"),
    (lambda t: {"kick": 1.0}, lambda t: (0.0, 0.0, 0.0), 1.5, "kick"),
    (lambda t: {"get_up": 1.0}, lambda t: (0.0, 0.0, 0.0), None, "get-up"),
])
def test_the_cause_is_the_first_that_holds(acts, walks, contact, cause) -> None:
    rec = _watch(_history(acts, walks, tilt_from_s=2.0, contact_at=contact))._record(2.9)
    assert rec["cause"] == cause
    assert rec["onset_s"] <= 2.25  # the onset: the trunk last within 12 deg of upright
    assert rec["ball_contact"] == (contact is not None)


def test_summary_and_table_fit_in_100_columns() -> None:
    rec = _watch(_history(lambda t: {"circle_ball": 0.7, "position_for_kick": 0.3},
                          lambda t: (-0.05, 0.04, -0.6 if t > 1.5 else 0.6), 2.0))._record(2.9)
    rows = [{"seed": 101, "minutes": 2.0, "falls": [rec]}, {"seed": 102, "minutes": 1.0,
                                                           "falls": []}]
    s = summarize(rows)
    assert s["falls"] == 1 and s["trials_with_falls"] == 1
    assert s["falls_per_min"] == pytest.approx(1 / 3.0, abs=1e-3)
    lines = [FALL_HEADER, *fall_lines("striker within 120 s", rows)]
    assert len(lines) == 2 and all(len(ln) < 100 for ln in lines)
