"""What a gait candidate scores in simulation: the objective of ``jupp tune gait``.

One evaluation is one candidate (gait params over a robot file) on one seed (sensor noise and
servo models draw from it), in the rollout runner's job form (:func:`evaluate`); a candidate's
objective is the mean over its seeds, so a gait that only suits one noise draw does not win.

The candidate walks with its envelope set to the **target envelope**: the amplitudes that, by the
calibration of the robot file's rig (one step covers (4/3) l sin(a) forward and sideways,
``STEP_GAIN``; turning follows a_y psi), would give the target speeds ``TARGET`` at the
candidate's own step frequency psi. So a faster psi needs a smaller swing for the same speed, and
the limits the study writes are those the winner was measured at. Per seed:

- **sustained speed**: forward, sideways (right on even seeds, left on odd) and turning
  (clockwise / counter-clockwise alike) at the envelope's edge, and backward at ``a_p_min``;
  each ``RUN_S`` long, measured over whole gait cycles after the start-up
  (benchmarks/walk_sim.py);
- **combinations** (with ``combined_s`` > 0): forward + turning and forward + sideways on the
  surface of the envelope's diamond (``COMBINED``, signs by seed as above), each ``combined_s``
  long: the limits are measured one direction at a time, but the gait clamps any command onto
  this surface, and a gait tuned for single directions alone fell there within 4-14 s;
- **transitions**: ``TRANSITION_S`` of abrupt random commands (the generator of ``jupp bench
  walk``: held 0.3-3 s, inside the diamond, beyond it, reversals, stops).

Cost (lower is better; the weights in ``WEIGHTS``): a fall costs ``fall`` plus the share of its
run still ahead (an early fall is worse than a late one); a direction that walks slower than its
target costs ``speed`` times the relative shortfall; trunk sway costs ``sway`` per 0.1 rad of
roll + pitch RMS; servo effort costs ``duty`` times the mean |duty| of all servos. Falls
dominate by design: speed without stability is worth nothing to a soccer robot.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

# target measured speeds, with margin over what the overlay must sustain (28.8 cm/s, 7.6 cm/s,
# 47 deg/s): m/s forward, m/s sideways, rad/s turning; backward as today's envelope
TARGET = {"forward": 0.31, "sideways": 0.082, "turning": math.radians(52.0),
          "backward": 0.20}
STEP_GAIN = 4.0 / 3.0   # the stance leg sweeps 2 a in 1.5 steps (robots/jupp.yaml leg_length)
TURN_GAIN = 0.93        # measured ccw rate / commanded a_y psi at the paper's constants
RUN_S = 15.0
TRANSITION_S = 30.0
T_MEASURE_S = 4.0
WEIGHTS = {"fall": 2.0, "speed": 2.0, "sway": 0.5, "duty": 0.3}
# name -> a_Robot as fractions of (a_r_max, a_p_max, a_y_max), |sum| = 1: points of the diamond's
# surface near where robots/jupp_fast.yaml's first tuning fell (0.35 of turn, 0.3 of sideways)
COMBINED = {"forward+turn": (0.0, 0.6, 0.4), "forward+side": (0.3, 0.7, 0.0)}


def envelope_for(psi: float, leg_length_m: float, target_scale: float = 1.0
                 ) -> dict[str, float]:
    """The gait limits (rad of a_Robot) that aim at ``TARGET`` x ``target_scale`` at step
    frequency ``psi``."""
    scale = STEP_GAIN * psi * leg_length_m / target_scale

    def asin(v: float) -> float:
        return math.asin(min(0.95, v / scale))

    return {"a_p_max": round(asin(TARGET["forward"]), 4),
            "a_p_min": round(-asin(TARGET["backward"]), 4),
            "a_r_max": round(asin(TARGET["sideways"]), 4),
            "a_y_max": round(target_scale * TARGET["turning"] / (TURN_GAIN * psi), 4)}


def evaluate(robot: str, params: dict[str, float], seed: int, run_s: float = RUN_S,
             transition_s: float = TRANSITION_S, target_scale: float = 1.0,
             combined_s: float = 0.0) -> dict[str, Any]:
    """One candidate on one seed: the cost and what it is made of (JSON-able).
    ``target_scale`` scales every target speed (a robot much less able than Jupp aims lower);
    ``combined_s`` > 0 adds the ``COMBINED`` runs (falls and sway only, no speed target)."""
    from benchmarks.walk import transition_schedule
    from benchmarks.walk_sim import WalkRig

    probe = WalkRig(robot, gait_overrides=params)
    limits = envelope_for(probe.constants.psi, probe.constants.leg_length_m, target_scale)
    target = {k: v * target_scale for k, v in TARGET.items()}
    rig = WalkRig(robot, gait_overrides={**params, **limits})
    c = rig.constants
    side = 1.0 if seed % 2 == 0 else -1.0
    # name -> (a_Robot, which measured speed: 0 forward, 1 left, 2 ccw)
    runs = {"forward": ((0.0, c.a_p_max, 0.0), 0), "backward": ((0.0, c.a_p_min, 0.0), 0),
            "sideways": ((side * c.a_r_max, 0.0, 0.0), 1),
            "turning": ((0.0, 0.0, side * c.a_y_max), 2)}
    duty: list[float] = []

    def sample(rt, t: float) -> None:
        if t >= T_MEASURE_S:
            duty.append(float(np.mean(np.abs(rt.backend.duty))))

    w = WEIGHTS
    parts: dict[str, Any] = {}
    cost, sway = 0.0, []
    for name, (a, axis) in runs.items():
        m = rig.run(a, run_s, seed=seed, t_measure_s=T_MEASURE_S, control=sample)
        # along the command: walking sideways or turning the other way is no speed at all
        # (REP-103 measures; the paper's a_r > 0 steps right, a_y > 0 turns clockwise)
        measured = (m.forward_mps, m.left_mps, m.ccw_rps)[axis]
        paper_axis, sense = ((1, 1.0), (0, -1.0), (2, -1.0))[axis]
        speed = max(0.0, sense * math.copysign(1.0, a[paper_axis]) * measured)
        speed = 0.0 if math.isnan(speed) else speed
        fall = _fall_cost(m, run_s)
        short = max(0.0, 1.0 - speed / target[name])
        cost += w["fall"] * fall + w["speed"] * short
        if not math.isnan(m.roll_rms_rad):
            sway.append(m.roll_rms_rad + m.pitch_rms_rad)
        parts[name] = {"speed": round(speed, 4), "fell": m.fell, "t_fall_s": m.t_fall_s}
    if combined_s > 0:
        for name, (fr, fp, fy) in COMBINED.items():
            a = (side * fr * c.a_r_max, fp * c.a_p_max, side * fy * c.a_y_max)
            m = rig.run(a, combined_s, seed=seed, t_measure_s=T_MEASURE_S, control=sample)
            cost += w["fall"] * _fall_cost(m, combined_s)
            if not math.isnan(m.roll_rms_rad):
                sway.append(m.roll_rms_rad + m.pitch_rms_rad)
            parts[name] = {"fell": m.fell, "t_fall_s": m.t_fall_s}
    sched = transition_schedule(seed, transition_s, rig)
    times = np.array([t for t, _ in sched])

    def command(t: float):
        return sched[int(np.searchsorted(times, t, side="right")) - 1][1]

    m = rig.run(command, transition_s, seed=seed, t_measure_s=2.0, control=sample)
    cost += w["fall"] * _fall_cost(m, transition_s)
    if not math.isnan(m.roll_rms_rad):
        sway.append(m.roll_rms_rad + m.pitch_rms_rad)
    parts["transitions"] = {"fell": m.fell, "t_fall_s": m.t_fall_s, "commands": len(sched)}
    sway_rad = float(np.mean(sway)) if sway else 1.0
    duty_mean = float(np.mean(duty)) if duty else 1.0
    cost += w["sway"] * sway_rad / 0.1 + w["duty"] * duty_mean
    return {"cost": round(cost, 6), "seed": seed, "limits": limits, "runs": parts,
            "falls": sum(int(p["fell"]) for p in parts.values()),
            "sway_rad": round(sway_rad, 5), "duty": round(duty_mean, 5)}


def _fall_cost(m, duration_s: float) -> float:
    if not m.fell:
        return 0.0
    return 1.0 + max(0.0, 1.0 - (m.t_fall_s or 0.0) / duration_s)
