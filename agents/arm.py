"""The ``arm`` agent kind: arm interface in, shoulder and elbow targets out.

The arm interface mirrors the leg's (section V-A) for a two-segment arm of equal upper arm and
forearm, one named vector :data:`ARM_COMMAND` (the arm agent's ``arm_command`` actuator and the
trunk's per-arm rows): ``arm_roll_rad`` (> 0 outward, the same on both arms: +roll about x on the
left arm, -roll on the right) and ``arm_pitch_rad`` (> 0 forward, -pitch about y in REP-103 on
both) are the angle of the line shoulder -> wrist, ``arm_extension`` gamma in [-1, 0] bends the
elbow so that the wrist comes to
eta = 1 + (1 - eta_min) gamma of the arm's length, keeping the line's direction: the elbow
flexes by 2 acos(eta) and the shoulder pitch gives back half of it (as the hip does for the knee).
Below -1, gamma is accepted down to the elbow's limit (``elbow_max_rad``; get-up motions).
``elbow_flex_sign`` says which sign of the elbow joint flexes the forearm forward in the robot
file. Joint order: ``ARM_JOINTS``. Like the leg, the arm has no ``side``: which arm is the left
one is the trunk layer's data (the gait's ``arms`` param).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.limb import JOINT_TARGET, match_children
from framework import Actuator, Agent, AgentParams, Fields, register_agent_kind
from framework.params import unit

ARM_JOINTS: tuple[str, ...] = ("shoulder_pitch", "shoulder_roll", "elbow")
#: One arm's command (signs in the module docstring).
ARM_COMMAND = Fields(arm_roll_rad="rad", arm_pitch_rad="rad", arm_extension="1")
_ROLL, _PITCH, _EXT = ARM_COMMAND.arm_roll_rad, ARM_COMMAND.arm_pitch_rad, ARM_COMMAND.arm_extension


class ArmParams(AgentParams):
    eta_min: float = Field(
        0.5, ge=0.0, le=1.0, **unit("1"),
        description="arm length fraction at gamma = -1 (chosen: bends the elbow by 120 deg)")
    elbow_flex_sign: float = Field(
        1.0, ge=-1.0, le=1.0, **unit("1"),
        description="+1 or -1: the sign of the elbow joint that flexes the forearm forward")
    elbow_max_rad: float = Field(
        2.6, ge=0.0, le=math.pi,
        description="the elbow's joint limit, which bounds arm_extension below -1")


def arm_gamma_limit(eta_min: float, elbow_max_rad: float) -> float:
    """The most negative arm extension the elbow can realise (eta = cos(elbow / 2))."""
    return (math.cos(0.5 * min(abs(elbow_max_rad), math.pi)) - 1.0) / (1.0 - eta_min)


def arm_interface_to_joints(command: np.ndarray, eta_min: float, elbow_flex_sign: float,
                            out: np.ndarray, gamma_min: float = -1.0) -> np.ndarray:
    """An :data:`ARM_COMMAND` vector -> (shoulder_pitch, shoulder_roll, elbow), rad.

    gamma is clipped to [gamma_min, 0]: never longer than straight, never beyond the elbow.
    """
    v = command.tolist()  # Python floats: the same operations as on numpy scalars, cheaper
    g = v[_EXT]
    g = gamma_min if g < gamma_min else g
    # min(max(g, gamma_min), 0.0) and max(-1.0, eta) as comparisons, bit for bit, NaN too:
    # 0.60 us -> 0.29 us per call (CPU time, one process, before / after)
    g = 0.0 if g > 0.0 else g
    eta = 1.0 + (1.0 - eta_min) * g
    half = math.acos(eta if eta > -1.0 else -1.0)
    out[0] = v[_PITCH] - half
    out[1] = v[_ROLL]
    out[2] = elbow_flex_sign * 2.0 * half
    return out


@register_agent_kind("arm")
class Arm(Agent):
    """An arm: arm interface in, three joint targets out."""

    Params = ArmParams
    actuators_spec: ClassVar[dict] = {
        "arm_command": ARM_COMMAND.actuator(doc="arm interface: roll (out), pitch (fwd), gamma"),
        JOINT_TARGET: Actuator(per_child=True, unit="rad", doc="joint targets"),
    }

    def setup(self) -> None:
        """Once before t = 0: map children to ARM_JOINTS."""
        self._rows = match_children(self, ARM_JOINTS)
        self._gamma_min = arm_gamma_limit(self.params.eta_min, self.params.elbow_max_rad)
        self._q = np.zeros(3)
        self._command, self._targets = self.actuators["arm_command"], self.actuators[JOINT_TARGET]
        # children in ARM_JOINTS order (the usual case): the targets are computed into the rows
        self._in_order = self._rows.tolist() == list(range(3))
        p = self.params
        self._consts = (p.eta_min, p.elbow_flex_sign)

    def actuate(self) -> None:
        """Act phase, after arbitration: arm interface -> the children's joint targets."""
        eta_min, flex = self._consts
        if self._in_order:
            arm_interface_to_joints(self._command, eta_min, flex, self._targets, self._gamma_min)
        else:
            arm_interface_to_joints(self._command, eta_min, flex, self._q, self._gamma_min)
            self._targets[self._rows] = self._q
