"""The Jupp-shaped synthetic hierarchy that ``jupp bench framework`` measures.

The hierarchy has Jupp's shape and rates (paper, section V): one robot agent at 41.7 Hz
(24 ms), five body-part agents (two legs of six joints, two arms of three, the trunk of one) at
83.3 Hz (12 ms), and 19 joint agents at 180 Hz batched into one group. Every layer holds two or
three trivial behaviors with an inhibition, aggregated sensors (max, mean, last) and
per-child actuators, so every mechanism of the layer tick is on the measured path. The kinds
and behaviors are defined here (registered as ``bench_*``) because the real ones live in
agents/ and behaviors/, which the framework must not depend on; tests/framework reuses
:func:`build` to check determinism on the same hierarchy. The measurement itself is in
:mod:`benchmarks.framework`.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from framework import (
    Actuator,
    Agent,
    AgentGroup,
    AgentParams,
    Behavior,
    BehaviorParams,
    KinematicBackend,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_behavior,
    register_sensor_function,
)

if TYPE_CHECKING:
    from framework.runtime import Runtime

LIMBS = {
    "leg_left": [
        f"l_{j}" for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
    ],
    "leg_right": [
        f"r_{j}" for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
    ],
    "arm_left": ["l_shoulder_pitch", "l_shoulder_roll", "l_elbow"],
    "arm_right": ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow"],
    "trunk": ["trunk_pitch"],
}
JOINTS = [j for js in LIMBS.values() for j in js]


class _JointParams(AgentParams):
    joint: str


@register_agent_kind("bench_joint")
class BenchJoints(AgentGroup):
    """19 joints in one group: measured position in, interpolated target out."""

    Params = _JointParams
    sensors_spec: ClassVar = {"pos_rad": Sensor(unit="rad"), "error_rad": Sensor(unit="rad")}
    actuators_spec: ClassVar = {"target_rad": Actuator(unit="rad")}
    config_reads: ClassVar = {"q_target_rad": ValueSpec(unit="rad")}

    def setup(self) -> None:
        self.idx = np.array([self.backend.joint_names.index(p.joint) for p in self.member_params])
        self.q = np.zeros(self.n)

    def sense(self) -> None:
        s = self.sensors
        np.take(self.frame.joint_pos_rad, self.idx, out=s["pos_rad"])
        np.subtract(self.actuators["target_rad"], s["pos_rad"], out=s["error_rad"])

    def actuate(self) -> None:
        self.q[self.idx] = self.actuators["target_rad"]
        self.backend.write_joint_targets(self.q)


@register_agent_kind("bench_part")
class BenchPart(Agent):
    actuators_spec: ClassVar = {
        "posture": Actuator(unit="1"),
        "q_target_rad": Actuator(per_child=True, unit="rad"),
    }

    def setup(self) -> None:
        self.pattern = np.linspace(-0.5, 0.5, len(self.children))

    def actuate(self) -> None:
        np.multiply(self.pattern, self.actuators["posture"], out=self.actuators["q_target_rad"])


@register_agent_kind("bench_robot")
class BenchRobot(Agent):
    actuators_spec: ClassVar = {"walk": Actuator(shape=(3,)), "mode": Actuator(dtype="int")}


class _Gain(BehaviorParams):
    gain: float = 1.0


@register_behavior("bench_follow")
class Follow(Behavior):
    """Joint layer: move toward the body part's target (first-order, per joint)."""

    Params = _Gain
    writes = ("target_rad",)
    config_reads: ClassVar = {"q_target_rad": ValueSpec(unit="rad")}

    def setup(self) -> None:
        self.buf = np.zeros(self.agent.n)

    def execute(self) -> None:
        q = self.actuators["target_rad"]
        np.subtract(self.config["q_target_rad"], q, out=self.buf)
        self.buf *= self.params.gain
        self.buf += q
        self.write("target_rad", self.buf)


@register_behavior("bench_hold")
class Hold(Behavior):
    """Joint layer: hold the current target while errors are large (rarely active)."""

    writes = ("target_rad",)
    sensor_reads: ClassVar = {"error_rad": ValueSpec(unit="rad")}  # per member (stacked)

    def activation(self) -> float:
        return 0.0 if abs(self.sensors["error_rad"][0]) < 1.0 else 1.0

    def execute(self) -> None:
        self.write("target_rad", self.actuators["target_rad"])


@register_behavior("bench_wave")
class Wave(Behavior):
    """Body part: posture follows the robot's walk command."""

    writes = ("posture",)
    config_reads: ClassVar = {"walk": ValueSpec(shape=(3,))}

    def execute(self) -> None:
        self.write("posture", float(np.sin(self.t)) * float(self.config["walk"][0]))


@register_behavior("bench_stand")
class Stand(Behavior):
    writes = ("posture",)

    def activation(self) -> float:
        return 0.25

    def execute(self) -> None:
        self.write("posture", 0.0)


@register_behavior("bench_guard")
class Guard(Behavior):
    """Inhibits the others when the aggregated joint error is large (never, here)."""

    writes = ("posture",)
    sensor_reads: ClassVar = {"worst_error_rad": ValueSpec()}

    def activation(self) -> float:
        return 1.0 if self.sensors["worst_error_rad"] > 2.0 else 0.0

    def execute(self) -> None:
        self.write("posture", 0.0)


@register_behavior("bench_walk")
class Walk(Behavior):
    writes = ("walk", "mode")

    def setup(self) -> None:
        self.cmd = np.array([0.25, 0.0, 0.0])

    def execute(self) -> None:
        self.write("walk", self.cmd)
        self.write("mode", 1)


@register_behavior("bench_idle")
class Idle(Behavior):
    writes = ("walk", "mode")

    def setup(self) -> None:
        self.zero = np.zeros(3)

    def activation(self) -> float:
        return 0.2

    def execute(self) -> None:
        self.write("walk", self.zero)
        self.write("mode", 0)


@register_behavior("bench_fallen")
class Fallen(Behavior):
    writes = ("mode",)
    sensor_reads: ClassVar = {"worst_error_rad": ValueSpec()}

    def activation(self) -> float:
        return 1.0 if self.sensors["worst_error_rad"] > 3.0 else 0.0

    def execute(self) -> None:
        self.write("mode", 2)


@register_sensor_function("bench_amax")
def amax(x: np.ndarray) -> float:
    """Largest absolute element (the worst joint error of a body part)."""
    return float(np.abs(x).max())


def composition_yaml() -> str:
    lines = [
        "description: jupp bench framework hierarchy",
        "run: {on_error: raise}",
        "agents:",
        "  robot:",
        "    kind: bench_robot",
        "    period_s: 0.024",
        "    sensors:",
        "      parts_worst_rad: {aggregate: max, source: '*.worst_error_rad'}",
        "      worst_error_rad: {function: bench_amax, inputs: [parts_worst_rad]}",
        "      mean_posture: {aggregate: mean, source: 'leg_left.mean_error_rad'}",
        "    behaviors:",
        "      fallen: {type: bench_fallen, inhibits: [walk, idle]}",
        "      walk: {type: bench_walk}",
        "      idle: {type: bench_idle}",
        "    children:",
    ]
    for part, joints in LIMBS.items():
        lines += [
            f"      {part}:",
            "        kind: bench_part",
            "        period_s: 0.012",
            "        sensors:",
            "          error_window_rad: {aggregate: max, source: '*.error_rad'}",
            "          worst_error_rad: {function: bench_amax, inputs: [error_window_rad]}",
            "          mean_error_rad: {aggregate: mean, source: '" + joints[0] + ".error_rad'}",
            "          first_pos_rad: {aggregate: last, source: '" + joints[0] + ".pos_rad'}",
            "        behaviors:",
            "          guard: {type: bench_guard, inhibits: [wave, stand]}",
            "          wave: {type: bench_wave}",
            "          stand: {type: bench_stand}",
            "        children:",
        ]
        for j in joints:
            lines += [
                f"          {j}:",
                "            kind: bench_joint",
                "            rate_hz: 180",
                f"            params: {{joint: {j}}}",
                "            behaviors:",
                "              hold: {type: bench_hold, inhibits: [follow]}",
                "              follow: {type: bench_follow, params: {gain: 0.5}}",
            ]
    return "\n".join(lines) + "\n"


@register_behavior("bench_noop")
class Noop(Behavior):
    """Does nothing: the ``noop`` variant measures the framework without behavior work."""


def noop_yaml() -> str:
    """The same hierarchy, sensors and inhibitions with every behavior a no-op."""
    return re.sub(r"type: bench_\w+(, params: \{[^}]*\})?", "type: bench_noop", composition_yaml())


def build(timing: bool = False, noop: bool = False) -> Runtime:
    """A fresh Runtime of the hierarchy (``noop``: every behavior a no-op)."""
    from framework.composition import load_composition
    from framework.runtime import Runtime

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "bench_framework.yaml"
        path.write_text(noop_yaml() if noop else composition_yaml())
        comp = load_composition(path, entry_points=False)
    return Runtime(comp, KinematicBackend(JOINTS), timing=timing)
