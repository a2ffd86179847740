"""Scenario tests: getting up from face down and face up through the whole hierarchy.

The robot starts lying (tests/soccer/lying*.yaml: the soccer layer with every ball skill
disabled); each seed perturbs every joint of the lying pose by up to +-0.08 rad (seeded) on top
of the seeded sensor noise. The robot layer's fall detector must notice, ``get_up`` must request
the routine for the side the robot lies on, the trunk's ``motion`` behavior must play it, and
after 9 s the robot must stand (ground truth: tilt < 20 deg, pelvis above 85 % of its standing
height). The claim is >= 9 of 10 seeds for each side; ``jupp bench soccer`` runs more seeds.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from sim.session import Session, tilt_rad

HERE = Path(__file__).resolve().parent


def get_up_trial(path: Path, seed: int, duration_s: float = 9.0) -> tuple[bool, list[str]]:
    """One seeded get-up; returns (standing at the end, the motions that were started)."""
    s = Session(path, seed=seed, on_error="raise")
    rng = np.random.default_rng(seed)
    d, b = s.sim.world.data, s.controlled[0]
    for i in range(len(b.joint_names)):
        d.qpos[b.layout.qpos_adr[i]] += rng.uniform(-0.08, 0.08)
    mujoco.mj_forward(s.sim.world.model, d)
    started: list[str] = []
    s.runtimes[0].events.subscribe(
        lambda ev: started.append(ev.text.split()[1]) if ev.text.startswith("motion ") and
        "starts" in ev.text else None)
    s.run(duration_s)
    tr = b.frame.truth
    ok = math.degrees(tilt_rad(tr["base_quat"])) < 20.0 and tr["base_pos"][2] > 0.27
    return bool(ok), started


@pytest.mark.parametrize(("fixture", "motion"), [("lying.yaml", "getup_front"),
                                                  ("lying_up.yaml", "getup_back")])
def test_get_up_succeeds_in_nine_of_ten_seeds(fixture: str, motion: str) -> None:
    results = [get_up_trial(HERE / fixture, seed) for seed in range(10)]
    assert all(started and started[0] == motion for _, started in results)
    assert sum(ok for ok, _ in results) >= 9, results


def push_trial(seed: int) -> tuple[bool, list[str], float]:
    """demos/get_up.yaml: walking, pushed from behind at 3 s and from the front at 14 s (seeded
    push directions); (standing at 25 s, fall events, distance walked after the second fall)."""
    s = Session(HERE.parents[1] / "demos" / "get_up.yaml", seed=seed, on_error="raise")
    falls: list[str] = []
    s.runtimes[0].events.subscribe(
        lambda ev: falls.append(ev.text.split(": ")[1]) if ev.text.startswith("fallen") else None)
    b = s.controlled[0]
    s.run(22.0)
    x_up = float(b.frame.truth["base_pos"][0])
    s.run(3.0)
    tr = b.frame.truth
    standing = math.degrees(tilt_rad(tr["base_quat"])) < 20.0 and tr["base_pos"][2] > 0.27
    return bool(standing), falls, float(tr["base_pos"][0]) - x_up


@pytest.mark.parametrize("seed", [0, 1])
def test_pushed_over_while_walking_gets_up_and_walks_on(seed: int) -> None:
    standing, falls, walked = push_trial(seed)
    assert falls == ["getup_front", "getup_back"]  # one attempt each, the right routine
    assert standing
    assert walked > 0.1  # walking again: the gait took over after the get-up
