"""The robot layer's percepts: named fields declared by their producers, the skills' declared
reads against a composition, and the field geometry taken from the composition's world."""

from __future__ import annotations

import textwrap
from pathlib import Path
from types import SimpleNamespace

import pytest

from behaviors.robot.perception import (
    BALL,
    GOAL,
    ODOMETRY,
    POSE,
    GoalParams,
    SelfLocalizationAggregator,
    _bind_goal,
)
from framework import ConfigError, KinematicBackend
from framework.build import Builder, check_build
from framework.composition import load_composition
from framework.events import EventLog
from framework.values import component_names
from sim.session import Session

ROOT = Path(__file__).resolve().parents[2]


def _comp(tmp_path: Path, text: str, base: str = "striker.yaml"):
    path = tmp_path / "comp.yaml"
    path.write_text(f"extends: [{ROOT / 'demos' / base}]\n" + textwrap.dedent(text))
    return load_composition(path)


def _robot_specs(comp):
    """The robot layer's sensor specs as built (the way ``jupp check`` builds, no robot)."""
    stub = SimpleNamespace(backend=KinematicBackend(()), on_error="raise", events=EventLog())
    b = Builder(comp, stub, check_capabilities=False)
    b.build()
    return b.by_name["jupp"].sensor_specs


def test_percepts_carry_the_named_fields_of_their_producers():
    comp = load_composition(ROOT / "demos" / "striker.yaml")
    check_build(comp)
    s = _robot_specs(comp)
    assert tuple(s["ball"].fields) == BALL.names == (
        "seen", "angle_rad", "distance_m", "age_s", "x_m", "y_m")
    assert tuple(s["pose"].fields) == POSE.names == ("x_m", "y_m", "heading_rad", "fixes")
    assert tuple(s["odometry"].fields) == ODOMETRY.names == ("x_m", "y_m", "theta_rad")
    assert tuple(s["goal"].fields) == GOAL.names == ("angle_rad", "distance_m")
    assert s["fallen"].dtype == "int" and s["alignment_rad"].unit == "rad"
    assert s["ball_seen"].dtype == "bool" and s["ball_distance_m"].unit == "m"
    assert component_names("ball", s["ball"], s["ball"].shape)[2] == "ball/distance_m [m]"
    assert component_names("pose", s["pose"], (4,))[2] == "pose/heading_rad [rad]"


def test_a_missing_percept_is_an_error_at_the_skills_line(tmp_path):
    comp = _comp(tmp_path, """
        agents:
          jupp:
            sensors:
              goal: !delete
              alignment_rad: !delete
    """)
    with pytest.raises(ConfigError) as e:
        check_build(comp)
    text = str(e.value)
    assert "soccer_layer.yaml" in text
    assert ("agents.jupp.behaviors.kick: expected agent 'jupp' to have sensor 'goal' (shape "
            "(2,), rad|m, frame robot, fields angle_rad, distance_m) that kick reads, found no "
            "such sensor") in text
    for skill in ("circle_ball", "position_for_kick"):
        assert f"agents.jupp.behaviors.{skill}: expected agent 'jupp' to have sensor 'goal'" in text


def test_a_percept_of_the_wrong_unit_is_an_error_at_the_reader(tmp_path):
    comp = _comp(tmp_path, """
        agents:
          jupp:
            sensors:
              ball_distance_m: {unit: s}
    """)
    with pytest.raises(ConfigError, match=r"soccer_layer\.yaml:\d+: agents\.jupp\.behaviors\."
                       r"approach_ball: expected .*'ball_distance_m'.*found unit 's'"):
        check_build(comp)


def test_a_stated_shape_must_match_the_aggregator(tmp_path):
    comp = _comp(tmp_path, "agents: {jupp: {sensors: {ball: {shape: [5]}}}}\n")
    with pytest.raises(ConfigError, match=r"comp\.yaml:2: agents\.jupp\.sensors\.ball\.shape: "
                       r"expected the shape \[6\] of aggregator 'ball_filter'"):
        check_build(comp)


def test_field_names_of_the_ball_are_checked(tmp_path):
    comp = _comp(tmp_path, "agents: {jupp: {sensors: {ball_seen: {params: {name: sen}}}}}\n")
    with pytest.raises(ConfigError, match=r"ball_seen\.params\.name: expected a field of the "
                       r"input \(seen, angle_rad, distance_m, age_s, x_m, y_m\), found 'sen'"):
        check_build(comp)


BIG_FIELD = """
world:
  field: {length: 8 m, width: 5 m}
"""


def test_goal_position_comes_from_the_world_field(tmp_path):
    comp = _comp(tmp_path, BIG_FIELD)
    spec = SelfLocalizationAggregator.output
    p = SelfLocalizationAggregator.bind(SelfLocalizationAggregator.Params(), spec, comp)
    assert p.goal_x_m == 4.0
    assert _bind_goal([spec], GoalParams(), comp).goal_x_m == 4.0
    # an explicit value still wins
    assert _bind_goal([spec], GoalParams(goal_x_m=2.5), comp).goal_x_m == 2.5
    default = load_composition(ROOT / "demos" / "striker.yaml")
    assert _bind_goal([spec], GoalParams(), default).goal_x_m == 3.0


def test_a_bigger_field_moves_the_goal_and_the_lines_without_edits(tmp_path):
    # the penalty demo on an 8 x 5 m field: the localisation starts at x = 0.6 m, so until the
    # first goal fix the goal percept reads 4.0 - 0.6 m (3.0 - 0.6 m on the 6 m field); the
    # camera's sightings of the real goal then agree with it; stay_in_field's lines move too
    path = tmp_path / "comp.yaml"
    path.write_text(f"extends: [{ROOT / 'demos' / 'penalty.yaml'}]\n" + BIG_FIELD)
    s = Session(path, seed=0, on_error="raise")
    jupp = s.runtimes[0].agents["jupp"]
    s.run(0.05)
    assert jupp.sensors["pose"][POSE.fixes] == 1.0  # the kick-off position only
    assert jupp.sensors["goal"][GOAL.distance_m] == pytest.approx(3.4, abs=1e-12)
    s.run(1.0)
    assert jupp.sensors["pose"][POSE.fixes] > 3.0
    assert jupp.sensors["pose"][POSE.x_m] == pytest.approx(0.6, abs=0.15)
    stay = next(b for b in jupp.layer.behaviors if b.name == "stay_in_field")
    assert stay._half == (4.0, 2.5)


def test_no_world_and_no_goal_position_is_an_error(tmp_path):
    path = tmp_path / "comp.yaml"
    path.write_text(f"extends: [{ROOT / 'demos' / 'striker.yaml'}]\nworld: !delete\n")
    comp = load_composition(path)
    with pytest.raises(ConfigError) as e:
        check_build(comp)
    text = str(e.value)
    assert ("agents.jupp.sensors.pose.params.goal_x_m: expected a goal_x_m, or a composition "
            "with world.field.length, found neither") in text
    assert ("agents.jupp.behaviors.stay_in_field.type: expected half_length_m and half_width_m "
            "params, or a composition with a world.field, found neither") in text
    # explicit values need no world
    path.write_text(f"extends: [{ROOT / 'demos' / 'striker.yaml'}]\nworld: !delete\n" + """
agents:
  jupp:
    sensors:
      pose: {params: {goal_x_m: 3.0}}
      goal: {params: {goal_x_m: 3.0}}
    behaviors:
      stay_in_field: {params: {half_length_m: 3.0, half_width_m: 2.0}}
""")
    check_build(load_composition(path))
