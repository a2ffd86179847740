"""Attitude feedback while standing (behaviors/body/stand.py): the ankle and hip strategy
against the standing attitude, in the leg interface's signs."""

from __future__ import annotations

import numpy as np
import pytest

from behaviors.body.attitude_feedback import AttitudeFeedback, AttitudeFeedbackParams

DT = 0.012
STAND = dict(enabled=True, ref_bins=1, ref_weight=0.01, deadband_rad=0.0, deadband_rad_s=0.0,
             ankle_p=1.0, ankle_p_d=0.1, hip_p=1.0, hip_p_d=0.1)


def _standing(**kw) -> AttitudeFeedback:
    """Standing feedback that has seen 2 s of a still robot leaning 0.02 rad forward."""
    fb = AttitudeFeedback(AttitudeFeedbackParams(**{**STAND, **kw}))
    for _ in range(170):
        fb.update(0.0, 0.02, 0.0, 0.0, 0.0, DT)
    return fb


def test_the_standing_attitude_is_the_reference():
    fb = _standing()
    fb.update(0.0, 0.02, 0.0, 0.0, 0.0, DT)
    assert fb.error == (0.0, 0.0) and fb.ankle_pitch == 0.0 and fb.posture_pitch == 0.0


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_tilt_presses_the_toes_or_heels_and_turns_the_trunk_back(sign):
    fb = _standing()
    fb.update(0.0, 0.02 + sign * 0.1, 0.0, sign * 0.5, 0.0, DT)  # forward (+) or back (-)
    assert fb.ankle_pitch == pytest.approx(sign * (0.1 + 0.1 * 0.5))
    assert fb.posture_pitch == pytest.approx(sign * (0.1 + 0.1 * 0.5))
    legs = np.zeros((2, 6))  # standing: no leg is shortened, so no lunge
    fb.apply_posture(legs, DT)
    hp, ap = fb.posture_pitch, fb.ankle_pitch
    # both legs alike: the hips turn the trunk against the tilt, the ankles press the toe
    # (forward tilt: foot pitch < 0, toe down) or the heel
    assert np.allclose(legs[:, 1], -hp) and np.allclose(legs[:, 4], -hp - ap)
    assert np.all(legs[:, [0, 2, 3, 5]] == 0.0)
