"""The per-tick evaluation of eqs (5)-(28) for two legs and two arms, in scalar ``math``.

behaviors/gait_equations.py is the reference: vectorised numpy, readable, used by the plots and
the tests. At 83.3 Hz the gait evaluates just two legs, where numpy's per-call overhead
dominates (~200 us per tick for ~60 small-array calls); this module computes the same numbers
with plain floats into preallocated arrays (~20 us), so the gait costs less than the physics.
tests/gait/test_gait_tick.py checks it equal to the reference (including the printed variants
of :data:`behaviors.gait_equations.PRINTED`) on random phases and commands.
"""

from __future__ import annotations

import math

import numpy as np

from behaviors.gait_equations import PRINTED, GaitConstants

_PI = math.pi
_TWO_PI = 2.0 * math.pi


def _wrap_from(x: float, lo: float) -> float:
    return (x - lo) % _TWO_PI + lo


def _swing(phi: float, b: float) -> float:
    if phi >= _PI / 2:
        return b * (phi - _PI / 2) + 1.0
    if phi >= -_PI / 2:
        return math.sin(phi)
    return b * (phi + _PI / 2) - 1.0


def body_targets(phi_trunk: float, a: np.ndarray, c: GaitConstants, legs: np.ndarray,
                 arms: np.ndarray) -> None:
    """Fill ``legs[2, 6]`` (leg r, p, y, foot r, p, gamma) and ``arms[2, 3]`` for (left, right)."""
    a_r, a_p, a_y = float(a[0]), float(a[1]), float(a[2])
    speed = math.hypot(a_r, a_p)
    printed = PRINTED
    a_shift = c.a_shift_0 + c.a_shift_speed * speed + c.a_shift_lateral * abs(a_r)
    shift_sign = 1.0 if "shift" in printed else -1.0
    a_short = c.a_short_0 + c.a_short_speed * speed
    c_fs = -1.25 if "foot_short" in printed else c.c_foot_short
    a_load = 1.0 if "load" in printed else c.a_load_0 + c.a_load_speed * (1.0 - math.cos(abs(a_p)))
    b = -2.0 / (2.0 * _PI * c.v_swing - _PI)
    swings = [0.0, 0.0]
    turn = a_y if "leg_bal" in printed else abs(a_y)
    for i, (ls, offset) in enumerate(((-1.0, _PI / 2), (1.0, -_PI / 2))):
        phi = (phi_trunk + offset + _PI) % _TWO_PI - _PI
        shift = shift_sign * a_shift * math.sin(phi)
        ps = c.v_short * _wrap_from(phi + _PI / 2 + c.o_short, -_PI / c.v_short)
        bump = 0.5 * (math.cos(ps) + 1.0) if -_PI <= ps < _PI else 0.0
        pl = c.v_load * ((phi + _PI / 2 - _PI / c.v_short + c.o_short + _PI) % _TWO_PI - _PI) - _PI
        load = -a_load * 0.5 * (math.cos(pl) + 1.0) if -_PI <= pl < _PI else 0.0
        pw = c.v_swing * _wrap_from(phi + _PI / 2 + c.o_swing, -_PI / (2 * c.v_swing))
        th = _swing(pw, b)
        swings[i] = th
        if "swing" in printed and pw >= _PI / 2:
            th -= 2.0
        if "foot_swing" in printed:
            fsw_r, fsw_p = c.foot_swing_r * a_r * th, ls * c.foot_swing_p * a_p * th
        else:
            fsw_r, fsw_p = ls * c.foot_swing_r * a_r * th, c.foot_swing_p * a_p * th
        row = legs[i]
        row[0] = (ls * a_r * th + shift + c.leg_bal_r_0
                  + c.leg_bal_r_lateral * (ls * a_r + abs(a_r)) + c.leg_bal_r_turn * turn)
        row[1] = a_p * th
        row[2] = ls * a_y * th
        row[3] = fsw_r + c.foot_shift * shift + c.foot_bal_r * ls * a_r * math.cos(
            phi + c.foot_bal_r_phase)
        row[4] = (fsw_p + a_p * c_fs * 2.0 * bump + c.foot_bal_p_0 + c.foot_bal_p_speed * a_p
                  - c.foot_bal_p_osc * a_p * math.cos(2.0 * phi + c.foot_bal_p_phase))
        row[5] = -a_short * bump + load
    for i in (0, 1):
        arm = arms[i]
        arm[0] = c.arm_roll_0
        arm[1] = c.arm_swing * a_p * swings[1 - i]  # the contralateral leg's swing
        arm[2] = c.arm_extension_0
