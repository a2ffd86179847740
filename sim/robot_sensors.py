"""All sampled sensors of one simulated robot: buffers, noise generators, the camera.

:class:`RobotSensors` applies the sensor models of :mod:`sim.sensors` to one robot of a
:class:`sim.physics.MujocoWorld`: :meth:`RobotSensors.sample` runs at every physics step at which
one of the robot's sensors is due (the world's event table knows which) and fills the delayed
buffers that :meth:`sim.backend.MujocoBackend.read` delivers from. Noise is drawn into
preallocated buffers from one generator per sensor, in a fixed order, so a run repeats bit for bit
and adding a sensor never changes another sensor's noise; the joint and inertial noise is drawn a
block of samples ahead (:class:`sim.sensors.NoiseBlock`), which yields the same values.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from framework.ufuncs import clip_ufunc
from sim.model import RobotLayout
from sim.sensors import (
    Camera,
    NoiseBlock,
    SampledSignal,
    StackedNoise,
    steps_for,
    wrap_angle,
)


class RobotSensors:
    """The sampled sensors of one robot (buffers, noise generators, camera)."""

    def __init__(self, lay: RobotLayout, rate: float, seed_seq: np.random.SeedSequence,
                 extra_latency: dict[str, int] | None = None):
        s = lay.section.sensors
        n = len(lay.joint_names)
        # the sixth child came later (the horizon); spawn(6)'s first five are spawn(5)'s
        rngs = [np.random.default_rng(ss) for ss in seed_seq.spawn(6)]
        self.rng_joint, self.rng_acc, self.rng_gyro, self.rng_comp, rng_cam, rng_hor = rngs
        self.spec = s
        self.layout = lay

        extra = extra_latency or {}

        def signal(dim: int, spec, name: str) -> SampledSignal:
            # a latency-spike fault (sim/faults.py) needs that much more history
            return SampledSignal(dim, steps_for(spec.rate, rate), round(spec.latency * rate),
                                 history_steps=extra.get(name, 0))

        self.joints = signal(2 * n, s.joints, "joints")
        self.acc = signal(3, s.accelerometer, "accelerometer")
        self.gyro = signal(3, s.gyro, "gyro")
        self.compass = signal(1, s.compass, "compass")
        self.camera = Camera(s.camera, rate, rng_cam, rng_hor)
        self.acc_available = np.array([a in s.accelerometer.axes for a in "xyz"])
        self.gyro_range = np.array(s.gyro.range)
        self.neg_gyro_range = -self.gyro_range
        self.periods = [self.joints.period, self.acc.period, self.gyro.period,
                        self.compass.period, self.camera.period]
        # steps (mod the periods' lcm) at which any of this robot's sensors samples
        self.lcm = math.lcm(*self.periods)  # bounded by MujocoWorld's event-table check
        table = np.zeros(min(self.lcm, 1 << 16), dtype=bool)
        for p in self.periods:
            table[::p] = True
        self.due_table = table.tolist()
        self.n = n
        # The joint row is positions then duties, noised and saturated as one vector. Position
        # noise is drawn before duty noise in every sample, so one draw over the noised part
        # of the row is the generator's stream of the separate draws. Noise comes in blocks
        # (NoiseBlock: the same values, fewer generator calls); per-tick constants are arrays
        # (a ufunc with an array operand skips the Python-float conversion).
        js = s.joints
        lo_i = 0 if js.noise > 0 else n
        hi_i = 2 * n if js.duty_noise > 0 else n
        scale = np.concatenate([np.full(n, js.noise), np.full(n, js.duty_noise)])[lo_i:hi_i]
        self._joint_noise = NoiseBlock(self.rng_joint, scale) if hi_i > lo_i else None
        jrows = self.joints.rows
        self._joint_noised = [r[lo_i:hi_i] for r in jrows]
        self._joint_pos = [r[:n] for r in jrows]
        self._joint_duty = [r[n:] for r in jrows]
        self.joint_hi = np.concatenate([np.full(n, js.range), np.ones(n)])
        self.joint_lo = -self.joint_hi
        self.acc_hi = np.full(3, s.accelerometer.range)
        self.acc_lo = -self.acc_hi
        self._acc_noise = NoiseBlock(self.rng_acc, np.full(3, s.accelerometer.noise))
        self._gyro_noise = NoiseBlock(self.rng_gyro, np.full(3, s.gyro.noise))
        self._joint_period, self._acc_period = self.joints.period, self.acc.period
        self._gyro_period, self._cam_period = self.gyro.period, self.camera.period
        self._compass_period = self.compass.period
        # Accelerometer and gyros of one rate and latency whose MuJoCo sensors are adjacent
        # (Jupp's IMU): their rings share one buffer, (acc, gyro) per row, so a sample is one
        # add of the model values and the noise pair and one clip to the ranges
        self._imu_rows: list[np.ndarray] | None = None
        if (self.acc.period == self.gyro.period and self.acc.latency == self.gyro.latency
                and self.acc.size == self.gyro.size  # a latency fault on one sizes its ring
                and lay.gyro_adr == lay.accel_adr + 3):
            imu = np.zeros((self.acc.size, 6))
            self.acc.buf, self.gyro.buf = imu[:, :3], imu[:, 3:]
            self.acc.rows, self.gyro.rows = list(self.acc.buf), list(self.gyro.buf)
            self._imu_rows = list(imu)
            self._imu_noise = StackedNoise([self._acc_noise, self._gyro_noise])
            self._imu_lo = np.concatenate([self.acc_lo, self.neg_gyro_range])
            self._imu_hi = np.concatenate([self.acc_hi, self.gyro_range])
        # Joints, accelerometer and gyros of one rate, latency and ring size, paired IMU, and
        # noise on the duties if on the joints at all (Jupp's board cycle): one ring of rows
        # (positions, duties, acc, gyro), the layout of SensorFrame.measurement_block, so a
        # sample is one noise add and one clip over the whole row, and read() delivers it with
        # one copy. Each stream keeps its own generator and block: the same values. (Striker
        # demo, physics with servos, sensor models and a read at 180 Hz: 28.1 ms of CPU per
        # simulated second with separate rings, 27.5 fused; one run, interleaved.)
        self.fused_rows: list[np.ndarray] | None = None
        jn = self._joint_noise
        if (self._imu_rows is not None and self.joints.period == self.acc.period
                and self.joints.latency == self.acc.latency
                and self.joints.size == self.acc.size and (jn is None or hi_i == 2 * n)):
            buf = np.zeros((self.acc.size, 2 * n + 6))
            self.joints.buf, imu = buf[:, :2 * n], buf[:, 2 * n:]
            self.acc.buf, self.gyro.buf = imu[:, :3], imu[:, 3:]
            for sig in (self.joints, self.acc, self.gyro):
                sig.rows = list(sig.buf)
            self._imu_rows = list(imu)
            lo_f = lo_i if jn is not None else 2 * n
            self.fused_rows = list(buf)
            self._fused_noised = [r[lo_f:] for r in self.fused_rows]
            self._joint_pos = [r[:n] for r in self.fused_rows]
            self._joint_duty = [r[n:2 * n] for r in self.fused_rows]
            self._joint_noised = [r[lo_i:hi_i] for r in self.fused_rows]  # (the separate path)
            streams = [jn, self._acc_noise, self._gyro_noise] if jn is not None else [
                self._acc_noise, self._gyro_noise]
            self._fused_noise = StackedNoise(streams)
            self._fused_lo = np.concatenate([self.joint_lo, self._imu_lo])
            self._fused_hi = np.concatenate([self.joint_hi, self._imu_hi])
        self._res = np.full(n, js.resolution) if js.resolution > 0 else None
        self._d: mujoco.MjData | None = None

    def signal(self, sensor: str):
        """The delivery object of a sensor by its robot-file name (its ``latency`` in steps)."""
        return {"joints": self.joints, "accelerometer": self.acc, "gyro": self.gyro,
                "compass": self.compass, "camera": self.camera}[sensor]

    def _bind(self, d: mujoco.MjData) -> None:
        """Views of the MjData arrays sample() reads (each ``d.qpos`` access builds an object)."""
        lay = self.layout
        self._d = d
        self._qpos = d.qpos
        self._qpos_adr = lay.qpos_adr
        self._acc_src = d.sensordata[lay.accel_adr:lay.accel_adr + 3]
        self._imu_src = d.sensordata[lay.accel_adr:lay.accel_adr + 6]  # (acc, gyro) if paired
        self._gyro_src = d.sensordata[lay.gyro_adr:lay.gyro_adr + 3]
        self._compass_R = d.xmat[lay.compass_body_id]
        self._root_R = d.xmat[lay.root_body_id]
        self._cam_pos = d.site_xpos[lay.camera_site_id]
        self._cam_mat = d.site_xmat[lay.camera_site_id]

    def sample(self, step: int, d: mujoco.MjData, duty: np.ndarray, dt: float, north: float,
               objects: list[tuple[str, np.ndarray]]) -> None:
        """Take the samples due at physics step ``step`` (``duty``: this robot's servo duties;
        ``objects``: what the camera can see, (kind, world position))."""
        if not self.due_table[step % self.lcm]:
            return
        if d is not self._d:
            self._bind(d)
        s, spec = self, self.spec
        if s.fused_rows is not None:
            if step % s._joint_period == 0:  # joints and IMU at once (see __init__)
                joints, acc, gyro = s.joints, s.acc, s.gyro
                i = (step // joints.period) % joints.size
                joints.step[i] = acc.step[i] = gyro.step[i] = step
                joints.count += 1
                acc.count += 1
                gyro.count += 1
                row = s.fused_rows[i]
                pos = s._joint_pos[i]
                s._qpos.take(s._qpos_adr, out=pos)
                s._joint_duty[i][...] = duty
                s._imu_rows[i][...] = s._imu_src
                noised = s._fused_noised[i]
                np.add(noised, s._fused_noise.next(), noised)
                res = s._res
                if res is not None:
                    np.divide(pos, res, pos)
                    np.rint(pos, pos)
                    np.multiply(pos, res, pos)
                clip_ufunc(row, s._fused_lo, s._fused_hi, row)
        else:
            s._sample_separate(step, duty)
        if step % s._compass_period == 0:
            row = s.compass.slot(step)
            R = s._compass_R
            heading = math.atan2(R[3], R[0])  # forward axis (column x) in the plane
            row[0] = wrap_angle(heading - north
                                + spec.compass.noise * float(s.rng_comp.standard_normal()))
        if step % s._cam_period == 0:
            R = s._root_R
            heading = math.atan2(R[3], R[0])
            s.camera.capture(step, dt, s._cam_pos, s._cam_mat, heading, objects)

    def _sample_separate(self, step: int, duty: np.ndarray) -> None:
        """The joints and inertial sensors of :meth:`sample` when they have rings of their own
        (rates, latencies or ring sizes differ)."""
        s = self
        if step % s._joint_period == 0:
            sig = s.joints  # SampledSignal.slot_index inlined (this runs at the board rate)
            i = (step // sig.period) % sig.size
            sig.step[i] = step
            sig.count += 1
            row = sig.rows[i]
            pos = s._joint_pos[i]
            s._qpos.take(s._qpos_adr, out=pos)
            s._joint_duty[i][...] = duty
            if s._joint_noise is not None:
                noised = s._joint_noised[i]
                np.add(noised, s._joint_noise.next(), noised)
            res = s._res
            if res is not None:  # the A/D steps (array operand: no Python-float conversion)
                np.divide(pos, res, pos)
                np.rint(pos, pos)  # what np.round(decimals=0) calls, without its wrapper
                np.multiply(pos, res, pos)
            clip_ufunc(row, s.joint_lo, s.joint_hi, row)
        if s._imu_rows is not None:
            if step % s._acc_period == 0:  # both sensors at once (see __init__)
                acc, gyro = s.acc, s.gyro
                i = (step // acc.period) % acc.size
                acc.step[i] = gyro.step[i] = step
                acc.count += 1
                gyro.count += 1
                row = s._imu_rows[i]
                np.add(s._imu_src, s._imu_noise.next(), out=row)
                clip_ufunc(row, s._imu_lo, s._imu_hi, row)
        elif step % s._acc_period == 0:  # model value + seeded noise, saturated at the range
            sig = s.acc
            i = (step // sig.period) % sig.size
            sig.step[i] = step
            sig.count += 1
            row = sig.rows[i]
            np.add(s._acc_src, s._acc_noise.next(), out=row)
            clip_ufunc(row, s.acc_lo, s.acc_hi, row)
        if s._imu_rows is None and step % s._gyro_period == 0:
            sig = s.gyro
            i = (step // sig.period) % sig.size
            sig.step[i] = step
            sig.count += 1
            row = sig.rows[i]
            np.add(s._gyro_src, s._gyro_noise.next(), out=row)
            clip_ufunc(row, s.neg_gyro_range, s.gyro_range, row)
