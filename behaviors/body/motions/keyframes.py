"""Keyframe motions: whole-body joint trajectories played back in time.

A motion is a list of keyframes, each a duration (s) and the joint targets (rad) to reach by its
end; joints a keyframe does not name keep their previous target. Playback starts from the pose the
robot is in (measured, or the last commanded targets), so a kick begins from wherever the gait left
the legs and a get-up from however the robot landed. Between keyframes the targets follow a
minimum-jerk profile (10 s^3 - 15 s^4 + 6 s^5): zero velocity and acceleration at each keyframe, the
smoothest profile for a given duration, which keeps the torque-limited servos from saturating on
velocity steps.

The motion is robot data, not code: the kick and get-up keyframes live in library.py per joint
name, and `mirrored()` makes the right-foot kick from the left one (swap left/right names, negate
the joints whose axis flips under the sagittal mirror: roll and yaw).

`MotionPlayer` is allocation-free per sample (preallocated numpy arrays), so it can run inside the
body-part layer at 83.3 Hz.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Keyframe:
    duration_s: float
    targets_rad: Mapping[str, float]

    def __post_init__(self) -> None:
        if not self.duration_s > 0.0:
            raise ValueError(f"keyframe duration must be > 0 s, found {self.duration_s}")


@dataclass(frozen=True)
class Motion:
    """A named sequence of keyframes over named joints."""

    name: str
    keyframes: tuple[Keyframe, ...]

    @property
    def duration_s(self) -> float:
        return float(sum(k.duration_s for k in self.keyframes))

    def joints(self) -> set[str]:
        out: set[str] = set()
        for k in self.keyframes:
            out.update(k.targets_rad)
        return out

    def mirrored(
        self, name: str, swap: Callable[[str], str], negate: Callable[[str], bool]
    ) -> Motion:
        """The mirror image in the sagittal plane: `swap` maps a left joint name to the right one
        and back; `negate(name)` says whether that joint's angle changes sign under the mirror."""
        frames = tuple(
            Keyframe(
                k.duration_s,
                {swap(j): (-q if negate(swap(j)) else q) for j, q in k.targets_rad.items()},
            )
            for k in self.keyframes
        )
        return Motion(name, frames)


def min_jerk(s: float) -> float:
    """Minimum-jerk blend 0 -> 1 for s in [0, 1] (clamped)."""
    s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


class MotionPlayer:
    """Samples a `Motion` over a fixed joint order.

    `start(q0)` fixes the starting pose; `sample(t_rel)` returns the targets at `t_rel` seconds
    after the start (a view into a preallocated array: copy it to keep it). Joints of
    `joint_names` that the motion never names stay at their start value.
    """

    def __init__(self, motion: Motion, joint_names: Sequence[str]) -> None:
        unknown = motion.joints() - set(joint_names)
        if unknown:
            raise ValueError(f"motion {motion.name!r} names unknown joints {sorted(unknown)}")
        self.motion = motion
        self.joint_names = tuple(joint_names)
        index = {n: i for i, n in enumerate(self.joint_names)}
        n, m = len(self.joint_names), len(motion.keyframes)
        # per keyframe: which joints it sets, and their targets
        self._mask = np.zeros((m, n), dtype=bool)
        self._value = np.zeros((m, n))
        for k, frame in enumerate(motion.keyframes):
            for j, q in frame.targets_rad.items():
                self._mask[k, index[j]] = True
                self._value[k, index[j]] = q
        self._ends = np.cumsum([k.duration_s for k in motion.keyframes])
        self._durations = np.array([k.duration_s for k in motion.keyframes])
        self._poses = np.zeros((m + 1, n))  # pose at the start of each segment (row 0 = start)
        self._out = np.zeros(n)

    @property
    def duration_s(self) -> float:
        return float(self._ends[-1])

    def start(self, q0_rad: np.ndarray) -> None:
        """Fix the start pose (order of joint_names); resolves every keyframe's held joints."""
        self._poses[0] = q0_rad
        for k in range(len(self._ends)):
            self._poses[k + 1] = np.where(self._mask[k], self._value[k], self._poses[k])

    def segment(self, t_rel_s: float) -> int:
        """Index of the keyframe being approached at t_rel (len(keyframes) once done)."""
        return int(np.searchsorted(self._ends, t_rel_s, side="right"))

    def sample(self, t_rel_s: float) -> np.ndarray:
        k = self.segment(t_rel_s)
        if k >= len(self._ends):
            self._out[:] = self._poses[-1]
            return self._out
        t0 = self._ends[k] - self._durations[k]
        b = min_jerk((t_rel_s - t0) / self._durations[k])
        np.subtract(self._poses[k + 1], self._poses[k], out=self._out)
        self._out *= b
        self._out += self._poses[k]
        return self._out

    def done(self, t_rel_s: float) -> bool:
        return t_rel_s >= self.duration_s
