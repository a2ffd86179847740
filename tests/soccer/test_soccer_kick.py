"""Scenario test: the kick through the whole hierarchy, with either foot.

The robot stands with the ball before one foot (tests/soccer/kick.yaml: only ``kick`` and
``get_up`` enabled); the robot layer's ``kick`` must choose the foot on the ball's side, step in
place, stand (the gait stopped, not stepping), re-check the ball, request the motion; the
trunk's ``motion`` behavior plays it. The ball must roll at least 1.2 m forward within 8 s and
the robot must still stand afterwards.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sim.session import Session, tilt_rad

FIXTURE = Path(__file__).resolve().parent / "kick.yaml"


@pytest.mark.parametrize(("ball_y", "foot"), [(0.07, "left"), (-0.07, "right")])
def test_kick_with_the_foot_on_the_balls_side(ball_y: float, foot: str) -> None:
    s = Session(FIXTURE, seed=3, on_error="raise")
    s.sim.world.set_ball(np.array([0.15, ball_y]))
    events: list[str] = []
    times: dict[str, float] = {}
    s.runtimes[0].events.subscribe(lambda ev: (events.append(ev.text),
                                               times.setdefault(ev.text, ev.t_s)))
    s.run(8.0)
    b = s.controlled[0]
    tr = b.frame.truth
    assert any(e.startswith(f"kick with the {foot} foot") for e in events), events
    assert any(e.startswith(f"motion kick_{foot} starts") for e in events), events
    # the stand holds the robot still before the motion (the gait stopped, not mid-step)
    start = next(t for e, t in times.items() if e.startswith(f"motion kick_{foot} starts"))
    assert start - times["gait stops"] >= 0.5, times
    assert tr["ball_pos"][0] - 0.15 > 1.2
    assert math.degrees(tilt_rad(tr["base_quat"])) < 20.0
    assert not any("fallen" in e for e in events)
