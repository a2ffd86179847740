"""The gait split into its components (shifting, shortening, loading, swinging, balance), and the
foot paths they produce: the data of the Fig. 3-5 equivalents (``jupp plot gait``).

Eqs (23)-(28) add the components: every leg-interface channel is a sum of a shifting, a
shortening, a loading, a swinging and a balance term. The split is not a second copy of the
equations: each component is the one implementation (:func:`gait_equations.leg_row`) evaluated
with the constants of every *other* component set to zero. Swinging has no constant of its own
to zero (it scales with the amplitudes a_Robot), so it is what remains with all the others
zeroed, and the split is exact by construction: the components add up to the gait's output
(tested), for any constants.

Foot paths: the ankle relative to the hip, from the leg interface's own geometry
(:func:`agents.leg_interface.ankle_position`: the hip-to-ankle line at the leg angle, its
length set by the leg extension).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from agents.leg_interface import ETA_MIN, ankle_position
from behaviors.body.gait_equations import LEG_SIGN, GaitConstants, leg_phases, leg_trajectories

#: the constants that are zero when a component is switched off (printed variants aside)
COMPONENT_CONSTANTS: dict[str, tuple[str, ...]] = {
    "shifting": ("a_shift_0", "a_shift_speed", "a_shift_lateral"),
    "shortening": ("a_short_0", "a_short_speed", "c_foot_short"),
    "loading": ("a_load_0", "a_load_speed"),
    "balance": ("foot_bal_r", "foot_bal_p_0", "foot_bal_p_speed", "foot_bal_p_osc",
                "leg_bal_r_0", "leg_bal_r_lateral", "leg_bal_r_turn"),
}
COMPONENTS = ("shifting", "shortening", "loading", "swinging", "balance")
#: leg-interface channels, in leg_row's order: (key, mathtext label)
CHANNELS = (
    ("leg_roll", r"$\theta_{Leg}^{r}$ [rad]"),
    ("leg_pitch", r"$\theta_{Leg}^{p}$ [rad]"),
    ("leg_yaw", r"$\theta_{Leg}^{y}$ [rad]"),
    ("foot_roll", r"$\theta_{Foot}^{r}$ [rad]"),
    ("foot_pitch", r"$\theta_{Foot}^{p}$ [rad]"),
    ("extension", r"$\gamma$ (leg extension)"),
)


def _stack(phi_trunk: np.ndarray, a: tuple[float, float, float], c: GaitConstants) -> np.ndarray:
    """leg_row over the trunk phase for both legs: ``[N, 2 legs, 6 channels]``."""
    leg, foot, gamma = leg_trajectories(leg_phases(phi_trunk), np.asarray(a, float), c, LEG_SIGN)
    return np.concatenate([leg, foot, gamma[..., None]], axis=-1)


def _without(c: GaitConstants, names: tuple[str, ...]) -> GaitConstants:
    return replace(c, **{n: 0.0 for n in names})


def components(phi_trunk: np.ndarray, a: tuple[float, float, float], c: GaitConstants
               ) -> dict[str, np.ndarray]:
    """Each component's contribution ``[N, 2, 6]`` and their sum ``total`` (the gait's output).

    Exact for the gait as implemented (the paper's corrections included); with printed variants
    switched on the components may not add up, so they are refused.
    """
    if c.printed:
        raise ValueError("the component split needs the corrected equations (printed: [])")
    total = _stack(phi_trunk, a, c)
    everything = tuple(n for names in COMPONENT_CONSTANTS.values() for n in names)
    swinging = _stack(phi_trunk, a, _without(c, everything))
    out = {"swinging": swinging}
    for comp, names in COMPONENT_CONSTANTS.items():
        out[comp] = total - _stack(phi_trunk, a, _without(c, names))
    out = {k: out[k] for k in COMPONENTS}
    out["total"] = total
    return out


def foot_paths(phi_trunk: np.ndarray, a: tuple[float, float, float], c: GaitConstants,
               eta_min: float = ETA_MIN) -> np.ndarray:
    """Ankle positions relative to the hip, REP-103 trunk frame, ``[N, 2 legs, 3]`` in m."""
    leg, _, gamma = leg_trajectories(leg_phases(phi_trunk), np.asarray(a, float), c, LEG_SIGN)
    return ankle_position(leg, gamma, LEG_SIGN, c.leg_length_m, eta_min)


def flat(y: np.ndarray, tol: float = 1e-6) -> bool:
    """Whether a channel is constant over the cycle (drawn as a note, not a panel)."""
    return bool(np.ptp(y) < tol)


def one_cycle(n: int = 721) -> np.ndarray:
    """phi_Trunk over one gait cycle (two steps), -pi to pi."""
    return np.linspace(-math.pi, math.pi, n)
