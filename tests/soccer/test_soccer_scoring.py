"""Scenario tests: the soccer skills score, seeded, through the whole hierarchy in MuJoCo.

Penalty (demos/penalty.yaml): the ball on the penalty mark, the robot behind it; the claim is a
goal in >= 9 of 10 seeds within 60 s, the robot never leaving the field. Striker
(demos/striker.yaml): the ball at a seeded random position; the test runs the first seed only
(a 120 s run is long for CI) and asserts that it scores inside the field; ``jupp bench soccer``
reports the striker rate over many seeds. Success is ground truth: the whole ball behind the
yellow goal line between the posts (benchmarks/soccer.py ``scoring_trial``).
"""

from __future__ import annotations

from pathlib import Path

from benchmarks.soccer import scoring_trial

DEMOS = Path(__file__).resolve().parents[2] / "demos"


def test_penalty_scores_in_nine_of_ten_seeds_within_60_s() -> None:
    results = [scoring_trial(DEMOS / "penalty.yaml", seed, 60.0) for seed in range(10)]
    assert not any(why == "robot left the field" for _, _, why in results), results
    assert sum(ok for ok, _, _ in results) >= 9, results


def test_striker_finds_the_ball_and_scores_within_120_s() -> None:
    ok, t, why = scoring_trial(DEMOS / "striker.yaml", 0, 120.0)
    assert ok, (t, why)
