"""The body-part chain through the framework without physics (KinematicBackend).

robot -> trunk (stand / gait) -> legs, arms (followers, eqs (1)-(2)) -> joint agents -> backend:
a held pose reaches the backend as exactly the joint angles of the leg and arm interfaces.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

from agents.arm import arm_interface_to_joints
from agents.leg_interface import LEG_COMMAND, leg_interface_to_joints
from agents.robot import WALK
from behaviors.body import gait_equations as ge
from framework.backend import KinematicBackend
from framework.build import run_checks
from framework.composition import load_composition
from framework.errors import ConfigError
from framework.runtime import Runtime
from sim.schema import HUMANOID_JOINTS

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"
LEG = [0.05, 0.1, 0.2, 0.03, -0.04, -0.5]
ARM = [0.2, 0.3, -0.4]


def _load(trunk_yaml: str):
    text = (f"extends: {json.dumps(str(ROBOT))}\n"
            "agents:\n  jupp:\n    children:\n      trunk:\n" + trunk_yaml)
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(text)
    try:
        return load_composition(fh.name), fh.name
    finally:
        Path(fh.name).unlink()


@pytest.fixture(scope="module")
def runtime():
    comp, _ = _load("        behaviors:\n"
                    f"          stand: {{params: {{leg: {LEG}, arm: {ARM}, trunk_pitch: 0.1}}}}\n")
    backend = KinematicBackend(HUMANOID_JOINTS)
    rt = Runtime(comp, backend, on_error="raise")
    return rt, backend


def test_held_stand_pose_reaches_the_servos_as_eqs_1_2(runtime):
    rt, backend = runtime
    rt.agents["jupp"].actuators["gait_enable"] = False
    rt.run(2.0)
    names = list(HUMANOID_JOINTS)
    q = backend._target
    leg_q = leg_interface_to_joints(np.array(LEG[:3]), np.array(LEG[3:5]), LEG[5])
    arm_q = arm_interface_to_joints(np.array(ARM), 0.5, 1.0, np.zeros(3))
    for side in ("left", "right"):  # per-leg mirrored conventions: same numbers on both sides
        got = [q[names.index(f"{side}_{j}")] for j in
               ("thigh_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")]
        np.testing.assert_allclose(got, leg_q, atol=1e-12)
        got = [q[names.index(f"{side}_{j}")] for j in ("shoulder_pitch", "shoulder_roll", "elbow")]
        np.testing.assert_allclose(got, arm_q, atol=1e-12)
    # the trunk joint is a child of the trunk (its own joint group, depth 2)
    trunk_joints = next(g for g in rt.groups.values() if "trunk_pitch" in g.member_names)
    assert trunk_joints.sensors["target_rad"][0] == pytest.approx(0.1)
    assert q[names.index("trunk_pitch")] == pytest.approx(0.1)  # and it reaches the servo
    trunk = rt.views["trunk"]
    act = {b.name: b.activation for b in trunk.behaviors}
    assert act == {"gait": 0.0, "stand": 1.0}
    np.testing.assert_array_equal(trunk.sensors["gait_velocity"], 0.0)  # no odometry drift


def test_walking_targets_are_the_engine_output_at_that_instant(runtime):
    rt, _ = runtime
    robot = rt.agents["jupp"]
    robot.actuators["gait_enable"] = True
    robot.actuators["walk"][:] = (0.05, 0.0, 0.0)  # forward, left, ccw
    rt.run(3.0)
    trunk = rt.agents["trunk"]
    gait = next(b for b in trunk.layer.behaviors if b.name == "gait")
    np.testing.assert_array_equal(trunk.actuators["leg_command"], gait.engine.legs)
    assert trunk.sensors["gait_velocity"][0] > 0.0  # the commanded forward speed, for odometry
    # l of eq (3) comes from the robot file when the gait params do not set it
    assert gait.engine.c.leg_length_m == rt.composition.section("robot").leg_length == 0.28
    assert trunk.actuators["phi_trunk"] == pytest.approx(
        float(ge.trunk_phase(trunk.t, gait.engine.c.psi)))
    # each leg follows its row of the trunk's leg_command (after the followers' fade-in)
    for name, side in (("left_leg", 0), ("right_leg", 1)):
        leg = rt.agents[name]
        target = trunk.actuators["leg_command"][trunk.slot_index("leg_command", name)]
        np.testing.assert_allclose(leg.actuators["leg_command"], target)
        np.testing.assert_array_equal(target, gait.engine.legs[side])


def test_walk_and_gait_velocity_share_one_sign_convention(runtime):
    # walking left while turning ccw (REP-103) is a_r < 0 and a_y < 0 in the paper's signs,
    # and the trunk reports the velocity in the command's signs again (odometry reads it as is)
    rt, _ = runtime
    robot = rt.agents["jupp"]
    robot.actuators["gait_enable"] = True
    robot.actuators["walk"][:] = (0.0, 0.03, 0.2)
    rt.run(3.0)
    trunk = rt.agents["trunk"]
    gait = next(b for b in trunk.layer.behaviors if b.name == "gait")
    assert gait.engine.a[0] < 0.0 and gait.engine.a[2] < 0.0
    v = trunk.sensors["gait_velocity"]
    assert v[WALK.left] > 0.0 and v[WALK.ccw] > 0.0 and abs(v[WALK.forward]) < 1e-9


def test_rows_only_for_the_children_that_read_them(runtime):
    # the imu and the legs have no joint_target row; only the legs and arms have command rows
    trunk = runtime[0].agents["trunk"]
    assert trunk.slots("joint_target") == {"trunk_pitch": 0}
    assert trunk.slots("leg_command") == {"left_leg": 0, "right_leg": 1}
    assert trunk.slots("arm_command") == {"left_arm": 0, "right_arm": 1}
    assert trunk.actuator_specs["leg_command"].fields == dict(zip(LEG_COMMAND.names,
                                                                  LEG_COMMAND.units,
                                                                  strict=True))


def test_swapped_leg_names_swap_the_rows_the_gait_writes():
    comp, _ = _load("        behaviors:\n          gait:\n            params:\n"
                    "              legs: {left: right_leg, right: left_leg}\n")
    rt = Runtime(comp, KinematicBackend(HUMANOID_JOINTS), on_error="raise")
    rt.agents["jupp"].actuators["gait_enable"] = True
    rt.agents["jupp"].actuators["walk"][:] = (0.0, 0.03, 0.0)
    rt.run(1.0)
    trunk = rt.agents["trunk"]
    gait = next(b for b in trunk.layer.behaviors if b.name == "gait")
    np.testing.assert_array_equal(trunk.actuators["leg_command"], gait.engine.legs[::-1])


def test_a_leg_name_that_is_no_reading_child_is_an_error_at_its_line():
    comp, path = _load("        behaviors:\n          gait:\n            params:\n"
                       "              legs: {left: left_lg}\n")
    with pytest.raises(ConfigError) as exc:
        run_checks(comp)
    (issue,) = exc.value.issues
    assert issue.path == ("agents", "jupp", "children", "trunk", "behaviors", "gait", "params",
                          "legs", "left")
    assert (issue.file, issue.line, issue.suggestion) == (path, 9, "left_leg")
    # a build that skips the checks reports the same at setup
    with pytest.raises(ConfigError) as exc:
        Runtime(comp, KinematicBackend(HUMANOID_JOINTS), on_error="raise")
    assert exc.value.issues[0].line == 9


def test_a_trunk_without_gait_enable_above_is_a_load_error():
    # a trunk under another trunk: the parent has no walk and no gait_enable actuator
    text = ("agents:\n  outer:\n    kind: trunk\n    period_s: 0.012\n    children:\n"
            "      trunk:\n        kind: trunk\n        period_s: 0.012\n"
            "        behaviors: {gait: {type: gait, params: {leg_length_m: 0.28}}}\n"
            "        children: {trunk_pitch: {kind: joint, rate_hz: 180, "
            "params: {joint: trunk_pitch}}}\n")
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(text)
    try:
        comp = load_composition(fh.name)
        with pytest.raises(ConfigError) as exc:
            Runtime(comp, KinematicBackend(HUMANOID_JOINTS), on_error="raise")
        text = str(exc.value)
        assert "actuator 'gait_enable'" in text and "actuator 'walk'" in text
        assert exc.value.issues[0].path == ("agents", "outer", "children", "trunk", "behaviors",
                                            "gait")
    finally:
        Path(fh.name).unlink()


@pytest.mark.parametrize("variant", ["foot_swing", "leg_bal"])
def test_printed_forms_break_the_mirror_symmetry(variant):
    phi = np.linspace(-math.pi, math.pi, 2001)[:-1]
    a = (0.0625, 0.1, 0.25)
    m = (-a[0], a[1], -a[2])

    def mirror_error(c):
        x = ge.leg_trajectories(ge.leg_phases(phi), np.array(a), c, ge.LEG_SIGN)
        y = ge.leg_trajectories(ge.leg_phases(phi + math.pi), np.array(m), c, ge.LEG_SIGN)
        return max(np.abs(p[:, 0] - q[:, 1]).max() for p, q in zip(x, y, strict=True))

    assert mirror_error(ge.GaitConstants()) < 1e-12
    assert mirror_error(ge.GaitConstants(printed=frozenset({variant}))) > 0.01


def test_printed_swing_jumps_and_printed_load_is_full_depth():
    phi = np.linspace(-math.pi, math.pi, 20001)[:-1]
    c = ge.GaitConstants(printed=frozenset({"swing", "load"}))
    leg, _foot, gamma = ge.leg_trajectories(ge.leg_phases(phi), np.array([0, 0.25, 0]), c,
                                            ge.LEG_SIGN)
    assert np.abs(np.diff(leg[:, 0, 1])).max() > 0.4  # 2 * a_p jump in the leg pitch
    assert gamma[:, 0].min() < -0.99                  # second shortening of the full gamma = -1


def test_gait_velocity_reads_zero_while_a_motion_inhibits_the_gait():
    # nobody writes zeros: the trunk's gait_velocity is `hold: false`, so a tick the gait does
    # not write it returns it to 0 (odometry must not integrate the last step during a kick)
    text = (f"extends: {json.dumps(str(ROBOT))}\n"
            "agents:\n  jupp:\n    actuators: {motion: {dtype: int}}\n    children:\n"
            "      trunk:\n        behaviors:\n"
            "          motion: {type: motion, inhibits: [gait, stand]}\n")
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(text)
    try:
        comp = load_composition(fh.name)
    finally:
        Path(fh.name).unlink()
    rt = Runtime(comp, KinematicBackend(HUMANOID_JOINTS), on_error="raise")
    robot, trunk = rt.agents["jupp"], rt.agents["trunk"]
    robot.actuators["gait_enable"] = True
    robot.actuators["walk"][:] = (0.05, 0.0, 0.0)
    rt.run(3.0)
    assert trunk.sensors["gait_velocity"][WALK.forward] > 0.0
    robot.actuators["motion"] = 1  # kick left
    rt.run(0.6)  # into the kick's second keyframe
    motion = next(b for b in trunk.layer.behaviors if b.name == "motion")
    assert motion.running and not next(b for b in trunk.layer.behaviors
                                       if b.name == "gait").running
    np.testing.assert_array_equal(trunk.actuators["gait_velocity"], 0.0)
    np.testing.assert_array_equal(trunk.sensors["gait_velocity"], 0.0)
    # the motion writes the rows its legs param names: the left leg kicks, the right one stands
    left = trunk.actuators["leg_command"][trunk.slot_index("leg_command", "left_leg")]
    right = trunk.actuators["leg_command"][trunk.slot_index("leg_command", "right_leg")]
    assert not np.array_equal(left, right)
