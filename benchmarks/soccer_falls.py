"""Why the robot falls: a ground-truth watch over a soccer trial, one record per fall.

:class:`FallWatch` samples one session every ``sample_s`` (the robot layer's rate halved) and
keeps the last ``HISTORY_S`` of samples: the robot layer's active behaviors with their
activations, its ``walk`` command, the trunk's roll and pitch (ground truth) and their rates,
and whether the ball touches the robot. A fall is the ``get_up`` skill's activation edge
(the robot layer's own fall detector, so a failed get-up attempt that retries is not a new
fall). On a fall the ``WINDOW_S`` before its onset (the trunk last within ``ONSET_DEG`` of
upright) becomes one record (:func:`FallWatch.falls`) with a
cause, the first of these that holds in the window (the order says what is most specific):

* ``get-up``: ``get_up`` was active (the robot fell again while or right after getting up),
* ``kick``: ``kick`` was active (preparing, kicking or settling),
* ``ball``: the ball touched the robot (a contact, or a jump of the ball's velocity while it
  lay within reach),
* ``hand-over``: the dominant walking skill changed,
* ``command``: the walking command changed by more than a quarter of the skills' envelope
  in some component (steps, reversals),
* ``walk``: none of these (walking alone).

It also counts activation edges per behavior (``flicker``: how often each skill switched on),
which is how activation flicker shows. Only benchmarks and tests use this; controllers never
read ground truth.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np

#: s of history a fall record looks back on, before the fall's onset
WINDOW_S = 1.0
#: s of history kept: the window plus the time from the onset to the detection
HISTORY_S = 3.0
#: deg: the trunk counts as upright (the fall has not begun) within this tilt
ONSET_DEG = 12.0
#: s between samples: every second robot tick (robots/jupp.yaml: 24 ms)
SAMPLE_S = 0.048
#: what counts as a command change (forward m/s, left m/s, ccw rad/s): a quarter of the
#: skills' default envelope (behaviors/robot/soccer.py WalkParams)
COMMAND_STEP = (0.035, 0.01, 0.1)
#: m/s: a jump of the ball's velocity between two samples larger than rolling friction makes
BALL_JUMP_MPS = 0.08
#: m: the ball lies within the robot's reach (centre to the pelvis, horizontally)
REACH_M = 0.3
#: the causes in the order they are tested
CAUSES = ("get-up", "kick", "ball", "hand-over", "command", "walk")
#: behaviors that are not walking skills (their activation says nothing about hand-overs)
_NOT_SKILLS = {"get_up", "kick", "attitude_monitor", "fall_guard"}


class FallWatch:
    """Watches one robot of a session; call :meth:`sample` every ``SAMPLE_S`` of simulated time."""

    def __init__(self, session: Any, robot: int = 0):
        self.s = session
        self.rt = session.runtimes[robot]
        self.b = session.controlled[robot]
        # the robot agent: the one that owns the walking command
        agent = next(a for a in self.rt.agents.values() if "walk" in a.actuators)
        self.behaviors = list(agent.layer.behaviors)
        self.walk = agent.actuators["walk"]
        built = session.sim.world.built
        self.model, self.data = session.sim.world.model, session.sim.world.data
        self.ball_body = built.ball_body_id
        # the robot's bodies: everything but the world body and the ball
        bodies = np.ones(self.model.nbody, dtype=bool)
        bodies[0] = False
        if self.ball_body >= 0:
            bodies[self.ball_body] = False
        self._robot_body = bodies
        self.samples: deque = deque(maxlen=round(HISTORY_S / SAMPLE_S) + 1)
        self.records: list[dict] = []
        self.edges: dict[str, int] = {}
        self._pending: list[float] = []
        self._kick_note: tuple[float, str] = (-math.inf, "")
        self._prev: tuple[float, np.ndarray, np.ndarray] | None = None
        self.rt.events.subscribe(self._event)

    def _event(self, ev: Any) -> None:
        if ev.source.endswith("/kick") and ev.text.startswith("kick"):
            self._kick_note = (ev.t_s, ev.text)
        if ev.text.startswith("activated"):
            name = ev.source.rsplit("/", 1)[-1]
            self.edges[name] = self.edges.get(name, 0) + 1
            if name == "get_up":
                self._pending.append(ev.t_s)

    def _contact(self) -> bool:
        d = self.data
        n = d.ncon
        if n == 0 or self.ball_body < 0:
            return False
        g = d.contact.geom[:n]
        bid = self.model.geom_bodyid[g]
        ball = (bid == self.ball_body)
        return bool(np.any((ball[:, 0] & self._robot_body[bid[:, 1]])
                           | (ball[:, 1] & self._robot_body[bid[:, 0]])))

    def sample(self) -> None:
        """One sample of the current instant; turns pending falls into records."""
        tr = self.b.frame.truth
        t = float(self.s.sim.world.time_s)
        rpy = np.array(tr["base_rpy"][:2])
        ball_v = np.array(tr["ball_vel"][:2]) if self.ball_body >= 0 else np.zeros(2)
        ball_d = (float(np.hypot(*(tr["ball_pos"][:2] - tr["base_pos"][:2])))
                  if self.ball_body >= 0 else math.inf)
        rate = np.zeros(2)
        jump = False
        if self._prev is not None:
            t0, rpy0, v0 = self._prev
            if t > t0:
                rate = (rpy - rpy0) / (t - t0)
            jump = bool(np.hypot(*(ball_v - v0)) > BALL_JUMP_MPS and ball_d < REACH_M)
        self._prev = (t, rpy, ball_v)
        act = {bh.name: bh.a for bh in self.behaviors if bh.a > 0.0}
        self.samples.append((t, act, np.array(self.walk, dtype=float), rpy, rate,
                             self._contact() or jump, ball_d))
        while self._pending:
            self.records.append(self._record(self._pending.pop(0)))

    def _record(self, t_fall: float) -> dict:
        hist = [s for s in self.samples if s[0] <= t_fall + 1e-9] or list(self.samples)[-1:]
        # the fall's onset: the last sample before the detection with the trunk within
        # ONSET_DEG of upright (the detector fires only once the tilt has been large for a
        # while); the window is the second before it, what the robot was doing when it tipped
        onset = hist[0][0]
        for s in reversed(hist):
            if max(abs(s[3][0]), abs(s[3][1])) < math.radians(ONSET_DEG):
                onset = s[0]
                break
        win = [s for s in hist if onset - WINDOW_S <= s[0] <= onset] or hist[:1]
        names: dict[str, float] = {}
        dominant = []
        for _, act, *_ in win:
            for k, a in act.items():
                names[k] = max(names.get(k, 0.0), a)
            skills = {k: a for k, a in act.items() if k not in _NOT_SKILLS}
            if skills:
                dominant.append(max(skills, key=skills.get))
        cmds = np.array([s[2] for s in win])
        change = cmds.max(axis=0) - cmds.min(axis=0)
        att = np.max(np.abs([s[3] for s in win]), axis=0)
        rate = np.max(np.abs([s[4] for s in win]), axis=0)
        contact = any(s[5] for s in win)
        handover = len(set(dominant)) > 1
        command = bool(np.any(change > np.array(COMMAND_STEP)))
        flags = {"get-up": "get_up" in {k for s in win[:-1] for k in s[1]},
                 "kick": "kick" in names, "ball": contact, "hand-over": handover,
                 "command": command, "walk": True}
        cause = next(c for c in CAUSES if flags[c])
        return {
            "t_s": round(t_fall, 2),
            "onset_s": round(onset, 2),
            "cause": cause,
            "active": {k: round(a, 2) for k, a in sorted(names.items(), key=lambda kv: -kv[1])
                       if k != "get_up" or flags["get-up"]},
            "skills": list(dict.fromkeys(dominant)),
            "walk": [round(float(x), 3) for x in win[0][2]],
            "walk_change": [round(float(x), 3) for x in change],
            "ball_contact": contact,
            "ball_m": round(min(s[6] for s in win), 2),
            "kick": flags["kick"],
            # the kick skill's last note (where the ball lay, or why it gave up) if recent
            "kick_note": (self._kick_note[1]
                          if onset - self._kick_note[0] < 2 * WINDOW_S + 3.0 else ""),
            "get_up": flags["get-up"],
            "attitude_deg": [round(math.degrees(float(x)), 1) for x in att],
            "rate_dps": [round(math.degrees(float(x)), 0) for x in rate],
        }

    def falls(self) -> list[dict]:
        """The fall records so far (call :meth:`sample` once more after the last instant)."""
        return self.records


def summarize(rows: list[dict]) -> dict:
    """Falls of one scenario: ``rows`` are per trial ``{"seed", "minutes", "falls": [...]}``."""
    n = len(rows)
    falls = [f for r in rows for f in r["falls"]]
    minutes = sum(r["minutes"] for r in rows)
    by_cause = {c: sum(f["cause"] == c for f in falls) for c in CAUSES}
    return {"falls": len(falls), "trials_with_falls": sum(bool(r["falls"]) for r in rows),
            "falls_per_trial": round(len(falls) / n, 2) if n else 0.0,
            "falls_per_min": round(len(falls) / minutes, 3) if minutes else 0.0,
            "by_cause": {c: k for c, k in by_cause.items() if k}}


def fall_lines(scenario: str, rows: list[dict]) -> list[str]:
    """The fall table of one scenario as text lines (< 100 columns)."""
    out = []
    for r in rows:
        for f in r["falls"]:
            skills = ">".join(f["skills"]) or "-"
            w = ",".join(f"{x:+.2f}" for x in f["walk"])
            dw = ",".join(f"{x:.2f}" for x in f["walk_change"])
            marks = "".join(m for m, on in (("B", f["ball_contact"]), ("K", f["kick"]),
                                            ("G", f["get_up"])) if on) or "-"
            att = "/".join(f"{x:.0f}" for x in f["attitude_deg"])
            rate = "/".join(f"{x:.0f}" for x in f["rate_dps"])
            out.append(f"{scenario.split()[0][:8]:<8} {r['seed']:>4} {f['t_s']:>5.1f} "
                       f"{f['cause']:<9} {skills[:18]:<18} {w:<17} {dw:<14} {marks:<3} "
                       f"{att:>5} {rate:>7}")
    return out


#: the header of :func:`fall_lines`
FALL_HEADER = (f"{'scenario':<8} {'seed':>4} {'t s':>5} {'cause':<9} {'skills (dominant)':<18} "
               f"{'walk 1 s before':<17} {'walk change':<14} {'BKG':<3} {'att':>5} {'rate':>7}")
