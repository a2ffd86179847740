"""The ``leg`` agent kind: a body-part agent whose actuators are the leg interface.

Actuators (written by the leg layer's behaviors, e.g. ``leg_gait`` or a kick):

* ``leg_angle`` (3,) rad: roll (> 0 outward), pitch (> 0 forward), yaw (> 0 foot outward),
* ``foot_angle`` (2,) rad: roll, pitch (> 0 toe up), relative to the pelvis plate,
* ``leg_extension`` gamma: 0 straight, -1 shortened to eta_min; down to the knee limit.

``actuate()`` (act phase, last step of every leg tick) turns them into the six joint targets by
eqs (1)-(2) (agents/leg_interface.py) and writes them into the per-child actuator the joint
agents read. The children are matched to the interface's joints by name suffix
(``left_hip_roll`` -> ``hip_roll``), so the YAML order of the joints does not matter.

Reading: ``self.config`` holds the trunk's actuators (the gait engine's per-leg targets), see
behaviors/gait.py; the leg itself never reads a sibling.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np

from agents.leg_interface import ETA_MIN, LEG_JOINTS, gamma_limit, leg_to_joints
from agents.limb import JOINT_TARGET, match_children
from framework import Actuator, Agent, AgentParams, register_agent_kind


class LegParams(AgentParams):
    side: Literal["left", "right"]
    eta_min: float = ETA_MIN          # paper, section V-A
    knee_min_rad: float = -2.4        # the knee joint's limit bounds leg_extension below -1


@register_agent_kind("leg")
class Leg(Agent):
    """A leg: leg interface in, six joint targets out (eqs (1)-(2))."""

    Params = LegParams
    actuators_spec: ClassVar[dict] = {
        "leg_angle": Actuator(shape=(3,), unit="rad", doc="leg roll (out), pitch (fwd), yaw (out)"),
        "foot_angle": Actuator(shape=(2,), unit="rad", doc="foot roll, pitch (toe up)"),
        "leg_extension": Actuator(unit="1", doc="gamma: 0 straight, -1 = eta_min of the length"),
        JOINT_TARGET: Actuator(per_child=True, unit="rad", doc="joint targets from eqs (1)-(2)"),
    }

    def setup(self) -> None:
        """Once before t = 0: map children to LEG_JOINTS, precompute the extension limit."""
        self.side_index = 0 if self.params.side == "left" else 1
        self._rows = match_children(self, LEG_JOINTS)
        self._gamma_min = gamma_limit(self.params.eta_min, self.params.knee_min_rad)
        self._q = np.zeros(6)

    def actuate(self) -> None:
        """Act phase, after arbitration: eqs (1)-(2) -> the children's joint targets."""
        a = self.actuators
        self._q[:] = leg_to_joints(*a["leg_angle"].tolist(), *a["foot_angle"].tolist(),
                                   float(a["leg_extension"]), self.params.eta_min,
                                   self._gamma_min)
        a[JOINT_TARGET][self._rows] = self._q
