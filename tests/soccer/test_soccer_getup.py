"""Scenario tests: getting up from face down and face up through the whole hierarchy.

The robot starts lying (benchmarks/scenarios/getup_face_*.yaml: the soccer layer with every
ball skill disabled); each seed perturbs every joint of the lying pose by up to +-0.08 rad
(seeded) on top of the seeded sensor noise. The robot layer's fall detector must notice,
``get_up`` must request the routine for the side the robot lies on, the trunk's ``motion``
behavior must play it, and after 9 s the robot must stand (benchmarks/soccer_trials.py). The
claim is >= 9 of 10 seeds for each side; ``jupp bench soccer`` runs more seeds.
"""

from __future__ import annotations

import pytest

from benchmarks.soccer_trials import SCENARIOS, get_up_trial, push_trial


@pytest.mark.parametrize(("fixture", "motion"), [("getup_face_down.yaml", "getup_front"),
                                                  ("getup_face_up.yaml", "getup_back")])
def test_get_up_succeeds_in_nine_of_ten_seeds(fixture: str, motion: str) -> None:
    results = [get_up_trial(SCENARIOS / fixture, seed) for seed in range(10)]
    assert all(started and started[0] == motion for _, started in results)
    assert sum(ok for ok, _ in results) >= 9, results


@pytest.mark.parametrize("seed", [0, 1])
def test_pushed_over_while_walking_gets_up_and_walks_on(seed: int) -> None:
    standing, falls, walked = push_trial(seed)
    assert falls == ["getup_front", "getup_back"]  # one attempt each, the right routine
    assert standing
    assert walked > 0.1  # walking again: the gait took over after the get-up
