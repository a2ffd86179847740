"""World-level agents (``world_agents:``): their own runtime on the world backend, beside the
robots; seeded like the robots' runtimes; kept out of a robot's tree by validation.

Seeded simulations of small compositions extending robots/jupp.yaml (the full hierarchy, so the
robot runtime is the one a demo runs); times are simulated, never wall-clock.
"""

from __future__ import annotations

import numpy as np
import pytest
from simtest_helpers import ROOT

from framework import check as jupp_check
from framework.errors import ConfigError
from framework.runtime import tick_counts
from sim.loader import load_sim
from sim.session import Session
from sim.world_backend import WorldBackend

JUPP = ROOT / "robots" / "jupp.yaml"
BOX = [[-2.0, -1.5], [2.4, 1.5]]


def _file(tmp_path, body: str, name: str = "comp.yaml"):
    p = tmp_path / name
    p.write_text(f"extends: {JUPP}\n{body}")
    return p


def _referee(tmp_path, params: str, rate: str = "25", world: str = ""):
    return _file(tmp_path, "world_agents:\n  referee:\n    kind: scenario\n"
                 f"    rate_hz: {rate}\n    params: {params}\n{world}")


def _ball_xy(s: Session) -> np.ndarray:
    return s.sim.world.data.xpos[s.sim.built.ball_body_id][:2].copy()


def test_world_agents_run_in_their_own_runtime_at_their_rate(tmp_path):
    s = Session(_referee(tmp_path, "{}"), seed=0, on_error="raise")
    wr = s.world_runtime
    assert wr is not None and isinstance(wr.backend, WorldBackend)
    assert wr.backend.joint_names == ()
    assert list(wr.agents) == ["referee"]
    assert "referee" not in s.runtimes[0].agents  # not in the robot's tree
    s.run(1.0)
    # instants 0, 40 ms, ..., 960 ms: 25 ticks in [0, 1) s, in lockstep with the robot's
    assert tick_counts(wr) == {"referee": 25}
    assert s.sim.world.time_s == pytest.approx(1.0)


def test_seeded_ball_is_the_draw_it_always_was_and_repeats_after_reset(tmp_path):
    path = _referee(tmp_path, f"{{ball_box: {BOX}}}")
    s = Session(path, seed=5, on_error="raise")
    # the referee's draw inside the robot's tree: default_rng([seed, 7919, seed_offset])
    rng = np.random.default_rng([5, 7919, 0])
    expected = np.array([rng.uniform(-2.0, 2.4), rng.uniform(-1.5, 1.5)])
    np.testing.assert_array_equal(_ball_xy(s), expected)
    np.testing.assert_array_equal(s.world_runtime.agents["referee"].sensors["ball_start"],
                                  expected)
    s.run(0.5)
    s.reset(5)  # the robots' resets reset the physics; the referee places the ball after them
    np.testing.assert_array_equal(_ball_xy(s), expected)
    again = Session(path, seed=5, on_error="raise")
    np.testing.assert_array_equal(_ball_xy(again), expected)
    other = Session(path, seed=6, on_error="raise")
    assert not np.array_equal(_ball_xy(other), expected)


TWO = ("world:\n  robots:\n    - {name: red, pos: -1.0 0.5 m}\n"
       "    - {name: blue, pos: -1.0 -0.5 m}\n")


def _two_robot_run(tmp_path, pushes: str, name: str) -> tuple[Session, dict[str, np.ndarray]]:
    d = tmp_path / name
    d.mkdir()
    s = Session(_referee(d, f"{{pushes: {pushes}}}", rate="83.333333333333", world=TWO), seed=0,
                on_error="raise")
    s.run(0.51)  # the push at 0.5 s lasts 0.15 s: still applied
    m = s.sim.world
    forces = {b.layout.instance: m.data.xfrc_applied[
        m.model.body(b.layout.root_body).id, :3].copy() for b in s.sim.backends}
    s.run(0.5)
    return s, forces


def test_a_push_reaches_the_robot_it_names(tmp_path):
    pushed, forces = _two_robot_run(tmp_path, "[[0.5, 40.0, 0.0, 0.0, 0.15, blue]]", "pushed")
    np.testing.assert_array_equal(forces["blue"], [40.0, 0.0, 0.0])
    np.testing.assert_array_equal(forces["red"], [0.0, 0.0, 0.0])
    calm, none = _two_robot_run(tmp_path, "[]", "calm")
    assert not none["blue"].any() and not none["red"].any()
    by = {st.name: st for st in pushed.stats}
    ref = {st.name: st for st in calm.stats}
    assert by["blue"].end_xy[0] - ref["blue"].end_xy[0] > 0.01  # pushed forward (+x)
    assert abs(by["red"].end_xy[0] - ref["red"].end_xy[0]) < 1e-3
    (ev,) = [e for e in pushed.world_runtime.events if "push" in e.text]
    assert ev.source == "referee" and ev.text.startswith("push blue [40.0, 0.0, 0.0] N")


def test_a_push_without_a_robot_name_pushes_the_first_robot(tmp_path):
    _, forces = _two_robot_run(tmp_path, "[[0.5, 0.0, 30.0, 0.0, 0.15]]", "default")
    np.testing.assert_array_equal(forces["red"], [0.0, 30.0, 0.0])
    assert not forces["blue"].any()


def _only_issue(path, capsys) -> str:
    with pytest.raises(ConfigError) as info:
        load_sim(path)
    (issue,) = info.value.issues
    assert issue.file == str(path) and issue.line > 0
    assert jupp_check.main([str(path)]) == 1  # `jupp check` reports the same line
    assert str(issue) in capsys.readouterr().out
    return str(issue)


def test_a_referee_inside_the_robot_tree_says_where_world_agents_belong(tmp_path, capsys):
    path = _file(tmp_path, "agents:\n  jupp:\n    children:\n"
                 "      referee: {kind: scenario, rate_hz: 25}\n")
    text = _only_issue(path, capsys)
    assert ": agents.jupp.children.referee.kind: expected a robot agent kind" in text
    assert "'scenario', a world-level kind" in text and "`world_agents:`" in text


def test_a_robot_kind_under_world_agents_is_refused(tmp_path, capsys):
    path = _file(tmp_path, "world_agents:\n  eye: {kind: camera, rate_hz: 25}\n")
    text = _only_issue(path, capsys)
    assert ": world_agents.eye.kind: expected a world-level agent kind (" in text
    assert "scenario" in text and "'camera', a robot kind" in text


def test_a_push_naming_no_robot_of_the_world_is_refused(tmp_path, capsys):
    path = _referee(tmp_path, "{pushes: [[1.0, 40.0, 0.0, 0.0, 0.15, jup]]}")
    text = _only_issue(path, capsys)
    assert ": world_agents.referee.params.pushes[0][5]: expected a robot of world.robots (jupp)" \
        ", found 'jup' (did you mean 'jupp'?)" in text


def test_a_push_row_of_another_length_is_one_clean_error(tmp_path, capsys):
    path = _referee(tmp_path, "{pushes: [[1.0, 40.0, 0.0, 0.0, 0.15, jupp, 7]]}")
    text = _only_issue(path, capsys)
    assert ": world_agents.referee.params.pushes[0]: expected a push [t_s, f_x N, f_y N, f_z N, " \
        "duration_s] with an optional robot name as a sixth item, found list" in text


def test_world_agents_in_a_robot_file_are_refused(tmp_path):
    robot = _referee(tmp_path, "{}")  # a robot file that declares a referee
    comp = tmp_path / "game.yaml"
    comp.write_text(f"extends: {JUPP}\nworld:\n  robots:\n"
                    f"    - {{name: jupp, pos: 0 0 m, file: {robot.name}}}\n")
    with pytest.raises(ConfigError) as info:
        Session(comp, seed=0)
    (issue,) = info.value.issues
    assert issue.file == str(robot) and "no world agents in a robot file" in str(issue)
