"""The ``leg`` agent kind: a body-part agent whose actuator is the leg interface.

Actuator (written by the leg layer's behaviors, e.g. ``leg_gait`` or a leg-layer kick):

* ``leg_command`` (6,) with the fields of :data:`agents.leg_interface.LEG_COMMAND`: leg roll,
  pitch, yaw, foot roll, pitch (rad) and the leg extension gamma; signs in
  agents/leg_interface.py (the paper's, the same on both legs).

``actuate()`` (act phase, last step of every leg tick) turns it into the six joint targets by
eqs (1)-(2) (agents/leg_interface.py) and writes them into the per-child actuator the joint
agents read. The children are matched to the interface's joints by name suffix
(``left_hip_roll`` -> ``hip_roll``), so the YAML order of the joints does not matter.

Reading: the leg's follower behavior (``leg_gait``, behaviors/body/gait.py) declares the read of the
trunk's per-leg ``leg_command``, which gives this leg its row there; the kind itself reads
nothing from its parent, so a leg can also sit under a parent that only sends motions.
The leg has no ``side``: its interface is mirror-symmetric, and which leg is the left one is the
trunk layer's data (the gait's ``legs`` param).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.leg_interface import ETA_MIN, LEG_COMMAND, LEG_JOINTS, gamma_limit, leg_to_joints
from agents.limb import JOINT_TARGET, match_children
from framework import Actuator, Agent, AgentParams, register_agent_kind
from framework.params import unit


class LegParams(AgentParams):
    eta_min: float = Field(
        ETA_MIN, ge=0.0, le=1.0, **unit("1"),
        description="leg length fraction at gamma = -1, eqs (1)-(2) (paper, section V-A)")
    knee_min_rad: float = Field(
        -2.4, ge=-math.pi, le=0.0,
        description="the knee joint's limit, which bounds leg_extension below -1")


@register_agent_kind("leg")
class Leg(Agent):
    """A leg: leg interface in, six joint targets out (eqs (1)-(2))."""

    Params = LegParams
    actuators_spec: ClassVar[dict] = {
        "leg_command": LEG_COMMAND.actuator(doc="leg interface (agents/leg_interface.py)"),
        JOINT_TARGET: Actuator(per_child=True, unit="rad", doc="joint targets from eqs (1)-(2)"),
    }

    def setup(self) -> None:
        """Once before t = 0: map children to LEG_JOINTS, precompute the extension limit."""
        self._rows = match_children(self, LEG_JOINTS)
        self._gamma_min = gamma_limit(self.params.eta_min, self.params.knee_min_rad)
        self._q = np.zeros(6)
        # children in LEG_JOINTS order (the usual case): the targets go straight into the rows
        self._in_order = self._rows.tolist() == list(range(6))
        self._command, self._targets = self.actuators["leg_command"], self.actuators[JOINT_TARGET]
        self._eta_min = self.params.eta_min

    def actuate(self) -> None:
        """Act phase, after arbitration: eqs (1)-(2) -> the children's joint targets."""
        # LEG_COMMAND's field order is leg_to_joints' argument order
        q = leg_to_joints(*self._command.tolist(), self._eta_min, self._gamma_min)
        if self._in_order:
            self._targets[...] = q
        else:
            self._q[...] = q
            self._targets[self._rows] = self._q
