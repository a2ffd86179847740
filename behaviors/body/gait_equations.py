"""The omnidirectional gait of Behnke (ICRA 2006), eqs (3)-(28), as pure functions.

Nothing here knows about agents, layers or simulation: every function maps a gait phase and the
swing amplitudes a_Robot = (a_r, a_p, a_y) to leg-interface values. The equations are written
once, on plain floats (:func:`leg_row`), because the gait evaluates just two legs per tick, where
numpy's per-call overhead would dominate; :func:`leg_trajectories` and :func:`arm_trajectories`
loop that one implementation over arrays for the plots and the tests. The behavior wrapper
(behaviors/body/gait.py) adds the clock, the command ramp, the fade-in and the framework plumbing.

Conventions (those of the leg interface, agents/leg_interface.py): per-leg roll and yaw are
mirrored (> 0 = outward on both legs), pitch > 0 = forward / toe up. The leg sign is ls = -1 for
the left leg and +1 for the right leg, as printed; with it, eqs (14) and (16) make a_r > 0 walk
to the **right** and a_y > 0 turn **clockwise** (to the right, seen from above), and a_p > 0
walk forward. v_Robot = (v_x, v_y, v_theta) has the same signs (eqs (3)-(4)).

Where this code departs from the printed equations (numbers are the items of docs/paper-notes.md,
which gives the reasons, the variant name that restores the printed form and the test of each):

1. Clock rate: phi_Trunk advances by pi * psi rad/s (two steps per 2 pi cycle), see
   :func:`trunk_phase`.
2. Which leg leads: phi_Leg = phi_Trunk + pi/2 for the left leg and - pi/2 for the right leg
   (the left leg is shortened around phi_Trunk = -pi, the right one around phi_Trunk = 0).
3. Eq (13): the branch for phi_Swing >= pi/2 is b (phi_Swing - pi/2) **+ 1** (printed: - 1, which
   jumps by 2); the branch below -pi/2 is written continuous too (**- 1**, printed + 1), though
   the phase window of eq (12) never reaches it.
4. Eq (11): gamma_Load = **-a_Load** * 0.5 (cos(phi_Load) + 1); the printed form drops a_Load.
5. Eqs (17)/(18): the leg sign multiplies the foot *roll* (17), not the foot *pitch* (18) -- the
   printed placement breaks left/right mirror symmetry of sideways and of forward walking.
6. theta_FootShort: **+** a_p * c_FootShort (cos(phi_Short) + 1): the toe goes up during the
   forward swing with our foot-pitch convention (printed sign: toe down), and c_FootShort =
   **0.125** (printed 1.25): 1.25 lifts the toe by 0.62 rad (36 deg) at a_p = 0.25, so the heel
   hits the carpet mid-swing.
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
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

LEFT, RIGHT = 0, 1
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = math.pi / 2
#: The departures that can be undone, by name: ``GaitConstants.printed`` (the gait param
#: ``printed``) lists those to compute as printed, for the evidence runs of
#: ``jupp bench walk --evidence`` and the tests. Empty in normal use.
PRINTED_VARIANTS: dict[str, str] = {
    "shift": "eq (5): the printed sign of theta_Shift (item 7)",
    "swing": "eq (13): the printed - 1 on the phi_Swing >= pi/2 branch (item 3)",
    "load": "eq (11): gamma_Load without a_Load, i.e. a_Load = 1 (item 4)",
    "foot_swing": "eqs (17)/(18): the leg sign on the foot pitch instead of the roll (item 5)",
    "foot_short": "theta_FootShort: the printed sign and c_FootShort = 1.25 (item 6)",
    "leg_bal": "eq (22): the printed a_y instead of |a_y| (item 8)",
}
#: ls per leg index (LEFT, RIGHT), as printed below eq (18).
LEG_SIGN = np.array([-1.0, 1.0])
#: Phase offset of each leg against the trunk clock (item 2).
LEG_PHASE_OFFSET = np.array([math.pi / 2, -math.pi / 2])
_LEG_SIGN = tuple(LEG_SIGN.tolist())
_LEG_OFFSET = tuple(LEG_PHASE_OFFSET.tolist())


@dataclass(frozen=True)
class GaitConstants:
    """Every constant of eqs (3)-(28), named after the paper (defaults = the printed values,
    except where docs/paper-notes.md says otherwise).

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
    # exponent q of the combined limit sum |a_i / a_i_max|^q <= 1: 1 is the diamond, q < 1
    # draws combinations further in while each axis alone keeps its bound
    envelope_q: float = 1.0
    # Arms (section V-C: "an arm moves synchronously with its contralateral leg")
    arm_swing: float = 1.0        # arm pitch per unit of the contralateral leg's pitch swing
    arm_roll_0: float = 0.15      # rad outward, keeps the arms clear of the swaying hips
    arm_extension_0: float = -0.3  # slight elbow bend
    trunk_pitch_0: float = 0.0    # rad, trunk joint while walking
    # names of PRINTED_VARIANTS to compute as printed instead of as corrected (evidence runs)
    printed: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        unknown = sorted(set(self.printed) - set(PRINTED_VARIANTS))
        if unknown:
            raise ValueError(f"unknown printed variant(s) {unknown}; "
                             f"known: {sorted(PRINTED_VARIANTS)}")
        object.__setattr__(self, "printed", frozenset(self.printed))
        # what the tick would otherwise recompute from the constants (see Derived)
        object.__setattr__(self, "derived", _derive(self))


def pi_cut(x: np.ndarray | float) -> np.ndarray:
    """Map to [-pi, pi) by adding multiples of 2 pi (the paper's piCut)."""
    return np.mod(np.asarray(x) + math.pi, 2.0 * math.pi) - math.pi


def trunk_phase(t_s: np.ndarray | float, psi: float, phi0: float = 0.0) -> np.ndarray:
    """The central clock phi_Trunk in [-pi, pi) at time t (pi * psi rad/s, paper-notes item 1)."""
    return pi_cut(phi0 + math.pi * psi * np.asarray(t_s))


def leg_phases(phi_trunk: np.ndarray | float) -> np.ndarray:
    """phi_Leg for (left, right): shape (..., 2) (docs/paper-notes.md item 2)."""
    return pi_cut(np.asarray(phi_trunk)[..., None] + LEG_PHASE_OFFSET)


def swing_amplitudes(v: np.ndarray, c: GaitConstants, out: np.ndarray | None = None) -> np.ndarray:
    """Eqs (3)-(4): v_Robot (v_x m/s right, v_y m/s forward, v_theta rad/s clockwise) -> a_Robot.

    The asin argument is limited to the envelope first, so any finite command maps to a finite,
    feasible amplitude; :func:`limit_amplitudes` then limits the combination.
    """
    v_x, v_y, v_theta = np.asarray(v, dtype=float).tolist()
    if out is None:
        out = np.empty(3)
    out[0], out[1], out[2] = swing_amplitudes_of(v_x, v_y, v_theta, c)
    return out


def swing_amplitudes_of(v_x: float, v_y: float, v_theta: float, c: GaitConstants
                        ) -> tuple[float, float, float]:
    """:func:`swing_amplitudes` on plain floats, the form the gait's tick calls: Python floats
    do the same IEEE operations as numpy scalars without their per-operation cost."""
    scale = c.psi * c.leg_length_m
    d = c.derived
    x, y = v_x / scale, v_y / scale
    # clip(x, lo, hi) as two comparisons, the result of min(max(x, lo), hi) bit for bit
    x = d.sin_r_min if x < d.sin_r_min else x
    y = d.sin_p_min if y < d.sin_p_min else y
    return limit_amplitudes_of(math.asin(d.sin_r_max if x > d.sin_r_max else x),
                               math.asin(d.sin_p_max if y > d.sin_p_max else y),
                               v_theta / c.psi, c)


def velocity_of(a: np.ndarray, c: GaitConstants) -> np.ndarray:
    """Inverse of eqs (3)-(4): the walking velocity a_Robot commands (for odometry, benches)."""
    scale = c.psi * c.leg_length_m
    return np.array([scale * math.sin(a[0]), scale * math.sin(a[1]), c.psi * a[2]])


def limit_amplitudes(a: np.ndarray, c: GaitConstants, out: np.ndarray | None = None) -> np.ndarray:
    """Limit a_Robot to the envelope: each axis to its bound, then the normalised sum to 1.

    The combined limit |a_r/a_r_max| + |a_p/a_p_lim| + |a_y/a_y_max| <= 1 (a diamond) reflects
    that combinations are harder than single directions (forward + sideways above all); with
    ``envelope_q`` < 1 the sum is of the q-th powers, a star that draws combinations further
    in (a gait tuned for speed along each axis falls on the diamond's surface).
    Non-finite input raises: a NaN command is a bug upstream, not something to walk with.
    """
    if out is None:
        out = np.empty(3)
    a0, a1, a2 = a.tolist() if isinstance(a, np.ndarray) else (float(x) for x in a)
    out[0], out[1], out[2] = limit_amplitudes_of(a0, a1, a2, c)
    return out


def limit_amplitudes_of(a0: float, a1: float, a2: float, c: GaitConstants
                        ) -> tuple[float, float, float]:
    """:func:`limit_amplitudes` on plain floats (a_r, a_p, a_y).

    The bounds as conditional expressions, not ``min(max(x, lo), hi)``: the same result bit for
    bit (NaN cannot reach them), at a fraction of the builtins' call cost: 0.88 us -> 0.32 us
    per call (CPU time, one process, before / after), twice per gait tick."""
    if not math.isfinite(a0 + a1 + a2):
        raise ValueError(f"gait command a_Robot is not finite: {np.array([a0, a1, a2])!r}")
    r_max, p_min, p_max, y_max = c.a_r_max, c.a_p_min, c.a_p_max, c.a_y_max
    a_r = -r_max if a0 < -r_max else a0
    a_r = r_max if a_r > r_max else a_r
    a_p = p_min if a1 < p_min else a1
    a_p = p_max if a_p > p_max else a_p
    a_y = -y_max if a2 < -y_max else a2
    a_y = y_max if a_y > y_max else a_y
    p_lim = p_max if a_p >= 0.0 else -p_min
    q = c.envelope_q
    if q == 1.0:
        norm = abs(a_r) / r_max + abs(a_p) / p_lim + abs(a_y) / y_max
        if norm > 1.0:
            k = 1.0 / norm
            return a_r * k, a_p * k, a_y * k
        return a_r, a_p, a_y  # * 1.0 changes no float
    norm = (abs(a_r) / r_max) ** q + (abs(a_p) / p_lim) ** q + (abs(a_y) / y_max) ** q
    if norm > 1.0:
        k = norm ** (-1.0 / q)  # sum |k a_i / a_i_max|^q = 1: on the surface, same direction
        return a_r * k, a_p * k, a_y * k
    return a_r, a_p, a_y


#: What the tick needs of the constants beyond their values, computed once per
#: :class:`GaitConstants` (``c.derived``): the sign of eq (5) (+1 printed, item 7), the
#: theta_FootShort coefficient (item 6), the printed-variant flags of eqs (11), (13), (17)/(18)
#: and (22), the phase windows of eqs (8), (9), (12) (-pi / v_short, pi / v_short,
#: -pi / (2 v_swing)), eq (13)'s slope and eq (3)'s limits of the asin argument.
_FLAGS = ("load_printed", "swing_printed", "foot_swing_printed", "leg_bal_printed")
_BOUNDS = ("lo_short", "pi_v_short", "lo_swing", "b_swing", "sin_r_min", "sin_r_max",
           "sin_p_min", "sin_p_max")
Derived = NamedTuple("Derived", [("shift_sign", float), ("c_fs", float)]
                     + [(n, bool) for n in _FLAGS] + [(n, float) for n in _BOUNDS])


def _derive(c: GaitConstants) -> Derived:
    p = c.printed
    return Derived(1.0 if "shift" in p else -1.0, -1.25 if "foot_short" in p else c.c_foot_short,
                   "load" in p, "swing" in p, "foot_swing" in p, "leg_bal" in p,
                   -_PI / c.v_short, _PI / c.v_short, -_PI / (2 * c.v_swing),
                   -2.0 / (2.0 * _PI * c.v_swing - _PI),
                   -math.sin(c.a_r_max), math.sin(c.a_r_max), math.sin(c.a_p_min),
                   math.sin(c.a_p_max))


def _swing(phi: float, b: float) -> float:
    """Eq (13) on one phase with b = -2 / (2 pi v_Swing - pi), the +1 fix included (item 3)."""
    if phi >= _HALF_PI:
        return b * (phi - _HALF_PI) + 1.0  # printed: ... - 1
    if phi >= -_HALF_PI:
        return math.sin(phi)
    return b * (phi + _HALF_PI) - 1.0


def swing(phi_swing: np.ndarray | float, v_swing: float) -> np.ndarray | float:
    """Eq (13) with the +1 fix on the phi_Swing >= pi/2 branch (docs/paper-notes.md, item 3).

    b = -2 / (2 pi v_Swing - pi) makes the linear return cover -2 over the remaining
    2 pi v_Swing - pi of swing phase, so the curve is continuous at +-pi/2 and over the cycle.
    Elementwise on arrays (plots, tests); the gait itself calls the scalar form.
    """
    b = -2.0 / (2.0 * _PI * v_swing - _PI)
    if np.ndim(phi_swing) == 0:
        return _swing(float(phi_swing), b)
    return np.vectorize(_swing, otypes=[float])(phi_swing, b)


def _amplitude_terms(a_r: float, a_p: float, a_y: float, c: GaitConstants) -> tuple:
    """The factors of eqs (5)-(22) that depend on a_Robot only, the same for both legs."""
    d = c.derived
    speed = math.hypot(a_r, a_p)
    abs_r = abs(a_r)
    a_shift = c.a_shift_0 + c.a_shift_speed * speed + c.a_shift_lateral * abs_r
    a_load = 1.0 if d.load_printed else c.a_load_0 + c.a_load_speed * (1.0 - math.cos(abs(a_p)))
    turn = a_y if d.leg_bal_printed else abs(a_y)
    return (d.shift_sign * a_shift, -(c.a_short_0 + c.a_short_speed * speed), -a_load * 0.5,
            a_p * d.c_fs * 2.0, c.foot_swing_r * a_r, c.foot_swing_p * a_p,
            c.foot_bal_p_speed * a_p, c.foot_bal_p_osc * a_p,
            c.leg_bal_r_turn * turn, abs_r)


def leg_row(phi: float, ls: float, a_r: float, a_p: float, a_y: float, c: GaitConstants,
            row: np.ndarray, terms: tuple | None = None) -> float:
    """Eqs (5)-(28) for one leg at phase ``phi`` (= phi_Leg) with leg sign ``ls``.

    Fills ``row[0:6]`` = (leg roll, pitch, yaw, foot roll, pitch, gamma) and returns the leg's
    theta_Swing of eq (13) (before any printed variant), which the contralateral arm follows.
    This is the only implementation of the equations: the gait calls it twice per tick on plain
    floats (numpy's per-call overhead on two legs would cost ten times as much, see
    :func:`body_targets`), and :func:`leg_trajectories` loops it over arrays for plots and tests.
    ``terms``: :func:`_amplitude_terms` of (a_r, a_p, a_y), when the caller evaluates both legs.

    Every expression keeps the operands and the order of the printed one (so the results are
    the same bit for bit); what depends only on the constants (``c.derived``) or only on a_Robot
    (``terms``, shared by both legs) is computed once: :func:`body_targets` 4.4 us -> 3.6 us
    per tick (CPU time, one process, before / after).
    """
    d = c.derived
    (shift_k, neg_short, neg_half_load, short_p, fsw_r_k, fsw_p_k, bal_p, bal_p_osc, bal_turn,
     abs_r) = _amplitude_terms(a_r, a_p, a_y, c) if terms is None else terms
    h = phi + _HALF_PI
    # Shifting, eqs (5)-(7); the sign departs from the print (item 7).
    shift = shift_k * math.sin(phi)
    # Shortening, eq (8) and gamma_Short, in the window -pi <= phi_Short < pi; theta_FootShort
    # lifts the toe during the forward swing (item 6).
    lo = d.lo_short
    ps = c.v_short * ((h + c.o_short - lo) % _TWO_PI + lo)
    bump = 0.5 * (math.cos(ps) + 1.0) if -_PI <= ps < _PI else 0.0
    # Loading, eqs (9)-(11), a_Load included (item 4).
    pl = c.v_load * ((h - d.pi_v_short + c.o_short + _PI) % _TWO_PI - _PI) - _PI
    load = neg_half_load * (math.cos(pl) + 1.0) if -_PI <= pl < _PI else 0.0
    # Swinging, eqs (12)-(18); ls on the foot roll, not on the foot pitch (item 5).
    lo = d.lo_swing
    pw = c.v_swing * ((h + c.o_swing - lo) % _TWO_PI + lo)
    th0 = th = _swing(pw, d.b_swing)
    if d.swing_printed and pw >= _HALF_PI:
        th -= 2.0
    ls_r = ls * a_r
    if d.foot_swing_printed:
        fsw_r, fsw_p = fsw_r_k * th, ls * c.foot_swing_p * a_p * th
    else:
        fsw_r, fsw_p = ls * c.foot_swing_r * a_r * th, fsw_p_k * th
    # Balance, eqs (19)-(22); |a_y| in (22) (item 8). Output, eqs (23)-(28).
    row[0] = ls_r * th + shift + c.leg_bal_r_0 + c.leg_bal_r_lateral * (ls_r + abs_r) + bal_turn
    row[1] = a_p * th
    row[2] = ls * a_y * th
    row[3] = fsw_r + c.foot_shift * shift + c.foot_bal_r * ls * a_r * math.cos(
        phi + c.foot_bal_r_phase)
    row[4] = (fsw_p + short_p * bump + c.foot_bal_p_0 + bal_p
              - bal_p_osc * math.cos(2.0 * phi + c.foot_bal_p_phase))
    row[5] = neg_short * bump + load
    return th0


def _arm_row(th_contra: float, a_p: float, c: GaitConstants, arm: np.ndarray) -> None:
    """Section V-C, "an arm moves synchronously with its contralateral leg": the arm's pitch
    follows that leg's sagittal swing theta_LegSwing^p scaled by ``arm_swing``; roll and
    extension hold ``arm_roll_0`` / ``arm_extension_0``. (The paper gives no arm equations;
    this is the minimal reading of that sentence.)"""
    arm[0] = c.arm_roll_0
    arm[1] = c.arm_swing * a_p * th_contra
    arm[2] = c.arm_extension_0


def body_targets(phi_trunk: float, a: np.ndarray | tuple[float, float, float], c: GaitConstants,
                 legs: np.ndarray, arms: np.ndarray) -> None:
    """The gait's tick: fill ``legs[2, 6]`` (see :func:`leg_row`) and ``arms[2, 3]`` (roll, pitch,
    extension) for (left, right) at trunk phase ``phi_trunk``.

    Plain floats on purpose: measured per call at this size (two legs, two arms), 4.5 us here
    against 60 us for the same equations as numpy expressions on shape-(2,) arrays.
    """
    a_r, a_p, a_y = float(a[0]), float(a[1]), float(a[2])
    terms = _amplitude_terms(a_r, a_p, a_y, c)
    phi = (phi_trunk + _LEG_OFFSET[LEFT] + _PI) % _TWO_PI - _PI  # leg_phases, on one float
    th_left = leg_row(phi, _LEG_SIGN[LEFT], a_r, a_p, a_y, c, legs[LEFT], terms)
    phi = (phi_trunk + _LEG_OFFSET[RIGHT] + _PI) % _TWO_PI - _PI
    th_right = leg_row(phi, _LEG_SIGN[RIGHT], a_r, a_p, a_y, c, legs[RIGHT], terms)
    _arm_row(th_right, a_p, c, arms[LEFT])
    _arm_row(th_left, a_p, c, arms[RIGHT])


def leg_trajectories(
    phi_leg: np.ndarray,
    a: np.ndarray,
    c: GaitConstants,
    ls: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`leg_row` over arrays: legs of phase ``phi_leg`` and sign ``ls`` (broadcast, shape S).

    ``a`` is (a_r, a_p, a_y), scalars. Returns ``(leg_angle[S, 3], foot_angle[S, 2],
    leg_extension[S])``.
    """
    phi, sign = np.broadcast_arrays(np.asarray(phi_leg, dtype=float), np.asarray(ls, dtype=float))
    a_r, a_p, a_y = float(a[0]), float(a[1]), float(a[2])
    out = np.empty((phi.size, 6))
    for k, (p, s) in enumerate(zip(phi.ravel().tolist(), sign.ravel().tolist(), strict=True)):
        leg_row(p, s, a_r, a_p, a_y, c, out[k])
    out = out.reshape((*phi.shape, 6))
    return out[..., :3], out[..., 3:5], out[..., 5]


def arm_trajectories(phi_legs: np.ndarray, a: np.ndarray, c: GaitConstants) -> np.ndarray:
    """Arm targets (left, right) x (roll, pitch, extension) from the legs' phases ``[..., 2]``,
    as :func:`body_targets` computes them."""
    phi = np.asarray(phi_legs, dtype=float)
    a_r, a_p, a_y = float(a[0]), float(a[1]), float(a[2])
    flat = phi.reshape(-1, 2).tolist()
    out = np.empty((len(flat), 2, 3))
    row = np.empty(6)
    for k, pair in enumerate(flat):
        th = [leg_row(pair[i], _LEG_SIGN[i], a_r, a_p, a_y, c, row) for i in (LEFT, RIGHT)]
        _arm_row(th[RIGHT], a_p, c, out[k, LEFT])
        _arm_row(th[LEFT], a_p, c, out[k, RIGHT])
    return out.reshape((*phi.shape, 3))
