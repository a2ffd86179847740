"""Scenario tests: the soccer skills score, seeded, through the whole hierarchy in MuJoCo.

Penalty (demos/penalty.yaml): the ball on the penalty mark, the robot behind it; the claim is a
goal in >= 9 of 10 seeds within 60 s, the robot never leaving the field. Striker
(demos/striker.yaml): the ball at a seeded random position; the claim is a goal in >= 8 of 10
seeds within 120 s, the robot never leaving the field; ``jupp bench soccer`` reports both rates
over more seeds (100 and up). Success is ground truth: the whole ball behind the
yellow goal line between the posts (benchmarks/soccer_trials.py).
"""

from __future__ import annotations

from pathlib import Path

from benchmarks.soccer_trials import scoring_trial

DEMOS = Path(__file__).resolve().parents[2] / "demos"


def test_penalty_scores_in_nine_of_ten_seeds_within_60_s() -> None:
    results = [scoring_trial(DEMOS / "penalty.yaml", seed, 60.0) for seed in range(10)]
    assert not any(why == "robot left the field" for _, _, why in results), results
    assert sum(ok for ok, _, _ in results) >= 9, results


def test_striker_scores_from_random_ball_positions_in_eight_of_ten_seeds() -> None:
    results = [scoring_trial(DEMOS / "striker.yaml", seed, 120.0) for seed in range(10)]
    assert not any(why == "robot left the field" for _, _, why in results), results
    assert sum(ok for ok, _, _ in results) >= 8, results
