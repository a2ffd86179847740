"""Malformed robot files: each gives a clear error naming file, line, key path, expected, found.

Every case takes robots/jupp.yaml, breaks one thing, writes it to a temporary file and loads it
the way ``jupp check`` / ``jupp sim`` do (:func:`sim.loader.load_sim`: framework validation, then
the model build). The table says what the message must contain.
"""

from __future__ import annotations

import re

import pytest
import yaml
from simtest_helpers import raw_robot_file

from framework.errors import ConfigError
from sim.loader import load_sim


def _set(path: str, value):
    def f(d):
        *head, last = path.split(".")
        node = d
        for h in head:
            node = node[h]
        if value is _DEL:
            del node[last]
        else:
            node[last] = value
    return f


_DEL = object()

# (case id, mutation of the parsed file, key path in the message, texts the message must contain)
CASES = [
    ("missing joint", _set("robot.joints.left_knee", _DEL), "robot.joints", ["missing left_knee"]),
    ("negative mass", _set("robot.segments.trunk.mass", "-470 g"), "robot.segments.trunk.mass",
     ["greater than 0"]),
    ("unknown servo type", _set("robot.joints.left_knee.servo", "S9125"),
     "robot.joints.left_knee.servo", ["a servo type of robot.servo_types", "did you mean 'S9152'"]),
    ("inverted limits", _set("robot.joints.left_knee.range", "2 -150 deg"),
     "robot.joints.left_knee.range", ["min < max", "found '2 -150 deg'"]),
    ("joint on a missing segment", _set("robot.joints.left_knee.segment", "left_shin"),
     "robot.joints.left_knee.segment", ["robot.segments", "left_shin"]),
    ("wrong units", _set("robot.segments.trunk.mass", "470 m"), "robot.segments.trunk.mass",
     ["expected a mass", "'m' is a unit of length", "found '470 m'"]),
    ("number without unit", _set("robot.segments.trunk.mass", 0.47), "robot.segments.trunk.mass",
     ["has no unit", "'85 g'"]),
    ("misspelt key", lambda d: d["robot"]["segments"]["trunk"].update(masss="1 g"),
     "robot.segments.trunk.masss", ["unknown key 'masss'", "did you mean 'mass'"]),
    ("missing parent segment", _set("robot.segments.head.parent", "torso"),
     "robot.segments.head.parent", ["the name of a segment", "torso"]),
    ("two roots", _set("robot.segments.head.parent", None), "robot.segments",
     ["exactly one root segment"]),
    ("parent cycle", _set("robot.segments.pelvis.parent", "trunk"), "robot.segments.pelvis.parent",
     ["pelvis -> trunk -> pelvis", "a cycle of 2 segment(s)"]),
    ("masses do not sum to the total", _set("robot.mass", "3 kg"), "robot.mass",
     ["sum of the segment masses"]),
    ("height contradicts the geometry", _set("robot.height", "70 cm"), "robot.height",
     ["tall at the zero pose", "0.700 m"]),
    ("zero joint axis", _set("robot.joints.trunk_pitch.axis", [0, 0, 0]),
     "robot.joints.trunk_pitch.axis", ["non-zero"]),
    ("box with two sizes", _set("robot.segments.trunk.size", "8 15 cm"), "robot.segments.trunk",
     ["needs 3 size value"]),
    ("stand pose outside the range", _set("robot.stand_pose", {"left_knee": "10 deg"}),
     "robot.stand_pose.left_knee", ["inside the joint range"]),
    ("sensor on unknown segment", _set("robot.sensors.compass.segment", "hed"),
     "robot.sensors.compass.segment", ["did you mean 'head'"]),
    ("servo rate not whole physics steps", _set("robot.servo_types.S9152.control_rate", "250 Hz"),
     "robot.servo_types.S9152.control_rate", ["divides run.physics.rate", "250 Hz"]),
    ("unknown shape", _set("robot.segments.head.shape", "cone"), "robot.segments.head.shape",
     ["'box'", "cone"]),
    ("mirror on a non-left segment", _set("robot.segments.trunk.mirror", True),
     "robot.segments.trunk.mirror", ["starting 'left_'"]),
    ("two joints move one segment", _set("robot.joints.left_hip_roll.segment", "left_upper_thigh"),
     "robot.joints.left_hip_pitch.segment", ["already moves it", "left_hip_roll"]),
    ("vector of the wrong length", _set("robot.segments.head.pos", "0 17 cm"),
     "robot.segments.head.pos", ["expected 3 numbers then a unit"]),
    ("field of view in metres", _set("robot.sensors.camera.fov", "112 150 m"),
     "robot.sensors.camera.fov", ["expected an angle"]),
    ("servo without stall torque", _set("robot.servo_types.SES640.stall_torque", _DEL),
     "robot.servo_types.SES640.stall_torque", ["required key 'stall_torque'"]),
    ("negative ball radius", _set("world.ball.radius", "-3 cm"), "world.ball.radius",
     ["greater than 0"]),
    ("unknown robot section key", lambda d: d["robot"].update(legs=2), "robot.legs",
     ["unknown key 'legs'"]),
    ("speed without time base", _set("robot.servo_types.S9152.no_load_speed", "0.2 s"),
     "robot.servo_types.S9152.no_load_speed", ["angular velocity", "'s' is a unit of time"]),
]


@pytest.mark.parametrize("case,mutate,path,texts", CASES, ids=[c[0] for c in CASES])
def test_malformed_robot_file_gives_a_clear_error(tmp_path, case, mutate, path, texts):
    data = raw_robot_file()
    mutate(data)
    bad = tmp_path / "bad_robot.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(ConfigError) as info:
        load_sim(bad)
    msg = str(info.value)
    assert re.search(r"bad_robot\.yaml:\d+: ", msg), msg  # file and line
    line = next(ln for ln in msg.splitlines() if f": {path}:" in ln or f": {path}." in ln)
    for text in texts:
        assert text in msg, f"{case}: {text!r} not in {msg!r}"
    assert "expected" in line and "found" in line


def test_at_least_fifteen_cases():
    assert len(CASES) >= 15
