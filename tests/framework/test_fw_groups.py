"""Batched agent groups: one tick for all members, members addressable, shared configs."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest
from fw_helpers import compose, runtime

from framework import (
    Actuator,
    Agent,
    AgentGroup,
    AgentParams,
    Behavior,
    ConfigError,
    Member,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_behavior,
)


class JParams(AgentParams):
    joint: str


@register_agent_kind("t_joint")
class TJoints(AgentGroup):
    Params = JParams
    sensors_spec: ClassVar = {"pos": Sensor(unit="rad"), "vel": Sensor(shape=(2,))}
    actuators_spec: ClassVar = {"target": Actuator(unit="rad")}
    config_reads: ClassVar = {"q": ValueSpec(unit="rad"), "gain": ValueSpec()}
    ticks: ClassVar[list] = []

    def setup(self) -> None:
        self.idx = np.array([self.backend.joint_names.index(p.joint) for p in self.member_params])
        self.q = np.zeros(len(self.backend.joint_names))

    def sense(self) -> None:
        TJoints.ticks.append(self.t)
        np.take(self.frame.joint_pos_rad, self.idx, out=self.sensors["pos"])
        self.sensors["vel"][:, 0] = self.sensors["pos"]

    def actuate(self) -> None:
        self.q[self.idx] = self.actuators["target"]
        self.backend.write_joint_targets(self.q)


@register_agent_kind("t_limb")
class TLimb(Agent):
    actuators_spec: ClassVar = {"q": Actuator(per_child=True), "gain": Actuator(initial=2.0)}


@register_behavior("t_follow")
class TFollow(Behavior):
    writes = ("target",)
    config_reads: ClassVar = {"q": ValueSpec(), "gain": ValueSpec()}

    def execute(self) -> None:
        self.write("target", self.config["q"] * self.config["gain"])


@register_behavior("t_readq")
class TReadQ(Behavior):
    """Gives a non-member child a row of its parent's per-child ``q``."""

    config_reads: ClassVar = {"q": ValueSpec()}


@register_behavior("t_pose")
class TPose(Behavior):
    writes = ("q",)

    def setup(self) -> None:
        self.pose = np.arange(1, len(self.agent.slots("q")) + 1) * 0.1

    def execute(self) -> None:
        self.write("q", self.pose + self.t)


TREE = """
templates:
  follow: &f {f: {type: t_follow}}
agents:
  robot:
    kind: t_limb
    period_s: 0.024
    children:
      leg:
        kind: t_limb
        period_s: 0.012
        behaviors: {pose: {type: t_pose}}
        sensors:
          pos_max: {aggregate: max, source: "*.pos"}
          knee_vel: {aggregate: last, source: knee.vel}
        children:
          hip: {kind: t_joint, rate_hz: 180, params: {joint: hip}, behaviors: *f}
          knee: {kind: t_joint, rate_hz: 180, params: {joint: knee}, behaviors: *f}
      arm:
        kind: t_limb
        period_s: 0.012
        behaviors: {pose: {type: t_pose}}
        children:
          elbow: {kind: t_joint, rate_hz: 180, params: {joint: elbow}, behaviors: *f}
          hand: {kind: t_node, rate_hz: 180, behaviors: {r: {type: t_readq}}}
          wrist: {kind: t_joint, rate_hz: 180, params: {joint: wrist}, behaviors: *f}
"""
JOINTS = ("elbow", "hip", "knee", "wrist")


def test_members_form_one_group_with_one_tick_per_instant(tmp_path):
    TJoints.ticks.clear()
    rt = runtime(compose(tmp_path, TREE), JOINTS)
    assert list(rt.groups) == ["t_joint_group"]
    g = rt.groups["t_joint_group"]
    assert g.member_names == ("hip", "knee", "elbow", "wrist")  # depth-first YAML order
    assert g.sensors["pos"].shape == (4,) and g.sensors["vel"].shape == (4, 2)
    rt.run(0.05)
    assert TJoints.ticks == pytest.approx([k / 180 for k in range(9)])


def test_members_are_addressable_agents(tmp_path):
    rt = runtime(compose(tmp_path, TREE), JOINTS)
    knee = rt.agents["knee"]
    assert isinstance(knee, Member) and knee.index == 1 and knee.kind_name == "t_joint"
    assert knee.parent is rt.agents["leg"] and rt.agents["leg"].children[1] is knee
    assert knee.params.joint == "knee"
    assert knee.path == "robot/leg/knee"
    rt.run(0.05)
    g = rt.groups["t_joint_group"]
    assert knee.sensors["pos"] == g.sensors["pos"][1]
    assert isinstance(knee.sensors["pos"], float)
    assert np.shares_memory(knee.sensors["vel"], g.sensors["vel"])


def test_per_child_config_is_shared_or_gathered(tmp_path):
    rt = runtime(compose(tmp_path, TREE), JOINTS)
    g = rt.groups["t_joint_group"]
    leg, arm = rt.agents["leg"], rt.agents["arm"]
    # the leg's children are exactly the members hip, knee: zero-copy
    assert np.shares_memory(leg.actuators["q"], g.config["q"])
    # the arm has a non-member child that reads q between its joints: gathered after the arm
    # acts
    assert not np.shares_memory(arm.actuators["q"], g.config["q"])
    rt.run(0.03)
    t_part = 0.024  # last body-part tick
    np.testing.assert_allclose(g.config["q"], [0.1 + t_part, 0.2 + t_part, 0.1 + t_part,
                                               0.3 + t_part])
    np.testing.assert_allclose(g.config["gain"], 2.0)  # non-per-child: broadcast
    # the joint targets reached the backend through the group's actuate()
    np.testing.assert_allclose(rt.backend._target, 2.0 * g.config["q"][[2, 0, 1, 3]])
    # a single-agent child sees its own row as a float (read through the behavior that
    # declares it: in a strict run the agent kind itself reads nothing)
    assert rt.agents["hand"].layer.behaviors[0].config["q"] == pytest.approx(0.2 + t_part)


def test_parent_sensors_aggregate_group_rows(tmp_path):
    rt = runtime(compose(tmp_path, TREE), JOINTS)
    rt.run(0.05)
    leg = rt.agents["leg"]
    g = rt.groups["t_joint_group"]
    np.testing.assert_array_equal(leg.sensors["knee_vel"], g.sensors["vel"][1])
    assert leg.sensors["pos_max"].shape == (2,)


def test_group_view_lists_members(tmp_path):
    rt = runtime(compose(tmp_path, TREE), JOINTS)
    v = rt.views["t_joint_group"]
    assert v.members == ("hip", "knee", "elbow", "wrist")
    assert [b.name for b in v.behaviors] == ["f"]
    with pytest.raises(ValueError):
        v.sensors["pos"][0] = 1.0  # read-only


def test_members_must_share_layer_content(tmp_path):
    bad = TREE.replace("params: {joint: knee}, behaviors: *f", "params: {joint: knee}")
    with pytest.raises(ConfigError, match=r"knee\.behaviors: expected the same behaviors as 'hip'"):
        runtime(compose(tmp_path, bad), JOINTS)


def test_parent_without_config_actuator_is_an_error(tmp_path):
    comp = compose(tmp_path, """
        agents:
          body:
            kind: t_node
            period_s: 0.01
            children:
              j: {kind: t_joint, rate_hz: 180, params: {joint: j}}
    """)
    with pytest.raises(ConfigError, match=r"agents\.body\.children\.j: expected the parent "
                       r"agent 'body' to have actuator 'q' \(a scalar, rad\) that kind 't_joint' "
                       r"reads, found no such actuator \(parent actuators: out, vec, mode\)"):
        runtime(comp, ("j",))


@pytest.mark.parametrize(("decl", "message"), [
    ("q: {per_child: true, dtype: int, arbitration: priority}",
     r"agents\.body\.children\.j: expected per-child rows 'q' of the parent 'body' to be a "
     r"scalar, rad \(what kind 't_joint' reads\), found dtype int"),
    ("q: {shape: [2]}", r"agents\.body\.children\.j: expected actuator 'q' of the parent 'body' "
     r"to be a scalar, rad .*found shape \(2,\)"),
])
def test_parent_config_actuator_must_match_what_members_read(tmp_path, decl, message):
    comp = compose(tmp_path, f"""
        agents:
          body:
            kind: t_node
            period_s: 0.01
            actuators:
              {decl}
              gain: {{}}
            children:
              j: {{kind: t_joint, rate_hz: 180, params: {{joint: j}}}}
    """)
    with pytest.raises(ConfigError, match=message):
        runtime(comp, ("j",))


def test_nan_in_one_group_row_holds_only_the_consumer_that_aggregates_it(tmp_path):
    from framework import KinematicBackend
    from framework.runtime import Runtime

    class NanKnee(KinematicBackend):
        def read(self):
            f = super().read()
            f.joint_pos_rad[:] = f.t_s
            if 0.05 <= f.t_s < 0.08:
                f.joint_pos_rad[self.joint_names.index("knee")] = float("nan")
            return f

    comp = compose(tmp_path, """
        templates:
          follow: &f {f: {type: t_follow}}
        agents:
          robot:
            kind: t_limb
            period_s: 0.024
            children:
              leg:
                kind: t_limb
                period_s: 0.01
                sensors: {m: {aggregate: max, source: "*.pos"}}
                children:
                  hip: {kind: t_joint, rate_hz: 200, params: {joint: hip}, behaviors: *f}
                  knee: {kind: t_joint, rate_hz: 200, params: {joint: knee}, behaviors: *f}
              arm:
                kind: t_limb
                period_s: 0.01
                sensors: {m: {aggregate: max, source: "*.pos"}}
                children:
                  elbow: {kind: t_joint, rate_hz: 200, params: {joint: elbow}, behaviors: *f}
    """)
    rt = Runtime(comp, NanKnee(("hip", "knee", "elbow")), on_error="raise")
    seen = {}
    rt.add_observer(lambda i: seen.update({(v.agent, round(i.t_s, 3)): v.sensors["m"].copy()
                                           for v in i.layers if v.agent in ("leg", "arm")}))
    rt.run(0.1)
    np.testing.assert_allclose(seen[("arm", 0.06)], [0.06])  # unaffected, updated
    np.testing.assert_allclose(seen[("leg", 0.06)], [0.04, 0.04])  # held at the last finite
    np.testing.assert_allclose(seen[("leg", 0.09)], [0.09, 0.09])  # recovered
    assert any("non-finite" in e.text and e.source == "leg.m" for e in rt.events)
    assert not any(e.source == "arm.m" for e in rt.events)


def test_leaf_members_of_different_depth_form_one_group(tmp_path):
    # a joint one level above the others (Jupp's trunk joint) joins them: one tick per instant,
    # rows in depth-first YAML order, sensing before and acting after every member's parent
    tree = TREE.replace("      arm:\n", "      neck: {kind: t_joint, rate_hz: 180, params: {joint: "
                        "neck}, behaviors: *f}\n      arm:\n")
    TJoints.ticks.clear()
    rt = runtime(compose(tmp_path, tree), (*JOINTS, "neck"))
    assert list(rt.groups) == ["t_joint_group"]
    g = rt.groups["t_joint_group"]
    assert g.member_names == ("hip", "knee", "neck", "elbow", "wrist")
    order = [ly.name for ly in rt.layers]
    assert order.index("t_joint_group") < min(order.index(n) for n in ("leg", "arm", "robot"))
    rt.run(0.05)
    assert TJoints.ticks == pytest.approx([k / 180 for k in range(9)])
    # the robot's per-child q row of the neck reaches the group like the limbs' rows do
    assert g.config["q"].shape == (5,)

