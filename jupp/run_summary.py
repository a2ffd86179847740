"""What ``jupp run`` prints at the end: what happened in the run, not only where things ended.

The summary is built from what the run already produces, so it cannot disagree with the
recording: the ground-truth statistics of ``sim.session`` (tilt, fall time, positions), the
runtime's event log (the same events the recording's text log holds) and a goal watch.

- **Falls and get-ups** are counted from the activation edges of the hierarchy's ``get_up``
  behaviors (found by behavior type, whatever their name): an ``activated`` edge is a fall the
  robot detected, a ``deactivated`` edge a completed get-up. Retries inside one get-up are not
  extra falls. The ground-truth fall time is printed as well, since a hierarchy without a
  ``get_up`` behavior detects nothing.
- **Goals**: no agent logs goals (the ``scenario`` referee only places the ball and pushes), so
  :class:`GoalWatch` checks the ball's ground-truth position against both goal mouths on the
  runtime's instants, at most every ``period_s`` of simulated time (a cheap float comparison;
  the ball crosses the line far slower). A goal is the ball entering a goal (whole ball behind
  the line, between the posts); it is logged as an ``info`` event, so it appears in the
  recording's text log at its time too.
- **Sequences** (framework/sequence.py): one line per sequencing behavior with its status and
  every step it entered, with start and end times and how each ended (the same steps as the
  ``step k/n`` events of the text log and the ``sequence_step`` actuator of the recording).
- **A match** (a ``game_controller`` world agent): the score, every goal with its time and
  scorer and per robot its falls, get-ups, distance walked and time in each role
  (sim/world_match.py); with several robots every per-robot line starts with the robot's name.
- **Role changes** (a robot with a team layer): how many and the latest few, with their times,
  from the team layer's log lines (``jupp_b role striker -> goalkeeper``: they name the robot).
- **World agents** (``world_agents:``, e.g. the referee) have their own runtime and event log:
  one line names them and what they logged (pushes), with their warnings and errors.
- **Warnings and errors** are shown as the last few *distinct* messages with counts: messages
  that differ only in their numbers (``tracking error: knee target +0.94 rad, measured ...``)
  are one kind, so a flood of one fault does not hide another.
"""

from __future__ import annotations

import re
from collections import OrderedDict
from typing import Any

from framework.sequence import Sequence

_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")
# distinct warning/error kinds shown in the summary (chosen: enough for a screen, the rest is in
# the recording's text log)
SHOW_KINDS = 5


class GoalWatch:
    """Runtime observer that turns the ball entering a goal into a ``goal`` event."""

    def __init__(self, session: Any, runtime: Any, period_s: float = 0.05) -> None:
        built = session.sim.built
        self.data = session.sim.world.data
        self.ball = int(built.ball_body_id)
        self.runtime = runtime
        ball = built.world.ball
        if ball is None:  # no ball in this world (``world: {ball: null}``): nothing to watch
            self.ball = -1
        r = float(ball.radius) if ball is not None else 0.0
        half_w = float(built.world.goals.width) / 2
        # (colour, sign of the x axis toward it, x of the goal line + ball radius, y centre)
        self.goals = [(c, 1.0 if p[0] > 0 else -1.0, abs(float(p[0])) + r, float(p[1]), half_w)
                      for c, p in sorted(built.goal_centers.items())]
        self.goals_scored: list[tuple[float, str]] = []
        self._inside: str | None = None
        self._units = max(1, round(period_s * runtime.scheduler.units_per_s))
        self._next = 0

    @property
    def active(self) -> bool:
        return self.ball >= 0 and bool(self.goals)

    def __call__(self, inst: Any) -> None:
        """Observer: every instant, a comparison; every ``period_s`` a look at the ball."""
        if inst.tick < self._next:
            return
        self._next = inst.tick + self._units
        x, y = float(self.data.xpos[self.ball][0]), float(self.data.xpos[self.ball][1])
        inside = None
        for colour, sign, line, yc, half_w in self.goals:
            if sign * x > line and abs(y - yc) < half_w:
                inside = colour
        if inside is not None and inside != self._inside:
            t = inst.tick / self.runtime.scheduler.units_per_s
            self.goals_scored.append((float(t), inside))
            self.runtime.events.add(t, "info", "sim/goal_watch", f"goal: ball in the {inside} goal")
        self._inside = inside


#: role changes shown per robot (the latest; the count says how many there were)
_ROLE_CHANGES_SHOWN = 4


def role_changes(runtime: Any) -> list[tuple[float, str]] | None:
    """(time s, ``striker -> goalkeeper``) of every role change the robot's team layer logged
    (``assign_roles``; its lines name the robot), or None for a robot without one."""
    sources = {f"{name}/{b.name}" for name, v in runtime.views.items() for b in v.behaviors
               if b.type == "assign_roles"}
    if not sources:
        return None
    return [(e.t_s, e.text.split(" role ", 1)[1]) for e in runtime.events
            if e.level == "info" and e.source in sources and " role " in e.text]


def falls_and_getups(runtime: Any) -> tuple[list[float], list[float]]:
    """Times (s) of detected falls and completed get-ups, from behavior edges: a fall is an
    activation of the robot file's ``fall_guard`` (of ``get_up`` in a file without one), a
    get-up a deactivation of ``get_up``."""
    def of(kind: str) -> set[str]:
        return {f"{name}/{b.name}" for name, v in runtime.views.items() for b in v.behaviors
                if b.type == kind}

    getup = of("get_up")
    fall = of("fall_guard") or getup
    falls, ups = [], []
    for e in runtime.events:
        if e.level != "info":
            continue
        if e.source in fall and e.text.startswith("activated"):
            falls.append(e.t_s)
        elif e.source in getup and e.text.startswith("deactivated"):
            ups.append(e.t_s)
    return falls, ups


def problem_kinds(runtime: Any, limit: int = SHOW_KINDS) -> list[tuple[Any, int]]:
    """The last ``limit`` distinct warning/error kinds: (last event of the kind, count)."""
    kinds: OrderedDict[tuple[str, str, str], list[Any]] = OrderedDict()
    for e in runtime.events:
        if e.level not in ("warning", "error"):
            continue
        key = (e.level, e.source, _NUMBER.sub("#", e.text))
        slot = kinds.pop(key, None) or [e, 0]
        slot[0] = e
        slot[1] += 1
        kinds[key] = slot  # re-inserted: the order is by last occurrence
    return [(e, n) for e, n in list(kinds.values())[-limit:]]


def _times(ts: list[float]) -> str:
    return ", ".join(f"{t:.2f}" for t in ts) + " s" if ts else ""


def print_summary(session: Any, wall_s: float, duration_s: float, recorder: Any = None,
                  goals: GoalWatch | None = None, out: Any = None,
                  end_known: bool = True, match: Any = None) -> None:
    """Print the run summary (see the module docstring) to ``out`` (default stdout).

    ``end_known=False`` after a physics divergence: MuJoCo reset the state, so end positions
    would be the model's reset pose, not where the robot was; they are not printed.
    """
    import sys

    from sim.cli import fall_text, summary

    out = out or sys.stdout
    s = summary(session, wall_s, duration_s)
    print(f"simulated {s['sim_s']:.3f} s in {s['wall_s']:.3f} s wall "
          f"({s['realtime_factor']}x real time), seed {session.seed}", file=out)
    for r in s["robots"]:
        fell = fall_text(r)
        where = (f"moved {r['start_xy_m']} -> {r['end_xy_m']} m, yaw {r['end_yaw_deg']:.1f} deg"
                 if end_known else
                 f"started at {r['start_xy_m']} m, end pose lost with the diverged physics")
        print(f"  {r['name']}: {fell} (ground truth); {where}, max trunk tilt "
              f"{r['max_tilt_deg']:.1f} deg", file=out)
    if "ball_xy_m" in s and end_known:
        print(f"  ball at {s['ball_xy_m']} m", file=out)
    if goals is not None and goals.active:
        if goals.goals_scored:
            print("  goals: " + ", ".join(f"{c} goal at {t:.2f} s" for t, c in goals.goals_scored),
                  file=out)
        else:
            print("  goals: none", file=out)
    if match is not None:  # a game controller ran the match (sim/world_match.py)
        for line in match.lines():
            print(f"  {line}", file=out)
    several = len(session.runtimes) > 1
    for rt, backend in zip(session.runtimes, session.controlled, strict=True):
        who = f"{backend.layout.instance}: " if several else ""
        falls, ups = falls_and_getups(rt)
        if falls or ups or any(b.type in ("get_up", "fall_guard") for v in rt.views.values()
                               for b in v.behaviors):
            print(f"  {who}falls detected: {len(falls)}" + (f" ({_times(falls)})" if falls else "")
                  + f"; got up: {len(ups)}" + (f" ({_times(ups)})" if ups else ""), file=out)
        roles = role_changes(rt)
        if roles:
            shown = ", ".join(f"{what} at {t:.2f} s" for t, what in roles[-_ROLE_CHANGES_SHOWN:])
            print(f"  {who}role changes: {len(roles)} "
                  f"({'last: ' if len(roles) > _ROLE_CHANGES_SHOWN else ''}{shown})", file=out)
        for ly in rt.layers:
            for b in ly.behaviors:
                if isinstance(b, Sequence):
                    print(f"  {who}sequence {ly.agent.name}:{b.name}: {b.describe()}", file=out)
        active = [f"{v.agent}:{b.name}" for v in rt.views.values() for b in v.behaviors
                  if b.activation > 0]
        print(f"  {who}active behaviors at the end: {', '.join(active) or 'none'}", file=out)
        n_warn = len(rt.events.of(level="warning"))
        n_err = len(rt.events.of(level="error"))
        print(f"  {who}{n_warn} warnings, {n_err} errors", end="", file=out)
        kinds = problem_kinds(rt)
        if kinds:
            print(" (last distinct ones, with counts):", file=out)
            for e, n in kinds:
                print(f"    {n:>4}x {e.level:<7} [last {e.t_s:.2f} s] {e.source}: {e.text}",
                      file=out)
        else:
            print(file=out)
    wr = session.world_runtime
    if wr is not None:
        infos = [e for e in wr.events if e.level == "info"]
        roots = [f"{n} ({a.kind_name}, {float(1 / a.period_s):.4g} Hz)"
                 for n, a in wr.agents.items() if a.parent is None]
        last = (f" (last: {infos[-1].source}: {infos[-1].text} at {infos[-1].t_s:.2f} s)"
                if infos else "")
        print(f"  world agents: {', '.join(roots)}; {len(infos)} info events{last}", file=out)
        for e, n in problem_kinds(wr):
            print(f"    {n:>4}x {e.level:<7} [last {e.t_s:.2f} s] {e.source}: {e.text}", file=out)
    if recorder is not None:
        print(f"  recorded {recorder.rows_logged()} agent rows at detail '{recorder.detail}'",
              file=out)
