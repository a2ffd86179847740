"""The gait's attitude feedback (behaviors/body/attitude_feedback.py): the responses' signs
(a push forward makes the response forward), off means open loop bit for bit, its params are
checked at their YAML line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from behaviors.body.attitude_feedback import AttitudeFeedback, AttitudeFeedbackParams
from behaviors.body.gait_engine import GaitEngine
from behaviors.body.gait_equations import GaitConstants
from framework import ConfigError
from framework.composition import load_composition

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"
DT = 0.012
GAINS = dict(enabled=True, deadband_rad=0.0, deadband_rad_s=0.0, hip_p=0.5, hip_r=0.5,
             ankle_p=0.3, ankle_r=0.3, step_p=1.0, step_p_d=0.1, step_r=1.0, step_r_d=0.1,
             widen=0.5, slow_gain=1.0, slow_tilt_rad=0.1)


def _learned(**kw) -> AttitudeFeedback:
    """Feedback that has seen three upright, still cycles (its reference is zero)."""
    fb = AttitudeFeedback(AttitudeFeedbackParams(**{**GAINS, **kw}))
    for phi in np.linspace(-math.pi, math.pi, 3 * 64, endpoint=False) % (2 * math.pi) - math.pi:
        fb.update(0.0, 0.0, 0.0, 0.0, float(phi), DT)
    return fb


def _legs(swinging: int) -> np.ndarray:
    """Leg rows (left, right) with one leg shortened (swinging) and the other in stance."""
    legs = np.zeros((2, 6))
    legs[swinging, 5] = -0.5
    return legs


def _applied(fb: AttitudeFeedback, swinging: int, ticks: int = 20) -> np.ndarray:
    for _ in range(ticks - 1):
        fb.apply_posture(_legs(swinging), DT)
    legs = _legs(swinging)
    fb.apply_posture(legs, DT)
    return legs


def test_a_forward_fall_steps_forward_and_tilts_the_trunk_back():
    fb = _learned(hip_r=0.0, ankle_r=0.0, widen=0.0)
    fb.update(0.0, 0.1, 0.0, 1.0, 0.3, DT)  # nose down 0.1 rad, pitching forward at 1 rad/s
    assert fb.step_p > 0.0 and fb.step_r == 0.0
    assert fb.posture_pitch > 0.0 and fb.ankle_pitch > 0.0
    legs = _applied(fb, swinging=0)
    hp, ap = fb.posture_pitch, fb.ankle_pitch
    # leg interface: pitch > 0 = forward / toe up on both legs. The hips turn the trunk back
    # (leg and foot pitch change alike), the ankles press the toes down, and the swinging
    # (left) leg reaches forward: a lunge step, toward the step offset
    assert legs[1, 1] == pytest.approx(-hp) and legs[1, 4] == pytest.approx(-hp - ap)
    lunge = legs[0, 1] + hp
    assert 0.9 * fb.step_p < lunge <= fb.step_p
    assert legs[0, 4] == pytest.approx(-hp - ap)  # the foot stays parallel to the pelvis
    assert np.all(legs[:, [0, 2, 3]] == 0.0)
    back = _learned()
    back.update(0.0, -0.1, 0.0, -1.0, 0.3, DT)
    assert back.step_p == pytest.approx(-fb.step_p)


def test_a_fall_to_the_right_steps_right_and_rolls_the_trunk_left():
    fb = _learned(hip_p=0.0, ankle_p=0.0)
    fb.update(0.1, 0.0, 1.0, 0.0, -2.0, DT)  # left side up: falling to the right
    assert fb.step_r > 0.0 and fb.step_p == 0.0  # the paper's sense: a_r > 0 is to the right
    hr, ar, w = fb.posture_roll, fb.ankle_roll, fb.widen
    assert hr > 0.0 and ar > 0.0 and w > 0.0
    legs = _applied(fb, swinging=1)
    # roll > 0 is outward on both legs: the hips roll the pelvis back (left side down: the
    # left leg's roll grows, the right one's shrinks), both widen, and the swinging right leg
    # steps out to the right
    assert legs[0, 0] == pytest.approx(hr + w) and legs[0, 3] == pytest.approx(hr + ar)
    assert legs[1, 3] == pytest.approx(-hr - ar)
    assert legs[1, 0] - (-hr + w) > 0.9 * fb.step_r
    assert np.all(legs[:, [1, 4]] == 0.0)
    # with the left leg swinging, the same fall moves the left foot inward (to the right)
    fb2 = _learned(hip_p=0.0, ankle_p=0.0)
    fb2.update(0.1, 0.0, 1.0, 0.0, -2.0, DT)
    legs = _applied(fb2, swinging=0)
    assert legs[0, 0] - (hr + w) < -0.9 * fb.step_r


def test_a_landed_leg_keeps_its_lunge_and_lets_it_fade():
    fb = _learned()
    fb.update(0.0, 0.1, 0.0, 1.0, 0.3, DT)
    _applied(fb, swinging=0)
    first = _applied(fb, swinging=1, ticks=1)[0, 1] + fb.posture_pitch
    later = _applied(fb, swinging=1, ticks=20)[0, 1] + fb.posture_pitch
    assert 0.0 < later < first  # held on landing, then fading: the foot does not slide back


def test_the_walks_own_cycle_is_no_disturbance():
    # a periodic sway at the clock's frequency, once learned, gives no response
    fb = AttitudeFeedback(AttitudeFeedbackParams(**{**GAINS, "deadband_rad": 0.01,
                                                    "deadband_rad_s": 0.1}))
    psi, t = 1.573, 0.0
    for _ in range(int(12.0 / DT)):
        phi = (math.pi * psi * t + math.pi) % (2 * math.pi) - math.pi
        fb.update(0.05 * math.sin(phi), 0.1 * math.cos(phi), 0.05 * math.pi * psi * math.cos(phi),
                  -0.1 * math.pi * psi * math.sin(phi), phi, DT)
        t += DT
    assert fb.step_p == fb.step_r == fb.posture_pitch == fb.posture_roll == 0.0
    assert fb.speed == 1.0


def test_a_lasting_tilt_slows_down_and_the_speed_recovers():
    fb = _learned()
    for _ in range(20):
        fb.update(0.0, 0.3, 0.0, 0.0, 0.0, DT)
    assert fb.speed == fb.p.slow_min  # 1 - 1.0 * (3 - 1) is below it
    for _ in range(10):
        fb.update(0.0, 0.0, 0.0, 0.0, 0.0, DT)
    assert 0.3 < fb.speed < 1.0  # recovering at slow_recover_per_s, not at once


def test_an_invalid_attitude_gives_no_response():
    fb = _learned()
    fb.update(0.0, 0.1, 0.0, 1.0, 0.3, DT)
    fb.update(math.nan, 0.1, 0.0, 1.0, 0.3, DT)
    assert fb.step_p == fb.posture_pitch == 0.0 and fb.speed == 1.0


def test_feedback_off_is_the_open_loop_gait_bit_for_bit():
    c = GaitConstants()
    off = AttitudeFeedback(AttitudeFeedbackParams(**{**GAINS, "enabled": False}))
    a, b = GaitEngine(c), GaitEngine(c)
    a.start()
    b.start()
    walk = np.array([0.1, 0.02, 0.1])
    for k in range(200):
        off.update(0.2, -0.3, 1.0, 2.0, 0.1, DT)  # ignored: off
        a.step(k * DT, DT, walk)
        b.step(k * DT, DT, walk, off)
        assert np.array_equal(a.legs, b.legs) and np.array_equal(a.arms, b.arms)
        assert np.array_equal(a.velocity, b.velocity)


def _with_feedback(tmp_path: Path, line: str) -> Path:
    path = tmp_path / "fb.yaml"
    path.write_text(f"extends: {str(ROBOT)!r}\nagents:\n  jupp:\n    children:\n      trunk:\n"
                    "        behaviors:\n          gait:\n            params:\n"
                    f"              feedback:\n                {line}\n")
    return path


@pytest.mark.parametrize(("line", "key", "expected"), [
    ("hip_p: -0.5", "hip_p", "greater than or equal to 0"),
    ("ref_bins: 0", "ref_bins", "greater than or equal to 1"),
    ("slow_min: 1.5", "slow_min", "less than or equal to 1"),
    ("enabled: maybe", "enabled", "bool"),
    ("step_gain: 1.0", "step_gain", "found unknown key 'step_gain'"),
])
def test_a_bad_feedback_param_is_an_error_at_its_line(tmp_path, line, key, expected):
    path = _with_feedback(tmp_path, line)
    with pytest.raises(ConfigError) as err:
        load_composition(path)
    (issue,) = err.value.issues
    text = str(issue)
    assert text.startswith(f"{path}:10:"), text
    assert f"feedback.{key}" in text and expected in text, text
