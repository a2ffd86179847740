"""Small agent kinds and behaviors for the recording tests (names start with ``ti_``).

A three-layer hierarchy like Jupp's in miniature: a robot agent whose ``seek``/``rest``
behaviors compete (``rest`` inhibits ``seek`` during a time window), two limbs whose ``swing``
behavior writes a vector and per-child joint targets from a phase, and a batched joint group
that follows its targets on a :class:`KinematicBackend`. Every value kind the recorder handles
is present: float scalars, vectors, a 2-D array, ints, bools, per-child actuators, stacked
group values, a group behavior.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import ClassVar

import numpy as np

from framework import (
    Actuator,
    Agent,
    AgentGroup,
    AgentParams,
    Behavior,
    BehaviorParams,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_behavior,
)


@register_agent_kind("ti_robot")
class TiRobot(Agent):
    sensors_spec: ClassVar = {"clock_s": Sensor(unit="s"), "grid": Sensor(shape=(2, 2))}
    actuators_spec: ClassVar = {
        "walk": Actuator(shape=(3,), unit="m/s"),
        "mode": Actuator(dtype="int"),
        "enable": Actuator(dtype="bool", initial=True),
    }

    def sense(self) -> None:
        self.sensors["clock_s"] = self.t
        self.sensors["grid"][:] = [[self.t, -self.t], [2 * self.t, 1.0]]


@register_agent_kind("ti_limb")
class TiLimb(Agent):
    config_reads: ClassVar = {"walk": ValueSpec(shape=(3,))}
    sensors_spec: ClassVar = {"phase_rad": Sensor(unit="rad")}
    actuators_spec: ClassVar = {
        "angle": Actuator(shape=(3,), unit="rad"),
        "extension": Actuator(unit="1"),
        "target": Actuator(per_child=True, unit="rad"),
    }

    def sense(self) -> None:
        walk = self.config["walk"]
        self.sensors["phase_rad"] = math.fmod(2 * math.pi * 1.5 * self.t + walk[0], 2 * math.pi)

    def actuate(self) -> None:
        a = self.actuators
        n = a["target"].shape[0]
        a["target"][:] = a["angle"][0] + 0.1 * np.arange(n) * a["extension"]


class _JointParams(AgentParams):
    joint: str


@register_agent_kind("ti_joint")
class TiJoints(AgentGroup):
    Params = _JointParams
    sensors_spec: ClassVar = {
        "pos_rad": Sensor(unit="rad"),
        "err_rad": Sensor(unit="rad"),
        "limit": Sensor(dtype="bool"),
    }
    actuators_spec: ClassVar = {"relax": Actuator(dtype="bool")}
    config_reads: ClassVar = {"target": ValueSpec(unit="rad")}

    def setup(self) -> None:
        self.idx = np.array([self.backend.joint_names.index(p.joint) for p in self.member_params])
        self.q = np.zeros(len(self.backend.joint_names))

    def sense(self) -> None:
        s = self.sensors
        np.take(self.frame.joint_pos_rad, self.idx, out=s["pos_rad"])
        np.subtract(self.config["target"], s["pos_rad"], out=s["err_rad"])
        np.greater(np.abs(s["pos_rad"]), 0.3, out=s["limit"])

    def actuate(self) -> None:
        self.q[self.idx] = self.config["target"]
        self.backend.write_joint_targets(self.q)


@register_behavior("ti_seek")
class TiSeek(Behavior):
    writes = ("walk", "mode")

    def activation(self) -> float:
        return 0.6 + 0.4 * math.sin(self.t)

    def execute(self) -> None:
        self.write("walk", np.array([0.1, 0.02 * self.t, -0.05]))
        self.write("mode", 1)


class _WindowParams(BehaviorParams):
    t_on_s: float = 0.5
    t_off_s: float = 0.8


@register_behavior("ti_rest")
class TiRest(Behavior):
    """Active (a = 1) in [t_on_s, t_off_s): inhibits ``seek`` completely there."""

    Params = _WindowParams
    writes = ("walk", "mode")

    def activation(self) -> float:
        return 1.0 if self.params.t_on_s <= self.t < self.params.t_off_s else 0.0

    def on_activate(self) -> None:
        self.log("info", "resting")

    def execute(self) -> None:
        self.write("walk", np.zeros(3))
        self.write("mode", 2)


@register_behavior("ti_swing")
class TiSwing(Behavior):
    writes = ("angle", "extension")
    sensor_reads: ClassVar = {"phase_rad": ValueSpec(unit="rad")}

    def execute(self) -> None:
        ph = self.sensors["phase_rad"]
        self.write("angle", np.array([0.2 * math.sin(ph), 0.1 * math.cos(ph), 0.0]))
        self.write("extension", -0.5 + 0.3 * math.sin(ph))


@register_behavior("ti_hold")
class TiHold(Behavior):
    """A group-layer behavior: one activation for all joints."""

    writes = ("relax",)

    def activation(self) -> float:
        return 0.0 if self.t < 0.25 else 1.0

    def execute(self) -> None:
        self.write("relax", False)


JOINTS = ("a1", "a2", "a3", "b1", "b2")

COMPOSITION = """\
plugins: [inspect_kinds]
run: {duration_s: 1.5, seed: 3}

agents:
  bot:
    kind: ti_robot
    period_s: 0.024
    behaviors:
      seek: {type: ti_seek}
      rest: {type: ti_rest, inhibits: [seek]}
    children:
      limb_a:
        kind: ti_limb
        period_s: 0.012
        behaviors: {swing: {type: ti_swing}}
        children:
          ja1:
            kind: ti_joint
            rate_hz: 180
            params: {joint: a1}
            behaviors: &hold {hold: {type: ti_hold}}
          ja2: {kind: ti_joint, rate_hz: 180, params: {joint: a2}, behaviors: *hold}
          ja3: {kind: ti_joint, rate_hz: 180, params: {joint: a3}, behaviors: *hold}
      limb_b:
        kind: ti_limb
        period_s: 0.012
        behaviors: {swing: {type: ti_swing}}
        children:
          jb1: {kind: ti_joint, rate_hz: 180, params: {joint: b1}, behaviors: *hold}
          jb2: {kind: ti_joint, rate_hz: 180, params: {joint: b2}, behaviors: *hold}
"""


def write_composition(tmp_path: Path) -> Path:
    path = tmp_path / "inspect_comp.yaml"
    path.write_text(textwrap.dedent(COMPOSITION))
    return path
