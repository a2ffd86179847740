"""Dynamic role assignment: behavior ``assign_roles`` of the team layer.

Every robot decides its own role from what it knows (its own time to the ball and its
teammates' last messages); no robot commands another. The rule, applied by each robot alike:

1. A teammate counts when its message is younger than ``stale_s`` and it is not fallen.
2. Striker: the robot (this one or a counting teammate) with the least time to the ball, where
   the current striker's time counts ``hysteresis_s`` less (a robot keeps attacking unless the
   other is clearly closer; ties go to the name that sorts first). Each robot uses the
   teammates' times as sent, so with late messages two robots may both think they are the
   striker for a moment, until the next message arrives.
3. The others guard the goal: the one nearest to its own goal is the goalkeeper, the rest are
   defenders.
4. With no counting teammate (messages lost, teammates fallen), a robot plays the role it
   started in (``world.teams``): the starting goalkeeper goes back to its goal however long the
   silence lasts, so both robots never leave the goal for longer than ``stale_s``.

Targets (field frame, ``target`` actuator): the goalkeeper stands ``keeper_depth_m`` in front of
its goal line on the line from the goal centre toward the ball, clamped to the goal's width (it
never leaves its area); a defender stands ``defend_fraction`` of the way from its goal to the
ball, in its own half; the striker's target is the ball. Each faces the ball.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from pydantic import Field

from behaviors.robot.perception import FALLEN_SPEC, POSE, POSE_SPEC
from behaviors.team.layer import (
    DEFENDER,
    GOALKEEPER,
    MATE,
    MATES_SPEC,
    STRIKER,
    TARGET,
    TEAM_BALL,
    TEAM_BALL_SPEC,
    TIME_SPEC,
    role_name,
)
from framework import Behavior, BehaviorParams, ValueSpec, register_behavior

ROLE_OF = {"striker": STRIKER, "defender": DEFENDER, "goalkeeper": GOALKEEPER}


@dataclass(frozen=True)
class Player:
    """What a robot knows about one player (itself or a teammate) for the role rule."""

    name: str
    time_to_ball_s: float
    role: int  # the role it plays now (a teammate: as its last message said)
    goal_distance_m: float


def decide_role(me: Player, mates: list[Player], start_role: int, hysteresis_s: float) -> int:
    """The role rule of the module docstring (``mates``: the counting teammates only)."""
    if not mates:
        return start_role
    players = [me, *mates]

    def cost(p: Player) -> tuple[float, str]:
        bonus = hysteresis_s if p.role == STRIKER else 0.0
        return (p.time_to_ball_s - bonus, p.name)

    striker = min(players, key=cost)
    if striker is me:
        return STRIKER
    guards = sorted((p for p in players if p is not striker),
                    key=lambda p: (p.goal_distance_m, p.name))
    return GOALKEEPER if guards[0] is me else DEFENDER


class AssignRolesParams(BehaviorParams):
    stale_s: float = Field(default=2.0, gt=0)  # chosen: 10 messages at 5 Hz lost in a row
    hysteresis_s: float = Field(default=3.0, ge=0)  # chosen: a robot walks ~0.4 m in 3 s
    keeper_depth_m: float = Field(default=0.3, ge=0)  # chosen: inside a 0.6 m goal area
    keeper_margin_m: float = Field(default=0.15, ge=0)  # chosen: stays this far inside the posts
    defend_fraction: float = Field(default=0.4, gt=0, lt=1)  # chosen


@register_behavior("assign_roles")
class AssignRoles(Behavior):
    """Role and target of this robot from the team's knowledge (see the module docstring).

    Activation: always 1. Writes: ``role``, ``target``."""

    Params = AssignRolesParams
    writes: ClassVar[tuple[str, ...]] = ("role", "target")
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        "mates": MATES_SPEC, "team_ball": TEAM_BALL_SPEC, "pose": POSE_SPEC,
        "fallen": FALLEN_SPEC, "time_to_ball_s": TIME_SPEC}

    def setup(self) -> None:
        """Once before t = 0: the match facts from the network endpoint, the starting role."""
        net = self.agent.net  # type: ignore[attr-defined]  # the team agent's endpoint
        self.sign, self.half_l, self.goal_half_w = net.attack_sign, net.half_length_m, \
            net.goal_half_width_m
        self.me = net.name
        self.start_role = ROLE_OF[net.start_role]
        self.role = self.start_role
        self._target = self.actuators["target"].copy()
        self.write("role", self.role)

    def activation(self) -> float:
        return 1.0

    def execute(self) -> None:
        """Every team tick: decide the role, then the target pose."""
        s, p = self.sensors, self.params
        pose, ball = s["pose"], s["team_ball"]
        gx = -self.sign * self.half_l  # own goal line
        me = Player(self.me, float(s["time_to_ball_s"]), self.role,
                    math.hypot(float(pose[POSE.x_m]) - gx, float(pose[POSE.y_m])))
        mates = [Player(f"mate{i}", float(r[MATE.time_to_ball_s]), int(r[MATE.role]),
                        math.hypot(float(r[MATE.x_m]) - gx, float(r[MATE.y_m])))
                 for i, r in enumerate(s["mates"])
                 if r[MATE.age_s] < p.stale_s and r[MATE.fallen] < 0.5]
        role = decide_role(me, mates, self.start_role, p.hysteresis_s)
        if role != self.role:
            self.log("info", f"role {role_name(self.role)} -> {role_name(role)}")
            self.role = role
        bx, by = float(ball[TEAM_BALL.x_m]), float(ball[TEAM_BALL.y_m])
        if role == GOALKEEPER:
            x = gx + self.sign * p.keeper_depth_m
            w = max(self.goal_half_w - p.keeper_margin_m, 0.0)
            # on the line goal centre -> ball, where it crosses the keeper's line
            dx = bx - gx
            y = by * p.keeper_depth_m / dx if self.sign * dx > p.keeper_depth_m else by
            y = max(-w, min(w, y))
        elif role == DEFENDER:
            x = gx + p.defend_fraction * (bx - gx)
            x = min(x, 0.0) if self.sign > 0 else max(x, 0.0)  # its own half
            y = p.defend_fraction * by
        else:
            x, y = bx, by
        t = self._target
        t[TARGET.x_m], t[TARGET.y_m] = x, y
        t[TARGET.heading_rad] = math.atan2(by - y, bx - x)
        self.write("role", role)
        self.write("target", t)
