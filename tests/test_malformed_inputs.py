"""Adversarial input files, one per class of mistake: `jupp check` and `jupp run` agree on each.

Every row is a composition (most extend the shipped robot or demo, so that everything but the
one mistake would run) with the issue it must produce: the file it names (the composition
itself unless the row says otherwise), its line, the key path, and fragments of the message.
Each row runs through the real commands in-process: ``jupp check FILE`` must exit 1 and print
the issue, ``jupp run FILE`` must exit 1 and print the same line on stderr, and neither may
raise (a traceback fails the test). The classes: oversized, deep or special files and bases,
non-YAML or non-mapping bases, YAML syntax, non-finite, boolean and out-of-range numbers,
rates against the physics step, value shapes, physical bounds, names that clash with the
reference syntax, the shape of the robot's agent tree, and a plugin whose ``setup()`` raises.
"""

from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path

import pytest

from framework import check as jupp_check
from jupp import run as jupp_run

ROOT = Path(__file__).resolve().parents[1]
JUPP = ROOT / "robots" / "jupp.yaml"
# the line of the robot file's left-leg declaration (where a deleted joint is reported)
LEFT_LEG_LINE = 1 + JUPP.read_text().splitlines().index("          left_leg:")
STRIKER = ROOT / "demos" / "striker.yaml"
EXT = f"extends: {JUPP}\n"  # line 1 of most rows
LEG = "agents:\n  jupp:\n    children:\n      trunk:\n        children:\n          left_leg:\n" \
      "            children:\n"  # lines 2-8
TRUNK = "agents:\n  jupp:\n    children:\n      trunk:\n        children:\n"  # lines 2-6

PLUGIN = '''
from framework import Behavior, register_behavior


@register_behavior("t_boom_setup")
class Boom(Behavior):
    """Raises in setup(), like a plugin with a broken resource."""

    def setup(self):
        raise RuntimeError("calibration file missing")

    def activation(self):
        return 0.0

    def execute(self):
        pass
'''

# a binary base: not UTF-8
BINARY = bytes(range(128, 256))

# id, composition text, extra files {name: text | bytes | "<fifo>" | "<dir>"}, (file, line),
# key path, fragments of the issue (expected and found together)
CASES: list[tuple[str, str, dict, tuple[str, int], str, list[str]]] = [
    # ---------------------------------------------------------------- size, depth, files
    ("file of 3 MB", "description: '" + "a" * (3 << 20) + "'\n", {}, ("comp.yaml", 0),
     "<document>", ["at most 2 MiB", "bytes"]),
    ("nesting 400 lists deep", "templates: " + "[" * 400 + "]" * 400 + "\n", {},
     ("comp.yaml", 1), "<document>", ["nested at most 100 deep", "depth 101"]),
    ("nesting 150 mappings deep", "templates: " + "{a: " * 150 + "1" + "}" * 150 + "\n", {},
     ("comp.yaml", 1), "<document>", ["nested at most 100 deep"]),
    ("extends a device", "extends: /dev/zero\n", {}, ("comp.yaml", 1), "extends",
     ["a regular YAML file", "/dev/zero: a device"]),
    ("include a device", EXT + "world: !include /dev/zero\n", {}, ("comp.yaml", 2), "world",
     ["a regular YAML file for !include", "/dev/zero: a device"]),
    ("extends a FIFO", "extends: pipe\n", {"pipe": "<fifo>"}, ("comp.yaml", 1), "extends",
     ["a regular YAML file", "pipe: a FIFO"]),
    ("include a FIFO", EXT + "world: !include pipe\n", {"pipe": "<fifo>"}, ("comp.yaml", 2),
     "world", ["for !include", "pipe: a FIFO"]),
    ("extends a directory", "extends: sub\n", {"sub": "<dir>"}, ("comp.yaml", 1), "extends",
     ["a YAML file", "sub: a directory"]),
    ("include a directory", EXT + "world: !include sub\n", {"sub": "<dir>"}, ("comp.yaml", 2),
     "world", ["for !include", "sub: a directory"]),
    ("extends a name with NUL", 'extends: "a\\0b"\n', {}, ("comp.yaml", 1), "extends",
     ["a file name", "a\\x00b: a name with a NUL byte"]),
    ("include a name with NUL", EXT + 'world: !include "a\\0b"\n', {}, ("comp.yaml", 2),
     "world", ["a file name for !include", "a name with a NUL byte"]),
    ("extends a missing file", "extends: nothere.yaml\n", {}, ("comp.yaml", 1), "extends",
     ["an existing file", "nothere.yaml"]),
    ("extends a list", "extends: list.yaml\n", {"list.yaml": "- 1\n- 2\n"}, ("comp.yaml", 1),
     "extends", ["a base file holding a mapping", "list.yaml: a list"]),
    ("extends a passwd file", "extends: passwd\n",
     {"passwd": "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/usr/sbin:/bin/false\n"},
     ("comp.yaml", 1), "extends", ["a base file holding a mapping", "plain text"]),
    ("extends plain text", f"extends: [{JUPP}, notes.txt]\n", {"notes.txt": "just words\n"},
     ("comp.yaml", 1), "extends", ["a base file holding a mapping", "plain text"]),
    ("extends a binary file", "extends: blob.bin\n", {"blob.bin": BINARY}, ("blob.bin", 0),
     "<document>", ["a UTF-8 text file", "undecodable byte"]),
    ("empty file", "", {}, ("comp.yaml", 0), "<document>", ["at least one top-level key",
                                                             "an empty file"]),
    ("comments only", "# nothing here\n\n", {}, ("comp.yaml", 0), "<document>",
     ["an empty file"]),
    ("robot agents without a robot", "agents:\n  jupp: {kind: robot, period_s: 0.024}\n", {},
     ("comp.yaml", 0), "<document>", ["a robot: section", "no robot"]),
    ("run options only", "run: {seed: 3}\n", {}, ("comp.yaml", 0), "<document>",
     ["a robot: section", "no robot"]),
    ("not a mapping", "just a sentence\n", {}, ("comp.yaml", 0), "<document>",
     ["a mapping of top-level keys"]),
    ("unclosed bracket", EXT + "robot:\n  color: [0.2, 0.2, 0.3, 1.0\n  name: x\n\n\n", {},
     ("comp.yaml", 3), "<document>", ["flow sequence opened here and not closed"]),
    ("unclosed brace", EXT + "run: {seed: 1\n\nworld: {}\n", {}, ("comp.yaml", 2), "<document>",
     ["flow mapping opened here and not closed"]),
    ("unclosed quote", EXT + "description: \"abc\nrun: {}\n", {}, ("comp.yaml", 2),
     "<document>", ["quoted scalar opened here and not closed"]),
    # ---------------------------------------------------------------- numbers
    ("rate_hz inf", EXT + TRUNK + "          imu: {rate_hz: .inf}\n", {}, ("comp.yaml", 7),
     "agents.jupp.children.trunk.children.imu.rate_hz", ["finite number", "inf"]),
    ("rate_hz nan", EXT + TRUNK + "          imu: {rate_hz: .nan}\n", {}, ("comp.yaml", 7),
     "agents.jupp.children.trunk.children.imu.rate_hz", ["finite number"]),
    ("rate_hz 1e308", EXT + TRUNK + "          imu: {rate_hz: 1.0e+308}\n", {},
     ("comp.yaml", 7), "agents.jupp.children.trunk.children.imu.rate_hz",
     ["less than or equal to 1000000", "1e+308"]),
    ("period_s inf", f"extends: {STRIKER}\nagents:\n  jupp: {{period_s: .inf}}\n", {},
     ("comp.yaml", 3), "agents.jupp.period_s", ["finite number", "inf"]),
    ("period_s true", f"extends: {STRIKER}\nagents:\n  jupp: {{period_s: true}}\n", {},
     ("comp.yaml", 3), "agents.jupp.period_s", ["a number (not true/false)", "boolean true"]),
    ("period_s zero", f"extends: {STRIKER}\nagents:\n  jupp: {{period_s: 0}}\n", {},
     ("comp.yaml", 3), "agents.jupp.period_s", ["greater than or equal to 0.000001", "int 0"]),
    ("duration inf", EXT + "run: {duration_s: .inf}\n", {}, ("comp.yaml", 2), "run.duration_s",
     ["finite number"]),
    ("duration 1e308", EXT + "run: {duration_s: 1.0e+308}\n", {}, ("comp.yaml", 2),
     "run.duration_s", ["less than or equal to 86400"]),
    ("duration true", EXT + "run: {duration_s: true}\n", {}, ("comp.yaml", 2), "run.duration_s",
     ["a number (not true/false)"]),
    ("seed true", EXT + "run: {seed: true}\n", {}, ("comp.yaml", 2), "run.seed",
     ["a number (not true/false)"]),
    ("physics rate 1e308 Hz", EXT + "run:\n  physics: {rate: 1e308 Hz}\n", {}, ("comp.yaml", 3),
     "run.physics.rate", ["less than or equal to 100000", "'1e308 Hz'"]),
    ("physics rate 1 mHz", EXT + "run:\n  physics: {rate: 0.001 Hz}\n", {}, ("comp.yaml", 3),
     "run.physics.rate", ["greater than or equal to 10"]),
    ("solver iterations true", EXT + "run:\n  physics: {solver_iterations: true}\n", {},
     ("comp.yaml", 3), "run.physics.solver_iterations", ["a number (not true/false)"]),
    ("carpet friction true", EXT + "world:\n  field:\n    carpet: {friction: true}\n", {},
     ("comp.yaml", 4), "world.field.carpet.friction", ["a number (not true/false)"]),
    ("behavior priority true", EXT + "agents:\n  jupp:\n    behaviors:\n"
     "      fall_guard: {priority: true}\n", {}, ("comp.yaml", 5),
     "agents.jupp.behaviors.fall_guard.priority", ["a number (not true/false)"]),
    ("hysteresis true", EXT + "agents:\n  jupp:\n    behaviors:\n"
     "      fall_guard: {hysteresis: {on_at: true, off_at: 0.1}}\n", {}, ("comp.yaml", 5),
     "agents.jupp.behaviors.fall_guard.hysteresis.on_at", ["a number (not true/false)"]),
    ("agent param true", EXT + TRUNK + "          imu: {params: {tau_s: true}}\n", {},
     ("comp.yaml", 7), "agents.jupp.children.trunk.children.imu.params.tau_s",
     ["a number (not true/false)", "boolean true"]),
    ("sensor latency 1e6 s", EXT + "robot:\n  sensors:\n    gyro: {latency: 1e6 s}\n", {},
     ("comp.yaml", 4), "robot.sensors.gyro.latency", ["less than or equal to 1 (SI units)",
                                                       "'1e6 s'"]),
    ("sensor rate not whole steps", EXT + "robot:\n  sensors:\n    gyro: {rate: 250 Hz}\n", {},
     ("comp.yaml", 4), "robot.sensors.gyro.rate",
     ["whole physics steps (the nearest is 225 Hz, every 4 steps)", "250 Hz"]),
    ("sensor periods of a huge cycle", EXT + "robot:\n  sensors:\n"
     "    joints: {rate: 128.571428571 Hz}\n    accelerometer: {rate: 81.8181818182 Hz}\n"
     "    gyro: {rate: 69.2307692308 Hz}\n    compass: {rate: 52.9411764706 Hz}\n"
     "    camera: {rate: 47.3684210526 Hz}\n", {}, ("comp.yaml", 3), "robot.sensors",
     ["common cycle is at most 65536", "repeating every 969969 steps"]),
    ("actuator of 1e18 elements", EXT + "agents:\n  jupp:\n    actuators:\n"
     "      big: {shape: [1000000000, 1000000000]}\n", {}, ("comp.yaml", 5),
     "agents.jupp.actuators.big.shape", ["at most 4 dimensions and 100,000 elements"]),
    ("sensor of 9 dimensions", EXT + "agents:\n  jupp:\n    sensors:\n      s: {function: pick,"
     " inputs: [ball], shape: [1, 1, 1, 1, 1, 1, 1, 1, 1]}\n", {}, ("comp.yaml", 5),
     "agents.jupp.sensors.s.shape", ["at most 4 dimensions"]),
    # ---------------------------------------------------------------- physical bounds
    ("robot mass 1e308 kg", EXT + "robot: {mass: 1e308 kg}\n", {}, ("comp.yaml", 2),
     "robot.mass", ["less than or equal to 500 (SI units)", "'1e308 kg'"]),
    ("joint range 1e9 deg", EXT + "robot:\n  joints:\n    left_knee: {range: -1e9 1e9 deg}\n",
     {}, ("comp.yaml", 4), "robot.joints.left_knee.range", ["within -360 .. 360 deg"]),
    ("leg length 1e300 m", EXT + "robot: {leg_length: 1e300 m}\n", {}, ("comp.yaml", 2),
     "robot.leg_length", ["less than or equal to 3 (SI units)"]),
    ("servo deadband 360 deg", EXT + "robot:\n  servo_types:\n    S9152: {deadband: 360 deg}\n",
     {}, ("comp.yaml", 4), "robot.servo_types.S9152.deadband", ["less than or equal to 0.175"]),
    ("stall torque 1e9 Nm", EXT + "robot:\n  servo_types:\n    S9152: {stall_torque: 1e9 Nm}\n",
     {}, ("comp.yaml", 4), "robot.servo_types.S9152.stall_torque", ["less than or equal to"]),
    ("servo rate 1 GHz", EXT + "robot:\n  servo_types:\n    S9152: {control_rate: 1e9 Hz}\n",
     {}, ("comp.yaml", 4), "robot.servo_types.S9152.control_rate", ["less than or equal to"]),
    ("segment mass 1e6 kg", EXT + "robot:\n  segments:\n    head: {mass: 1e6 kg}\n", {},
     ("comp.yaml", 4), "robot.segments.head.mass", ["less than or equal to 100"]),
    ("segment 1e9 m away", EXT + "robot:\n  segments:\n    head: {pos: 0 0 1e9 m}\n", {},
     ("comp.yaml", 4), "robot.segments.head.pos", ["a position within +-3"]),
    ("negative segment size", EXT + "robot:\n  segments:\n    trunk: {size: -8 15 20 cm}\n", {},
     ("comp.yaml", 4), "robot.segments.trunk.size", ["sizes in (0, 3] m", "-0.08 0.15 0.2 m"]),
    ("segment size count", EXT + "robot:\n  segments:\n    trunk: {size: 8 15 cm}\n", {},
     ("comp.yaml", 4), "robot.segments.trunk.size", ["a box needs 3 size value(s)",
                                                      "found 2 value(s)"]),
    ("ball radius 5 m", EXT + "world:\n  ball: {radius: 5 m}\n", {}, ("comp.yaml", 3),
     "world.ball.radius", ["less than or equal to 1"]),
    ("field 1e300 m long", EXT + "world:\n  field: {length: 1e300 m}\n", {}, ("comp.yaml", 3),
     "world.field.length", ["less than or equal to 100"]),
    # ---------------------------------------------------------------- names, tree shape
    ("agent named ''", EXT + TRUNK + "          '': {kind: joint, rate_hz: 180, "
     "params: {joint: trunk_pitch}}\n", {}, ("comp.yaml", 7),
     "agents.jupp.children.trunk.children.", ["a name of letters, digits", "''"]),
    ("agent named '*'", EXT + TRUNK + "          '*': {kind: imu, rate_hz: 180}\n", {},
     ("comp.yaml", 7), "agents.jupp.children.trunk.children.*", ["a name of letters"]),
    ("agent named 'a.b'", EXT + TRUNK + "          a.b: {kind: imu, rate_hz: 180}\n", {},
     ("comp.yaml", 7), "agents.jupp.children.trunk.children.a.b", ["a name of letters"]),
    ("behavior named 'x/y'", EXT + "agents:\n  jupp:\n    behaviors:\n"
     "      x/y: {type: fall_guard}\n", {}, ("comp.yaml", 5), "agents.jupp.behaviors.x/y",
     ["a name of letters"]),
    ("robot instance named ''", EXT + "world:\n  robots:\n    - {name: ''}\n", {},
     ("comp.yaml", 4), "world.robots[0].name", ["a name of letters, digits", "''"]),
    ("robot file a device", EXT + "world:\n  robots:\n    - {name: a, file: /dev/zero}\n", {},
     ("comp.yaml", 4), "world.robots[0].file", ["a regular robot file", "/dev/zero: a device"]),
    ("robot file name with NUL", EXT + "world:\n  robots:\n    - {name: a, file: \"x\\0y\"}\n",
     {}, ("comp.yaml", 4), "world.robots[0].file", ["a file name", "a name with a NUL byte"]),
    ("two robot roots", EXT + "agents:\n  jupp2: {kind: robot, period_s: 0.024}\n", {},
     ("comp.yaml", 3), "agents.jupp2", ["one root agent under agents:", "another root"]),
    ("two joint agents on one joint", EXT + LEG + "              left_knee: {params: "
     "{joint: left_hip_roll}}\n", {}, ("comp.yaml", 9),
     "agents.jupp.children.trunk.children.left_leg.children.left_knee.params.joint",
     ["a joint no other joint agent drives", "'left_hip_roll'"]),
    ("explicit twin beside a mirror", EXT + "robot:\n  segments:\n    right_foot: {parent: "
     "right_shank, pos: 0 0 -14 cm, shape: box, size: 10 6 1 cm, mass: 100 g}\n", {},
     ("comp.yaml", 4), "robot.segments.right_foot", ["either mirror: true on 'left_foot'"]),
    ("boolean inside a list param", EXT + "world_agents:\n  referee:\n    kind: scenario\n"
     "    rate_hz: 25\n    params: {pushes: [[true, 40.0, 0.0, 0.0, 0.15]]}\n", {},
     ("comp.yaml", 6), "world_agents.referee.params.pushes[0][0]",
     ["a number (not true/false)", "the boolean true"]),
    ("boolean for a float param", EXT + TRUNK + "          left_leg:\n            behaviors:\n"
     "              gait: {params: {fade_s: false}}\n", {}, ("comp.yaml", 9),
     "agents.jupp.children.trunk.children.left_leg.behaviors.gait.params.fade_s",
     ["a number (not true/false)", "the boolean false"]),
    ("deleted joint agent", EXT + LEG + "              left_knee: !delete\n", {},
     ("jupp.yaml", LEFT_LEG_LINE + 1), "agents.jupp.children.trunk.children.left_leg.kind",
     ["an agent whose setup() succeeds", "needs exactly one child joint named '*_knee'"]),
    ("plugin setup raises", EXT + "plugins: [boom_plugin_t10]\nagents:\n  jupp:\n"
     "    behaviors:\n      boom: {type: t_boom_setup}\n", {"boom_plugin_t10.py": PLUGIN},
     ("comp.yaml", 6), "agents.jupp.behaviors.boom.type",
     ["a behavior whose setup() succeeds", "'boom' raised RuntimeError: calibration file"]),
]


def _write(tmp_path: Path, text: str, files: dict) -> Path:
    for name, content in files.items():
        p = tmp_path / name
        if content == "<fifo>":
            os.mkfifo(p)
        elif content == "<dir>":
            p.mkdir()
        elif isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    comp = tmp_path / "comp.yaml"
    comp.write_text(text)
    return comp


def _line(out: str, where: tuple[str, int], key: str) -> str:
    """The printed issue line for ``key`` in the named file and line."""
    name, line = where
    loc = f"{name}:{line}" if line else name
    for ln in out.splitlines():
        head = ln.split(": expected ", 1)[0]
        if head.endswith(f": {key}") and (f"{loc}:" in head or f"{loc}: " in head
                                           or head.startswith(loc)):
            return ln.removeprefix("jupp run: ")
    raise AssertionError(f"no issue {loc}: {key} in:\n{out}")


def test_the_table_covers_every_class():
    assert len(CASES) >= 60
    assert len({c[0] for c in CASES}) == len(CASES)


@pytest.mark.parametrize(("case", "text", "files", "where", "key", "texts"), CASES,
                         ids=[c[0] for c in CASES])
def test_check_and_run_refuse_with_the_same_issue(tmp_path, monkeypatch, case, text, files,
                                                 where, key, texts):
    monkeypatch.chdir(tmp_path)  # relative `extends:` names resolve beside the file
    comp = _write(tmp_path, text, files)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = jupp_check.main([str(comp)])
    checked = out.getvalue()
    assert status == 1, checked
    issue = _line(checked, where, key)
    for t in texts:
        assert t in issue, f"{t!r} not in {issue!r}"
    assert issue.count(", found ") == 1 and "dict {" not in issue, issue
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        status = jupp_run.main([str(comp), "--duration", "0.05"])
    assert status == 1, err.getvalue() + out.getvalue()
    assert issue in err.getvalue(), f"jupp run did not report {issue!r}:\n{err.getvalue()}"
