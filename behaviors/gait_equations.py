"""The omnidirectional gait of Behnke (ICRA 2006), eqs (3)-(28), as pure numpy functions.

Nothing here knows about agents, layers or simulation: every function maps a gait phase and the
swing amplitudes a_Robot = (a_r, a_p, a_y) to leg-interface values, vectorised over any leading
shape (two legs per tick, or a thousand phases for a plot). The behavior wrapper
(behaviors/gait.py) adds the clock, the command ramp, the fade-in and the framework plumbing.

Conventions (those of the leg interface, agents/leg_interface.py): per-leg roll and yaw are
mirrored (> 0 = outward on both legs), pitch > 0 = forward / toe up. The leg sign is ls = -1 for
the left leg and +1 for the right leg, as printed; with it, eqs (14) and (16) make a_r > 0 walk
to the **right** and a_y > 0 turn **clockwise** (to the right, seen from above), and a_p > 0
walk forward. v_Robot = (v_x, v_y, v_theta) has the same signs (eqs (3)-(4)).

Where this code departs from the printed equations (each pinned in tests/gait/test_paper_notes.py,
numbers refer to shared/docs/paper-notes.md):

1. Clock rate: phi_Trunk advances by pi * psi rad/s (two steps per 2 pi cycle), see
   :func:`trunk_phase`.
2. Which leg leads: phi_Leg = phi_Trunk + pi/2 for the left leg and - pi/2 for the right leg
   (the left leg is shortened around phi_Trunk = -pi, the right one around phi_Trunk = 0).
3. Eq (13): the branch for phi_Swing >= pi/2 is b (phi_Swing - pi/2) **+ 1** (printed: - 1, which
   jumps by 2); the "otherwise" branch is continuous as printed.
4. Eq (11): gamma_Load = **-a_Load** * 0.5 (cos(phi_Load) + 1); the printed form drops a_Load.
5. Eqs (17)/(18): the leg sign multiplies the foot *roll* (17), not the foot *pitch* (18) -- the
   printed placement breaks left/right mirror symmetry of sideways and of forward walking.
6. theta_FootShort: **+** a_p * c_FootShort (cos(phi_Short) + 1): the toe goes up during the
   forward swing with our foot-pitch convention (printed sign: toe down), and c_FootShort =
   **0.125** (printed 1.25): 1.25 lifts the toe by 0.62 rad (36 deg) at a_p = 0.25, so the heel
   hits the carpet mid-swing; in simulation the printed size falls walking backward at
   a_p = -0.25 within 4 s, 0.125 walks both ways (``jupp bench walk --evidence``).
7. Eq (5): theta_Shift = **-** a_Shift sin(phi_Leg): with roll > 0 = outward, the printed sign
   puts the trunk over the leg that is being shortened; the negated sign puts it over the stance
   leg (at phi_Leg = -pi/2, the middle of the shortening, the swing leg is rolled outward and the
   stance leg inward, so both feet sit under the trunk's side of the stance leg).
8. Eq (22): the turning term is 0.1 * **|a_y|** (both legs spread while turning, as the text says:
   "the legs do not collide ... while rotating"); the printed 0.1 * a_y is not mirror-symmetric.
9. Eq (3): |v / (psi l)| is limited to sin(a_max) before asin (see :func:`swing_amplitudes`), and
   the resulting amplitudes are limited to the feasible envelope, never turned into NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

LEFT, RIGHT = 0, 1
#: Evidence runs only (``jupp bench walk --evidence``): names of departures to undo, so that the
#: printed form of an equation can be simulated beside ours. Empty in normal use. Keys:
#: "shift" (item 7), "swing" (3), "load" (4), "foot_swing" (5), "foot_short" (6: sign and 1.25),
#: "leg_bal" (8).
PRINTED: set[str] = set()
#: ls per leg index (LEFT, RIGHT), as printed below eq (18).
LEG_SIGN = np.array([-1.0, 1.0])
#: Phase offset of each leg against the trunk clock (paper-notes item 2).
LEG_PHASE_OFFSET = np.array([math.pi / 2, -math.pi / 2])


@dataclass(frozen=True)
class GaitConstants:
    """Every constant of eqs (3)-(28), named after the paper (defaults = the printed values).

    The gait behavior's pydantic ``Params`` is generated from these fields, so robots/jupp.yaml
    sets them under exactly these names.
    """

    psi: float = 1.573            # step frequency, steps/s (section VI)
    leg_length_m: float = 0.28    # l of eq (3): hip-to-ankle length, m (robot.leg_length)
    # eq (5): a_Shift = a_shift_0 + a_shift_speed * |(a_r, a_p)| + a_shift_lateral * |a_r|, rad
    a_shift_0: float = 0.12
    a_shift_speed: float = 0.08
    a_shift_lateral: float = 0.7
    foot_shift: float = -0.5      # eq (7): theta_FootShift = foot_shift * theta_Shift
    # eq (8): phi_Short = v_short (phi_Leg + pi/2 + o_short)
    v_short: float = 3.0
    o_short: float = -0.05
    # a_Short = a_short_0 + a_short_speed * |(a_r, a_p)|
    a_short_0: float = 0.2
    a_short_speed: float = 2.0
    c_foot_short: float = 0.125   # theta_FootShort coefficient (printed 1.25, item 6)
    # eqs (9)-(11): loading
    v_load: float = 3.0
    a_load_0: float = 0.025
    a_load_speed: float = 0.5
    # eq (12): phi_Swing = v_swing (phi_Leg + pi/2 + o_swing)
    v_swing: float = 2.0
    o_swing: float = -0.15
    # eqs (17)-(18): foot swing gains
    foot_swing_r: float = 0.25
    foot_swing_p: float = 0.25
    # eq (19): theta_FootBal^r = foot_bal_r * ls * a_r * cos(phi_Leg + foot_bal_r_phase)
    foot_bal_r: float = 0.5
    foot_bal_r_phase: float = 0.35
    # eqs (20)-(21): theta_FootBal^p = foot_bal_p_0 + foot_bal_p_speed * a_p
    #                                  - foot_bal_p_osc * a_p * cos(2 phi_Leg + foot_bal_p_phase)
    foot_bal_p_0: float = 0.02
    foot_bal_p_speed: float = 0.08
    foot_bal_p_osc: float = 0.04
    foot_bal_p_phase: float = 0.7
    # eq (22): theta_LegBal^r = leg_bal_r_0 + leg_bal_r_lateral * (ls a_r + |a_r|)
    #                           + leg_bal_r_turn * |a_y|
    leg_bal_r_0: float = 0.01
    leg_bal_r_lateral: float = 1.0
    leg_bal_r_turn: float = 0.1
    # Feasible envelope of the swing amplitudes (rad); eq (3) never sees |v/(psi l)| > sin(a_max).
    a_r_max: float = 0.15
    a_p_max: float = 0.35
    a_p_min: float = -0.25
    a_y_max: float = 0.4
    # Arms (section V-C: "an arm moves synchronously with its contralateral leg")
    arm_swing: float = 1.0        # arm pitch per unit of the contralateral leg's pitch swing
    arm_roll_0: float = 0.15      # rad outward, keeps the arms clear of the swaying hips
    arm_extension_0: float = -0.3  # slight elbow bend
    trunk_pitch_0: float = 0.0    # rad, trunk joint while walking

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))


def pi_cut(x: np.ndarray | float) -> np.ndarray:
    """Map to [-pi, pi) by adding multiples of 2 pi (the paper's piCut)."""
    return np.mod(np.asarray(x) + math.pi, 2.0 * math.pi) - math.pi


def trunk_phase(t_s: np.ndarray | float, psi: float, phi0: float = 0.0) -> np.ndarray:
    """The central clock phi_Trunk in [-pi, pi) at time t (paper-notes item 1: pi * psi rad/s)."""
    return pi_cut(phi0 + math.pi * psi * np.asarray(t_s))


def leg_phases(phi_trunk: np.ndarray | float) -> np.ndarray:
    """phi_Leg for (left, right): shape (..., 2) (paper-notes item 2)."""
    return pi_cut(np.asarray(phi_trunk)[..., None] + LEG_PHASE_OFFSET)


def swing_amplitudes(v: np.ndarray, c: GaitConstants, out: np.ndarray | None = None) -> np.ndarray:
    """Eqs (3)-(4): v_Robot (v_x m/s right, v_y m/s forward, v_theta rad/s clockwise) -> a_Robot.

    The asin argument is limited to the envelope first, so any finite command maps to a finite,
    feasible amplitude; :func:`limit_amplitudes` then limits the combination.
    """
    # Python floats (tolist): the same IEEE operations as on numpy scalars, without their
    # per-operation cost (this runs every gait tick)
    v_x, v_y, v_theta = np.asarray(v, dtype=float).tolist()
    if out is None:
        out = np.empty(3)
    scale = c.psi * c.leg_length_m
    out[0] = math.asin(min(max(v_x / scale, -math.sin(c.a_r_max)), math.sin(c.a_r_max)))
    out[1] = math.asin(min(max(v_y / scale, math.sin(c.a_p_min)), math.sin(c.a_p_max)))
    out[2] = v_theta / c.psi
    return limit_amplitudes(out, c, out=out)


def velocity_of(a: np.ndarray, c: GaitConstants) -> np.ndarray:
    """Inverse of eqs (3)-(4): the walking velocity a_Robot commands (for odometry, benches)."""
    scale = c.psi * c.leg_length_m
    return np.array([scale * math.sin(a[0]), scale * math.sin(a[1]), c.psi * a[2]])


def limit_amplitudes(a: np.ndarray, c: GaitConstants, out: np.ndarray | None = None) -> np.ndarray:
    """Limit a_Robot to the envelope: each axis to its bound, then the normalised sum to 1.

    The combined limit |a_r/a_r_max| + |a_p/a_p_lim| + |a_y/a_y_max| <= 1 (a diamond) reflects
    that combinations are harder than single directions (forward + sideways above all).
    Non-finite input raises: a NaN command is a bug upstream, not something to walk with.
    """
    if out is None:
        out = np.empty(3)
    a0, a1, a2 = a.tolist() if isinstance(a, np.ndarray) else (float(x) for x in a)
    if not math.isfinite(a0 + a1 + a2):
        raise ValueError(f"gait command a_Robot is not finite: {a!r}")
    a_r = min(max(a0, -c.a_r_max), c.a_r_max)
    a_p = min(max(a1, c.a_p_min), c.a_p_max)
    a_y = min(max(a2, -c.a_y_max), c.a_y_max)
    p_lim = c.a_p_max if a_p >= 0.0 else -c.a_p_min
    norm = abs(a_r) / c.a_r_max + abs(a_p) / p_lim + abs(a_y) / c.a_y_max
    k = 1.0 / norm if norm > 1.0 else 1.0
    out[0], out[1], out[2] = a_r * k, a_p * k, a_y * k
    return out


def _wrap_from(x: np.ndarray, lo: float) -> np.ndarray:
    """Map a phase to [lo, lo + 2 pi): eqs (8) and (12) read phi_Leg on the cycle that starts
    where their window opens, so the windows are periodic in phi_Leg for any constants (with the
    printed constants this equals the printed, unwrapped formula wherever the window is open)."""
    return np.mod(np.asarray(x) - lo, 2.0 * math.pi) + lo


def swing(phi_swing: np.ndarray, v_swing: float) -> np.ndarray:
    """Eq (13) with the +1 fix on the phi_Swing >= pi/2 branch (paper-notes item 3).

    b = -2 / (2 pi v_Swing - pi) makes the linear return cover -2 over the remaining
    2 pi v_Swing - pi of swing phase, so the curve is continuous at +-pi/2 and over the cycle.
    """
    b = -2.0 / (2.0 * math.pi * v_swing - math.pi)
    phi = np.asarray(phi_swing, dtype=float)
    return np.where(
        phi >= math.pi / 2,
        b * (phi - math.pi / 2) + 1.0,  # printed: ... - 1
        np.where(phi >= -math.pi / 2, np.sin(phi), b * (phi + math.pi / 2) - 1.0),
    )


def leg_trajectories(
    phi_leg: np.ndarray,
    a: np.ndarray,
    c: GaitConstants,
    ls: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eqs (5)-(28): leg-interface targets of legs with phase ``phi_leg`` and sign ``ls``.

    ``phi_leg`` and ``ls`` broadcast (shape S); ``a`` is (a_r, a_p, a_y), scalars.
    Returns ``(leg_angle[S, 3], foot_angle[S, 2], leg_extension[S])``.
    """
    phi = np.asarray(phi_leg, dtype=float)
    ls = np.asarray(ls, dtype=float)
    a_r, a_p, a_y = float(a[0]), float(a[1]), float(a[2])
    speed = math.hypot(a_r, a_p)

    # Shifting, eqs (5)-(7); sign departs from the print (module docstring, item 7).
    a_shift = c.a_shift_0 + c.a_shift_speed * speed + c.a_shift_lateral * abs(a_r)
    shift = (1.0 if "shift" in PRINTED else -1.0) * a_shift * np.sin(phi)
    leg_shift = shift
    foot_shift = c.foot_shift * shift

    # Shortening, eq (8) and gamma_Short; the window -pi <= phi_Short < pi.
    phi_short = c.v_short * _wrap_from(phi + math.pi / 2 + c.o_short, -math.pi / c.v_short)
    in_short = (phi_short >= -math.pi) & (phi_short < math.pi)
    bump_short = np.where(in_short, 0.5 * (np.cos(phi_short) + 1.0), 0.0)
    a_short = c.a_short_0 + c.a_short_speed * speed
    gamma_short = -a_short * bump_short
    # theta_FootShort: toe up during the forward swing (item 6).
    foot_short = a_p * c.c_foot_short * 2.0 * bump_short
    if "foot_short" in PRINTED:
        foot_short = -a_p * 1.25 * 2.0 * bump_short

    # Loading, eqs (9)-(11), a_Load included (item 4).
    phi_load = c.v_load * pi_cut(phi + math.pi / 2 - math.pi / c.v_short + c.o_short) - math.pi
    in_load = (phi_load >= -math.pi) & (phi_load < math.pi)
    a_load = c.a_load_0 + c.a_load_speed * (1.0 - math.cos(abs(a_p)))
    if "load" in PRINTED:
        a_load = 1.0
    gamma_load = np.where(in_load, -a_load * 0.5 * (np.cos(phi_load) + 1.0), 0.0)

    # Swinging, eqs (12)-(18); ls on foot roll, not foot pitch (item 5).
    phi_swing = c.v_swing * _wrap_from(phi + math.pi / 2 + c.o_swing, -math.pi / (2 * c.v_swing))
    th_swing = swing(phi_swing, c.v_swing)
    if "swing" in PRINTED:  # the printed -1 on the phi_Swing >= pi/2 branch
        th_swing = np.where(phi_swing >= math.pi / 2, th_swing - 2.0, th_swing)
    leg_swing_r = ls * a_r * th_swing
    leg_swing_p = a_p * th_swing
    leg_swing_y = ls * a_y * th_swing
    foot_swing_r = ls * c.foot_swing_r * a_r * th_swing
    foot_swing_p = c.foot_swing_p * a_p * th_swing
    if "foot_swing" in PRINTED:
        foot_swing_r = c.foot_swing_r * a_r * th_swing
        foot_swing_p = ls * c.foot_swing_p * a_p * th_swing

    # Balance, eqs (19)-(22); |a_y| in (22) (item 8).
    foot_bal_r = c.foot_bal_r * ls * a_r * np.cos(phi + c.foot_bal_r_phase)
    foot_bal_p = (c.foot_bal_p_0 + c.foot_bal_p_speed * a_p
                  - c.foot_bal_p_osc * a_p * np.cos(2.0 * phi + c.foot_bal_p_phase))
    leg_bal_r = (c.leg_bal_r_0 + c.leg_bal_r_lateral * (ls * a_r + abs(a_r))
                 + c.leg_bal_r_turn * (a_y if "leg_bal" in PRINTED else abs(a_y)))

    # Output, eqs (23)-(28).
    shape = np.broadcast_shapes(phi.shape, ls.shape)
    leg = np.empty((*shape, 3))
    foot = np.empty((*shape, 2))
    leg[..., 0] = leg_swing_r + leg_shift + leg_bal_r
    leg[..., 1] = leg_swing_p
    leg[..., 2] = leg_swing_y
    foot[..., 0] = foot_swing_r + foot_shift + foot_bal_r
    foot[..., 1] = foot_swing_p + foot_short + foot_bal_p
    gamma = np.broadcast_to(gamma_short + gamma_load, shape).copy()
    return leg, foot, gamma


def arm_trajectories(phi_legs: np.ndarray, a: np.ndarray, c: GaitConstants) -> np.ndarray:
    """Arm interface targets (left, right) x (roll, pitch, extension) from the legs' phases.

    Section V-C: "an arm moves synchronously with its contralateral leg": the left arm's pitch
    follows the right leg's sagittal swing theta_LegSwing^p and vice versa, scaled by
    ``arm_swing``; roll and extension hold the ``arm_roll_0`` / ``arm_extension_0`` posture.
    (The paper gives no arm equations; these are the minimal reading of that sentence.)
    """
    phi = np.asarray(phi_legs, dtype=float)
    contra = phi[..., ::-1]
    phi_swing = c.v_swing * _wrap_from(contra + math.pi / 2 + c.o_swing,
                                       -math.pi / (2 * c.v_swing))
    out = np.empty((*phi.shape, 3))
    out[..., 0] = c.arm_roll_0
    out[..., 1] = c.arm_swing * float(a[1]) * swing(phi_swing, c.v_swing)
    out[..., 2] = c.arm_extension_0
    return out
