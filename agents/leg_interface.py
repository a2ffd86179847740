"""The leg interface of Behnke (ICRA 2006), section V-A: eqs (1)-(2), exactly, and their inverse.

The leg interface is the body-part layer's abstract actuator space for a leg:

* ``leg_angle`` = (roll, pitch, yaw) rad: the angle between the pelvis plate and the line from
  the hip to the ankle. Roll > 0 moves the leg outward (away from the body's midline), pitch > 0
  moves it in front of the trunk, yaw > 0 twists the leg so that the foot points outward.
* ``foot_angle`` = (roll, pitch) rad: the foot plate against the pelvis plate, (0, 0) = parallel.
  Its roll and pitch use the same sense as the leg's (the ankle joints are parallel to the hip
  joints when the leg is straight): foot pitch > 0 lifts the toe, foot roll > 0 lifts the outer
  edge.
* ``leg_extension`` gamma in [-1, 0]: 0 = fully extended, -1 = shortened to ``eta_min`` of the
  length (eta = 1 + (1 - eta_min) * gamma). Values below -1 are accepted down to the knee limit
  (getting up needs deep knee bends); the gait itself stays in [-1, 0].

The joint angles use the paper's joint conventions, which robots/jupp.yaml adopts joint by joint
(mirrored per leg, so that a positive roll is outward on both sides):
``thigh_yaw``, ``hip_roll``, ``hip_pitch``, ``knee`` (< 0 bends the leg), ``ankle_pitch``,
``ankle_roll``. The column order of the arrays is ``LEG_JOINTS``.

Eqs (1)-(2) as printed, with R = [[cos, sin], [-sin, cos]] of theta_Thigh = theta_Leg^y::

    theta_Knee  = -2 acos(eta)
    theta_Hip   = (leg_r, leg_p) + R (0, -0.5 theta_Knee)
    theta_Ankle = (0, -0.5 theta_Knee) + R^-1 ((foot_r, foot_p) - (leg_r, leg_p))

Everything is vectorised over leading axes (one row per leg, or a whole trajectory for plots):
the per-tick path calls it with preallocated ``out`` arrays, so nothing is allocated per tick
beyond numpy's small temporaries. The inverse (joints -> interface) is exact for knee angles in
[-pi, 0]; keyframe motions (kick, get up) designed in joint space convert through it.
"""

from __future__ import annotations

import math

import numpy as np

#: Column order of joint-angle arrays returned by :func:`leg_interface_to_joints`.
LEG_JOINTS: tuple[str, ...] = (
    "thigh_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll",
)
THIGH, HIP_ROLL, HIP_PITCH, KNEE, ANKLE_PITCH, ANKLE_ROLL = range(6)

#: Paper value (section V-A): gamma = -1 shortens the leg to 87.5 % of its length.
ETA_MIN = 0.875


def gamma_limit(eta_min: float, knee_min_rad: float) -> float:
    """The most negative leg extension the knee can realise (knee_min_rad < 0 is the joint limit).

    eta = cos(knee/2) at the limit, gamma = (eta - 1) / (1 - eta_min).
    """
    if not 0.0 < eta_min < 1.0:
        raise ValueError(f"eta_min must lie in (0, 1), got {eta_min}")
    eta = np.cos(0.5 * max(knee_min_rad, -np.pi))
    return float((eta - 1.0) / (1.0 - eta_min))


def leg_interface_to_joints(
    leg_angle: np.ndarray,
    foot_angle: np.ndarray,
    leg_extension: np.ndarray | float,
    eta_min: float = ETA_MIN,
    gamma_min: float = -1.0,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Eqs (1)-(2): leg interface -> joint angles (rad), columns in ``LEG_JOINTS`` order.

    ``leg_angle[..., 3]`` (roll, pitch, yaw), ``foot_angle[..., 2]`` (roll, pitch) and
    ``leg_extension[...]`` broadcast over their leading axes. ``leg_extension`` is clipped to
    [gamma_min, 0] (a leg cannot be longer than straight, and not shorter than the knee allows)
    so that acos never sees a value outside [-1, 1]; NaN input raises instead of propagating.
    """
    leg_angle = np.asarray(leg_angle, dtype=float)
    foot_angle = np.asarray(foot_angle, dtype=float)
    gamma = np.asarray(leg_extension, dtype=float)
    if not (np.isfinite(leg_angle).all() and np.isfinite(foot_angle).all()
            and np.isfinite(gamma).all()):
        raise ValueError("leg interface received a non-finite value (NaN or inf)")
    shape = np.broadcast_shapes(leg_angle.shape[:-1], foot_angle.shape[:-1], gamma.shape)
    if out is None:
        out = np.empty((*shape, 6))
    eta = 1.0 + (1.0 - eta_min) * np.clip(gamma, gamma_min, 0.0)
    half = np.arccos(np.clip(eta, -1.0, 1.0))  # = -0.5 * theta_Knee >= 0
    yaw = leg_angle[..., 2]
    c, s = np.cos(yaw), np.sin(yaw)
    leg_r, leg_p = leg_angle[..., 0], leg_angle[..., 1]
    d_r, d_p = foot_angle[..., 0] - leg_r, foot_angle[..., 1] - leg_p
    out[..., THIGH] = yaw
    # eq (1): R (0, h) = (s h, c h)
    out[..., HIP_ROLL] = leg_r + s * half
    out[..., HIP_PITCH] = leg_p + c * half
    out[..., KNEE] = -2.0 * half
    # eq (2): R^-1 = R^T = [[c, -s], [s, c]]
    out[..., ANKLE_PITCH] = half + s * d_r + c * d_p
    out[..., ANKLE_ROLL] = c * d_r - s * d_p
    return out


def leg_interface_to_joints_one(
    leg_angle: np.ndarray,
    foot_angle: np.ndarray,
    leg_extension: float,
    eta_min: float,
    gamma_min: float,
    out: np.ndarray,
) -> np.ndarray:
    """:func:`leg_interface_to_joints` for one leg (the per-tick path of agents/leg.py).

    The same operations in the same order on Python floats: a dozen numpy calls on 0-d arrays
    cost ~20 us per leg and tick, this ~3 us. Bit-identical to the array version: ``math.cos``
    and ``math.sin`` give numpy's results, and ``acos`` stays ``np.arccos`` (numpy's own
    arccos differs from libm's in the last bit for ~10 % of arguments).
    """
    leg_r, leg_p, yaw = leg_angle.tolist()
    foot_r, foot_p = foot_angle.tolist()
    gamma = float(leg_extension)
    if not (math.isfinite(leg_r) and math.isfinite(leg_p) and math.isfinite(yaw)
            and math.isfinite(foot_r) and math.isfinite(foot_p) and math.isfinite(gamma)):
        raise ValueError("leg interface received a non-finite value (NaN or inf)")
    eta = 1.0 + (1.0 - eta_min) * min(max(gamma, gamma_min), 0.0)
    half = float(np.arccos(min(max(eta, -1.0), 1.0)))
    c, s = math.cos(yaw), math.sin(yaw)
    d_r, d_p = foot_r - leg_r, foot_p - leg_p
    out[:] = (yaw, leg_r + s * half, leg_p + c * half, -2.0 * half,
              half + s * d_r + c * d_p, c * d_r - s * d_p)
    return out


def joints_to_leg_interface(
    q: np.ndarray, eta_min: float = ETA_MIN
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact inverse of :func:`leg_interface_to_joints` for knee in [-pi, 0].

    Returns ``(leg_angle[..., 3], foot_angle[..., 2], leg_extension[...])``.
    """
    q = np.asarray(q, dtype=float)
    yaw = q[..., THIGH]
    half = -0.5 * q[..., KNEE]
    c, s = np.cos(yaw), np.sin(yaw)
    leg_r = q[..., HIP_ROLL] - s * half
    leg_p = q[..., HIP_PITCH] - c * half
    a_p = q[..., ANKLE_PITCH] - half
    a_r = q[..., ANKLE_ROLL]
    # (d_r, d_p) = R (a_r, a_p)
    d_r = c * a_r + s * a_p
    d_p = -s * a_r + c * a_p
    leg = np.stack([leg_r, leg_p, yaw], axis=-1)
    foot = np.stack([leg_r + d_r, leg_p + d_p], axis=-1)
    gamma = (np.cos(half) - 1.0) / (1.0 - eta_min)
    return leg, foot, gamma
