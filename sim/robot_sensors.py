"""All sampled sensors of one simulated robot: buffers, noise generators, the camera.

:class:`RobotSensors` applies the sensor models of :mod:`sim.sensors` to one robot of a
:class:`sim.backend.MujocoWorld`: :meth:`RobotSensors.sample` runs at every physics step at which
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
from sim.sensors import Camera, NoiseBlock, SampledSignal, steps_for, wrap_angle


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
        self._acc_src = d.sensordata[lay.accel_adr:lay.accel_adr + 3]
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
        if step % s._joint_period == 0:
            i = s.joints.slot_index(step)
            row = s.joints.rows[i]
            pos = s._joint_pos[i]
            s._qpos.take(s.layout.qpos_adr, out=pos)
            s._joint_duty[i][:] = duty
            if s._joint_noise is not None:
                noised = s._joint_noised[i]
                noised += s._joint_noise.next()
            res = spec.joints.resolution
            if res > 0:
                pos /= res
                np.rint(pos, out=pos)  # what np.round(decimals=0) calls, without its wrapper
                pos *= res
            clip_ufunc(row, s.joint_lo, s.joint_hi, out=row)
        if step % s._acc_period == 0:  # model value + seeded noise, saturated at the range
            row = s.acc.slot(step)
            np.add(s._acc_src, s._acc_noise.next(), out=row)
            clip_ufunc(row, s.acc_lo, s.acc_hi, out=row)
        if step % s._gyro_period == 0:
            row = s.gyro.slot(step)
            np.add(s._gyro_src, s._gyro_noise.next(), out=row)
            clip_ufunc(row, s.neg_gyro_range, s.gyro_range, out=row)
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

