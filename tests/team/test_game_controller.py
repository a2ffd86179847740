"""The game controller (behaviors/world/game_controller.py) on two standing robots: its states,
a goal counted with its scorer and the restart, a ball out placed back, two halves, and the
broadcast the team robots receive."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from behaviors.world.game_controller import FINISHED, GAME, PLAYING, READY, SET
from sim.session import Session

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="module")
def session():
    return Session(HERE / "gc_pair.yaml", seed=1, on_error="raise")


def _gc(s):
    return s.world_runtime.agents["game_controller"]


def test_states_goals_ball_out_and_halves(session):
    s = session
    gc, world = _gc(s), s.sim.world
    states = []
    s.run(0.25)
    states.append(gc.state)  # ready after initial_s
    s.run(0.5)
    states.append(gc.state)  # set after ready_s
    s.run(0.4)
    states.append(gc.state)  # playing after set_s
    assert states == [READY, SET, PLAYING]
    # sepp (blue) stands at (1, 0): the ball next to it, then behind the yellow goal line: an
    # own goal of blue's robot nearest its goal (its keeper), for red
    world.set_ball(np.array([1.15, 0.0]))
    s.run(0.1)
    world.set_ball(np.array([3.2, 0.1]))
    s.run(0.1)
    assert [(g.goal, g.team, g.scorer, g.own_goal, g.keeper_own_goal) for g in gc.goals] == [
        ("yellow", "red", "sepp", True, True)]
    assert gc.state == READY and list(gc.sensors["score"]) == [1.0, 0.0]
    assert np.allclose(world.data.qpos[world.built.ball_qpos_adr:][:2], 0.0, atol=1e-6)
    s.run(0.9)
    assert gc.state == PLAYING
    # over the left side line, last touched by nobody: placed 0.2 m inside where it left
    world.set_ball(np.array([0.5, 2.2]))
    s.run(0.1)
    xy = world.data.qpos[world.built.ball_qpos_adr:][:2]
    assert xy == pytest.approx([0.5, 2.0 - 0.2], abs=0.02) and gc.state == PLAYING
    # the second half starts at initial_s + half_s with a ready, and the match ends after it
    s.run(4.3 - s.sim.world.time_s)
    assert gc.half == 2 and gc.state in (READY, SET)
    s.run(8.3 - s.sim.world.time_s)
    assert gc.state == FINISHED


def test_the_robots_receive_the_broadcast():
    s = Session(HERE / "gc_pair.yaml", seed=1, on_error="raise")
    gc_ch = s.controlled[0].game_channel
    s.run(1.2)
    got = gc_ch.published(s.sim.world.time_s + 1e-9)
    assert got is not None and int(got[GAME.state]) == PLAYING
    assert got[GAME.kickoff_sign] == 1.0  # red (attacking yellow) kicks off the first half
    assert gc_ch.published(0.0) is None  # nothing before the first tick


def test_the_run_summary_names_every_robot_and_the_score():
    import io

    from jupp.run_summary import print_summary
    from sim.world_match import MatchWatch

    s = Session(HERE / "gc_pair.yaml", seed=1, on_error="raise")
    watch = MatchWatch(s)
    s.run(1.2)
    s.sim.world.set_ball(np.array([-3.2, 0.0]))  # into the blue goal: for blue, nobody near
    s.run(0.1)
    out = io.StringIO()
    print_summary(s, 1.0, s.sim.world.time_s, match=watch, out=out)
    text = out.getvalue()
    assert "match: red 0, blue 1" in text, text
    assert "goal 1.2 s (half 1): blue goal, for blue" in text, text
    for name in ("jupp (red): falls 0, got up 0, walked", "sepp (blue): falls 0"):
        assert name in text, text
    assert "  jupp: active behaviors" in text and "  sepp: active behaviors" in text, text
