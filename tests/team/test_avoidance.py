"""Robots as obstacles: a striker walks around a standing robot to the ball.

tests/team/avoid_pair.yaml: Jupp (soccer layer) walks to a ball 2.2 m ahead, Sepp stands on
the line between them. The camera sees Sepp (the ``robot_*`` sensors), the ``obstacle``
percept holds it with odometry, and ``avoid_robots`` (behaviors/robot/avoidance.py) walks Jupp
around it: Jupp reaches the ball without ever touching Sepp (no MuJoCo contact between the two
robots' bodies) and without a fall. Without the avoidance the same run walks into Sepp.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from framework.composition import load_composition
from sim.session import Session

HERE = Path(__file__).resolve().parent
STEP = 0.05


def _walk(seed: int, avoid: bool, seconds: float = 30.0) -> dict:
    comp = load_composition(HERE / "avoid_pair.yaml")
    if not avoid:
        comp.decl.agents["jupp"].behaviors["avoid_robots"].enabled = False
    s = Session(HERE / "avoid_pair.yaml", seed=seed, on_error="raise", composition=comp)
    m, d = s.sim.world.model, s.sim.world.data
    jupp, sepp = (b.layout.root_body_id for b in s.sim.backends)
    root = m.body_rootid
    contact_t, reached_t, nearest = None, None, math.inf
    for _ in range(int(seconds / STEP)):
        s.run(STEP)
        for c in range(d.ncon):
            r1 = root[m.geom_bodyid[d.contact.geom1[c]]]
            r2 = root[m.geom_bodyid[d.contact.geom2[c]]]
            if {r1, r2} == {jupp, sepp} and contact_t is None:
                contact_t = s.world.time_s
        j, o = (b.frame.truth["base_pos"] for b in s.sim.backends)
        ball = s.sim.backends[0].frame.truth["ball_pos"]
        nearest = min(nearest, math.hypot(j[0] - o[0], j[1] - o[1]))
        if reached_t is None and math.hypot(j[0] - ball[0], j[1] - ball[1]) < 0.25:
            reached_t = s.world.time_s
    falls = [e for e in s.runtimes[0].events if "fall" in e.text.lower()]
    return dict(contact_t=contact_t, reached_t=reached_t, nearest_m=nearest, falls=falls)


@pytest.mark.parametrize("seed", [0, 3])
def test_a_striker_walks_around_a_standing_robot_to_the_ball(seed):
    r = _walk(seed, avoid=True)
    assert r["contact_t"] is None, r
    assert r["reached_t"] is not None and r["reached_t"] < 30.0, r
    assert not r["falls"], r
    assert r["nearest_m"] > 0.25, r


def test_without_the_avoidance_it_walks_into_the_robot():
    r = _walk(0, avoid=False, seconds=15.0)
    assert r["contact_t"] is not None, r
