"""The Rerun recording of a whole session: every controlled robot, the world, the world agents.

``record_session(session, rec, detail=...)`` makes one ``framework.recording.Recorder`` per
robot's runtime on the one stream, as ``jupp run --rrd`` records (and ``jupp bench match
--speed`` measures): a single robot keeps the paths every single-robot tool knows
(``agents/<root>/...``); several robots (a match) each get their own name as a path level
(``agents/<robot>/...``, ``hierarchy/<robot>``, ``log/<robot>``, ``cost/<robot>``: the robots
of a match have the same agent names, so without it they would write one entity) and the
blueprint opens on a team view with a tab per robot (``team_blueprint``). The first recorder
drives the 3D world (``sim.rerun_world``), whose robots wear their team's colour
(``world.teams``); the world agents (a game controller) log under ``world/agents`` with their
events in the shared ``log``.

``SessionRecording.attach()`` after the stream's sinks are opened with its ``blueprint``;
``detach()`` flushes everything.
"""

from __future__ import annotations

from typing import Any

import rerun as rr
import rerun.blueprint as rrb

from framework.recording import Recorder
from framework.recording.blueprint import team_blueprint
from sim.rerun_world import MujocoWorldLog
from sim.rerun_world_agents import WORLD_AGENTS, WorldAgentsLog
from sim.world_teams import team_colours


class SessionRecording:
    """The recorders of every robot of a session and the world agents' log, driven as one."""

    def __init__(self, session: Any, rec: rr.RecordingStream, *, detail: str = "default",
                 live: bool = False) -> None:
        self.session = session
        ws = session.sim.composition.section("world")
        world = MujocoWorldLog(session.sim.world.model, session.sim.world.data,
                               core_rgb=team_colours(ws.teams) if ws is not None else None)
        several = len(session.runtimes) > 1
        self.recorders: list[Recorder] = []
        for i, (rt, b) in enumerate(zip(session.runtimes, session.controlled, strict=True)):
            name = str(b.layout.instance) if several else None
            # the first recorder samples the 3D world; the others only their hierarchy
            self.recorders.append(Recorder(
                rt, rec, detail=detail, world=world if i == 0 else None, live=live, robot=name,
                focus=world.follow_paths.get(name) if name is not None else None))
        self.world_log = (WorldAgentsLog(session.world_runtime, rec)
                          if session.world_runtime is not None else None)
        self.detail = self.recorders[0].detail
        self.blueprint: rrb.Blueprint = self.final_blueprint(ranges=False)

    def final_blueprint(self, *, ranges: bool = True) -> rrb.Blueprint:
        """The session's blueprint; ``ranges``: with every plot's y range from the data
        recorded so far (``Recorder.ranges``), as ``jupp run`` sends it again at the end."""
        if len(self.recorders) == 1:
            r = self.recorders[0]
            return r.final_blueprint() if ranges else r.blueprint
        shared = [] if self.world_log is None else [
            (p, p.removeprefix(f"{WORLD_AGENTS}/"), n) for p, n in self.world_log.entity_widths()
            if p.endswith("/sensors")]
        data: dict[str, tuple[float, float]] | None = None
        if ranges:
            data = {}
            for r in self.recorders:
                data.update(r.ranges())
        return team_blueprint([(r.agents, r.focus) for r in self.recorders], shared, data)

    def attach(self) -> SessionRecording:
        for r in self.recorders:
            r.attach()
        if self.world_log is not None:
            self.world_log.attach()
            # game events (goals, ball out, states) in the shared log, beside every robot's
            self.session.world_runtime.events.subscribe(self.recorders[0].on_world_event)
        return self

    def detach(self) -> None:
        """Stop observing and send everything buffered."""
        if self.world_log is not None:
            self.world_log.detach()
        for r in self.recorders:
            r.detach()

    def rows_logged(self) -> int:
        return sum(r.rows_logged() for r in self.recorders)

    def log_text(self, t_s: float, level: str, source: str, text: str,
                 robot: str | None = None) -> None:
        """A line in ``robot``'s log (the first robot's if it has no recorder)."""
        r = next((r for r in self.recorders if r.robot == robot), self.recorders[0])
        r.log_text(t_s, level, source, text)
