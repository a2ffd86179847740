"""On the robot (benchmarks/push.py :func:`trial`, robots/jupp.yaml gains, feedback switched on
for the run): seeded pushes that fell the open-loop robot are survived with feedback, standing
and walking. The seeds are not the bench's (11, 12) nor the tuner's (31)."""

from __future__ import annotations

import pytest

from benchmarks.push import trial


@pytest.mark.parametrize("seed", [21, 22, 23])
def test_a_standing_robot_survives_with_feedback_a_push_that_fells_it_open_loop(seed):
    # toward its back at 3 times the open-loop threshold of the bench (0.25 N s)
    assert not trial("standing", 180.0, 0.75, False, seed)
    assert trial("standing", 180.0, 0.75, True, seed)


@pytest.mark.parametrize("seed", [21, 22, 23])
def test_a_walking_robot_survives_with_feedback_a_push_that_fells_it_open_loop(seed):
    # walking forward at a_p 0.25, pushed from behind at 1.75 times the bench's open-loop
    # threshold (0.5 N s)
    assert not trial("forward", 0.0, 0.875, False, seed)
    assert trial("forward", 0.0, 0.875, True, seed)
