"""All sampled sensors of one simulated robot: buffers, noise generators, the camera.

:class:`RobotSensors` applies the sensor models of :mod:`sim.sensors` to one robot of a
:class:`sim.backend.MujocoWorld`: :meth:`RobotSensors.sample` runs at every physics step at which
one of the robot's sensors is due (the world's event table knows which) and fills the delayed
buffers that :meth:`sim.backend.MujocoBackend.read` delivers from. Noise is drawn into
preallocated buffers from one generator per sensor, in a fixed order, so a run repeats bit for bit
and adding a sensor never changes another sensor's noise.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim.model import RobotLayout
from sim.sensors import Camera, SampledSignal, steps_for, wrap_angle
from sim.servo import clip_ufunc


class RobotSensors:
    """The sampled sensors of one robot (buffers, noise generators, camera)."""

    def __init__(self, lay: RobotLayout, rate: float, seed_seq: np.random.SeedSequence):
        s = lay.section.sensors
        n = len(lay.joint_names)
        rngs = [np.random.default_rng(ss) for ss in seed_seq.spawn(5)]
        self.rng_joint, self.rng_acc, self.rng_gyro, self.rng_comp, rng_cam = rngs
        self.spec = s
        self.layout = lay

        def signal(dim: int, spec) -> SampledSignal:
            return SampledSignal(dim, steps_for(spec.rate, rate), round(spec.latency * rate))

        self.joints = signal(2 * n, s.joints)
        self.acc = signal(3, s.accelerometer)
        self.gyro = signal(3, s.gyro)
        self.compass = signal(1, s.compass)
        self.camera = Camera(s.camera, rate, rng_cam)
        self.acc_available = np.array([a in s.accelerometer.axes for a in "xyz"])
        self.gyro_range = np.array(s.gyro.range)
        self.neg_gyro_range = -self.gyro_range
        self.noise_n = np.zeros(n)
        self.noise_3 = np.zeros(3)
        self.periods = [self.joints.period, self.acc.period, self.gyro.period,
                        self.compass.period, self.camera.period]
        # steps (mod the periods' lcm) at which any of this robot's sensors samples
        self.lcm = math.lcm(*self.periods)  # bounded by MujocoWorld's event-table check
        table = np.zeros(min(self.lcm, 1 << 16), dtype=bool)
        for p in self.periods:
            table[::p] = True
        self.due_table = table.tolist()
        self.n = n
        # per-tick constants of sample() as arrays: a ufunc with an array operand skips the
        # Python-float conversion, and the joint row (positions then duties) is noised and
        # saturated as one 2n vector. One draw of 2n normals is the same stream as the two draws
        # of n the row would otherwise take (positions first), so the run is bit-identical.
        js = s.joints
        self._joint_fused = js.noise > 0 and js.duty_noise > 0
        self.noise_2n = np.zeros(2 * n)
        self.noise_scale_2n = np.concatenate([np.full(n, js.noise), np.full(n, js.duty_noise)])
        self.joint_hi = np.concatenate([np.full(n, js.range), np.ones(n)])
        self.joint_lo = -self.joint_hi
        self.acc_hi = np.full(3, s.accelerometer.range)
        self.acc_lo = -self.acc_hi
        # accelerometer and gyro at one period: processed as one 6-vector (adjacent in
        # sensordata, as the model builder puts them), each still drawing its own noise
        self._imu_fused = (self.acc.period == self.gyro.period
                           and lay.gyro_adr == lay.accel_adr + 3)
        self._imu = np.zeros(6)
        self._imu_noise = np.zeros(6)
        self._imu_noise_a, self._imu_noise_g = self._imu_noise[:3], self._imu_noise[3:]
        self._imu_scale = np.concatenate([np.full(3, s.accelerometer.noise),
                                          np.full(3, s.gyro.noise)])
        self._imu_hi = np.concatenate([self.acc_hi, self.gyro_range])
        self._imu_lo = -self._imu_hi
        self._imu_a, self._imu_g = self._imu[:3], self._imu[3:]
        self._joint_period, self._acc_period = self.joints.period, self.acc.period
        self._gyro_period, self._cam_period = self.gyro.period, self.camera.period
        self._d: mujoco.MjData | None = None

    def _bind(self, d: mujoco.MjData) -> None:
        """Views of the MjData arrays sample() reads (each ``d.qpos`` access builds an object)."""
        lay = self.layout
        self._d = d
        self._qpos, self._sensordata = d.qpos, d.sensordata
        self._imu_src = d.sensordata[lay.accel_adr:lay.accel_adr + 6]
        self._compass_R = d.xmat[lay.compass_body_id]
        self._root_R = d.xmat[lay.root_body_id]
        self._cam_pos = d.site_xpos[lay.camera_site_id]
        self._cam_mat = d.site_xmat[lay.camera_site_id]

    def reset(self) -> None:
        """Empty the buffers (the world's reset builds new RobotSensors; kept for reuse)."""
        for sig in (self.joints, self.acc, self.gyro, self.compass):
            sig.reset()
        self.camera.reset()

    def sample(self, step: int, d: mujoco.MjData, duty: np.ndarray, dt: float, north: float,
               objects: list[tuple[str, np.ndarray]]) -> None:
        """Take the samples due at physics step ``step`` (``duty``: this robot's servo duties;
        ``objects``: what the camera can see, (kind, world position))."""
        if not self.due_table[step % self.lcm]:
            return
        if d is not self._d:
            self._bind(d)
        s, lay, spec = self, self.layout, self.spec
        if step % s._joint_period == 0:
            row = s.joints.slot(step)
            n = s.n
            pos = row[:n]
            s._qpos.take(lay.qpos_adr, out=pos)
            row[n:] = duty
            js = spec.joints
            if s._joint_fused:
                nb = s.noise_2n
                s.rng_joint.standard_normal(out=nb)
                nb *= s.noise_scale_2n
                row += nb
            elif js.noise > 0:
                nb = s.noise_n
                s.rng_joint.standard_normal(out=nb)
                nb *= js.noise
                pos += nb
            if js.resolution > 0:
                pos /= js.resolution
                np.rint(pos, out=pos)  # what np.round(decimals=0) calls, without its wrapper
                pos *= js.resolution
            if not s._joint_fused and js.duty_noise > 0:
                nb = s.noise_n
                s.rng_joint.standard_normal(out=nb)
                nb *= js.duty_noise
                row[n:] += nb
            clip_ufunc(row, s.joint_lo, s.joint_hi, out=row)
        if s._imu_fused:
            if step % s._acc_period == 0:
                imu, nb = s._imu, s._imu_noise
                s.rng_acc.standard_normal(out=s._imu_noise_a)
                s.rng_gyro.standard_normal(out=s._imu_noise_g)
                nb *= s._imu_scale
                np.add(s._imu_src, nb, out=imu)
                clip_ufunc(imu, s._imu_lo, s._imu_hi, out=imu)
                s.acc.slot(step)[:] = s._imu_a
                s.gyro.slot(step)[:] = s._imu_g
        elif step % s._acc_period == 0:
            _sample_axes(s.acc.slot(step), s._sensordata, lay.accel_adr, s.rng_acc, s.noise_3,
                         spec.accelerometer.noise, s.acc_lo, s.acc_hi)
        if not s._imu_fused and step % s._gyro_period == 0:
            _sample_axes(s.gyro.slot(step), s._sensordata, lay.gyro_adr, s.rng_gyro, s.noise_3,
                         spec.gyro.noise, s.neg_gyro_range, s.gyro_range)
        if s.compass.due(step):
            row = s.compass.slot(step)
            R = s._compass_R
            heading = math.atan2(R[3], R[0])  # forward axis (column x) in the plane
            row[0] = wrap_angle(heading - north
                                + spec.compass.noise * float(s.rng_comp.standard_normal()))
        if step % s._cam_period == 0:
            R = s._root_R
            heading = math.atan2(R[3], R[0])
            s.camera.capture(step, dt, s._cam_pos, s._cam_mat, heading, objects)


def _sample_axes(row: np.ndarray, sensordata: np.ndarray, adr: int, rng: np.random.Generator,
                 noise_buf: np.ndarray, noise: float, lo: np.ndarray, hi: np.ndarray) -> None:
    """One 3-axis inertial reading into ``row`` in place: model value + seeded Gaussian noise,
    saturated at the sensor's range (accelerometer and gyro when they are not fused)."""
    row[:] = sensordata[adr:adr + 3]
    rng.standard_normal(out=noise_buf)
    noise_buf *= noise
    row += noise_buf
    np.minimum(row, hi, out=row)
    np.maximum(row, lo, out=row)
