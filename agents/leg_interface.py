"""The leg interface of Behnke (ICRA 2006), section V-A: eqs (1)-(2), exactly, and their inverse.

The leg interface is the body-part layer's abstract actuator space for a leg, one named vector
:data:`LEG_COMMAND` (the leg agent's ``leg_command`` actuator and the trunk's per-leg rows):

* ``leg_roll_rad``, ``leg_pitch_rad``, ``leg_yaw_rad``: the angle between the pelvis plate and
  the line from the hip to the ankle. Roll > 0 moves the leg outward (away from the body's
  midline), pitch > 0 moves it in front of the trunk, yaw > 0 twists the leg so that the foot
  points outward.
* ``foot_roll_rad``, ``foot_pitch_rad``: the foot plate against the pelvis plate, 0 = parallel.
  Its roll and pitch use the same sense as the leg's (the ankle joints are parallel to the hip
  joints when the leg is straight): foot pitch > 0 lifts the toe, foot roll > 0 lifts the outer
  edge.
* ``leg_extension`` gamma in [-1, 0]: 0 = fully extended, -1 = shortened to ``eta_min`` of the
  length (eta = 1 + (1 - eta_min) * gamma). Values below -1 are accepted down to the knee limit
  (getting up needs deep knee bends); the gait itself stays in [-1, 0].

Signs against REP-103 (x forward, y left, z up, counter-clockwise positive). The interface is
the paper's and mirror-symmetric: one number means the same motion on either leg, which is what
eqs (5)-(28) and the keyframe mirror rely on, so it cannot be REP-103 on both legs at once. In
REP-103 rotations of the trunk frame:

* left leg: ``leg_roll_rad`` and ``foot_roll_rad`` are +roll about x (outward = to the left),
  ``leg_yaw_rad`` is +yaw about z (toe to the left); ``leg_pitch_rad`` and ``foot_pitch_rad`` are
  -pitch about y (a positive REP-103 pitch swings the foot backward and the toe down).
* right leg: roll and yaw are the negated REP-103 angles (outward = to the right, toe to the
  right), pitch as on the left (-pitch about y).

The joint angles use the paper's joint conventions, which robots/jupp.yaml adopts joint by joint
(mirrored per leg, so that a positive roll is outward on both sides):
``thigh_yaw``, ``hip_roll``, ``hip_pitch``, ``knee`` (< 0 bends the leg), ``ankle_pitch``,
``ankle_roll``. The column order of the arrays is ``LEG_JOINTS``.

Eqs (1)-(2) as printed, with R = [[cos, sin], [-sin, cos]] of theta_Thigh = theta_Leg^y::

    theta_Knee  = -2 acos(eta)
    theta_Hip   = (leg_r, leg_p) + R (0, -0.5 theta_Knee)
    theta_Ankle = (0, -0.5 theta_Knee) + R^-1 ((foot_r, foot_p) - (leg_r, leg_p))

Eqs (1)-(2) are written once, on plain floats (:func:`leg_to_joints`, the per-tick path of the
leg agent); :func:`leg_interface_to_joints` loops it over leading axes (one row per leg, or a
whole trajectory). The inverse (joints -> interface) is exact for knee angles in [-pi, 0];
keyframe motions (kick, get up) designed in joint space convert through it.
"""

from __future__ import annotations

import math

import numpy as np

from framework import Fields

#: One leg's command, in the order eqs (1)-(2) take it (:func:`leg_to_joints`).
LEG_COMMAND = Fields(leg_roll_rad="rad", leg_pitch_rad="rad", leg_yaw_rad="rad",
                     foot_roll_rad="rad", foot_pitch_rad="rad", leg_extension="1")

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
    ``leg_extension[...]`` broadcast over their leading axes; :func:`leg_to_joints` on each leg.
    """
    leg_angle = np.asarray(leg_angle, dtype=float)
    foot_angle = np.asarray(foot_angle, dtype=float)
    gamma = np.asarray(leg_extension, dtype=float)
    shape = np.broadcast_shapes(leg_angle.shape[:-1], foot_angle.shape[:-1], gamma.shape)
    if out is None:
        out = np.empty((*shape, 6))
    legs = np.broadcast_to(leg_angle, (*shape, 3)).reshape(-1, 3).tolist()
    feet = np.broadcast_to(foot_angle, (*shape, 2)).reshape(-1, 2).tolist()
    gammas = np.broadcast_to(gamma, shape).ravel().tolist()
    flat = out.reshape(-1, 6)
    for k, (leg, foot, g) in enumerate(zip(legs, feet, gammas, strict=True)):
        flat[k] = leg_to_joints(*leg, *foot, g, eta_min, gamma_min)
    if not np.shares_memory(flat, out):
        out[...] = flat.reshape(out.shape)
    return out


def leg_to_joints(leg_r: float, leg_p: float, yaw: float, foot_r: float, foot_p: float,
                  gamma: float, eta_min: float, gamma_min: float
                  ) -> tuple[float, float, float, float, float, float]:
    """Eqs (1)-(2) for one leg: the joint angles in ``LEG_JOINTS`` order.

    ``gamma`` is clipped to [gamma_min, 0] (a leg cannot be longer than straight, and not
    shorter than the knee allows) so that acos never sees a value outside [-1, 1]; NaN input
    raises instead of propagating. Written on plain floats because the leg agent converts one
    leg per tick: measured per call, 1.6 us against 18 us for the same operations as numpy
    expressions on one leg's arrays. ``acos`` is numpy's (``np.arccos``), which differs from
    libm's in the last bit for ~10 % of arguments; keeping it keeps the joint targets of every
    earlier run bit for bit.
    """
    if not (math.isfinite(leg_r) and math.isfinite(leg_p) and math.isfinite(yaw)
            and math.isfinite(foot_r) and math.isfinite(foot_p) and math.isfinite(gamma)):
        raise ValueError("leg interface received a non-finite value (NaN or inf)")
    # the bounds as comparisons: what min(max(x, lo), hi) gives, bit for bit (x is finite
    # here); 0.92 us -> 0.49 us per call (CPU time, one process, before / after)
    g = gamma_min if gamma < gamma_min else gamma
    eta = 1.0 + (1.0 - eta_min) * (0.0 if g > 0.0 else g)
    eta = -1.0 if eta < -1.0 else (1.0 if eta > 1.0 else eta)
    half = float(np.arccos(eta))  # = -0.5 * theta_Knee >= 0
    c, s = math.cos(yaw), math.sin(yaw)
    d_r, d_p = foot_r - leg_r, foot_p - leg_p
    # eq (1): theta_Hip = leg + R (0, h) = leg + (s h, c h); eq (2) with R^-1 = R^T
    return (yaw, leg_r + s * half, leg_p + c * half, -2.0 * half,
            half + s * d_r + c * d_p, c * d_r - s * d_p)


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
    gamma = (np.cos(half) - 1.0) / (1.0 - eta_min)
    if q.ndim == 1:  # one leg (a motion's tick): the same values, without np.stack's generality
        return np.array((leg_r, leg_p, yaw)), np.array((leg_r + d_r, leg_p + d_p)), gamma
    leg = np.stack([leg_r, leg_p, yaw], axis=-1)
    foot = np.stack([leg_r + d_r, leg_p + d_p], axis=-1)
    return leg, foot, gamma


def ankle_position(leg_angle: np.ndarray, leg_extension: np.ndarray, ls: np.ndarray,
                   leg_length_m: float, eta_min: float = ETA_MIN) -> np.ndarray:
    """The leg interface's forward kinematics: the ankle relative to the hip, REP-103 trunk
    frame (x forward, y left, z up), ``[..., 3]`` in m.

    The hip-to-ankle line has the leg angle's roll and pitch (yaw turns the leg about that line
    and moves no ankle) and the length ``eta * leg_length_m``, eta = 1 + (1 - eta_min) gamma.
    ``ls`` is the leg sign (-1 left, +1 right): roll > 0 is outward, i.e. +y on the left leg and
    -y on the right; pitch > 0 moves the ankle forward on both.
    """
    leg_angle = np.asarray(leg_angle, dtype=float)
    eta = 1.0 + (1.0 - eta_min) * np.asarray(leg_extension, dtype=float)
    length = eta * leg_length_m
    roll, pitch = leg_angle[..., 0], leg_angle[..., 1]
    outward = -np.asarray(ls, dtype=float)  # +1 on the left leg: outward is +y
    out = np.empty((*np.broadcast_shapes(roll.shape, length.shape), 3))
    out[..., 0] = length * np.sin(pitch)
    out[..., 1] = outward * length * np.cos(pitch) * np.sin(roll)
    out[..., 2] = -length * np.cos(pitch) * np.cos(roll)
    return out
