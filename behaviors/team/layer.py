"""The team layer: the top of the Behnke-Rojas hierarchy, one copy on every robot.

Agent kind ``team`` sits above the robot agent (``adopts: [jupp]``, framework/adoption.py) and
ticks slower than it. Like every layer it has abstract sensors, behaviors and actuators:

- **Sensors** combine the robot's own percepts (``ball``, ``pose``, ``fallen``: aggregated from the
  robot layer below, declared in behaviors/team/team_layer.yaml) with what the teammates sent over
  the team network (sim/team_network.py). The kind fills ``mates`` from its network
  endpoint at every tick (one row per teammate, :data:`MATE`: the message's age and content; a
  teammate never heard of has age :data:`NEVER_S`). Sensor functions of this module fuse them:
  ``team_ball`` (the freshest of the own and the teammates' ball estimates, field frame) and
  ``time_to_ball`` (how long this robot needs to reach the ball, the quantity roles are
  assigned by).
- **Behaviors** (behaviors/team/roles.py) decide the robot's role and where it should stand.
  The game controller's broadcast (behaviors/world/game_controller.py) is the sensor ``game``
  (``GAME``; the state ``playing`` while no controller runs).
- **Actuators** configure the robot layer: ``role`` (:data:`STRIKER`, :data:`DEFENDER`,
  :data:`GOALKEEPER`), ``target`` (:data:`TARGET`: a field-frame pose) and ``mode``
  (:data:`STAND`, :data:`POSITION`: walk to the target, :data:`PLAY`: play the role). The robot
  layer's skills read them as their config (behaviors/team/positioning.py).

After its behaviors ran, the kind sends this robot's message when the network's rate allows:
its role (its intention), fallen state, pose, ball estimate and time to the ball; the sensor
``sent`` keeps it (what the teammates know of this robot, which the role rule compares with
what it knows of them). Nothing else leaves the robot: no robot reads another robot's state.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from pydantic import Field

from behaviors.robot.perception import BALL, BALL_SPEC, FALLEN_SPEC, POSE, POSE_SPEC
from behaviors.robot.soccer_geometry import ego_to_world, wrap_angle
from behaviors.world.game_controller import GAME, PLAYING
from framework import (
    Actuator,
    Agent,
    Fields,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_sensor_function,
)
from framework.params import Params

#: one message: the sender's number in its team (its place in ``world.teams``, the role rule's
#: tie-break), its intention (the role it plays), its fallen state, its own pose and its ball
#: estimate in the field frame (age in s at sending; 1000 = never seen), its estimated time to
#: walk to the team's ball (s) and that estimate's age at sending (``estimate_age_s``: the role
#: rule ages it by the message's age, so that every robot compares times of one instant). The
#: network (sim/team_network.py) carries it as it is.
MSG = Fields(number="1", role="1", fallen="1", x_m="m", y_m="m", heading_rad="rad",
             ball_x_m="m", ball_y_m="m", ball_age_s="s", time_to_ball_s="s",
             estimate_age_s="s")

STRIKER, DEFENDER, GOALKEEPER = 0, 1, 2
ROLE_NAMES = ("striker", "defender", "goalkeeper")
#: at most this many teammates (a KidSize team: up to 4 robots, plus spares)
MAX_MATES = 4
#: the age of what was never heard or seen (s), as the ball filter's
NEVER_S = 1000.0

MATE = Fields(age_s="s", **dict(zip(MSG.names, MSG.units, strict=True)))
TEAM_BALL = Fields(x_m="m", y_m="m", age_s="s", from_mate="1")
TARGET = Fields(x_m="m", y_m="m", heading_rad="rad")

#: what the robot layer does (``mode`` actuator, from the game state)
STAND, POSITION, PLAY = 0, 1, 2

ROLE_SPEC = ValueSpec(dtype="int", doc="0 striker, 1 defender, 2 goalkeeper")
MODE_SPEC = ValueSpec(dtype="int", doc="0 stand, 1 walk to target, 2 play the role")
GAME_SPEC = GAME.spec(doc="the game controller's newest broadcast")
SENT_SPEC = MSG.spec(frame="field", doc="the message this robot sent last (what its teammates "
                     "know of it)")
SENT_AGE_SPEC = ValueSpec(unit="s", doc="age of the message this robot sent last")
TARGET_SPEC = TARGET.spec(frame="field", doc="where the robot layer should stand (field frame)")
MATES_SPEC = MATE.spec(shape=(MAX_MATES, len(MATE)), frame="field",
                       doc="each teammate's newest message and its age; absent: age 1000 s")
TEAM_BALL_SPEC = TEAM_BALL.spec(frame="field", doc="the team's ball estimate, field frame")
TIME_SPEC = ValueSpec(unit="s", doc="this robot's time to walk to the team's ball")

_B_SEEN, _B_AGE, _B_X, _B_Y = BALL.seen, BALL.age_s, BALL.x_m, BALL.y_m
_P_X, _P_Y, _P_H = POSE.x_m, POSE.y_m, POSE.heading_rad
_M = {n: getattr(MATE, n) for n in MATE.names}
_T = {n: getattr(TEAM_BALL, n) for n in TEAM_BALL.names}


@register_agent_kind("team")
class Team(Agent):
    """One robot's team layer: reads its teammates' messages, sends its own (module docstring)."""

    # backend.team_network, backend.game_channel
    requires_capabilities: ClassVar[tuple] = ("team_network", "game_state")
    sensors_spec: ClassVar[dict] = {
        "mates": MATES_SPEC,
        "game": GAME_SPEC,
        "sent": SENT_SPEC,
        "sent_age_s": Sensor(unit="s", initial=NEVER_S, doc="age of the message this robot "
                             "sent last"),
        "mates_heard": Sensor(dtype="int", doc="teammates with a message younger than 1000 s"),
    }
    actuators_spec: ClassVar[dict] = {
        "role": Actuator(dtype="int", initial=STRIKER, doc="0 striker, 1 defender, 2 goalkeeper"),
        "target": TARGET.actuator(frame="field", doc="target pose of the robot (field frame)"),
        "mode": Actuator(dtype="int", initial=PLAY, doc="0 stand, 1 walk to target, 2 play"),
    }
    sensor_reads: ClassVar[dict] = {"team_ball": TEAM_BALL_SPEC, "pose": POSE_SPEC,
                                    "fallen": FALLEN_SPEC, "time_to_ball_s": TIME_SPEC}

    def setup(self) -> None:
        """Once before t = 0: the network endpoint, reset for this run's seed."""
        self.net = self.backend.team_network  # type: ignore[attr-defined]  # capability
        self.net.reset(int(self.runtime.seed))
        self.gc = self.backend.game_channel  # type: ignore[attr-defined]  # capability
        self.sensors["game"][:] = 0.0
        self.sensors["game"][GAME.state] = PLAYING  # no game controller: play
        self.sensors["sent"][:] = 0.0
        self.sensors["sent"][MSG.time_to_ball_s] = NEVER_S
        self.sensors["sent"][MSG.number] = self.net.index
        self._msg = np.zeros(len(MSG))
        self._msg[MSG.number] = self.net.index
        self._sent_t = -NEVER_S
        self.sensors["mates"][:] = 0.0
        self.sensors["mates"][:, _M["age_s"]] = NEVER_S

    def sense(self) -> None:
        """Every tick, first: the teammates' newest arrived messages into ``mates``."""
        rows = self.sensors["mates"]
        got = self.net.receive(self.t)
        heard = 0
        for i, r in enumerate(got[:MAX_MATES]):
            rows[i, _M["age_s"]] = self.t - r.t_sent_s
            rows[i, 1:] = r.payload
            heard += 1
        rows[heard:] = 0.0
        rows[heard:, _M["age_s"]] = NEVER_S
        self.sensors["mates_heard"] = heard
        self.sensors["sent_age_s"] = min(self.t - self._sent_t, NEVER_S)
        game = self.gc.published(self.t)
        if game is not None:
            self.sensors["game"][:] = game

    def actuate(self) -> None:
        """Every tick, last: send this robot's message when the network's rate allows."""
        if not self.net.due(self.t):
            return
        s, m = self.sensors, self._msg
        pose, ball = s["pose"], s["team_ball"]
        m[MSG.role] = self.actuators["role"]
        m[MSG.fallen] = float(s["fallen"] != 0)
        m[MSG.x_m], m[MSG.y_m], m[MSG.heading_rad] = pose[_P_X], pose[_P_Y], pose[_P_H]
        # a ball the robot knows only from a teammate is not news for the team
        own = ball[_T["from_mate"]] < 0.5
        m[MSG.ball_x_m], m[MSG.ball_y_m] = ball[_T["x_m"]], ball[_T["y_m"]]
        m[MSG.ball_age_s] = ball[_T["age_s"]] if own else NEVER_S
        m[MSG.time_to_ball_s] = s["time_to_ball_s"]
        m[MSG.estimate_age_s] = ball[_T["age_s"]]
        self.net.send(self.t, m)
        s["sent"][:] = m
        self._sent_t = self.t
        s["sent_age_s"] = 0.0


# ----------------------------------------------------------------------- sensor functions
_TB = np.zeros(len(TEAM_BALL))


@register_sensor_function("team_ball", output=TEAM_BALL_SPEC)
def team_ball(ball: np.ndarray, pose: np.ndarray, mates: np.ndarray) -> np.ndarray:
    """The freshest ball estimate of the team, field frame: the robot's own (``ball``, made
    absolute with its ``pose``) unless a teammate saw it more recently (its message's ball
    age plus the message's age)."""
    p = (float(pose[_P_X]), float(pose[_P_Y]), float(pose[_P_H]))
    x, y = ego_to_world(p, (float(ball[_B_X]), float(ball[_B_Y])))
    age, src = float(ball[_B_AGE]), 0.0
    for row in mates:
        a = float(row[_M["age_s"]] + row[_M["ball_age_s"]])
        if a < age:
            x, y, age, src = float(row[_M["ball_x_m"]]), float(row[_M["ball_y_m"]]), a, 1.0
    _TB[_T["x_m"]], _TB[_T["y_m"]], _TB[_T["age_s"]], _TB[_T["from_mate"]] = x, y, min(age,
                                                                                     NEVER_S), src
    return _TB


class TimeToBallParams(Params):
    walk_mps: float = Field(
        default=0.14, gt=0, le=2.0,
        description="walking speed toward the ball (chosen: the striker skills' forward speed, "
                    "behaviors/robot/soccer.py)")
    turn_rps: float = Field(
        default=0.40, gt=0, le=10.0,
        description="turning rate toward the ball (chosen: the skills' turning rate)")
    getup_s: float = Field(
        default=8.0, ge=0, le=60.0,
        description="time added while the robot lies (chosen: a get-up motion and settling, "
                    "measured ~6 s)")


@register_sensor_function("time_to_ball", params=TimeToBallParams, output=TIME_SPEC)
def time_to_ball(pose: np.ndarray, ball: np.ndarray, fallen: int,
                 params: TimeToBallParams) -> float:
    """Seconds this robot needs to reach the team's ball: the walk there, the turn toward it
    and a get-up if it lies. How old the estimate is, the role rule weighs (at the instant it
    decides, behaviors/team/roles.py), not this function (at the instant it was computed)."""
    dx = float(ball[_T["x_m"]] - pose[_P_X])
    dy = float(ball[_T["y_m"]] - pose[_P_Y])
    turn = abs(wrap_angle(math.atan2(dy, dx) - float(pose[_P_H])))
    t = math.hypot(dx, dy) / params.walk_mps + turn / params.turn_rps
    return t + (params.getup_s if fallen else 0.0)


def role_name(role: Any) -> str:
    r = int(role)
    return ROLE_NAMES[r] if 0 <= r < len(ROLE_NAMES) else f"role {r}"


__all__ = ["BALL_SPEC", "DEFENDER", "GOALKEEPER", "MATE", "ROLE_SPEC", "STRIKER", "TARGET",
           "TARGET_SPEC", "Team"]
