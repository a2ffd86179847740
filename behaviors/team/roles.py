"""Dynamic role assignment: behavior ``assign_roles`` of the team layer.

Every robot decides its own role from what it knows (its own time to the ball and its
teammates' last messages); no robot commands another. The rule, applied by each robot alike:

1. A teammate counts when its message is younger than ``stale_s`` (a fallen one too: its time
   to the ball includes getting up, and as a guard it is where it lies).
2. Striker: the robot (this one or a counting teammate) with the least cost, where the cost
   is the time to walk to the ball plus ``age_cost`` per second of the ball estimate's age (an
   old ball is searched for first), and the current striker's counts ``hysteresis_s`` less (a
   robot keeps attacking unless the other is clearly closer). Each robot compares what the
   team knows: its own numbers from its last message (sensor ``sent``), the teammates' from
   theirs, every estimate aged to the present instant (its age at sending plus the message's
   age), and equal costs go to the lower robot number. So two robots that have each other's
   last message decide alike, however differently old those messages are. With a late or lost
   message two robots may both think they are the striker (or both guard) for a moment, until
   the next message arrives.
3. The others guard the goal: the one nearest to its own goal (ties: the lower number) is
   the goalkeeper, the rest are defenders. A goalkeeper's ball cost counts ``keeper_leave_s``
   more per metre the ball lies outside its goal area (``area_depth_m`` deep), so the keeper
   takes over as striker only for balls near its goal, and a striker far up the field does
   not give up its place to send the keeper out of its goal.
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

import numpy as np
from pydantic import Field

from behaviors.team.layer import (
    DEFENDER,
    GAME_SPEC,
    GOALKEEPER,
    MATE,
    MATES_SPEC,
    MSG,
    NEVER_S,
    PLAY,
    POSITION,
    SENT_AGE_SPEC,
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
from framework import Behavior, BehaviorParams, Fields, ValueSpec, register_behavior
from framework.params import unit

# (m back from the centre line, m left): in the own half, within a 6 m x 4 m field's half
_KickoffSpot = tuple[Annotated[float, Field(ge=0, le=10.0)], Annotated[float, Field(ge=-10.0,
                                                                                   le=10.0)]]
ROLE_OF = {"striker": STRIKER, "defender": DEFENDER, "goalkeeper": GOALKEEPER}


@dataclass(frozen=True)
class Player:
    """What a robot knows about one player (itself or a teammate) for the role rule."""

    number: int  # its place in its team (world.teams): the tie-break every robot applies alike
    cost_s: float  # its time to the ball with the estimate's age cost, aged to one instant
    role: int  # the role it plays (as its last message said)
    goal_distance_m: float


def decide_role(me: Player, mates: list[Player], start_role: int, hysteresis_s: float) -> int:
    """The role rule of the module docstring (``mates``: the counting teammates only)."""
    if not mates:
        return start_role
    players = [me, *mates]

    def cost(p: Player) -> tuple[float, int]:
        bonus = hysteresis_s if p.role == STRIKER else 0.0
        return (p.cost_s - bonus, p.number)

    striker = min(players, key=cost)
    if striker is me:
        return STRIKER
    guards = sorted((p for p in players if p is not striker),
                    key=lambda p: (p.goal_distance_m, p.number))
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
    age_cost: float = Field(
        default=0.5, ge=0, le=10.0, **unit("1"),
        description="seconds of cost per second of the ball estimate's age (chosen: an old "
                    "ball is searched for first)")
    max_age_s: float = Field(
        default=60.0, gt=0, le=NEVER_S,
        description="the age cost stops growing at this age (chosen: a ball unseen for a "
                    "minute is as lost as one never seen)")
    keeper_leave_s: float = Field(
        default=4.0, ge=0, le=1000.0, **unit("s/m"),
        description="a goalkeeper's cost grows this much per metre the ball lies outside its "
                    "goal area (chosen: a ball 1 m out is left to the striker unless the "
                    "striker needs ~4 s more, ~0.5 m of walking)")
    area_depth_m: float = Field(
        default=0.6, ge=0, le=3.0,
        description="depth of the goal area the goalkeeper guards, from the goal line "
                    "(rules 2009: the KidSize goal area is 0.6 m deep, as recalled)")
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
        "mates": MATES_SPEC, "game": GAME_SPEC, "sent": SENT_SPEC, "sent_age_s": SENT_AGE_SPEC,
        "team_ball": TEAM_BALL_SPEC, "time_to_ball_s": TIME_SPEC}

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
        # this robot as its teammates know it (its last message), not as it is now: when the
        # messages are through, every robot compares the same numbers and decides alike
        me = self._player(s["sent"], float(s["sent_age_s"]), MSG, gx)
        mates = [self._player(r, float(r[MATE.age_s]), MATE, gx) for r in s["mates"]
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

    def _player(self, msg: np.ndarray, msg_age_s: float, f: Fields, gx: float) -> Player:
        """A message (``f``: its layout, MSG or MATE) as the role rule weighs it now: the
        estimate aged by the message's age, and a goalkeeper's cost for leaving its area."""
        p = self.params
        age = min(float(msg[f.estimate_age_s]) + msg_age_s, p.max_age_s)
        cost = float(msg[f.time_to_ball_s]) + p.age_cost * age
        role = int(msg[f.role])
        if role == GOALKEEPER:  # the ball as the keeper sent it: every robot weighs it alike
            out = self.sign * (float(msg[f.ball_x_m]) - gx) - p.area_depth_m
            cost += p.keeper_leave_s * max(out, 0.0)
        return Player(int(msg[f.number]), cost, role,
                      math.hypot(float(msg[f.x_m]) - gx, float(msg[f.y_m])))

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
