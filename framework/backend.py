"""The boundary between the control hierarchy and a robot (simulated or real).

The framework never imports a simulator. A :class:`Backend` is all it knows of the robot:
advance time, read what the robot measures into a preallocated :class:`SensorFrame`, write joint
targets, relax joints. ``sim.MujocoBackend`` implements it for MuJoCo; a serial backend for the
real robot would implement the same five methods (``advance_to`` then waits for the wall clock
instead of stepping physics).

Beyond those, the contract has two queries with defaults: ``joint_limits()`` (range and speed
per joint; default unlimited) and ``joint_targets()`` (the servos' current targets; default the
measured positions). Anything else a backend offers (a world to place objects in, pushes) is a
declared optional capability: ``capabilities`` names them, an agent kind or behavior that uses
one lists it in ``requires_capabilities`` and the builder refuses a composition whose backend
lacks it, naming the agent, the capability and the backend class.

The runner calls, for every scheduler instant ``t``: ``advance_to(t)``, ``read()``, then the
sense and act phases of the agents due at ``t``; joint agents call ``write_joint_targets`` /
``set_relaxed`` during the act phase, and the backend applies them from ``t`` on.

:class:`KinematicBackend` is a complete backend without physics (ideal position servos: the
measured joint position is the last target); tests and ``jupp bench framework`` use it.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

DETECTION_KINDS = ("ball", "goal_yellow", "goal_blue", "robot")


@dataclass
class Detection:
    """One camera detection: what, where (egocentric, robot frame) and when it was seen."""

    kind: str  # one of DETECTION_KINDS
    angle_rad: float  # bearing, counter-clockwise from straight ahead
    distance_m: float
    t_s: float  # time of the image the detection comes from


@dataclass
class SensorFrame:
    """What the robot measures at one instant (SI units). Filled in place by ``Backend.read``.

    ``accel_available`` flags which accelerometer axes exist (Jupp's ADXL203 is dual-axis: x, y);
    unavailable axes still hold finite model values. ``truth`` is ground truth for analysis and
    tests only (base pose, foot contact forces, ball pose); controllers must not read it.
    """

    n_joints: int
    t_s: float = 0.0
    joint_pos_rad: np.ndarray = field(init=False)
    joint_duty: np.ndarray = field(init=False)  # -1..1, motor duty as the servo reports it
    # (2, n): the rows are joint_pos_rad and joint_duty (views), so a backend fills both and a
    # joint agent reads both with one array operation; fill in place, never rebind
    joint_rows: np.ndarray = field(init=False)
    accel_mps2: np.ndarray = field(init=False)
    accel_available: np.ndarray = field(default_factory=lambda: np.ones(3, dtype=bool))
    gyro_rps: np.ndarray = field(init=False)
    # (2 n + 6,): joint_rows, accel_mps2 and gyro_rps as one array (they are its views), so a
    # backend whose joint and inertial samples share a capture step delivers them with one copy
    measurement_block: np.ndarray = field(init=False)
    compass_rad: float = 0.0
    detections: list[Detection] = field(default_factory=list)
    # capture time (s) of each delivered sample; NaN: the backend does not stamp its samples.
    # A sample that stops arriving keeps its stamp, which is how a sensor agent tells a dead
    # sensor from a quiet one (agents/health.py)
    joints_t_s: float = math.nan
    accel_t_s: float = math.nan
    gyro_t_s: float = math.nan
    compass_t_s: float = math.nan
    camera_t_s: float = math.nan
    camera_blank: bool = False  # the image has no texture (a covered or failed lens)
    # (roll, pitch) of the camera's segment from the horizon in the image (agents/attitude.py
    # conventions), NaN while the horizon is out of view; time of the image: camera_t_s
    horizon_rad: np.ndarray = field(default_factory=lambda: np.full(2, math.nan))
    truth: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n2 = 2 * self.n_joints
        self.measurement_block = np.zeros(n2 + 6)
        self.joint_rows = self.measurement_block[:n2].reshape(2, self.n_joints)
        self.joint_pos_rad, self.joint_duty = self.joint_rows
        self.accel_mps2 = self.measurement_block[n2:n2 + 3]
        self.gyro_rps = self.measurement_block[n2 + 3:]


class Backend(ABC):
    """A robot the hierarchy controls. Subclasses set ``joint_names`` and ``frame`` in __init__."""

    joint_names: tuple[str, ...]
    frame: SensorFrame
    #: optional features beyond this contract (checked against ``requires_capabilities``)
    capabilities: ClassVar[frozenset[str]] = frozenset()

    @abstractmethod
    def reset(self, seed: int) -> None:
        """Put the robot in its initial state; all randomness derives from ``seed``.

        Runs once in ``Runtime.reset`` before t = 0 (and before agents' ``setup``)."""

    @abstractmethod
    def advance_to(self, t_s: float) -> None:
        """Advance the robot's clock to ``t_s`` (simulation: physics steps; hardware: wait).

        Called before every scheduler instant; ``t_s`` never decreases."""

    @abstractmethod
    def read(self) -> SensorFrame:
        """Fill ``self.frame`` with the current measurements and return it (no allocation).

        Called once per instant, after ``advance_to`` and before the sense phase."""

    @abstractmethod
    def write_joint_targets(self, q_rad: np.ndarray) -> None:
        """Set position targets, in the order of ``joint_names``; used from the act phase."""

    @abstractmethod
    def set_relaxed(self, mask: np.ndarray) -> None:
        """``mask[i]`` True switches joint i's torque off (relaxed), False on again."""

    def joint_limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(min rad, max rad, max speed rad/s) per joint, in ``joint_names`` order. Default:
        unlimited (infinite arrays)."""
        n = len(self.joint_names)
        return np.full(n, -np.inf), np.full(n, np.inf), np.full(n, np.inf)

    def joint_targets(self) -> np.ndarray:
        """The servos' current position targets (rad, ``joint_names`` order), a copy. Default:
        the measured positions (a servo holds where it is)."""
        return self.frame.joint_pos_rad.copy()

    def close(self) -> None:  # noqa: B027 - optional hook, default does nothing
        """Release resources (viewer, serial port). Called by ``Runtime.close``."""


class KinematicBackend(Backend):
    """Ideal position servos and a motionless trunk: no physics, fully deterministic.

    The measured joint position follows the last target at once (relaxed joints keep their
    position); the accelerometer reads gravity in the trunk frame, the gyro zero. Useful to test
    and benchmark hierarchies without a simulator.
    """

    def __init__(self, joint_names: tuple[str, ...] | list[str], gravity_mps2: float = 9.81):
        self.joint_names = tuple(joint_names)
        self.frame = SensorFrame(len(self.joint_names))
        self._target = np.zeros(len(self.joint_names))
        self._relaxed = np.zeros(len(self.joint_names), dtype=bool)
        self._active = np.ones(len(self.joint_names), dtype=bool)
        self._dirty = False
        self._g = gravity_mps2
        self.writes = 0  # number of write_joint_targets calls, for tests

    def reset(self, seed: int) -> None:
        self._target[:] = 0.0
        self._relaxed[:] = False
        self._active[:] = True
        self._dirty = False
        f = self.frame
        f.t_s = 0.0
        f.joint_pos_rad[:] = 0.0
        f.joint_duty[:] = 0.0
        f.accel_mps2[:] = (0.0, 0.0, self._g)
        f.gyro_rps[:] = 0.0
        f.detections.clear()
        self.writes = 0

    def advance_to(self, t_s: float) -> None:
        f = self.frame
        f.t_s = f.joints_t_s = f.accel_t_s = f.gyro_t_s = f.compass_t_s = t_s
        if self._dirty:  # targets or relax mask changed since the last instant
            np.copyto(f.joint_pos_rad, self._target, where=self._active)
            self._dirty = False

    def read(self) -> SensorFrame:
        return self.frame

    def write_joint_targets(self, q_rad: np.ndarray) -> None:
        self._target[:] = q_rad
        self._dirty = True
        self.writes += 1

    def set_relaxed(self, mask: np.ndarray) -> None:
        self._relaxed[:] = mask
        np.logical_not(self._relaxed, out=self._active)
        self._dirty = True
