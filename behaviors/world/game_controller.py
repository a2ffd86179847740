"""``game_controller``: the referee and the game controller of a match, a world-level agent.

As in the RoboCup Humanoid League, the match is run from outside the robots: this agent
(declared under ``world_agents:``, it is in no robot's tree) watches the field, decides the
game state and broadcasts it (:class:`sim.team_network.GameChannel`); every team robot's team
layer receives it as its abstract sensor ``game`` (behaviors/team/layer.py). The rules it
applies, with their sources, are in docs/rules.md; in short:

- states ``initial`` -> ``ready`` (robots walk to their kick-off positions, ``ready_s``) ->
  ``set`` (robots stand, ``set_s``) -> ``playing`` -> ... -> ``finished``;
- until kick-off (``ready``, ``set``) the ball stays on the centre spot: moved more than
  ``hold_m``, it is put back;
- a goal (the ball wholly behind the goal line, between the posts, under the crossbar) counts
  for the team that attacks that goal; the conceding team kicks off: ``ready`` again, the ball
  on the centre spot;
- a ball out of the field (wholly over a side or goal line) is placed back ``inside_m`` inside
  the line where it left, moved ``out_back_m`` toward the goal of the team that last touched it,
  and play goes on;
- two halves of ``half_s`` each (the clock runs from the first ready to the end of the half);
  the first team of ``world.teams`` kicks off the first half, the other the second; teams keep
  their goals (chosen: a simulated field has no side to prefer);
- the last touch: the robot whose pelvis was nearest the ball within ``touch_m`` at the latest
  tick (a referee's eye; it names the scorer); an own goal last touched by the defending team's
  robot nearest its own goal counts as the goalkeeper's.

Params: ``half_s``, ``ready_s``, ``set_s``, ``initial_s``, ``inside_m``, ``out_back_m``,
``touch_m``, ``hold_m`` (see :class:`GameControllerParams`). Sensors: ``state``, ``score``
(goals in the yellow goal, in the blue goal), ``half``, ``remaining_s``; every goal, ball out and
state change is logged (``goal yellow by jupp (red) for red, 1:0``), and
:attr:`GameController.goals` keeps the goals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import Field

from framework import Agent, AgentParams, Fields, Sensor, register_agent_kind

INITIAL, READY, SET, PLAYING, FINISHED = range(5)
STATE_NAMES = ("initial", "ready", "set", "playing", "finished")

#: the broadcast: the state, the goal of the team that kicks off (+1 yellow, -1 blue, 0 none),
#: the goals scored in the yellow and in the blue goal, the half (1 or 2) and the seconds left in it
GAME = Fields(state="1", kickoff_sign="1", score_yellow="1", score_blue="1", half="1",
              remaining_s="s")


@dataclass
class Goal:
    """One goal as the run summary reports it."""

    t_s: float
    half: int
    goal: str  # the goal the ball went into: yellow or blue
    team: str  # the team credited (the one attacking that goal)
    scorer: str | None  # the last robot that touched the ball (None: nobody near)
    scorer_team: str | None
    own_goal: bool
    # an own goal whose last touch was the defending team's robot nearest its goal (its keeper)
    keeper_own_goal: bool


class GameControllerParams(AgentParams):
    half_s: float = Field(
        default=600.0, gt=0, le=86_400.0,
        description="length of each of the two halves (rules 2009: two halves of 10 minutes)")
    ready_s: float = Field(
        default=30.0, gt=0, le=600.0,
        description="time in ready for the robots to walk to their kick-off positions (chosen: "
                    "the rules give 45 s; robots here are slower)")
    set_s: float = Field(
        default=2.0, ge=0, le=60.0,
        description="time in set before play starts (chosen: long enough for every robot to "
                    "stop)")
    initial_s: float = Field(
        default=1.0, ge=0, le=60.0,
        description="time in initial before the first ready (chosen)")
    inside_m: float = Field(
        default=0.2, ge=0, le=2.0,
        description="a ball out is placed this far inside the line it crossed (chosen: a "
                    "ball's width or so)")
    out_back_m: float = Field(
        default=1.0, ge=0, le=10.0,
        description="a ball out is moved this far toward the goal of the team that last "
                    "touched it (rules 2009, as recalled: 1 m penalty)")
    touch_m: float = Field(
        default=0.25, gt=0, le=2.0,
        description="a robot whose pelvis is this near the ball touches it (chosen: a kick "
                    "reaches this far)")
    hold_m: float = Field(
        default=0.05, gt=0, le=1.0,
        description="before kick-off a ball pushed this far from the centre spot is put back "
                    "(chosen)")


@register_agent_kind("game_controller")
class GameController(Agent):
    """Runs the match and broadcasts its state (see the module docstring)."""

    Params = GameControllerParams
    world_level: ClassVar[bool] = True
    requires_capabilities: ClassVar[tuple] = ("world", "game_controller")
    sensors_spec: ClassVar[dict] = {
        "state": Sensor(dtype="int", doc="0 initial, 1 ready, 2 set, 3 playing, 4 finished"),
        "score": Sensor(shape=(2,), doc="goals in the yellow goal, in the blue goal"),
        "half": Sensor(dtype="int", initial=1, doc="the half being played"),
        "remaining_s": Sensor(unit="s", doc="time left in the half"),
    }

    def setup(self) -> None:
        """Once before t = 0: the teams, the field and the first state."""
        b = self.backend
        ws = b.world.built.world  # type: ignore[attr-defined]  # capability "world"
        self.L, self.W = ws.field.length / 2, ws.field.width / 2
        self.goal_w, self.goal_h = ws.goals.width / 2, ws.goals.height
        if ws.ball is None:  # setup() raising is a ConfigError at this agent's line
            raise ValueError("a game controller needs a ball: world.ball")
        self.r = ws.ball.radius
        self.names = list(b.robot_names)  # type: ignore[attr-defined]
        self.team_of: dict[str, str] = {}
        self.keeper_start: dict[str, str] = {}
        self.attacker_of: dict[str, str] = {}  # goal colour -> the team that attacks it
        for tname, team in ws.teams.items():
            self.attacker_of[team.attacks] = tname
            for m in team.robots:
                self.team_of[m.name] = tname
        self.teams = list(ws.teams)
        self.goals: list[Goal] = []
        self._score = {"yellow": 0, "blue": 0}
        self._msg = np.zeros(len(GAME))
        self._last_touch: str | None = None
        self.half = 1
        self._half_start = self.params.initial_s
        self._enter(INITIAL, 0.0)
        self._kickoff_team = self.teams[0] if self.teams else None
        b.game.reset()  # type: ignore[attr-defined]

    # ------------------------------------------------------------------ tick
    def sense(self) -> None:
        p, t = self.params, self.t
        if self.state == INITIAL and t >= p.initial_s:
            self._restart(t, "kick-off")
        elif self.state == READY and t - self._since >= p.ready_s:
            self._enter(SET, t)
        elif self.state == SET and t - self._since >= p.set_s:
            self._enter(PLAYING, t)
        elif self.state == PLAYING:
            self._watch_ball(t)
        if self.state in (READY, SET):
            self._hold_ball()
        if self.state in (READY, SET, PLAYING) and t - self._half_start >= p.half_s:
            if self.half == 1:
                self.half = 2
                self._half_start = t
                self._kickoff_team = self.teams[1] if len(self.teams) > 1 else self._kickoff_team
                self.log("info", "half time")
                self._restart(t, "second half")
            else:
                self._enter(FINISHED, t)
                s = self._score
                self.log("info", f"full time {s['yellow']}:{s['blue']} (yellow goal : blue goal)")
        self._broadcast(t)

    # ------------------------------------------------------------------ rules
    def _watch_ball(self, t: float) -> None:
        b = self.backend
        x, y, z = (float(v) for v in b.ball_xyz())  # type: ignore[attr-defined]
        near, best = None, self.params.touch_m
        for i, name in enumerate(self.names):
            d = float(np.hypot(*(b.robot_xy(i) - (x, y))))  # type: ignore[attr-defined]
            if d < best:
                near, best = name, d
        if near is not None:
            self._last_touch = near
        r = self.r
        if abs(x) > self.L + r:
            if abs(y) < self.goal_w and z < self.goal_h:
                self._goal("yellow" if x > 0 else "blue", t)
                return
            self._ball_out(x, y, t)
        elif abs(y) > self.W + r:
            self._ball_out(x, y, t)

    def _hold_ball(self) -> None:
        """Until kick-off the ball stays on the centre spot (a robot that plays it in ready or
        set, as one without a team layer does, has it put back)."""
        x, y, _ = self.backend.ball_xyz()  # type: ignore[attr-defined]
        if x * x + y * y > self.params.hold_m ** 2:
            self.backend.world.set_ball(np.zeros(2))  # type: ignore[attr-defined]

    def _goal(self, colour: str, t: float) -> None:
        self._score[colour] += 1
        team = self.attacker_of.get(colour, colour)
        who = self._last_touch
        wteam = self.team_of.get(who) if who is not None else None
        own = wteam is not None and wteam != team
        keeper = own and who == self._nearest_to_own_goal(wteam, colour)
        self.goals.append(Goal(t, self.half, colour, team, who, wteam, own, keeper))
        s = self._score
        by = f" by {who} ({wteam})" if who else ""
        self.log("info", f"goal {colour}{by}{' (own goal)' if own else ''} for {team}, "
                 f"{s['yellow']}:{s['blue']}")
        defending = next((tm for tm in self.teams if tm != team), None)
        self._kickoff_team = defending or self._kickoff_team
        self._restart(t, "goal")

    def _nearest_to_own_goal(self, team: str | None, goal: str) -> str | None:
        """The robot of ``team`` nearest to the ``goal`` it defends: its goalkeeper, as a
        referee tells one (by where it plays, not by asking the robots)."""
        gx = self.L if goal == "yellow" else -self.L
        mine = [(float(np.hypot(*(self.backend.robot_xy(i) - (gx, 0.0)))), n)  # type: ignore
                for i, n in enumerate(self.names) if self.team_of.get(n) == team]
        return min(mine)[1] if mine else None

    def _ball_out(self, x: float, y: float, t: float) -> None:
        p = self.params
        nx = max(-self.L + p.inside_m, min(self.L - p.inside_m, x))
        ny = max(-self.W + p.inside_m, min(self.W - p.inside_m, y))
        who = self._last_touch
        team = self.team_of.get(who) if who is not None else None
        # toward the goal of the team that touched it last: the goal it defends
        attacks = next((g for g, tm in self.attacker_of.items() if tm == team), None)
        if attacks is not None:
            back = -1.0 if attacks == "yellow" else 1.0
            nx = max(-self.L + p.inside_m, min(self.L - p.inside_m, nx + back * p.out_back_m))
        self.backend.world.set_ball(np.array([nx, ny]))  # type: ignore[attr-defined]
        by = f", last touched by {who}" if who else ""
        self.log("info", f"ball out at ({x:.2f}, {y:.2f}) m{by}, placed at ({nx:.2f}, {ny:.2f})")

    def _restart(self, t: float, why: str) -> None:
        self.backend.world.set_ball(np.zeros(2))  # type: ignore[attr-defined]
        self._last_touch = None
        self._enter(READY, t)
        self.log("info", f"ready ({why}), kick-off {self._kickoff_team}")

    def _enter(self, state: int, t: float) -> None:
        self.state, self._since = state, t
        self.sensors["state"] = state
        if state != INITIAL:
            self.log("info", f"state {STATE_NAMES[state]}")

    def _broadcast(self, t: float) -> None:
        m = self._msg
        m[GAME.state] = self.state
        ko = self._kickoff_team
        attacks = next((g for g, tm in self.attacker_of.items() if tm == ko), None)
        m[GAME.kickoff_sign] = 0.0 if attacks is None else (1.0 if attacks == "yellow" else -1.0)
        m[GAME.score_yellow], m[GAME.score_blue] = self._score["yellow"], self._score["blue"]
        m[GAME.half] = self.half
        left = max(0.0, self.params.half_s - max(0.0, t - self._half_start))
        m[GAME.remaining_s] = left if math.isfinite(left) else 0.0
        self.sensors["score"][:] = (self._score["yellow"], self._score["blue"])
        self.sensors["half"] = self.half
        self.sensors["remaining_s"] = m[GAME.remaining_s]
        self.backend.game.publish(t, m)  # type: ignore[attr-defined]
