"""The gait engine's state: central clock, command ramp, fade-in; pure numpy, no framework.

One :class:`GaitEngine` per robot computes, once per body-part instant, everything the limbs
need: the trunk phase, the ramped and limited swing amplitudes a_Robot and the leg, arm and trunk
targets of eqs (5)-(28). The gait behavior (behaviors/body/gait.py) wraps it in the trunk's layer;
the walk benchmark's direct mode and the tests drive it without the framework.

Design decisions:

* **The clock is a function of simulated time**, phi_Trunk(t) = piCut(phi_0 + pi psi t). It runs
  whether or not the gait is active (a clock in the trunk does not stop while the robot kicks),
  so every consumer that evaluates it at the same instant agrees bit for bit and no phase has to
  be handed around or re-synchronised after an inhibition.
* **Command ramp in amplitude space.** The walking command v_Robot is turned into a target
  a_Robot by eqs (3)-(4) (limited to the envelope), and the engine's a_Robot moves toward it by
  at most ``ramp_*`` per second on each axis, then is limited to the envelope again (the ramp
  path between two feasible commands may leave the diamond). Starting, stopping and reversing
  therefore never need a stop.
* **Fade-in from any pose.** On (re)activation the engine remembers the targets the limbs held
  (the standing pose, or the end of a kick) and blends from them to the gait's output with a
  weight that rises smoothly (a raised cosine) from 0 to 1 over ``fade_s``; a_Robot restarts at
  0 so the first steps are steps in place. Nothing jumps when the gait takes over.
* **One sign convention outside, the paper's inside.** The engine's command and its reported
  velocity are REP-103, like every other interface of the robot: (forward m/s, left m/s,
  counter-clockwise rad/s). The paper's v_Robot = (v_x, v_y, v_theta) and a_Robot =
  (a_r, a_p, a_y) have v_x and a_r to the right and v_theta and a_y clockwise (with the leg sign
  ls = +1 on the right leg, eqs (14) and (16) step and turn that way;
  behaviors/body/gait_equations.py).
  The equations keep those signs and names; :func:`rep103_to_paper` and :func:`paper_to_rep103`
  are the only places where the two meet. Both are pure negations and a swap, so no value
  changes but its sign.
* **Attitude feedback enters at two places** (behaviors/body/attitude_feedback.py): its speed
  factor scales the target a_Robot before the ramp (slowing down goes at the ramp's rate), and
  its posture and lunge terms are added to the leg rows after the fade-in (a lunge step must
  not wait for the ramp, and moves only the swing leg). Without feedback (``None`` or
  disabled) the engine is the open-loop gait bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from behaviors.body.attitude_feedback import AttitudeFeedback
from behaviors.body.gait_equations import (
    GaitConstants,
    body_targets,
    limit_amplitudes_of,
    swing_amplitudes_of,
)


def rep103_to_paper(v: np.ndarray, out: np.ndarray) -> np.ndarray:
    """(forward m/s, left m/s, ccw rad/s) -> the paper's v_Robot = (v_x right, v_y forward,
    v_theta clockwise), written into ``out``."""
    fwd, left, ccw = v.tolist()
    out[0], out[1], out[2] = -left, fwd, -ccw
    return out


def paper_to_rep103(v_robot: np.ndarray, out: np.ndarray) -> np.ndarray:
    """The paper's v_Robot = (v_x right, v_y forward, v_theta clockwise) -> (forward m/s,
    left m/s, ccw rad/s), written into ``out``. Inverse of :func:`rep103_to_paper`."""
    v_x, v_y, v_theta = v_robot.tolist()
    out[0], out[1], out[2] = v_y, -v_x, -v_theta
    return out


@dataclass(frozen=True)
class RampLimits:
    """How fast the swing amplitudes may change, rad (of a_Robot) per second, and the fade."""

    ramp_r: float = 0.1
    ramp_p: float = 0.25
    ramp_y: float = 0.4
    fade_s: float = 1.0
    phi0: float = 0.0  # trunk phase at t = 0, rad


class GaitEngine:
    """Clock + ramp + fade + eqs (5)-(28) for two legs, two arms and the trunk joint.

    Outputs (preallocated, updated in place by :meth:`step`):
    ``legs[2, 6]`` = (leg roll, pitch, yaw, foot roll, pitch, gamma) for (left, right),
    ``arms[2, 3]`` = (arm roll, pitch, extension), ``trunk_pitch`` (rad), ``phi_trunk`` (rad),
    ``a`` (ramped a_Robot, the paper's signs), ``velocity`` (the walking velocity a commands,
    times the fade, REP-103: forward m/s, left m/s, ccw rad/s).
    """

    def __init__(self, c: GaitConstants, ramp: RampLimits | None = None):
        self.c = c
        self.ramp = ramp or RampLimits()
        self._rate_list = (self.ramp.ramp_r, self.ramp.ramp_p, self.ramp.ramp_y)
        self.legs = np.zeros((2, 6))
        self.arms = np.zeros((2, 3))
        self.trunk_pitch = 0.0
        self.phi_trunk = 0.0
        self.a = np.zeros(3)
        self.a_target = np.zeros(3)
        self.velocity = np.zeros(3)
        self.v_robot = np.zeros(3)  # the command in the paper's signs
        self._v_paper = np.zeros(3)  # the reported velocity in the paper's signs
        self.fade = 0.0
        self._fade_t = 0.0
        self._start_legs = np.zeros((2, 6))
        self._start_arms = np.zeros((2, 3))
        self._start_trunk = 0.0

    def start(self, legs: np.ndarray | None = None, arms: np.ndarray | None = None,
              trunk_pitch: float = 0.0) -> None:
        """(Re)start from the given pose (default: straight limbs) with a = 0 and fade = 0."""
        self._start_legs[...] = 0.0 if legs is None else legs
        self._start_arms[...] = 0.0 if arms is None else arms
        self._start_trunk = float(trunk_pitch)
        self.a[...] = 0.0
        self.fade = 0.0
        self._fade_t = 0.0

    def phase_at(self, t_s: float) -> float:
        """The central clock, phi_Trunk = piCut(phi_0 + pi psi t) (docs/paper-notes.md item 1)."""
        return (self.ramp.phi0 + math.pi * self.c.psi * t_s + math.pi) % (2.0 * math.pi) - math.pi

    def step(self, t_s: float, dt_s: float, walk: np.ndarray,
             feedback: AttitudeFeedback | None = None) -> None:
        """Advance by one body-part tick at time ``t_s`` toward the command ``walk``.

        ``walk`` = (forward m/s, left m/s, ccw rad/s), REP-103. ``feedback``, updated for this
        tick by the caller, adds its responses (module docstring).
        Non-finite commands raise ``ValueError`` (from :func:`limit_amplitudes_of`).
        Plain floats and inline bounds: 10.8 us -> 7.1 us per tick (CPU time, one process,
        before / after, the numpy-scalar and min/max form it replaced).
        """
        c, ramp = self.c, self.ramp
        # plain floats through the tick (the arrays are the outputs): the same IEEE operations
        # as on numpy scalars, without their per-operation cost; the bounds as conditional
        # expressions, which give what min(max(x, lo), hi) gives at a fifth of its cost
        v_x, v_y, v_theta = rep103_to_paper(walk, self.v_robot).tolist()
        target = swing_amplitudes_of(v_x, v_y, v_theta, c)
        fb = feedback if feedback is not None and feedback.p.enabled else None
        if fb is not None and fb.speed < 1.0:
            k = fb.speed
            target = (target[0] * k, target[1] * k, target[2] * k)
        a_target = self.a_target
        a_target[0], a_target[1], a_target[2] = target
        a = self.a
        cur = a.tolist()
        for i in (0, 1, 2):  # per-axis rate limit
            lim = self._rate_list[i] * dt_s
            d = target[i] - cur[i]
            d = -lim if d < -lim else d
            cur[i] += lim if d > lim else d
        a_r, a_p, a_y = amp = limit_amplitudes_of(cur[0], cur[1], cur[2], c)
        a[0], a[1], a[2] = amp

        # weight 0 at the first tick after start(), 1 after fade_s: a raised cosine
        fade_s = ramp.fade_s
        x = self._fade_t / fade_s if fade_s > 0 else 1.0
        f = 0.5 - 0.5 * math.cos(math.pi * x)
        self.fade = f
        t_next = self._fade_t + dt_s
        self._fade_t = fade_s if fade_s < t_next else t_next  # min(t_next, fade_s)

        phi = self.phase_at(t_s)
        self.phi_trunk = phi
        legs = self.legs
        body_targets(phi, amp, c, legs, self.arms)
        trunk = c.trunk_pitch_0
        if f < 1.0:
            legs *= f
            legs += (1.0 - f) * self._start_legs
            self.arms *= f
            self.arms += (1.0 - f) * self._start_arms
            trunk = f * trunk + (1.0 - f) * self._start_trunk
        if fb is not None:
            fb.apply_posture(legs, dt_s)
        self.trunk_pitch = trunk
        scale = c.psi * c.leg_length_m * f
        vel = self._v_paper
        # inverse of eqs (3)-(4), see velocity_of
        vel[0], vel[1], vel[2] = scale * math.sin(a_r), scale * math.sin(a_p), c.psi * a_y * f
        paper_to_rep103(vel, self.velocity)
