"""The ``robot`` agent kind: the whole robot, top of the body hierarchy.

Its layer holds the robot-level behaviors (soccer skills, behaviors/) and their abstract
sensors; its actuators configure the body-part layer below:

* ``walk`` (3,) = :data:`WALK` fields (``forward`` m/s, ``left`` m/s, ``ccw`` rad/s): the paper's
  walking-direction actuator v_Robot (section V-C) in the robot's REP-103 frame, like every
  other interface. The paper's v_Robot has v_x to the right and v_theta clockwise; the gait
  engine converts once, at its boundary (behaviors/body/gait_engine.py ``rep103_to_paper``), so
  skills write their egocentric command as it is. Arbitration: activation-weighted mean, so two
  skills blending their walking directions blend smoothly. The gait engine in the trunk
  (behaviors/body/gait.py) turns it into swing amplitudes by eqs (3)-(4), limits and ramps it.
* ``gait_enable`` bool: True = step (walking, possibly with zero speed, as the paper's gait does
  at v = 0); False = the trunk's ``stand`` behavior takes over and the gait is inhibited.
  Initially False: a robot stands still until a skill that walks writes True (the paper's gait
  steps in place at v = 0, which sways the trunk by a few degrees; standing is the sensible
  default for a composition without skills). The value is held while nobody writes it.

Robot-level perception (attitude, ball, goals, odometry) is added by sensors and aggregators in
the composition (behaviors/ registers them); the kind itself declares none.
"""

from __future__ import annotations

from typing import ClassVar

from framework import Actuator, Agent, AgentParams, Fields, register_agent_kind

#: The walking command and the velocity the gait reports (the robot's ``walk`` actuator, the
#: trunk's ``gait_velocity``), REP-103 in the robot's frame: ``v[WALK.forward]`` m/s along x,
#: ``v[WALK.left]`` m/s along y, ``v[WALK.ccw]`` rad/s about z, counter-clockwise seen from above.
WALK = Fields(forward="m/s", left="m/s", ccw="rad/s")


class RobotParams(AgentParams):
    pass


@register_agent_kind("robot")
class Robot(Agent):
    """The whole robot: owns the walking-direction actuator."""

    Params = RobotParams
    actuators_spec: ClassVar[dict] = {
        "walk": WALK.actuator(frame="robot", doc="walking direction (forward, left, ccw)"),
        "gait_enable": Actuator(dtype="bool", initial=False, doc="True: step; False: stand"),
    }
