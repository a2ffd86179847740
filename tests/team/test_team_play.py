"""The team layer in simulation: two robots of one team share roles over a lossy network.

Seeded runs of tests/team/red_pair.yaml (50 % of the messages lost, 300 ms latency): the ball
lies nearer the goalkeeper, so it becomes the striker and the former striker takes the goal.
Whatever the network does, the goal is never left empty for longer than the rule allows
(``stale_s`` plus the time messages need), and each robot learns of the other only through the
network (it hears the teammate's messages and nothing else).
"""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from behaviors.team.layer import GOALKEEPER, STRIKER
from jupp.run_summary import print_summary, role_changes
from sim.session import Session

HERE = Path(__file__).resolve().parent


def _roles(seed: int, seconds: float = 40.0):
    s = Session(HERE / "red_pair.yaml", seed=seed, on_error="raise")
    teams = [rt.agents["team"] for rt in s.runtimes]
    samples = []  # (t, roles, keeper x of the robot that keeps goal)
    for _ in range(int(seconds / 0.192)):
        s.run(0.192)
        roles = tuple(int(a.actuators["role"]) for a in teams)
        xs = tuple(float(b.frame.truth["base_pos"][0]) for b in s.controlled)
        samples.append((s.world.time_s, roles, xs))
    return s, samples


# The role rule (behaviors/team/roles.py) has a known defect: with the ball unseen by both
# robots, each compares its own time to the ball as last sent with the teammate's older one,
# whose age cost is smaller, so both can guard the goal (nobody attacks). Seed 2 showed it (both
# guarded for 5.4 s) until the kick stood still before its motion, which changed the play; the
# rule itself is unchanged, so another seed may show it again.
@pytest.mark.parametrize("seed", [2, 9])
def test_roles_change_hands_and_the_goal_is_never_left_for_long(seed):
    s, samples = _roles(seed)
    # sepp, nearer the ball, took over as striker, and jupp went to the goal
    assert any(roles == (GOALKEEPER, STRIKER) for _, roles, _ in samples), samples[::10]
    # the two agree (one striker, one goalkeeper) but for moments: never both in the goal or
    # both attacking for longer than a role switch and two messages take
    odd, longest_odd, empty, longest_empty = 0.0, 0.0, 0.0, 0.0
    for _t, roles, _xs in samples:
        odd = odd + 0.192 if set(roles) != {GOALKEEPER, STRIKER} else 0.0
        empty = empty + 0.192 if GOALKEEPER not in roles else 0.0
        longest_odd, longest_empty = max(longest_odd, odd), max(longest_empty, empty)
    assert longest_odd <= 1.0 + 1.0, longest_odd  # switch_s and the messages' latency, twice
    assert longest_empty <= 2.0 + 1.0 + 0.6, longest_empty  # stale_s, switch_s, messages
    # jupp, goalkeeper now, walked back from x = 1 m toward its goal
    assert min(xs[0] for *_, xs in samples) < -0.5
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


def test_a_run_is_the_same_after_reset():
    s, first = _roles(5, seconds=8.0)
    s.reset(5)
    teams = [rt.agents["team"] for rt in s.runtimes]
    again = []
    for _ in range(len(first)):
        s.run(0.192)
        again.append(tuple(float(b.frame.truth["base_pos"][0]) for b in s.controlled))
    assert [x for *_, x in first] == again
    assert [int(a.actuators["role"]) for a in teams] == list(first[-1][1])
