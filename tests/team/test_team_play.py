"""The team layer in simulation: two robots of one team share roles over a lossy network.

Seeded runs of tests/team/red_pair.yaml (50 % of the messages lost, 300 ms latency; the ball in
the own half, 1 m outside the goal area) and red_pair_near.yaml (the ball near the goal area):
there the ball lies nearer the goalkeeper by far, so it becomes the striker and the former
striker takes the goal.
Whatever the network does, the goal is never left empty for longer than the rule allows
(``stale_s`` plus the time messages need), and each robot learns of the other only through the
network (it hears the teammate's messages and nothing else).
"""

from __future__ import annotations

import functools
import io
from pathlib import Path

import pytest

from behaviors.team.layer import DEFENDER, GOALKEEPER, STRIKER
from jupp.run_summary import print_summary, role_changes
from sim.session import Session

HERE = Path(__file__).resolve().parent


@functools.lru_cache(maxsize=8)
def _roles_cached(seed: int, scenario: str = "red_pair.yaml"):
    return _roles(seed, scenario=scenario)


def _roles(seed: int, seconds: float = 40.0, scenario: str = "red_pair.yaml"):
    s = Session(HERE / scenario, seed=seed, on_error="raise")
    teams = [rt.agents["team"] for rt in s.runtimes]
    samples = []  # (t, roles, keeper x of the robot that keeps goal)
    for _ in range(int(seconds / 0.192)):
        s.run(0.192)
        roles = tuple(int(a.actuators["role"]) for a in teams)
        xys = tuple((float(b.frame.truth["base_pos"][0]), float(b.frame.truth["base_pos"][1]))
                    for b in s.controlled)
        samples.append((s.world.time_s, roles, tuple(x for x, _ in xys), xys))
    return s, samples


@pytest.mark.parametrize("seed", [2, 9])
def test_roles_change_hands_and_the_goal_is_never_left_for_long(seed):
    s, samples = _roles_cached(seed, "red_pair_near.yaml")
    # sepp, nearer the ball, took over as striker, and jupp went to the goal
    assert any(roles == (GOALKEEPER, STRIKER) for _, roles, *_ in samples), samples[::10]
    # the two agree (one striker, one goalkeeper) but for moments: never both in the goal or
    # both attacking for longer than a role switch and two messages take
    odd, longest_odd, empty, longest_empty = 0.0, 0.0, 0.0, 0.0
    for _t, roles, _xs, _xys in samples:
        odd = odd + 0.192 if set(roles) != {GOALKEEPER, STRIKER} else 0.0
        empty = empty + 0.192 if GOALKEEPER not in roles else 0.0
        longest_odd, longest_empty = max(longest_odd, odd), max(longest_empty, empty)
    assert longest_odd <= 1.0 + 1.0, longest_odd  # switch_s and the messages' latency, twice
    assert longest_empty <= 2.0 + 1.0 + 0.6, longest_empty  # stale_s, switch_s, messages
    # jupp, goalkeeper now, walked back from x = 1 m toward its goal
    assert min(xs[0] for _t, _r, xs, _xy in samples) < -0.5
    nets = [b.team_network for b in s.controlled]
    assert all(0.35 < n.lost / n.sent < 0.65 for n in nets), [(n.lost, n.sent) for n in nets]
    # the role changes name the robot (both robots' team layers have the same agent names)
    jupp_changes = [e.text for e in s.runtimes[0].events if e.source == "team/assign_roles"
                    and " role " in e.text]
    assert "jupp role striker -> goalkeeper" in jupp_changes, jupp_changes
    out = io.StringIO()
    print_summary(s, 1.0, s.world.time_s, out=out)
    lines = [ln.strip() for ln in out.getvalue().splitlines()]
    for name, rt in zip(("jupp", "sepp"), s.runtimes, strict=True):
        changes = role_changes(rt)
        assert changes and all(" -> " in what for _, what in changes)
        line = next(ln for ln in lines if ln.startswith(f"{name}: role changes: "))
        assert line.startswith(f"{name}: role changes: {len(changes)} (")
        t, what = changes[-1]
        assert line.endswith(f"{what} at {t:.2f} s)"), line


# the goal area (m): the keeper stands keeper_depth_m = 0.3 m in front of the line at x = -3 m,
# area_depth_m = 0.6 m deep, and 0.2 m of sway and walking error allowed; the goal is 1.5 m wide
AREA_X, AREA_Y = -3.0 + 0.6 + 0.2, 0.75 + 0.2
DT = 0.192


# Seed 2 of red_pair.yaml once showed both robots guarding for 5.4 s while the ball was unseen:
# each compared its own time to the ball as last sent with the teammate's older one. The rule
# now ages every estimate to the same instant (behaviors/team/roles.py).
@pytest.mark.parametrize(("scenario", "seed"), [
    ("red_pair.yaml", 2), ("red_pair.yaml", 4), ("red_pair.yaml", 13),
    ("red_pair_near.yaml", 2), ("red_pair_near.yaml", 9), ("red_pair_near.yaml", 11)])
def test_the_goal_is_guarded_and_the_keeper_stays_in_its_area(scenario, seed):
    """50 % of the messages lost and 300 ms latency: some robot guards the goal but for a role
    switch and a few messages, and the goalkeeper, once in its area, does not leave it for
    long while it keeps goal."""
    s, samples = _roles_cached(seed, scenario)
    # a keeper that falls (and gets up, 6 s) may lie or stand outside its area through no
    # decision of the role rule: from its fall on, it counts as not yet arrived again
    falls = [sorted(e.t_s for e in rt.events if e.source.endswith("get_up") and "fallen" in e.text)
             for rt in s.runtimes]
    no_guard = longest_no_guard = 0.0
    outside = longest_outside = 0.0
    arrived = [False, False]
    t_prev = 0.0
    for t, roles, _xs, xys in samples:
        for i, ts in enumerate(falls):
            if any(t_prev < tf <= t for tf in ts):
                arrived[i] = False
        t_prev = t
        guard = any(r in (GOALKEEPER, DEFENDER) for r in roles)
        no_guard = 0.0 if guard else no_guard + DT
        longest_no_guard = max(longest_no_guard, no_guard)
        out_now = False
        for i, r in enumerate(roles):
            x, y = xys[i]
            inside = x < AREA_X and abs(y) < AREA_Y
            if r != GOALKEEPER:
                arrived[i] = False
                continue
            arrived[i] = arrived[i] or inside
            out_now = out_now or (arrived[i] and not inside)
        outside = outside + DT if out_now else 0.0
        longest_outside = max(longest_outside, outside)
    assert longest_no_guard <= 1.0 + 1.0, longest_no_guard  # switch_s and messages
    assert longest_outside <= 2.0, longest_outside  # a push or a stumble at most (falls above)
    # and the goalkeeper did take its area at some point
    assert any(r == GOALKEEPER and xy[0] < AREA_X for _t, roles, _xs, xys in samples
               for r, xy in zip(roles, xys, strict=True)), samples[::20]


def test_a_run_is_the_same_after_reset():
    s, first = _roles(5, seconds=8.0)
    s.reset(5)
    teams = [rt.agents["team"] for rt in s.runtimes]
    again = []
    for _ in range(len(first)):
        s.run(0.192)
        again.append(tuple(float(b.frame.truth["base_pos"][0]) for b in s.controlled))
    assert [xs for _t, _r, xs, _xy in first] == again
    assert [int(a.actuators["role"]) for a in teams] == list(first[-1][1])
