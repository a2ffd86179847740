"""Teams in the composition (``world.teams``, sim/world_teams.py) and Sepp, Jupp's twin.

Every mistake in a team file is one clean issue at the user's own file and line, in ``jupp
check`` and in the run path alike; a valid team paints its robots in its colour.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from framework import check as jupp_check
from framework.composition import load_composition
from framework.errors import ConfigError
from sim.loader import load_sim

ROOT = Path(__file__).resolve().parents[2]
JUPP = ROOT / "robots" / "jupp.yaml"
SEPP = ROOT / "robots" / "sepp.yaml"

ROBOTS = f"""world:
  robots:
    - {{name: jupp, pos: -1 0 m}}
    - {{name: sepp, file: {SEPP}, pos: 1 0 m, yaw: 180 deg}}
"""


def _teams(red: str = "", blue: str = "") -> str:
    red = red or "      attacks: yellow\n      robots: [{name: jupp, role: striker}]\n"
    blue = blue or "      attacks: blue\n      robots: [{name: sepp, role: goalkeeper}]\n"
    return ("  teams:\n    red:\n      color: [0.8, 0.15, 0.15, 1.0]\n" + red
            + "    blue:\n      color: [0.15, 0.3, 0.9, 1.0]\n" + blue)


def _file(tmp_path: Path, teams: str) -> Path:
    p = tmp_path / "match.yaml"
    p.write_text(f"extends: {JUPP}\n{ROBOTS}{teams}")
    return p


# (case, teams text, key path of the one issue, texts it must contain)
CASES = [
    ("unknown role",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp, role: goalie}]\n"),
     "world.teams.red.robots[0].role", ["'striker', 'defender' or 'goalkeeper'", "'goalie'"]),
    ("a robot listed twice in a team",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp}, {name: jupp}]\n"),
     "world.teams.red.robots[1].name", ["robots[0] is already 'jupp'"]),
    ("a robot that is not in the world",
     _teams(red="      attacks: yellow\n      robots: [{name: jup}]\n"),
     "world.teams.red.robots[0].name", ["a robot of world.robots (jupp, sepp)", "found 'jup'"]),
    ("a robot in two teams",
     _teams(blue="      attacks: blue\n      robots: [{name: sepp}, {name: jupp}]\n"),
     "world.teams.blue.robots[1].name", ["plays for team 'red'"]),
    ("a team without a goal to attack",
     _teams(blue="      robots: [{name: sepp}]\n"),
     "world.teams.blue.attacks", ["the required key 'attacks'"]),
    ("two teams attacking the same goal",
     _teams(blue="      attacks: yellow\n      robots: [{name: sepp}]\n"),
     "world.teams.blue.attacks", ["team 'red' attacks yellow", "found 'yellow'"]),
    ("a goal that does not exist",
     _teams(blue="      attacks: green\n      robots: [{name: sepp}]\n"),
     "world.teams.blue.attacks", ["'yellow' or 'blue'", "'green'"]),
    ("network rate out of range",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp}]\n"
                "      network: {rate: 500 Hz}\n"),
     "world.teams.red.network.rate", ["less than or equal to 100", "'500 Hz'"]),
    ("negative network latency",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp}]\n"
                "      network: {latency: -20 ms}\n"),
     "world.teams.red.network.latency", ["greater than or equal to 0", "'-20 ms'"]),
    ("a network that loses everything",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp}]\n"
                "      network: {loss: 100 %}\n"),
     "world.teams.red.network.loss", ["less than 1", "'100 %'"]),
    ("network rate without a unit",
     _teams(red="      attacks: yellow\n      robots: [{name: jupp}]\n"
                "      network: {rate: 5}\n"),
     "world.teams.red.network.rate", ["frequency"]),
]


def test_a_robot_that_scores_in_the_other_goal_is_refused(tmp_path, capsys):
    blue = ROOT / "demos" / "match" / "blue_jupp.yaml"
    p = tmp_path / "match.yaml"
    p.write_text(f"extends: {JUPP}\nworld:\n  robots:\n    - {{name: jupp, file: {blue}}}\n"
                 "  teams:\n    red: {color: [1, 0, 0, 1], attacks: yellow, "
                 "robots: [{name: jupp}]}\n")
    assert jupp_check.main([str(p)]) == 1
    out = capsys.readouterr().out
    assert "world.teams.red.attacks: expected the goal robot 'jupp' scores in" in out, out
    assert "attacks: blue" in out and "1 error(s)" in out, out


@pytest.mark.parametrize("case,teams,key,texts", CASES, ids=[c[0] for c in CASES])
def test_a_bad_team_file_is_one_clean_issue(tmp_path, capsys, case, teams, key, texts):
    path = _file(tmp_path, teams)
    with pytest.raises(ConfigError) as info:
        load_sim(path)
    issues = info.value.issues
    assert len(issues) == 1, "\n".join(map(str, issues))
    (issue,) = issues
    text = str(issue)
    assert f": {key}: expected " in text, text
    assert issue.file == str(path) and issue.line > 0, text
    lines = path.read_text().splitlines()
    # the line of the offending key (a missing key: of the mapping that lacks it)
    names = [p.split("[")[0] for p in key.split(".")[2:]]
    assert any(f"{n}:" in lines[issue.line - 1] for n in names), (text, lines[issue.line - 1])
    assert text.count("found") == 1 and "{" not in text, text
    for t in texts:
        assert t in text, text
    assert jupp_check.main([str(path)]) == 1
    out = capsys.readouterr().out
    assert text in out and "1 error(s)" in out, out


def test_a_valid_match_paints_each_robot_in_its_team_colour(tmp_path):
    path = _file(tmp_path, _teams())
    world = load_composition(path).section("world")
    assert [m.role for t in world.teams.values() for m in t.robots] == ["striker", "goalkeeper"]
    assert world.teams["red"].network.rate == 5.0  # the default network
    sim = load_sim(path)
    m = sim.world.model
    assert list(m.geom("jupp/trunk").rgba) == pytest.approx([0.8, 0.15, 0.15, 1.0])
    assert list(m.geom("sepp/trunk").rgba) == pytest.approx([0.15, 0.3, 0.9, 1.0])


def test_sepp_is_jupps_twin_in_yaml_only():
    jupp, sepp = load_composition(JUPP), load_composition(SEPP)
    rj, rs = jupp.section("robot"), sepp.section("robot")
    assert (rj.name, rs.name) == ("jupp", "sepp")
    assert rs.color != rj.color
    same = {k for k in type(rj).model_fields if k not in ("name", "color")}
    assert {k: getattr(rs, k) for k in same} == {k: getattr(rj, k) for k in same}
    assert sepp.data["agents"] == jupp.data["agents"]
    assert [r.name for r in sepp.section("world").robots] == ["sepp"]


def test_two_robots_of_one_name_are_one_clean_issue(tmp_path, capsys):
    # a team names its robots by name: two robots of the world with one name would make its
    # membership (and the team network's endpoints) ambiguous
    p = tmp_path / "match.yaml"
    p.write_text(f"extends: {JUPP}\nworld:\n  robots:\n    - {{name: jupp, pos: -1 0 m}}\n"
                 f"    - {{name: jupp, file: {SEPP}, pos: 1 0 m}}\n"
                 "  teams:\n    red: {color: [1, 0, 0, 1], attacks: yellow, "
                 "robots: [{name: jupp}]}\n")
    with pytest.raises(ConfigError) as info:
        load_sim(p)
    (issue,) = info.value.issues
    text = str(issue)
    assert ": world.robots[1].name: expected a robot name no other robot has" in text, text
    assert "world.robots[0] is already 'jupp'" in text and issue.line == 5, text
    assert jupp_check.main([str(p)]) == 1
    assert "1 error(s)" in capsys.readouterr().out
