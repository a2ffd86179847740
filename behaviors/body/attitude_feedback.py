"""Attitude feedback of the gait: the paper's postural responses to an external disturbance.

The paper's future work: "To prevent falls, we use attitude feedback to detect external
disturbances. Slowing down, tilting the robot against the disturbance, and lunge steps are
possible postural responses to improve stability." :class:`AttitudeFeedback` computes those
three responses, once per body-part tick, from the trunk's fused attitude and its rate (the imu's
``attitude_rad`` / ``attitude_rate_rad_s``, agents/attitude.py: roll > 0 the left side up,
pitch > 0 the nose down). Pure floats, no framework: the gait behavior (behaviors/body/gait.py)
feeds it its declared sensor reads and applies the result, the unit tests drive it directly.

Design decisions:

* **The disturbance is the error against the walk's own attitude at this gait phase.** An
  undisturbed Jupp walking forward at a_p = 0.25 sways by up to 4 deg in roll and 7 deg in pitch
  (pitch rate up to 1.6 rad/s), periodically with the trunk clock, so feedback on the raw
  attitude fights the gait itself (measured: with step gains on the raw rate it fell without
  any push). The reference is therefore learned per phase: ``ref_bins`` bins over one cycle of
  phi_Trunk, each an average of the attitude and the rate seen in that bin (weight
  ``ref_weight`` per visit, the first visit sets it), and the error is the measured value minus
  its bin's. A push shows up as a departure from the learned cycle; what is left of the gait's
  own cycle-to-cycle scatter stays inside the dead bands ``deadband_rad`` / ``deadband_rad_s``.
* **Tilting against the disturbance** (hip and ankle strategy) in the leg interface
  (agents/leg_interface.py): the hip term rotates the trunk back against its tilt with the legs
  fixed in the world, i.e. the same change of leg and foot angle (only the hip joints move); the
  ankle term changes the foot angle alone, which presses the toe (heel, edge) that the robot
  tips over into the floor. In the interface's mirrored signs a forward tilt (pitch > 0) gives
  negative leg and foot pitch on both legs, a tilt to the right (roll > 0) positive roll on the
  left leg and negative on the right. A PD law on (e, rate), each in rad of interface angle per
  rad (per rad/s) of tilt, limited to ``max_posture_rad``.
* **Adjusting the step** (lunge / capture step) on the swing leg only: the offset
  step_p (pitch e) + step_p_d (pitch rate) of leg pitch (a forward fall puts the swinging foot
  further forward) and step_r e + step_r_d rate of sideways placement (a fall to the right,
  roll > 0, puts it further right: outward for the right leg, inward for the left), limited to
  ``max_step_*``. A leg counts as swinging by its shortening (gamma of eq (11), full at
  ``swing_gamma``). Changing the paper's a_p instead would also move the stance leg, whose
  pitch is a_p times its stance phase: in late stance a longer step pushes the trunk further
  forward, which is why an a_p offset helped in some phases and felled the robot in others
  (measured). The offset a leg has when it lands is held while it carries the robot and fades
  out over ``lunge_decay_s``, so the foot does not slide back on the floor. The feet are also
  put wider apart (``widen``, rad of leg roll per rad of |roll e|) while the trunk rolls.
* **Slowing down**: an instability index, the larger of |e| / ``slow_tilt_rad`` and the
  oscillation (a low-pass of |rate|, ``osc_tau_s``) over ``slow_rate_rad_s``, above 1 lowers a
  speed factor in [``slow_min``, 1] that scales the walking command's target amplitudes; the
  gait's ramp then moves the amplitudes down at its usual rate and the factor recovers at
  ``slow_recover_per_s``. A trunk that tilts or oscillates is walked slower, toward the safe
  amplitudes around stepping in place.
* Off (``enabled: false``) every response is exactly zero and the factor exactly 1, so the gait
  is the open-loop gait bit for bit: `jupp bench push` compares both in one run.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from framework import BehaviorParams
from framework.params import unit


class AttitudeFeedbackParams(BehaviorParams):
    """The gains of the gait's attitude feedback (units per field; robots/jupp.yaml says why)."""

    enabled: bool = Field(default=False, description="True: respond to the trunk's attitude; "
                          "False: the open-loop gait, bit for bit")
    ref_bins: int = Field(default=32, ge=1, le=512, **unit("1"),
                          description="1, phase bins of the learned reference over one cycle")
    ref_weight: float = Field(default=0.1, gt=0.0, le=1.0, **unit("1"),
                              description="1, weight of one visit in a bin's average")
    deadband_rad: float = Field(default=0.02, ge=0.0, le=0.5,
                                description="rad of tilt error that is the gait's own scatter")
    deadband_rad_s: float = Field(default=0.2, ge=0.0, le=5.0,
                                  description="rad/s of rate error that is the gait's own "
                                  "scatter")
    hip_p: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/rad"),
                         description="rad of trunk counter-rotation per rad of pitch error")
    hip_p_d: float = Field(default=0.0, ge=0.0, le=2.0, **unit("rad/(rad/s)"),
                           description="rad per rad/s of pitch rate")
    ankle_p: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/rad"),
                           description="rad of foot pitch per rad of pitch error")
    ankle_p_d: float = Field(default=0.0, ge=0.0, le=2.0, **unit("rad/(rad/s)"),
                             description="rad per rad/s")
    hip_r: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/rad"),
                         description="rad of trunk counter-rotation per rad of roll error")
    hip_r_d: float = Field(default=0.0, ge=0.0, le=2.0, **unit("rad/(rad/s)"),
                           description="rad per rad/s of roll rate")
    ankle_r: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/rad"),
                           description="rad of foot roll per rad of roll error")
    ankle_r_d: float = Field(default=0.0, ge=0.0, le=2.0, **unit("rad/(rad/s)"),
                             description="rad per rad/s")
    max_posture_rad: float = Field(default=0.3, ge=0.0, le=1.0,
                                   description="rad, limit of each posture term")
    step_p: float = Field(default=0.0, ge=0.0, le=10.0, **unit("rad/rad"),
                          description="rad of a_p per rad of pitch error (forward fall -> "
                          "forward step)")
    step_p_d: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/(rad/s)"),
                            description="rad of a_p per rad/s")
    step_r: float = Field(default=0.0, ge=0.0, le=10.0, **unit("rad/rad"),
                          description="rad of a_r per rad of roll error (fall to the right -> "
                          "step right)")
    step_r_d: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/(rad/s)"),
                            description="rad of a_r per rad/s")
    max_step_p: float = Field(default=0.2, ge=0.0, le=1.0, **unit("rad"),
                              description="rad, limit of the "
                              "swing leg's pitch offset")
    max_step_r: float = Field(default=0.1, ge=0.0, le=1.0, **unit("rad"),
                              description="rad, limit of the "
                              "swing leg's roll offset")
    swing_gamma: float = Field(default=0.25, gt=0.0, le=1.0, **unit("1"), description="1, the leg "
                               "shortening at which a leg counts as fully swinging")
    lunge_tau_s: float = Field(default=0.05, gt=0.0, le=1.0, description="s, how fast the "
                               "swing leg follows the step offset")
    lunge_decay_s: float = Field(default=0.5, gt=0.0, le=5.0, description="s, fade of a landed "
                                 "leg's offset")
    widen: float = Field(default=0.0, ge=0.0, le=5.0, **unit("rad/rad"),
                         description="rad of outward leg roll (both legs) per rad of |roll "
                         "error|")
    slow_tilt_rad: float = Field(default=0.15, gt=0.0, le=1.0,
                                 description="rad of tilt error at which slowing down starts")
    slow_rate_rad_s: float = Field(default=1.0, gt=0.0, le=20.0,
                                   description="rad/s of mean |rate| at which slowing starts")
    osc_tau_s: float = Field(default=0.5, gt=0.0, le=10.0,
                             description="s, low-pass of |rate| (the oscillation measure)")
    slow_gain: float = Field(default=0.0, ge=0.0, le=10.0, **unit("1"),
                             description="1 of speed factor lost per unit of instability "
                             "above 1")
    slow_min: float = Field(default=0.3, ge=0.0, le=1.0, **unit("1"),
                            description="1, the lowest speed "
                            "factor")
    slow_recover_per_s: float = Field(default=0.5, gt=0.0, le=10.0,
                                      description="1/s, how fast the speed factor returns to 1")


def _clip(x: float, lim: float) -> float:
    return min(max(x, -lim), lim)


def _dead(x: float, band: float) -> float:
    """x with a dead band: 0 inside +-band, continuous outside."""
    return x - band if x > band else (x + band if x < -band else 0.0)


class AttitudeFeedback:
    """The state and responses of the feedback (module docstring). Call :meth:`update` once per
    tick, then read :attr:`posture_pitch`, :attr:`posture_roll`, :attr:`ankle_pitch`,
    :attr:`ankle_roll`, :attr:`widen`, :attr:`step_r`, :attr:`step_p` (rad, signs as documented
    there) and :attr:`speed` (1)."""

    def __init__(self, p: AttitudeFeedbackParams):
        self.p = p
        self.reset()

    def reset(self) -> None:
        """Forget the reference (learned again from the next updates) and every response."""
        n = self.p.ref_bins
        self._ref = np.zeros((n, 4))  # per bin: roll, pitch, roll rate, pitch rate
        self._seen = np.zeros(n, dtype=bool)
        self._osc = 0.0
        self.error = (0.0, 0.0)
        self.posture_pitch = self.posture_roll = 0.0
        self.ankle_pitch = self.ankle_roll = 0.0
        self.widen = 0.0
        self.step_r = self.step_p = 0.0
        self.speed = 1.0
        self._lunge = np.zeros((2, 2))  # per leg (left, right): pitch, sideways offset (rad)

    def update(self, roll: float, pitch: float, roll_rate: float, pitch_rate: float,
               phase: float, dt: float) -> None:
        """One tick: attitude (rad) and rate (rad/s) of the trunk, REP-103 (module docstring),
        at the gait phase ``phase`` (phi_Trunk, rad, [-pi, pi))."""
        p = self.p
        if not p.enabled:
            return
        if not math.isfinite(roll + pitch + roll_rate + pitch_rate):
            # an invalid attitude (a failed imu): no feedback rather than a wrong one
            self.reset()
            return
        n = p.ref_bins
        b = min(int((phase + math.pi) / (2.0 * math.pi) * n), n - 1) if n > 1 else 0
        ref = self._ref[b]
        if self._seen[b]:
            r0, p0, rr0, pr0 = ref.tolist()
        else:  # first visit: this cycle is the reference
            r0, p0, rr0, pr0 = roll, pitch, roll_rate, pitch_rate
            self._seen[b] = True
        e_r, e_p = _dead(roll - r0, p.deadband_rad), _dead(pitch - p0, p.deadband_rad)
        d_r = _dead(roll_rate - rr0, p.deadband_rad_s)
        d_p = _dead(pitch_rate - pr0, p.deadband_rad_s)
        # a disturbed cycle is no reference: outside the dead bands the bin learns ten times
        # slower, so the feedback's own response is not learned as the gait's (a loop that
        # would chase itself), while a reference that started off still converges
        quiet = e_r == e_p == d_r == d_p == 0.0
        w = p.ref_weight if quiet else 0.1 * p.ref_weight
        ref[0], ref[1] = r0 + w * (roll - r0), p0 + w * (pitch - p0)
        ref[2], ref[3] = rr0 + w * (roll_rate - rr0), pr0 + w * (pitch_rate - pr0)
        self.error = (e_r, e_p)
        lim = p.max_posture_rad
        self.posture_pitch = _clip(p.hip_p * e_p + p.hip_p_d * d_p, lim)
        self.ankle_pitch = _clip(p.ankle_p * e_p + p.ankle_p_d * d_p, lim)
        self.posture_roll = _clip(p.hip_r * e_r + p.hip_r_d * d_r, lim)
        self.ankle_roll = _clip(p.ankle_r * e_r + p.ankle_r_d * d_r, lim)
        self.widen = min(p.widen * abs(e_r), lim)
        self.step_p = _clip(p.step_p * e_p + p.step_p_d * d_p, p.max_step_p)
        self.step_r = _clip(p.step_r * e_r + p.step_r_d * d_r, p.max_step_r)
        # slowing down: instability = the larger of tilt and oscillation against their bounds
        ko = dt / (p.osc_tau_s + dt)
        self._osc += ko * (math.hypot(d_r, d_p) - self._osc)
        s = max(math.hypot(e_r, e_p) / p.slow_tilt_rad, self._osc / p.slow_rate_rad_s)
        target = max(p.slow_min, 1.0 - p.slow_gain * (s - 1.0)) if s > 1.0 else 1.0
        self.speed = target if target < self.speed else min(
            target, self.speed + p.slow_recover_per_s * dt)

    def apply_posture(self, legs: np.ndarray, dt: float) -> None:
        """Add the responses to the leg-interface rows ``legs[0]`` (left) and ``legs[1]``
        (right), :data:`agents.leg_interface.LEG_COMMAND` order (roll, pitch, yaw, foot roll,
        foot pitch, gamma), mirrored signs (roll > 0 outward on both legs)."""
        p = self.p
        hp, ap, hr, ar, w = (self.posture_pitch, self.ankle_pitch, self.posture_roll,
                             self.ankle_roll, self.widen)
        lunge = self._lunge
        k = dt / (p.lunge_tau_s + dt)
        decay = dt / p.lunge_decay_s
        for i, side in ((0, 1.0), (1, -1.0)):  # left: +REP roll, right: -REP roll
            row = legs[i]
            swing = min(max(-float(row[5]) / p.swing_gamma, 0.0), 1.0)
            off = lunge[i]
            lp, lr = off.tolist()
            # a fall to the right (step_r > 0) moves the right foot out, the left foot in
            tr = -side * self.step_r
            lp += swing * k * (self.step_p - lp) - (1.0 - swing) * decay * lp
            lr += swing * k * (tr - lr) - (1.0 - swing) * decay * lr
            off[0], off[1] = lp, lr
            row[0] += side * hr + w + lr
            row[1] += lp - hp
            row[3] += side * (hr + ar)
            row[4] -= hp + ap
