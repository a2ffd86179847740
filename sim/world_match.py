"""What a match was, per robot and per team: :class:`MatchWatch`, an observer of the world runtime.

The game controller (behaviors/world/game_controller.py) keeps the score and every goal with its
time and scorer; the robots' own runtimes know their falls and get-ups (``get_up`` edges,
jupp/run_summary.py ``falls_and_getups``) and their team layer's role. What neither knows is
observed here, on ground truth, at the world runtime's instants (the game controller's rate):
the distance each robot walked (its pelvis path on the carpet, steps under ``jitter_m`` ignored
so that swaying in place is not walking) and the time it spent in each role. ``jupp run`` prints
:meth:`MatchWatch.lines` in its summary and ``jupp bench match`` takes :meth:`MatchWatch.report`.
"""

from __future__ import annotations

import math
from typing import Any

ROLE_NAMES = ("striker", "defender", "goalkeeper")


class MatchWatch:
    """Per-robot distance and role time of a session with a game controller."""

    def __init__(self, session: Any, jitter_m: float = 0.01) -> None:
        self.session = session
        wr = session.world_runtime
        self.gc = next((a for a in wr.agents.values() if a.kind_name == "game_controller"), None) \
            if wr is not None else None
        self.names = [b.layout.instance for b in session.sim.backends]
        self.backends = session.sim.backends
        # each robot's team agent (None: a robot without a team layer)
        by_backend = {id(b): rt for rt, b in zip(session.runtimes, session.controlled,
                                                  strict=True)}
        self.runtimes = [by_backend.get(id(b)) for b in self.backends]
        self.teams = [next((a for a in rt.agents.values() if a.kind_name == "team"), None)
                      if rt is not None else None for rt in self.runtimes]
        ws = session.sim.built.world
        self.team_of = {m.name: t for t, team in ws.teams.items() for m in team.robots}
        self.jitter_m = jitter_m
        self.distance_m = [0.0] * len(self.backends)
        self.role_s = [[0.0] * len(ROLE_NAMES) for _ in self.backends]
        self._last_xy = [tuple(b.frame.truth["base_pos"][:2]) for b in self.backends]
        self._last_t = session.sim.world.time_s
        if wr is not None:
            wr.add_observer(self)

    @property
    def active(self) -> bool:
        return self.gc is not None

    def __call__(self, inst: Any) -> None:
        """Observer of the world runtime: every instant, the robots' paths and roles."""
        t = inst.t_s
        dt, self._last_t = t - self._last_t, t
        for i, b in enumerate(self.backends):
            x, y = b.frame.truth["base_pos"][:2]
            lx, ly = self._last_xy[i]
            d = math.hypot(float(x) - lx, float(y) - ly)
            if d >= self.jitter_m:
                self.distance_m[i] += d
                self._last_xy[i] = (float(x), float(y))
            team = self.teams[i]
            if team is not None:
                r = int(team.actuators["role"])
                if 0 <= r < len(ROLE_NAMES):
                    self.role_s[i][r] += dt

    def report(self) -> dict[str, Any]:
        """Score, goals and per-robot figures as JSON-able values."""
        from jupp.run_summary import falls_and_getups

        gc = self.gc
        goals = [dict(t_s=round(g.t_s, 2), half=g.half, goal=g.goal, team=g.team,
                      scorer=g.scorer, scorer_team=g.scorer_team, own_goal=g.own_goal,
                      keeper_own_goal=g.keeper_own_goal) for g in (gc.goals if gc else [])]
        score: dict[str, int] = {t: 0 for t in dict.fromkeys(self.team_of.values())}
        for g in goals:
            score[g["team"]] = score.get(g["team"], 0) + 1
        robots = []
        for i, name in enumerate(self.names):
            rt = self.runtimes[i]
            falls, ups = falls_and_getups(rt) if rt is not None else ([], [])
            robots.append(dict(
                name=name, team=self.team_of.get(name), falls=len(falls), getups=len(ups),
                distance_m=round(self.distance_m[i], 2),
                role_s={r: round(self.role_s[i][k], 1) for k, r in enumerate(ROLE_NAMES)}
                if self.teams[i] is not None else None))
        return dict(score=score, goals=goals, robots=robots)

    def lines(self) -> list[str]:
        """The summary's match section."""
        rep = self.report()
        out = ["match: " + ", ".join(f"{t} {n}" for t, n in rep["score"].items())]
        for g in rep["goals"]:
            by = f" by {g['scorer']} ({g['scorer_team']})" if g["scorer"] else ""
            own = " own goal" if g["own_goal"] else ""
            out.append(f"  goal {g['t_s']:.1f} s (half {g['half']}): {g['goal']} goal{by}{own}"
                       f", for {g['team']}")
        for r in rep["robots"]:
            roles = (", " + ", ".join(f"{k} {v:.0f} s" for k, v in r["role_s"].items() if v)
                     if r["role_s"] else ", no team layer")
            out.append(f"  {r['name']} ({r['team'] or 'no team'}): falls {r['falls']}, got up "
                       f"{r['getups']}, walked {r['distance_m']:.1f} m{roles}")
        return out
