"""``adopts:`` (framework/adoption.py): the team layer above a robot's tree from robots/jupp.yaml,
without copying it; mistakes are reported at the user's own lines."""

from __future__ import annotations

from pathlib import Path

import pytest

from framework.composition import load_composition
from framework.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
RED = ROOT / "demos" / "match" / "red_jupp.yaml"
JUPP = ROOT / "robots" / "jupp.yaml"


def test_the_team_layer_adopts_the_robot_tree_with_its_lines():
    comp = load_composition(RED)
    assert list(comp.agents) == ["team"]
    team = comp.agents["team"]
    assert list(team.children) == ["jupp"] and team.children["jupp"].kind == "robot"
    # a mark of the robot's tree still points into robots/jupp.yaml, under the new key path
    m = comp.source.mark(("agents", "team", "children", "jupp", "children", "trunk", "period_s"))
    assert Path(m.file).resolve() == JUPP
    assert "period_s" in JUPP.read_text().splitlines()[m.line - 1]


def test_a_mistake_in_the_adopted_tree_points_at_the_line_written(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(f"extends: {RED}\nagents:\n  jupp:\n    behaviors:\n"
                 "      kick: {type: kik}\n")
    with pytest.raises(ConfigError) as info:
        load_composition(p)
    (issue,) = info.value.issues
    assert issue.file == str(p) and issue.line == 5, str(issue)
    assert "did you mean 'kick'" in str(issue)


@pytest.mark.parametrize("adopts,expected", [
    ("[jup]", "another root agent of agents: (jupp)"),
    ("[team]", "another root agent of agents: (jupp)"),
])
def test_bad_adopts_are_clean_issues(tmp_path, adopts, expected):
    p = tmp_path / "bad.yaml"
    p.write_text(f"extends: {JUPP}\nagents:\n  team:\n    kind: team\n    period_s: 0.096\n"
                 f"    adopts: {adopts}\n")
    with pytest.raises(ConfigError) as info:
        load_composition(p)
    (issue,) = info.value.issues
    assert issue.file == str(p) and issue.line == 6, str(issue)
    assert expected in str(issue)


def test_two_adopters_of_one_root_are_refused(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(f"extends: {RED}\nagents:\n  coach:\n    kind: team\n    period_s: 0.096\n"
                 "    adopts: [jupp]\n")
    with pytest.raises(ConfigError) as info:
        load_composition(p)
    text = "\n".join(map(str, info.value.issues))
    assert "a root no other agent adopts ('team' adopts 'jupp')" in text, text
