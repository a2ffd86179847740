"""Sensor models: what Jupp measures, with range, noise, rate and latency from the robot file.

Every sensor is sampled on its own period, a whole number of physics steps (a rate that does not
divide the physics rate is refused by :mod:`sim.check`, naming the nearest one that does), noise is
added and the range saturated at sampling time, and the sample is delivered ``latency`` later:
:meth:`SampledSignal.latest` returns the newest sample taken at or before ``now - latency``. All
randomness comes from one seeded ``numpy.random.Generator`` per sensor (spawned from the run's
seed), so adding a sensor never changes another sensor's noise, and a run repeats bit for bit.

The models (``robot.sensors`` in the robot file):

- **joints**: potentiometer position (noise, ADC resolution) and the motor duty estimate.
- **accelerometer** (ADXL203, dual axis): specific force in the trunk frame, from MuJoCo's
  accelerometer at the IMU site, so it reads +g upward when standing. Axes not in ``axes`` hold
  the model value but are flagged unavailable (``SensorFrame.accel_available``).
- **gyro** (ADXRS150/300): angular rate in the trunk frame; per-axis range.
- **compass**: heading of its segment's forward axis in the horizontal plane, measured from
  magnetic north (``world.magnetic_north`` is north's direction in field coordinates).
- **camera**: perception of the field objects (ball, both goals, other robots) whose centre
  lies inside the wide-angle field of view (horizontal x vertical about the optical axis,
  pitched by ``pitch``) and within ``max_distance``; each becomes a
  :class:`framework.backend.Detection` with egocentric bearing (counter-clockwise from the
  trunk's heading) and ground distance from the camera, with angle noise (std) and relative
  distance noise, detected with ``detection_probability``. Occlusion is not modelled.

MuJoCo computes sensor values in the forward pass at the start of a step, so a value read
after ``mj_step`` describes the state one physics step (1.1 ms at 900 Hz) earlier; that step is
part of the configured latency, not added to it.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from framework.backend import Detection


class SampledSignal:
    """A vector sampled every ``period_steps`` and delivered ``latency_steps`` later.

    A ring of ``size`` rows; the row views and the capture steps are kept in Python lists, since
    a list index is several times cheaper than indexing a numpy array for a row or a scalar."""

    def __init__(self, dim: int, period_steps: int, latency_steps: int, history_steps: int = 0):
        self.period = max(1, int(period_steps))
        self.latency = max(0, int(latency_steps))
        self.size = (self.latency + max(0, history_steps)) // self.period + 2
        self.buf = np.zeros((self.size, dim))
        self.rows = list(self.buf)
        self.step = [-1] * self.size
        self.count = 0

    def due(self, step: int) -> bool:
        return step % self.period == 0

    def slot(self, step: int) -> np.ndarray:
        """The buffer row to fill with the sample taken at ``step``."""
        i = (step // self.period) % self.size
        self.step[i] = step
        self.count += 1
        return self.rows[i]

    def slot_index(self, step: int) -> int:
        """As :meth:`slot`, but the row's index in ``rows``."""
        i = (step // self.period) % self.size
        self.step[i] = step
        self.count += 1
        return i

    def latest(self, step_now: int) -> np.ndarray | None:
        """The newest sample taken at or before ``step_now - latency`` (None before the first)."""
        s = step_now - self.latency
        if s < 0:
            return None
        i = (s // self.period) % self.size
        return self.rows[i] if self.step[i] >= 0 else None


class NoiseBlock:
    """Scaled Gaussian noise rows of one generator, drawn ``rows`` samples at a time.

    A generator fills an array with the same values one call or many calls produce (the
    normals are taken in sequence from the bit stream), so drawing ahead changes no value; it
    saves the per-call cost of the generator and of the scaling, both done once per block."""

    def __init__(self, rng: np.random.Generator, scale: np.ndarray, rows: int = 256):
        self.rng = rng
        self.scale = np.asarray(scale, float)
        self.block = np.zeros((rows, self.scale.size))
        self.rows = list(self.block)
        self.i = rows

    def next(self) -> np.ndarray:
        """The next noise vector (a row of the block; valid until the block is refilled)."""
        i = self.i
        if i == len(self.rows):
            self.rng.standard_normal(out=self.block)
            self.block *= self.scale
            i = 0
        self.i = i + 1
        return self.rows[i]


class StackedNoise:
    """:class:`NoiseBlock` streams side by side, for sensors always sampled together (the
    accelerometer and the gyros; with them the joints when they share the board cycle): one
    row holds all vectors, so one ufunc call adds them. Each stream is drawn from its own
    generator in blocks as before, so every value is the one the separate blocks give."""

    def __init__(self, streams: list[NoiseBlock]):
        self.streams = streams
        rows = len(streams[0].rows)
        if any(len(nb.rows) != rows for nb in streams):
            raise ValueError("stacked noise streams need blocks of the same number of rows")
        widths = [nb.block.shape[1] for nb in streams]
        self.block = np.zeros((rows, sum(widths)))
        edges = np.cumsum([0, *widths]).tolist()
        self._parts = [self.block[:, a:b] for a, b in itertools.pairwise(edges)]
        self.rows = list(self.block)
        self.i = rows

    def next(self) -> np.ndarray:
        """The next row of all streams' noise vectors (valid until the block is refilled)."""
        i = self.i
        if i == len(self.rows):
            for nb, part in zip(self.streams, self._parts, strict=True):
                nb.rng.standard_normal(out=nb.block)
                nb.block *= nb.scale
                part[...] = nb.block
            i = 0
        self.i = i + 1
        return self.rows[i]


def steps_for(rate_hz: float, physics_rate_hz: float) -> int:
    """A sensor period in whole physics steps (at least one)."""
    return max(1, round(physics_rate_hz / rate_hz))


def wrap_angle(a: float) -> float:
    """An angle in (-pi, pi]."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


_NO_HORIZON = np.full(2, math.nan)


class Camera:
    """Field-object perception of one robot's camera (see module docstring)."""

    def __init__(self, spec, physics_rate: float, rng: np.random.Generator,
                 rng_horizon: np.random.Generator | None = None):
        self.spec = spec
        self.rng = rng
        # the horizon's noise has its own generator: the detections' stream stays as it was
        self.rng_horizon = rng_horizon or np.random.default_rng(0)
        self.period = steps_for(spec.rate, physics_rate)
        self.latency = round(spec.latency * physics_rate)
        self.half_h = spec.fov[0] / 2
        self.half_v = spec.fov[1] / 2
        cp, sp = math.cos(spec.pitch), math.sin(spec.pitch)
        # optical axis and the camera's "up", in the camera segment's frame
        self.axis = np.array([cp, 0.0, sp])
        self.up = np.array([-sp, 0.0, cp])
        # frames in flight: (capture step, detections) oldest first; bounded by latency/period
        self._frames: list[tuple[int, list[Detection]]] = []
        self.delivered: list[Detection] = []
        self.delivered_step = -1  # capture step of the delivered image
        self.delivered_horizon = _NO_HORIZON
        self._horizons: list[np.ndarray] = []
        # the horizon line must lie this far inside the image's vertical field of view
        self.horizon_half_v = self.half_v - math.radians(5.0)
        self._d = np.zeros(3)
        self._ds = np.zeros(3)
        self._mat: np.ndarray | None = None
        self._RT = np.eye(3)

    def capture(self, step: int, dt: float, cam_pos: np.ndarray, cam_mat: np.ndarray,
                heading: float, objects: list[tuple[str, np.ndarray]]) -> None:
        """Take one image at ``step``: which objects are in view, with noise."""
        sp = self.spec
        dets: list[Detection] = []
        t = step * dt
        if cam_mat is not self._mat:  # the transposed view, made once per bound MjData
            self._mat, self._RT = cam_mat, cam_mat.reshape(3, 3).T
        RT = self._RT
        d, ds, axis_dot, up_dot = self._d, self._ds, self.axis.dot, self.up.dot
        max_dist, half_h, half_v = sp.max_distance, self.half_h, self.half_v
        cx, cy, cz = cam_pos.tolist()
        # Python floats (the same IEEE differences as np.subtract, without its call), and
        # ndarray.dot for the 3-vector products (the same BLAS dot as ``@``, half its cost): a
        # capture of Jupp's three field objects took 42 us before, 31 us with both (CPU, back to
        # back on one machine)
        for kind, pos in objects:
            px, py, pz = pos.tolist()
            dx, dy = px - cx, py - cy
            ground = math.hypot(dx, dy)
            if ground > max_dist:
                continue
            d[0], d[1], d[2] = dx, dy, pz - cz
            np.dot(RT, d, out=ds)
            fwd = float(axis_dot(ds))
            if fwd <= 0.0:
                continue
            h = math.atan2(ds.item(1), fwd)
            v = math.atan2(float(up_dot(ds)), fwd)
            if abs(h) > half_h or abs(v) > half_v:
                continue
            # draw noise for every visible object in a fixed order (determinism)
            u, na, nd = self.rng.random(), self.rng.standard_normal(), self.rng.standard_normal()
            if u >= sp.detection_probability:
                continue
            bearing = wrap_angle(math.atan2(dy, dx) - heading + sp.angle_noise * na)
            dist = max(0.0, ground * (1.0 + sp.distance_noise * nd))
            dets.append(Detection(kind=kind, angle_rad=bearing, distance_m=dist, t_s=t))
        self._frames.append((step, dets))
        self._horizons.append(self._horizon(cam_mat))

    def _horizon(self, cam_mat: np.ndarray) -> np.ndarray:
        """(roll, pitch) of the camera's segment from the horizon line in the image, with the
        accelerometer's conventions (agents/attitude.py: roll > 0 left side up, pitch > 0 nose
        down; asin of the up vector's components in the segment frame), or NaN when the line
        is outside the image (the optical axis too steep: the camera looks at the floor or the
        ceiling). Vision finds the horizon from the field's border and the walls."""
        up = cam_mat[6:9]  # world z in the segment frame: the third row of R
        elev = math.asin(max(-1.0, min(1.0, float(self.axis.dot(up)))))
        if abs(elev) > self.horizon_half_v:
            return _NO_HORIZON
        n = self.spec.angle_noise
        rng = self.rng_horizon  # two scalar draws: the values of standard_normal(2), cheaper
        nr, npitch = rng.standard_normal(), rng.standard_normal()
        return np.array([math.asin(max(-1.0, min(1.0, float(up[1])))) + n * nr,
                         math.asin(max(-1.0, min(1.0, -float(up[0])))) + n * npitch])

    def deliver(self, step_now: int) -> list[Detection]:
        """Detections of the newest image whose latency has elapsed (kept until a newer one)."""
        while self._frames and self._frames[0][0] + self.latency <= step_now:
            self.delivered_step, self.delivered = self._frames.pop(0)
            self.delivered_horizon = self._horizons.pop(0)
        return self.delivered
