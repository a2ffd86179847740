"""Jupp's whole-body motions as keyframes in joint space (degrees here, radians in the Motion).

Each motion was designed in simulation by driving the MuJoCo backend directly with the keyframe
player (the design loop: film the motion, read the contact and duty diagnostics, then refine
the keyframes with a small (1+lambda) evolution strategy over the angles and durations, scored
on perturbed seeds). The constraints they respect: 19 position servos limited
to 2 Nm (legs, trunk) and 0.64 Nm (arms), so the weak arms only ever support load when straight
and near vertical, and every stand-up ends through the same statically stable deep squat (feet
flat, hips over the ankles) from which the legs can extend.

Joint names are the robot file's (``left_knee``...); a name without a side applies to both sides
(`_both`), which keeps the symmetric get-ups symmetric by construction. The kicks are mirror
images of each other (``Motion.mirrored``); the robot file's conventions are the same on both
sides (roll > 0 outward, yaw > 0 toe outward), so the mirror only swaps the side prefixes.

Motion ids are the values of the robot layer's discrete ``motion`` actuator.
"""

from __future__ import annotations

import math

from behaviors.body.motions.keyframes import Keyframe, Motion

NONE, KICK_LEFT, KICK_RIGHT, GETUP_FRONT, GETUP_BACK = 0, 1, 2, 3, 4
NAMES = {KICK_LEFT: "kick_left", KICK_RIGHT: "kick_right", GETUP_FRONT: "getup_front",
         GETUP_BACK: "getup_back"}


def _both(d: dict[str, float]) -> dict[str, float]:
    """Degrees, side-less names applied to both sides -> radians per joint."""
    out: dict[str, float] = {}
    for k, v in d.items():
        if k == "trunk_pitch" or k.startswith(("left_", "right_")):
            out[k] = math.radians(v)
        else:
            out["left_" + k] = out["right_" + k] = math.radians(v)
    return out


def _motion(name: str, frames: list[tuple[float, dict[str, float]]]) -> Motion:
    return Motion(name, tuple(Keyframe(d, _both(t)) for d, t in frames))


def swap_side(name: str) -> str:
    if name.startswith("left_"):
        return "right_" + name[5:]
    if name.startswith("right_"):
        return "left_" + name[6:]
    return name


# Joints a motion's first keyframe sets in any case, so that it never inherits the gait's arm
# swing or leg twist (the motions were designed from this rest: limbs untwisted, arms straight).
_REST = dict(thigh_yaw=0.0, hip_roll=0.0, ankle_roll=0.0, shoulder_roll=0.0, elbow=0.0,
             shoulder_pitch=0.0, trunk_pitch=0.0)


def _first(d: dict[str, float]) -> dict[str, float]:
    return {**_REST, **d}


# Every get-up first lies flat (all joints zero, then a moment to settle): the routines were
# designed from that pose, and a robot can land in any pose (a failed attempt leaves it folded).
_FLAT = [(0.6, _first(dict(hip_pitch=0.0, knee=0.0, ankle_pitch=0.0))), (0.3, {})]


# From the deep squat (hips ~110 deg, knees -150, ankles dorsiflexed, chest forward) to standing:
# the legs extend while the chest stays forward, so the centre of mass stays over the feet.
_STAND_UP = [
    (1.5, dict(hip_pitch=30, knee=-60, ankle_pitch=30, trunk_pitch=30, shoulder_pitch=30,
               elbow=0, shoulder_roll=0)),
    (1.0, dict(hip_pitch=0, knee=0, ankle_pitch=0, trunk_pitch=0, shoulder_pitch=0)),
]

# Lying face up: sit up with trunk and hips (the legs' weight anchors the pelvis), tuck the feet
# under the hips with the straight arms behind as props, throw the chest forward over the feet,
# settle in the squat, stand up.
GETUP_BACK_MOTION = _motion("getup_back", [
    *_FLAT,
    (0.80, dict(trunk_pitch=90, hip_pitch=90, shoulder_pitch=45)),
    (0.84, dict(trunk_pitch=-5.6, hip_pitch=78.2, knee=-150.0, ankle_pitch=44.4,
                shoulder_pitch=-54.6)),
    (0.43, dict(trunk_pitch=38.6, hip_pitch=94.2, knee=-150.0, ankle_pitch=35.1,
                shoulder_pitch=-43.0)),
    (0.52, dict(trunk_pitch=27.1, hip_pitch=102.3, knee=-150.0, ankle_pitch=52.5,
                shoulder_pitch=115.2)),
    *_STAND_UP,
])

# Lying face down: fold forward at the trunk joint and the hips with the arms reaching forward,
# so the pelvis rises over the chest (a pike); pull the bent legs under the body with the feet
# dorsiflexed; lift the chest while the arms push the body back over the feet; squat; stand up.
GETUP_FRONT_MOTION = _motion("getup_front", [
    *_FLAT,
    (0.97, dict(trunk_pitch=90.0, hip_pitch=96.4, knee=0.0, ankle_pitch=-25.1,
                shoulder_pitch=104.2)),
    (0.78, dict(trunk_pitch=90.0, hip_pitch=107.4, knee=-142.4, ankle_pitch=70.0,
                shoulder_pitch=53.4)),
    (0.83, dict(trunk_pitch=47.5, hip_pitch=110.0, knee=-135.7, ankle_pitch=45.1,
                shoulder_pitch=74.5)),
    (0.64, dict(trunk_pitch=47.7, hip_pitch=109.6, knee=-150.0, ankle_pitch=70.0,
                shoulder_pitch=64.0)),
    *_STAND_UP,
])

# Kick with the left foot, from standing: shift the weight onto the slightly bent right leg (hip
# and ankle rolls), lean the chest forward against the swing's reaction, lift the left leg, wind
# back, swing through fast, retract, put it down, shift back. Found with the ES from a
# hand-made sequence, scored on the ball's travel and on standing afterwards, starting from the
# trunk's ``stand`` pose. After a walk the ball travels 2-3 m, 11-34 deg outward of the heading
# (soccer.py's ``kick_dir_*_rad`` aim for it).
_A, _SK = 10.7, -15.2  # weight-shift roll (deg), stance knee bend (deg)
_LIFT = dict(left_hip_pitch=22.9, left_knee=-50.2, left_ankle_pitch=16.5)
KICK_LEFT_MOTION = Motion("kick_left", tuple(Keyframe(d, _both(t)) for d, t in [
    (0.45, _first(dict(left_hip_roll=_A, right_hip_roll=-_A, left_ankle_roll=-_A,
                       right_ankle_roll=_A, trunk_pitch=11.3, right_knee=_SK,
                       right_hip_pitch=-_SK / 2, right_ankle_pitch=-_SK / 2, left_hip_pitch=0,
                       left_knee=0, left_ankle_pitch=0))),
    (0.35, _LIFT),
    (0.43, dict(left_hip_pitch=28.6, left_knee=-95.9, left_ankle_pitch=3.6)),
    (0.33, dict(left_hip_pitch=76.5, left_knee=-7.6, left_ankle_pitch=2.7)),
    (0.49, _LIFT),
    (0.49, dict(left_hip_pitch=-_SK / 2, left_knee=_SK, left_ankle_pitch=-_SK / 2)),
    (0.38, dict(left_hip_roll=0, right_hip_roll=0, left_ankle_roll=0, right_ankle_roll=0,
                trunk_pitch=0, left_hip_pitch=0, left_knee=0, left_ankle_pitch=0,
                right_hip_pitch=0, right_knee=0, right_ankle_pitch=0)),
]))
KICK_RIGHT_MOTION = KICK_LEFT_MOTION.mirrored("kick_right", swap_side, lambda _name: False)

#: motion id (value of the robot layer's ``motion`` actuator) -> motion
MOTIONS: dict[int, Motion] = {
    KICK_LEFT: KICK_LEFT_MOTION,
    KICK_RIGHT: KICK_RIGHT_MOTION,
    GETUP_FRONT: GETUP_FRONT_MOTION,
    GETUP_BACK: GETUP_BACK_MOTION,
}
