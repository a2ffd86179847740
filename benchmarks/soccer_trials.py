"""Seeded soccer-skill trials, shared by the scenario tests (tests/soccer) and
``jupp bench soccer``: each runs one composition through the whole hierarchy in MuJoCo and judges
success on ground truth, never on the robot's own percepts.

* :func:`scoring_trial`: the whole ball behind the yellow goal line between the posts within the
  time limit, the robot never leaving the field (penalty, striker demos);
  :func:`watched_scoring_trial` is the same run with a fall watch (benchmarks/soccer_falls.py):
  every fall, classified, and the skills' activation edges.
* :func:`get_up_trial`: the robot starts lying (benchmarks/scenarios/getup_face_*.yaml), every
  joint of the lying pose perturbed by up to +-0.08 rad (seeded); after 9 s it must stand (tilt
  < 20 deg, pelvis above 85 % of its standing height); :func:`get_up_run` also counts the falls
  after the lying start.
* :func:`push_trial`: demos/get_up.yaml, walking, pushed over twice (seeded directions).
"""

from __future__ import annotations

import math
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = Path(__file__).resolve().parent / "scenarios"
BALL_R = 0.033  # m, robots/jupp.yaml world.ball.radius
STANDING_PELVIS_M = 0.27  # m, 85 % of the standing pelvis height of robots/jupp.yaml


def scoring_trial(path: Path, seed: int, duration_s: float) -> tuple[bool, float, str]:
    """Run until the ball is in the yellow goal; (scored, time s, why it ended)."""
    r = watched_scoring_trial(path, seed, duration_s)
    return r["scored"], r["t_s"], r["why"]


def watched_scoring_trial(path: Path, seed: int, duration_s: float) -> dict:
    """:func:`scoring_trial` with a :class:`benchmarks.soccer_falls.FallWatch`: ``scored``,
    ``t_s``, ``why`` it ended, ``falls`` (the fall records), ``minutes`` simulated and
    ``edges`` (activation edges per behavior)."""
    from benchmarks.soccer_falls import SAMPLE_S, FallWatch
    from sim.session import Session

    s = Session(path, seed=seed, on_error="log")
    watch = FallWatch(s)
    b = s.controlled[0]
    t, why, scored = 0.0, "time", False
    # the verdict every 0.5 s, the watch's samples in between (the physics steps the same)
    per = max(1, round(0.5 / SAMPLE_S))
    while t < duration_s:
        for _ in range(per):
            s.run(0.5 / per)
            watch.sample()
        t += 0.5
        bx, by = b.frame.truth["ball_pos"][:2]
        rx, ry = b.frame.truth["base_pos"][:2]
        if abs(rx) > 3.0 or abs(ry) > 2.0:
            why = "robot left the field"
            break
        # the whole ball behind the goal line between the posts (0.75 m either side) scores
        if bx > 3.0 + BALL_R and abs(by) < 0.75:
            why, scored = "goal", True
            break
        if (abs(bx) > 3.0 and abs(by) >= 0.75) or bx < -3.0 - BALL_R or abs(by) > 2.0 + BALL_R:
            why = "ball out"
            break
    return {"scored": scored, "t_s": t, "why": why, "falls": watch.falls(),
            "minutes": t / 60.0, "edges": dict(watch.edges)}


def _standing(truth: dict) -> bool:
    from sim.session import tilt_rad

    tilt_deg = math.degrees(tilt_rad(truth["base_quat"]))
    return bool(tilt_deg < 20.0 and truth["base_pos"][2] > STANDING_PELVIS_M)


def get_up_trial(path: Path, seed: int, duration_s: float = 9.0) -> tuple[bool, list[str]]:
    """One seeded get-up; returns (standing at the end, the motions that were started)."""
    r = get_up_run(path, seed, duration_s)
    return r["standing"], r["started"]


def get_up_run(path: Path, seed: int, duration_s: float = 9.0) -> dict:
    """:func:`get_up_trial` as a dict: ``standing``, ``started`` (motions), ``falls`` (falls
    after the start: activations of ``get_up`` beyond the first, which is the lying start)."""
    import mujoco
    import numpy as np

    from sim.session import Session

    s = Session(path, seed=seed, on_error="raise")
    rng = np.random.default_rng(seed)
    d, b = s.sim.world.data, s.controlled[0]
    for i in range(len(b.joint_names)):
        d.qpos[b.layout.qpos_adr[i]] += rng.uniform(-0.08, 0.08)
    mujoco.mj_forward(s.sim.world.model, d)
    started: list[str] = []
    episodes = [0]

    def seen(ev) -> None:
        if ev.text.startswith("motion ") and "starts" in ev.text:
            started.append(ev.text.split()[1])
        elif ev.source.endswith("/get_up") and ev.text.startswith("activated"):
            episodes[0] += 1

    s.runtimes[0].events.subscribe(seen)
    s.run(duration_s)
    return {"standing": _standing(b.frame.truth), "started": started,
            "falls": max(0, episodes[0] - 1), "minutes": duration_s / 60.0}


def push_trial(seed: int) -> tuple[bool, list[str], float]:
    """demos/get_up.yaml: walking, pushed from behind at 3 s and from the front at 14 s (seeded
    push directions); (standing at 25 s, fall events, distance walked after the second fall)."""
    from sim.session import Session

    s = Session(ROOT / "demos" / "get_up.yaml", seed=seed, on_error="raise")
    falls: list[str] = []
    s.runtimes[0].events.subscribe(
        lambda ev: falls.append(ev.text.split(": ")[1]) if ev.text.startswith("fallen") else None
    )
    b = s.controlled[0]
    s.run(22.0)
    x_up = float(b.frame.truth["base_pos"][0])
    s.run(3.0)
    tr = b.frame.truth
    return _standing(tr), falls, float(tr["base_pos"][0]) - x_up
