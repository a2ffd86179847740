"""The ``trunk`` agent kind: the body part that carries the central clock and the limbs.

Hierarchy decision: the paper's central clock "runs in the trunk" and both legs and
the arms derive their phases from it, while in this framework sibling agents never read each
other. So the limbs are the trunk's *children* (robot -> trunk -> legs, arms, trunk joint): the
gait engine is one behavior in the trunk's layer (behaviors/gait.py), it computes the clock, the
ramped command and eqs (5)-(28) once per body-part instant and writes them into the trunk's
actuators, and each limb reads its row as configuration (``self.config``), exactly the way any
higher agent configures a lower one. Since parents act before children at an instant, the limbs
apply the targets the trunk computed at the same instant: no lag, no shared state.

Actuators (written by trunk-layer behaviors: ``gait``, ``stand``, whole-body motions):

* ``leg_targets`` (2, 6): per leg (left, right) leg roll, pitch, yaw, foot roll, pitch, gamma,
* ``arm_targets`` (2, 3): per arm arm roll, pitch, extension,
* ``trunk_pitch`` rad: the trunk joint (applied by ``actuate()`` to the child joint),
* ``phi_trunk`` rad and ``gait_velocity`` (3,) (forward m/s, left m/s, ccw rad/s): the gait's
  clock and the walking velocity its amplitudes command; ``sense()`` copies them into same-named
  sensors so the robot layer can aggregate them (odometry) and the recording shows them.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from agents.limb import JOINT_TARGET, match_children
from framework import Actuator, Agent, AgentParams, Sensor, register_agent_kind


class TrunkParams(AgentParams):
    pass


@register_agent_kind("trunk")
class Trunk(Agent):
    """The trunk: hosts the gait engine, configures the limbs, drives the trunk joint."""

    Params = TrunkParams
    actuators_spec: ClassVar[dict] = {
        "leg_targets": Actuator(shape=(2, 6), unit="rad|1",
                                doc="(left, right) x (leg r, p, y, foot r, p, gamma)"),
        "arm_targets": Actuator(shape=(2, 3), unit="rad|1",
                                doc="(left, right) x (arm r, p, extension)"),
        "trunk_pitch": Actuator(unit="rad", doc="trunk joint target"),
        "phi_trunk": Actuator(unit="rad", doc="central clock, [-pi, pi)"),
        "gait_velocity": Actuator(shape=(3,), unit="m/s|rad/s",
                                  doc="velocity the gait amplitudes command (forward, left, ccw)"),
        JOINT_TARGET: Actuator(per_child=True, unit="rad", doc="row of the trunk joint"),
    }
    sensors_spec: ClassVar[dict] = {
        "phi_trunk": Sensor(unit="rad", doc="central clock at the last tick"),
        "gait_velocity": Sensor(shape=(3,), unit="m/s|rad/s",
                                doc="gait's commanded velocity (forward, left, ccw)"),
    }

    def setup(self) -> None:
        """Once before t = 0: find the trunk joint among the children, and the gait."""
        self._row = int(match_children(self, ("trunk_pitch",))[0])
        self._gait = next((b for b in self.layer.behaviors if b.type_name == "gait"), None)

    def sense(self) -> None:
        """Sense phase: expose the gait state of the last act phase as sensors.

        ``gait_velocity`` reads 0 whenever the gait did not execute at the last tick (a stand
        or a whole-body motion inhibited it), whatever the motion left in the actuator, so
        odometry built on it does not drift during a kick.
        """
        self.sensors["phi_trunk"] = self.actuators["phi_trunk"]
        if self._gait is not None and not self._gait.executed:
            self.sensors["gait_velocity"][:] = 0.0
        else:
            np.copyto(self.sensors["gait_velocity"], self.actuators["gait_velocity"])

    def actuate(self) -> None:
        """Act phase, after arbitration: the trunk joint's target."""
        self.actuators[JOINT_TARGET][self._row] = self.actuators["trunk_pitch"]
