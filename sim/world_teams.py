"""Schema of ``world.teams``: which robots of ``world.robots`` play together, in which colour,
at which goal, and how their team network behaves.

Teams are part of the world, beside its robots, because they say who the robots are to each
other (and to the game controller), not how one robot is controlled: both teams run the same
robot files and the same code, and only this section tells one side from the other::

    world:
      teams:
        red:
          color: [0.8, 0.15, 0.15, 1.0]   # the robots' body colour in 3D (RGBA, 0..1)
          attacks: yellow                 # the goal this team scores in
          robots:
            - {name: jupp, role: striker}  # the role it starts a match in
            - {name: sepp, role: goalkeeper}
          network: {rate: 5 Hz, latency: 100 ms, loss: 10 %}

Roles: ``striker`` (goes for the ball), ``defender`` (supports the striker from behind the ball,
covering its own goal), ``goalkeeper`` (stays in its own goal area). A role is where a robot
starts; a team layer may reassign roles during play.

Network: every robot sends one message per ``1 / rate`` seconds to each teammate; a message
arrives ``latency`` later or, with probability ``loss``, never. Bounds: a rate above 100 Hz is
faster than the robot layer that writes the messages (41.7 Hz), so it would only repeat them; a
latency above 5 s makes every message stale on arrival (a robot walks across the field in 20 s),
and a loss of 100 % is no network at all (write no teammates instead).

What needs the robot list is checked here too, with file and line: a team names only robots of
``world.robots``, a robot plays for one team and appears once in it, two teams never attack the
same goal (one of them would have no goal to attack); and (sim/check.py, which knows the robot
files) a team robot's goal percept scores in the goal its team attacks.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from sim.units import quantity_type

Freq = quantity_type("frequency")
Time = quantity_type("time")
Ratio = quantity_type("ratio")
Color = Annotated[list[Annotated[float, Field(ge=0, le=1)]], Field(min_length=4, max_length=4)]

ROLES = ("striker", "defender", "goalkeeper")
Role = Literal["striker", "defender", "goalkeeper"]
GOALS = ("yellow", "blue")

MAX_NETWORK_HZ = 100.0
MAX_LATENCY_S = 5.0


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class NetworkSpec(_Strict):
    """The team network of one team (see the module docstring for the bounds)."""

    # chosen: 5 messages per second is what a 2005 WLAN link between two robots carried
    # without congestion and is fast enough for a ball that rolls ~1 m/s
    rate: Freq = Field(default=5.0, gt=0, le=MAX_NETWORK_HZ)
    latency: Time = Field(default=0.1, ge=0, le=MAX_LATENCY_S)  # chosen: WLAN with retries
    loss: Ratio = Field(default=0.1, ge=0, lt=1)  # chosen: a busy competition hall


class TeamMember(_Strict):
    name: str
    role: Role = "striker"


class TeamSpec(_Strict):
    color: Color
    attacks: Literal["yellow", "blue"]
    robots: list[TeamMember] = Field(min_length=1)
    network: NetworkSpec = Field(default_factory=NetworkSpec)


def team_problems(teams: dict[str, TeamSpec], robot_names: list[str]
                  ) -> list[tuple[tuple, str, str]]:
    """(key path under ``world``, expected, found) for every inconsistency of the teams with
    each other and with the robots of the world."""
    bad: list[tuple[tuple, str, str]] = []
    team_of: dict[str, str] = {}
    goal_of: dict[str, str] = {}
    listed = ", ".join(robot_names) or "none"
    for tname, team in teams.items():
        seen: dict[str, int] = {}
        for i, m in enumerate(team.robots):
            loc = ("teams", tname, "robots", i, "name")
            if m.name in seen:
                bad.append((loc, f"a robot listed once in team {tname!r} (robots[{seen[m.name]}] "
                            f"is already {m.name!r})", m.name))
                continue
            seen[m.name] = i
            if m.name not in robot_names:
                bad.append((loc, f"a robot of world.robots ({listed})", m.name))
            elif m.name in team_of:
                bad.append((loc, f"a robot of no other team ({m.name!r} plays for team "
                            f"{team_of[m.name]!r})", m.name))
            else:
                team_of[m.name] = tname
        if team.attacks in goal_of:
            other = next(g for g in GOALS if g != team.attacks)
            bad.append((("teams", tname, "attacks"),
                        f"a goal no other team attacks (team {goal_of[team.attacks]!r} attacks "
                        f"{team.attacks}; this team would have no goal: {other}?)",
                        team.attacks))
        else:
            goal_of[team.attacks] = tname
    return bad


def team_of_robot(teams: dict[str, TeamSpec], robot: str) -> tuple[str, TeamSpec] | None:
    """(team name, team) of a robot, or None when it plays for no team."""
    for tname, team in teams.items():
        if any(m.name == robot for m in team.robots):
            return tname, team
    return None


def attack_side_problems(teams: dict[str, TeamSpec], instances: list[Any]
                         ) -> list[tuple[tuple, str, str]]:
    """A team robot whose robot file scores in the other goal: its ``goal_ego`` sensors (the
    soccer layer's ``goal`` percept, behaviors/robot/perception.py, param ``attacks``) must
    name the goal its team attacks. ``instances``: sim.check's robot instances (with the
    composition each robot's agents come from)."""
    team_of = {m.name: (tname, t) for tname, t in teams.items() for m in t.robots}
    bad = []
    for inst in instances:
        got = team_of.get(inst.inst.name)
        if got is None:
            continue
        tname, team = got
        stack = list(inst.source.agents.values())
        while stack:
            decl = stack.pop()
            stack.extend(decl.children.values())
            for sname, s in decl.sensors.items():
                if s.function == "goal_ego":
                    side = (s.params or {}).get("attacks", "yellow")
                    if side != team.attacks:
                        bad.append((("teams", tname, "attacks"),
                                    f"the goal robot {inst.inst.name!r} scores in (its sensor "
                                    f"{sname!r} has attacks: {side}, {inst.source.path})",
                                    team.attacks))
    return bad


def team_colours(teams: dict[str, TeamSpec]) -> dict[str, tuple[int, int, int]]:
    """Each team robot's team colour as 0-255 RGB (the recording's ``core_rgb``: the robot's
    core body parts wear it, so the 3D view shows who plays for whom)."""
    return {m.name: tuple(round(c * 255) for c in team.color[:3])  # type: ignore[misc]
            for team in teams.values() for m in team.robots}
