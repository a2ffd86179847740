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
from agents.leg_interface import leg_interface_to_joints
from behaviors import gait_equations as ge
from framework.backend import KinematicBackend
from framework.composition import load_composition
from framework.runtime import Runtime
from sim.schema import HUMANOID_JOINTS

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"
LEG = [0.05, 0.1, 0.2, 0.03, -0.04, -0.5]
ARM = [0.2, 0.3, -0.4]


@pytest.fixture(scope="module")
def runtime():
    text = (f"extends: {json.dumps(str(ROBOT))}\n"
            "agents:\n  jupp:\n    children:\n      trunk:\n        behaviors:\n"
            f"          stand: {{params: {{leg: {LEG}, arm: {ARM}, trunk_pitch: 0.1}}}}\n")
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(text)
    try:
        comp = load_composition(fh.name)
    finally:
        Path(fh.name).unlink()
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
    arm_q = arm_interface_to_joints(np.array(ARM[:2]), ARM[2], 0.5, 1.0, np.zeros(3))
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
    np.testing.assert_array_equal(trunk.actuators["leg_targets"], gait.engine.legs)
    assert trunk.sensors["gait_velocity"][0] > 0.0  # the commanded forward speed, for odometry
    # l of eq (3) comes from the robot file when the gait params do not set it
    assert gait.engine.c.leg_length_m == rt.composition.section("robot").leg_length == 0.28
    assert trunk.actuators["phi_trunk"] == pytest.approx(
        float(ge.trunk_phase(trunk.t, gait.engine.c.psi)))
    # each leg follows its row of the trunk's targets (after the followers' fade-in)
    for name, row in (("left_leg", 0), ("right_leg", 1)):
        leg, target = rt.agents[name], trunk.actuators["leg_targets"][row]
        np.testing.assert_allclose(leg.actuators["leg_angle"], target[:3])
        assert leg.actuators["leg_extension"] == pytest.approx(target[5])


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
    assert v[1] > 0.0 and v[2] > 0.0 and abs(v[0]) < 1e-9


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
