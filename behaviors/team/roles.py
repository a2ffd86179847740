"""Dynamic role assignment: behavior ``assign_roles`` of the team layer.

Every robot decides its own role from what it knows (its own time to the ball and its
teammates' last messages); no robot commands another. The rule, applied by each robot alike:

1. A teammate counts when its message is younger than ``stale_s`` (a fallen one too: its time
   to the ball includes getting up, and as a guard it is where it lies).
2. Striker: the robot (this one or a counting teammate) with the least time to the ball, where
   the current striker's time counts ``hysteresis_s`` less (a robot keeps attacking unless the
   other is clearly closer). Each robot compares the times *as sent*: its own from its last
   message (sensor ``sent``), the teammates' from theirs, so two robots that have each other's
   last message decide alike. With a late or lost message two robots may both think they are
   the striker (or both guard) for a moment, until the next message arrives.
3. The others guard the goal: the one nearest to its own goal is the goalkeeper, the rest are
   defenders.
4. With no counting teammate (its messages lost), a robot plays the role it
   started in (``world.teams``): the starting goalkeeper goes back to its goal however long the
   silence lasts, so both robots never leave the goal for longer than ``stale_s`` plus ``switch_s``.
5. A robot takes a new role once rules 1-4 have given it for ``switch_s`` without a break.

The game state (sensor ``game``) sets the robot layer's ``mode``: during ``ready`` every robot
walks to the kick-off position of its role (the kicking team's striker just behind the centre
spot, the other's outside the centre circle, the goalkeeper in its goal), in ``initial``,
``set`` and ``finished`` it stands, in ``playing`` it plays its role.

Targets while playing (field frame, ``target`` actuator): the goalkeeper stands
``keeper_depth_m`` in front of its goal line on the line from the goal centre toward the ball,
clamped to the goal's width (it never leaves its area); a defender stands ``defend_fraction`` of
the way from its goal to the ball, in its own half; the striker's target is the ball. Each
faces the ball.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, ClassVar

from pydantic import Field

from behaviors.team.layer import (
    DEFENDER,
    GAME_SPEC,
    GOALKEEPER,
    MATE,
    MATES_SPEC,
    MSG,
    PLAY,
    POSITION,
    SENT_SPEC,
    STAND,
    STRIKER,
    TARGET,
    TEAM_BALL,
    TEAM_BALL_SPEC,
    TIME_SPEC,
    role_name,
)
from behaviors.world.game_controller import GAME, PLAYING, READY
from framework import Behavior, BehaviorParams, ValueSpec, register_behavior
from framework.params import unit

# (m back from the centre line, m left): in the own half, within a 6 m x 4 m field's half
_KickoffSpot = tuple[Annotated[float, Field(ge=0, le=10.0)], Annotated[float, Field(ge=-10.0,
                                                                                   le=10.0)]]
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
    stale_s: float = Field(
        default=2.0, gt=0, le=60.0,
        description="a teammate's message older than this no longer counts (chosen: 10 "
                    "messages at 5 Hz lost in a row)")
    hysteresis_s: float = Field(
        default=3.0, ge=0, le=60.0,
        description="the current striker's time to the ball counts this much less (chosen: a "
                    "robot walks ~0.4 m in 3 s)")
    switch_s: float = Field(
        default=1.0, ge=0, le=60.0,
        description="a new role is taken once the rule has given it this long without a break "
                    "(chosen: noisy estimates would otherwise swap roles back and forth)")
    keeper_depth_m: float = Field(
        default=0.3, ge=0, le=2.0,
        description="the goalkeeper stands this far in front of its goal line (chosen: inside "
                    "a 0.6 m goal area)")
    keeper_margin_m: float = Field(
        default=0.15, ge=0, le=1.0,
        description="the goalkeeper stays this far inside the goal posts (chosen)")
    defend_fraction: float = Field(
        default=0.4, gt=0, lt=1, **unit("1"),
        description="a defender stands this fraction of the way from its goal to the ball "
                    "(chosen)")
    # kick-off positions in the own half, facing the opponent goal
    kickoff_striker: _KickoffSpot = Field(
        default=(0.25, 0.0), **unit("m"),
        description="kick-off position of the kicking team's striker: (back from the centre "
                    "line, left) (chosen: just behind the ball)")
    kickoff_receiver: _KickoffSpot = Field(
        default=(0.9, 0.0), **unit("m"),
        description="kick-off position of the receiving team's striker: (back from the "
                    "centre line, left) (chosen: outside the 0.6 m centre circle of the rules)")
    kickoff_defender: _KickoffSpot = Field(
        default=(1.6, 0.5), **unit("m"),
        description="kick-off position of a defender: (back from the centre line, left) "
                    "(chosen: between the striker and the goal)")


@register_behavior("assign_roles")
class AssignRoles(Behavior):
    """Role and target of this robot from the team's knowledge (see the module docstring).

    Activation: always 1. Writes: ``role``, ``target``, ``mode``."""

    Params = AssignRolesParams
    writes: ClassVar[tuple[str, ...]] = ("role", "target", "mode")
    sensor_reads: ClassVar[dict[str, ValueSpec]] = {
        "mates": MATES_SPEC, "game": GAME_SPEC, "sent": SENT_SPEC, "team_ball": TEAM_BALL_SPEC,
        "time_to_ball_s": TIME_SPEC}

    def setup(self) -> None:
        """Once before t = 0: the match facts from the network endpoint, the starting role."""
        net = self.agent.net  # type: ignore[attr-defined]  # the team agent's endpoint
        self.sign, self.half_l, self.goal_half_w = net.attack_sign, net.half_length_m, \
            net.goal_half_width_m
        self.me = net.name
        self.start_role = ROLE_OF[net.start_role]
        self.role = self.start_role
        self._wanted, self._wanted_since = self.role, 0.0
        self._target = self.actuators["target"].copy()
        self.write("role", self.role)

    def activation(self) -> float:
        return 1.0

    def execute(self) -> None:
        """Every team tick: decide the role, then the target pose."""
        s, p = self.sensors, self.params
        ball = s["team_ball"]
        gx = -self.sign * self.half_l  # own goal line
        sent = s["sent"]
        # this robot as its teammates know it (its last message), not as it is now: when the
        # messages are through, every robot compares the same numbers and decides alike
        me = Player(self.me, float(sent[MSG.time_to_ball_s]), self.role,
                    math.hypot(float(sent[MSG.x_m]) - gx, float(sent[MSG.y_m])))
        mates = [Player(f"mate{i}", float(r[MATE.time_to_ball_s]), int(r[MATE.role]),
                        math.hypot(float(r[MATE.x_m]) - gx, float(r[MATE.y_m])))
                 for i, r in enumerate(s["mates"])
                 if r[MATE.age_s] < p.stale_s]
        wanted = decide_role(me, mates, self.start_role, p.hysteresis_s)
        if wanted != self._wanted:
            self._wanted, self._wanted_since = wanted, self.t
        role = wanted if self.t - self._wanted_since >= p.switch_s else self.role
        if role != self.role:
            # the robot named: every robot's team layer has the same agent and behavior names
            self.log("info", f"{self.me} role {role_name(self.role)} -> {role_name(role)}")
            self.role = role
        bx, by = float(ball[TEAM_BALL.x_m]), float(ball[TEAM_BALL.y_m])
        state = int(s["game"][GAME.state])
        if state == READY:
            self._kickoff(role, float(s["game"][GAME.kickoff_sign]) == self.sign, gx)
            return
        if state != PLAYING:
            self.write("role", role)
            self.write("mode", STAND)
            return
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
        self.write("mode", PLAY)

    def _kickoff(self, role: int, kicking: bool, gx: float) -> None:
        """The legal kick-off position of the role, facing the opponent goal."""
        p, t = self.params, self._target
        if role == GOALKEEPER:
            back, y = self.half_l - p.keeper_depth_m, 0.0
        elif role == DEFENDER:
            back, y = p.kickoff_defender
        else:
            back, y = p.kickoff_striker if kicking else p.kickoff_receiver
        t[TARGET.x_m], t[TARGET.y_m] = -self.sign * back, y
        t[TARGET.heading_rad] = 0.0 if self.sign > 0 else math.pi
        self.write("role", role)
        self.write("target", t)
        self.write("mode", POSITION)
