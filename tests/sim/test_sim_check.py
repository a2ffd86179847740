"""What ``jupp run`` rejects, ``jupp check`` reports too, with one clear message per mistake.

Each case is a small composition extending robots/jupp.yaml with one mistake a user made: it
must fail in ``jupp check`` (``framework.check.main``, which runs the registered composition
checks after its robot-less build) and in the run path (:func:`sim.loader.load_sim`) with the
same issue: file and line of the user's own file, the key path ending at the offending key, one
"found", no dict dumps.
"""

from __future__ import annotations

import pytest
from simtest_helpers import ROOT

from framework import check as jupp_check
from framework.composition import load_composition
from framework.errors import ConfigError
from sim.loader import load_sim

JUPP = ROOT / "robots" / "jupp.yaml"


def _file(tmp_path, body: str, name: str = "comp.yaml"):
    p = tmp_path / name
    p.write_text(f"extends: {JUPP}\n{body}")
    return p


def _issues(path) -> list:
    with pytest.raises(ConfigError) as info:
        load_sim(path)
    return info.value.issues


def _one_issue(path, key: str):
    """The single issue of a file in the run path; `jupp check` prints the same line."""
    issues = _issues(path)
    assert len(issues) == 1, "\n".join(map(str, issues))
    (issue,) = issues
    text = str(issue)
    assert f": {key}: expected " in text, text
    assert text.count("found") == 1 and "{" not in text, text  # one found, no dict dump
    assert issue.file == str(path) and issue.line > 0, text  # the user's file, with a line
    return issue


# (case id, composition body after `extends:`, key path of the issue, texts it must contain)
CASES = [
    ("duplicate robot names",
     "world:\n  robots:\n    - {name: jupp, pos: 0 0 m}\n    - {name: jupp, pos: 1 0 m}\n",
     "world.robots[1].name", ["world.robots[0] is already 'jupp'"]),
    ("physics rate the servo loop does not divide", "run:\n  physics: {rate: 1000 Hz}\n",
     "run.physics.rate", ["whole multiple", "S9152 300 Hz", "found 1000 Hz"]),
    ("joint agent names a joint the robot lacks",
     "agents:\n  jupp:\n    children:\n      trunk:\n        children:\n"
     "          trunk_pitch: {kind: joint, rate_hz: 180, params: {joint: trunk_pich}}\n",
     "agents.jupp.children.trunk.children.trunk_pitch.params.joint",
     ["a joint of robot 'jupp'", "found 'trunk_pich'", "did you mean 'trunk_pitch'"]),
    ("agent faster than the physics",
     "agents:\n  jupp:\n    children:\n      camera: {kind: camera, rate_hz: 2000}\n",
     "agents.jupp.children.camera.rate_hz", ["at most run.physics.rate (900 Hz)"]),
    ("sensor faster than the physics", "robot:\n  sensors:\n    gyro: {rate: 2000 Hz}\n",
     "robot.sensors.gyro.rate", ["at most run.physics.rate", "found 2000 Hz"]),
    ("robot outside the carpet", "world:\n  robots:\n    - {name: jupp, pos: 50 0 m}\n",
     "world.robots[0].pos", ["on the carpet", "|x| <= 3.7 m", "found '50 0 m'"]),
    ("ball outside the carpet", "world:\n  ball: {pos: 0 -9 m}\n",
     "world.ball.pos", ["on the carpet", "found '0 -9 m'"]),
    ("camera field of view of 400 deg", "robot:\n  sensors:\n    camera: {fov: 400 150 deg}\n",
     "robot.sensors.camera.fov", ["each angle in (0, 180) deg", "found '400 150 deg'"]),
    ("camera field of view of 0 deg", "robot:\n  sensors:\n    camera: {fov: 0 150 deg}\n",
     "robot.sensors.camera.fov", ["(0, 180) deg"]),
    ("inverted joint range", "robot:\n  joints:\n    left_knee: {range: 2 -150 deg}\n",
     "robot.joints.left_knee.range", ["min < max", "found '2 -150 deg'"]),
    ("zero joint axis", "robot:\n  joints:\n    left_knee: {axis: [0, 0, 0]}\n",
     "robot.joints.left_knee.axis", ["non-zero rotation axis", "found list [0, 0, 0]"]),
    ("NaN in a plain number", "world:\n  field:\n    carpet: {friction: .nan}\n",
     "world.field.carpet.friction", ["finite"]),
    ("infinite quantity", "robot:\n  segments:\n    head: {mass: 1e999 g}\n",
     "robot.segments.head.mass", ["finite numbers"]),
    ("colour component above 1", "robot:\n  color: [0.2, 0.2, 2.0, 1.0]\n",
     "robot.color[2]", ["less than or equal to 1"]),
    ("goal wider than the field", "world:\n  goals: {width: 5 m}\n",
     "world.goals.width", ["narrower than the field"]),
    ("wrong segment name, mirrored joint",
     "robot:\n  joints:\n    left_knee: {segment: left_shin}\n",
     "robot.joints.left_knee.segment", ["found 'left_shin'", "did you mean 'left_shank'"]),
    ("segment cycle", "robot:\n  segments:\n    pelvis: {parent: left_foot}\n",
     "robot.segments.pelvis.parent", ["this one loops: pelvis -> left_foot ->", "-> pelvis)"]),
]


@pytest.mark.parametrize("case,body,key,texts", CASES, ids=[c[0] for c in CASES])
def test_run_and_check_report_the_same_single_issue(tmp_path, capsys, case, body, key, texts):
    path = _file(tmp_path, body)
    issue = _one_issue(path, key)
    for t in texts:
        assert t in str(issue), f"{case}: {t!r} not in {issue}"
    assert jupp_check.main([str(path)]) == 1
    out = capsys.readouterr().out
    assert str(issue) in out and "1 error(s)" in out, out


def test_a_twin_only_problem_names_the_mirrored_twin(tmp_path):
    # left_knee moves a segment that has no mirror: the right twin's segment does not exist,
    # and the user never wrote 'right_...': the message must say where that name comes from
    raw = (
        "robot:\n  segments:\n"
        "    left_shank: {mirror: false}\n"
        "    right_shank: !delete\n"
    )
    issues = _issues(_file(tmp_path, raw))
    text = "\n".join(map(str, issues))
    knee = [i for i in issues if i.path == ("robot", "joints", "left_knee", "segment")]
    assert len(knee) == 1, text
    assert knee[0].expected.startswith("(for 'right_knee', the mirrored twin of 'left_knee') ")
    assert knee[0].found == "'right_shank'"


def test_valid_files_pass_both(tmp_path, capsys):
    for f in ("robots/jupp.yaml", "robots/max.yaml", "demos/striker.yaml"):
        assert jupp_check.main([str(ROOT / f)]) == 0, capsys.readouterr().out


def test_negative_seed_is_refused_before_numpy_sees_it(tmp_path):
    with pytest.raises(ConfigError, match=r"command line: --seed: expected a non-negative"):
        load_sim(JUPP, seed=-1)
    path = _file(tmp_path, "run: {seed: -1}\n")
    with pytest.raises(ConfigError, match=r"comp\.yaml:2: run\.seed"):
        load_sim(path)
    assert jupp_check.main([str(path)]) == 1


@pytest.mark.parametrize("text,expected,found", [
    ("", "at least one top-level key", "an empty file"),
    ("run: {seed: 3}\n", "a robot: section", "no robot"),
    ("world: {}\n", "a robot: section", "no robot")])
def test_a_composition_without_robot_is_a_clear_error(tmp_path, capsys, text, expected, found):
    p = tmp_path / "norobot.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_sim(p)
    (issue,) = info.value.issues
    assert expected in issue.expected and issue.found == found
    assert jupp_check.main([str(p)]) == 1  # `jupp check` refuses what `jupp run` cannot run
    assert str(issue) in capsys.readouterr().out


def test_ball_delete_removes_the_ball(tmp_path):
    # decision: `!delete` removes the inherited ball, like `ball: null`; a world holds a
    # ball only where `ball:` is written, so the deletion cannot bring a default ball back
    gone = load_composition(_file(tmp_path, "world:\n  ball: !delete\n", "gone.yaml"))
    assert gone.section("world").ball is None
    null = load_composition(_file(tmp_path, "world:\n  ball: null\n", "null.yaml"))
    assert null.section("world").ball is None
    sim = load_sim(_file(tmp_path, "world:\n  ball: !delete\n", "gone.yaml"))
    assert sim.built.ball_body_id == -1
    std = tmp_path / "std.yaml"
    std.write_text("world: {ball: {}}\n")  # `ball: {}` = the standard ball at its defaults
    ball = load_composition(std).section("world").ball
    assert ball is not None and ball.pos == [0.5, 0.0] and ball.mass == pytest.approx(0.057)
    kept = load_composition(JUPP).section("world").ball
    assert kept is not None and kept.pos == [0.5, 0.0]
