"""The simulated team network (sim/team_network.py) and the role rule (behaviors/team/roles.py)
on their own: rate, latency and loss as configured, seeded, and roles that stay consistent when
messages are late or lost."""

from __future__ import annotations

import numpy as np
import pytest

from behaviors.team.layer import DEFENDER, GOALKEEPER, STRIKER
from behaviors.team.roles import Player, decide_role
from sim.team_network import TeamNetwork


def _net(rate=5.0, latency=0.1, loss=0.0):
    return TeamNetwork("red", 0, {"a": "striker", "b": "goalkeeper"}, "yellow", rate, latency,
                       loss, 3.0, 0.75)


def _play(net, seconds=60.0, dt=0.024, seed=3):
    """a sends its clock every tick the rate allows; b listens: [(t, t_sent)]"""
    a, b = net.endpoints
    a.reset(seed)
    b.reset(seed)
    heard = []
    for k in range(int(seconds / dt)):
        t = k * dt
        if a.due(t):
            a.send(t, np.array([t]))
        for r in b.receive(t):
            heard.append((t, r.t_sent_s, float(r.payload[0])))
    return a, heard


def test_messages_arrive_at_the_rate_after_the_latency():
    a, heard = _play(_net(rate=5.0, latency=0.1))
    assert a.sent == pytest.approx(60 * 5, abs=2) and a.lost == 0
    ages = [t - ts for t, ts, _ in heard]
    assert min(ages) >= 0.1 - 1e-9  # never before the latency
    assert max(ages) <= 0.1 + 0.2 + 0.024 + 1e-9  # the newest is at most one period older
    assert all(ts == v for _, ts, v in heard)  # the payload is what was sent then


def test_loss_is_seeded_and_near_the_configured_rate():
    a, _ = _play(_net(loss=0.3), seconds=200.0)
    assert 0.25 < a.lost / a.sent < 0.35
    again, _ = _play(_net(loss=0.3), seconds=200.0)
    other, _ = _play(_net(loss=0.3), seconds=200.0, seed=4)
    assert again.lost == a.lost and other.lost != a.lost


def test_a_message_is_never_seen_at_the_instant_it_is_sent():
    net = _net(latency=0.0)
    a, b = net.endpoints
    a.reset(0)
    b.reset(0)
    a.send(1.0, np.array([1.0]))
    assert b.receive(1.0) == [] and len(b.receive(1.001)) == 1
    assert a.receive(2.0) == []  # nobody hears itself


def test_out_of_range_network_is_refused():
    with pytest.raises(ValueError, match="out of range"):
        _net(loss=1.0)


def P(name, t, role, goal=1.0):
    return Player("abc".index(name), t, role, goal)


def test_the_closest_robot_attacks_and_the_other_keeps_goal():
    me = P("a", 10.0, GOALKEEPER, goal=0.3)
    assert decide_role(me, [P("b", 12.0, STRIKER, goal=4.0)], GOALKEEPER, 3.0) == GOALKEEPER
    assert decide_role(me, [P("b", 14.0, STRIKER, goal=4.0)], GOALKEEPER, 3.0) == STRIKER
    # the other of two robots is keeper; a third is a defender
    far = P("c", 30.0, GOALKEEPER, goal=5.0)
    assert decide_role(far, [P("a", 5.0, STRIKER), P("b", 9.0, GOALKEEPER, goal=0.2)],
                       DEFENDER, 3.0) == DEFENDER


def test_without_teammates_a_robot_plays_its_starting_role():
    assert decide_role(P("a", 1.0, STRIKER), [], GOALKEEPER, 3.0) == GOALKEEPER
    assert decide_role(P("a", 99.0, GOALKEEPER), [], STRIKER, 3.0) == STRIKER


def test_hysteresis_keeps_the_striker_until_the_other_is_clearly_closer():
    # both robots decide with the same numbers: exactly one attacks, on either side of the margin
    for t_b in (7.5, 8.5, 9.5, 10.5):
        a, b = P("a", 10.0, STRIKER, goal=3.0), P("b", t_b, GOALKEEPER, goal=0.5)
        roles = {decide_role(a, [b], STRIKER, 3.0), decide_role(b, [a], GOALKEEPER, 3.0)}
        assert roles == {STRIKER, GOALKEEPER}, t_b


def test_equal_costs_go_to_the_lower_number_in_every_robot():
    # the same two numbers seen from either robot: one striker, one goalkeeper, never both
    a, b = P("a", 10.0, GOALKEEPER, goal=1.0), P("b", 10.0, GOALKEEPER, goal=1.0)
    assert decide_role(a, [b], GOALKEEPER, 3.0) == STRIKER
    assert decide_role(b, [a], GOALKEEPER, 3.0) == GOALKEEPER
