"""``MujocoBackend``: the framework's :class:`framework.backend.Backend` on a MuJoCo world.

Several robots share one physics world, :class:`sim.physics.MujocoWorld` (model, data, servo
bank, sensor sampling, the physics clock; re-exported here). :class:`MujocoBackend` is one
robot's view of it: ``joint_names`` in the robot's order, its slice of the servo targets, its
sensors delivered into its :class:`framework.backend.SensorFrame`.

``frame.truth`` (tests and analysis only, never for control) is a :class:`sim.truth.Truth`:
base pose and velocity, CoM, foot forces, ball pose, exact joint angles, computed when read.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from framework.backend import Backend, SensorFrame
from sim.physics import MujocoWorld, SimulationError
from sim.truth import TruthSource

__all__ = ["MujocoBackend", "MujocoWorld", "SimulationError"]


class MujocoBackend(Backend):
    """One robot of a :class:`MujocoWorld` behind the framework's Backend interface.

    Capabilities beyond the contract: ``world`` (``self.world``, the shared MujocoWorld: ball
    placement) and ``push`` (:meth:`push`, an external force on the trunk)."""

    capabilities: ClassVar[frozenset[str]] = frozenset({"world", "push"})

    def __init__(self, world: MujocoWorld, robot: int | str = 0, truth_contacts: bool = True):
        self.world = world
        if isinstance(robot, str):
            names = [lay.instance for lay in world.built.robots]
            if robot not in names:
                raise KeyError(f"no robot instance {robot!r} in the world, found {names}")
            robot = names.index(robot)
        self.index = robot
        self.layout = world.built.robots[robot]
        self.joint_names = self.layout.joint_names
        n = len(self.joint_names)
        self.frame = SensorFrame(n)
        self._joint_flat = self.frame.joint_rows.reshape(-1)  # a view, in the ring's row layout
        self._block = self.frame.measurement_block  # joints, accel, gyro: a fused ring's row
        self._off = world.servos.offsets[robot]
        self._sl = slice(self._off, self._off + n)
        self._target_view = world.servos.target[self._sl]
        self._ones = np.ones(n)
        self.truth_contacts = truth_contacts
        lo = world.model.jnt_range[[world.model.dof_jntid[a] for a in self.layout.dof_adr]]
        self.joint_min = lo[:, 0].copy()
        self.joint_max = lo[:, 1].copy()
        sec = self.layout.section
        self.joint_speed = np.array(
            [sec.servo_types[st].no_load_speed for st in self.layout.servo_types])
        self._truth = TruthSource(world.built, world.data, self.layout, truth_contacts)
        self._read_cache: tuple = ()
        self.frame.truth = self._truth.truth
        self.frame.accel_available[...] = world.sensors[robot].acc_available

    # -- Backend interface -------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Reset the whole world (all robots) to t = 0 with ``seed``; runs before t = 0."""
        self.world.reset(seed)
        self.frame.accel_available[...] = self.world.sensors[self.index].acc_available
        self.read()

    def advance_to(self, t_s: float) -> None:
        """Step the shared world's physics to ``t_s`` (no-op if another robot already did)."""
        self.world.advance_to(t_s)

    def read(self) -> SensorFrame:
        """Delivered (delayed, noisy, saturated) measurements of this robot, plus truth."""
        w, f = self.world, self.frame
        s = w.sensors[self.index]
        step = w.step
        f.t_s = step * w.dt
        # SampledSignal.latest inlined, and a sample already copied at an earlier read is not
        # copied again (``last``: capture step of the sample in the frame, per signal: joints,
        # accelerometer, gyros, compass, camera horizon)
        cache = self._read_cache
        if not cache or cache[0] is not s:  # a world reset builds new RobotSensors
            cache = self._read_cache = (s, [-1, -1, -1, -1, -1])
            self._clear_frame()
        last = cache[1]
        faults = w.faults.robots[self.index] if w.faults is not None else None
        if faults is not None and faults.signals:
            for k in faults.signals:  # re-copy what a fault changes (see sim/faults.py)
                if k < 4:
                    last[k] = -1
        dt = w.dt
        fused = s.fused_rows if faults is None else None
        if fused is not None:  # joints and IMU in one ring (sim/robot_sensors.py): one copy
            sig = s.joints
            k = step - sig.latency
            if k >= 0:
                i = (k // sig.period) % sig.size
                taken = sig.step[i]
                if taken >= 0 and taken != last[0]:
                    self._block[...] = fused[i]
                    f.joints_t_s = f.accel_t_s = f.gyro_t_s = taken * dt
                    last[0] = last[1] = last[2] = taken
        else:
            self._read_separate(s, step, last)
        sig = s.compass
        k = step - sig.latency
        if k >= 0:
            i = (k // sig.period) % sig.size
            taken = sig.step[i]
            if taken >= 0 and taken != last[3]:
                f.compass_rad = sig.rows[i].item(0)
                f.compass_t_s = taken * dt
                last[3] = taken
        cam = s.camera
        dets = cam.deliver(step)
        if f.detections is not dets:
            f.detections = dets
        taken = cam.delivered_step
        if taken >= 0:
            f.camera_t_s = taken * dt
            if taken != last[4] or faults is not None:  # (a fault may have changed it)
                f.horizon_rad[...] = cam.delivered_horizon
                last[4] = taken
        if faults is not None and faults.active:
            f.camera_blank = False
            faults.apply(f)
        elif f.camera_blank:
            f.camera_blank = False
        return f

    def _read_separate(self, s, step: int, last: list[int]) -> None:
        """The joints, accelerometer and gyros of :meth:`read` from rings of their own (or
        while a fault may change one signal's latency or value)."""
        f, dt = self.frame, self.world.dt
        sig = s.joints
        k = step - sig.latency
        if k >= 0:
            i = (k // sig.period) % sig.size
            taken = sig.step[i]
            if taken >= 0 and taken != last[0]:
                self._joint_flat[...] = s.joints.rows[i]  # (positions, duties): one copy
                f.joints_t_s = taken * dt
                last[0] = taken
        sig = s.acc
        k = step - sig.latency
        if k >= 0:
            i = (k // sig.period) % sig.size
            taken = sig.step[i]
            if taken >= 0 and taken != last[1]:
                f.accel_mps2[...] = sig.rows[i]
                f.accel_t_s = taken * dt
                last[1] = taken
        sig = s.gyro
        k = step - sig.latency
        if k >= 0:
            i = (k // sig.period) % sig.size
            taken = sig.step[i]
            if taken >= 0 and taken != last[2]:
                f.gyro_rps[...] = sig.rows[i]
                f.gyro_t_s = taken * dt
                last[2] = taken

    def _clear_frame(self) -> None:
        """The frame as a fresh backend has it, at the first read after a world reset.

        Until a signal's first sample has passed its latency, ``read`` leaves the frame's value
        alone; after a reset that would be the reading of the previous run (the compass heading
        of the last run for the first latency), so a reset run would not repeat a fresh one.
        """
        f = self.frame
        f.joint_pos_rad[...] = 0.0
        f.joint_duty[...] = 0.0
        f.accel_mps2[...] = 0.0
        f.gyro_rps[...] = 0.0
        f.compass_rad = 0.0
        f.detections = []
        f.joints_t_s = f.accel_t_s = f.gyro_t_s = f.compass_t_s = f.camera_t_s = math.nan
        f.camera_blank = False
        f.horizon_rad[...] = math.nan

    def write_joint_targets(self, q_rad: np.ndarray) -> None:
        """Servo targets (rad, joint order), taken as they are.

        They act from the next servo control tick on. A non-finite target is refused (ValueError
        naming the joints): it would turn into a NaN torque and a diverged simulation. The range
        is not clipped here: the joint agents own it (agents/joint.py clips every target to
        :meth:`joint_limits` or to their own narrower limits), and a target beyond the range
        from any other writer does what it does to a real servo, which drives into the joint's
        stop (the MuJoCo joint range) with at most its stall torque (the actuator's force range).
        """
        if not math.isfinite(q_rad.dot(self._ones)):  # one dot product (NaN/inf propagate)
            bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(q_rad))]
            raise ValueError(f"non-finite joint targets for {bad}")
        self._target_view[...] = q_rad
        sv = self.world.servos
        if self.world.faults is not None:  # a jammed servo holds where it jammed
            sl = self._sl
            np.copyto(self._target_view, sv.stuck_pos[sl], where=sv.stuck[sl])

    def set_relaxed(self, mask: np.ndarray) -> None:
        """True = servo unpowered: no torque and no back-EMF braking (a limp-servo fault keeps
        its servo unpowered whatever the mask says)."""
        sv = self.world.servos
        sv.requested[self._sl] = mask
        m = mask | sv.limp[self._sl] if self.world.faults is not None else mask
        if not np.array_equal(sv.relaxed[self._sl], m):
            sv.relaxed[self._sl] = m
            sv.apply_relaxed()

    # -- extras (scenarios, tests) -------------------------------------------------------------
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(min rad, max rad, max speed rad/s) per joint: the robot file's ranges and the
        servos' no-load speeds; joint agents limit their targets with them."""
        return self.joint_min, self.joint_max, self.joint_speed

    @property
    def targets(self) -> np.ndarray:
        return self.world.servos.target[self._sl]

    def joint_targets(self) -> np.ndarray:
        """The servos' current targets (a copy, joint order)."""
        return self.targets.copy()

    @property
    def duty(self) -> np.ndarray:
        return self.world.servos.duty[self._sl]

    def push(self, force_n: np.ndarray, duration_s: float, segment: str | None = None) -> None:
        """Push this robot (world-frame force in N at a segment, default the root) for a while."""
        body = f"{self.layout.instance}/{segment}" if segment else self.layout.root_body
        self.world.push(body, force_n, duration_s)

