"""The ``trunk`` agent kind: the body part that carries the central clock and the limbs.

Hierarchy decision: the paper's central clock "runs in the trunk" and both legs and
the arms derive their phases from it, while in this framework sibling agents never read each
other. So the limbs are the trunk's *children* (robot -> trunk -> legs, arms, trunk joint): the
gait engine is one behavior in the trunk's layer (behaviors/body/gait.py), it computes the clock,
the ramped command and eqs (5)-(28) once per body-part instant and writes them into the trunk's
actuators, and each limb reads its row as configuration (``self.config``), exactly the way any
higher agent configures a lower one. Since parents act before children at an instant, the limbs
apply the targets the trunk computed at the same instant: no lag, no shared state.

Actuators (written by trunk-layer behaviors: ``gait``, ``stand``, the whole-body ``motion``):

* ``leg_command`` per child: one :data:`agents.leg_interface.LEG_COMMAND` row per child that
  reads it (each leg, through its ``leg_gait`` follower), found by
  ``slot_index("leg_command", name)``; which row is the left leg is the writing behavior's
  ``legs`` param, not a property of the leg,
* ``arm_command`` per child: one :data:`agents.arm.ARM_COMMAND` row per arm, the same way,
* ``trunk_pitch`` rad: the trunk joint (applied by ``actuate()`` to the child joint),
* ``phi_trunk`` rad: the gait's clock at its last execution (held: the recording shows where the
  clock stood when the gait was inhibited),
* ``gait_velocity`` :data:`agents.robot.WALK` (forward m/s, left m/s, ccw rad/s): the walking
  velocity the gait's amplitudes command. ``hold: false``: a tick the gait does not write it (a
  stand or a whole-body motion inhibits the gait) it reads 0, so odometry built on it does not
  drift during a kick, and no other behavior has to write zeros.

``sense()`` copies ``phi_trunk`` and ``gait_velocity`` (as left by the last act phase) into
same-named sensors so the robot layer can aggregate them (odometry) and the recording shows them.
"""

from __future__ import annotations

from typing import ClassVar

from agents.arm import ARM_COMMAND
from agents.leg_interface import LEG_COMMAND
from agents.limb import JOINT_TARGET, match_children
from agents.robot import WALK
from framework import Actuator, Agent, AgentParams, Sensor, register_agent_kind


class TrunkParams(AgentParams):
    pass


@register_agent_kind("trunk")
class Trunk(Agent):
    """The trunk: hosts the gait engine, configures the limbs, drives the trunk joint."""

    Params = TrunkParams
    actuators_spec: ClassVar[dict] = {
        "leg_command": LEG_COMMAND.actuator(per_child=True, doc="one leg interface row per leg"),
        "arm_command": ARM_COMMAND.actuator(per_child=True, doc="one arm interface row per arm"),
        "trunk_pitch": Actuator(unit="rad", doc="trunk joint target"),
        "phi_trunk": Actuator(unit="rad", doc="central clock, [-pi, pi)"),
        "gait_velocity": WALK.actuator(
            frame="robot", hold=False,
            doc="velocity the gait amplitudes command (forward, left, ccw); 0 when not walking"),
        JOINT_TARGET: Actuator(per_child=True, unit="rad", doc="row of the trunk joint"),
    }
    sensors_spec: ClassVar[dict] = {
        "phi_trunk": Sensor(unit="rad", doc="central clock at the last tick"),
        "gait_velocity": WALK.spec(frame="robot",
                                   doc="gait's commanded velocity (forward, left, ccw)"),
    }

    def setup(self) -> None:
        """Once before t = 0: the trunk joint's row (its child joint named ``*trunk_pitch``)."""
        self._row = int(match_children(self, ("trunk_pitch",))[0])

    def sense(self) -> None:
        """Sense phase: expose the gait state of the last act phase as sensors."""
        self.sensors["phi_trunk"] = self.actuators["phi_trunk"]
        # [...] = rather than np.copyto, whose Python-level dispatch costs twice the copy
        self.sensors["gait_velocity"][...] = self.actuators["gait_velocity"]

    def actuate(self) -> None:
        """Act phase, after arbitration: the trunk joint's target."""
        self.actuators[JOINT_TARGET][self._row] = self.actuators["trunk_pitch"]
