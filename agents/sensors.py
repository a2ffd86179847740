"""Sensor agent kinds: ``imu``, ``compass``, ``camera`` -- the robot's own sensors as agents.

Each reads the backend's :class:`framework.backend.SensorFrame` in its sense phase at its own
rate and offers the reading as sensors of its layer, so that body-part and robot layers
aggregate them like any other child sensor (``source: imu.attitude_rad``). They have no
actuators; they never read ``frame.truth``.

- ``imu`` (in the trunk, 180 Hz on Jupp's board cycle): ``accel_mps2`` (3), ``gyro_rps`` (3),
  ``attitude_rad`` = (roll, pitch) and its rate ``attitude_rate_rad_s`` (the x and y gyros).
  The attitude is the robot's one tilt sensor (agents/attitude.py has the conventions: roll > 0
  = left side up, pitch > 0 = nose down): a complementary filter, time constant ``tau_s``, of
  the integrated gyro rates with the tilt the dual-axis accelerometer measures
  (``attitude.tilt_from_accel``). The gyros carry the fast part; the accelerometer the slow
  part, so the drift of integrating body rates as angle rates (exact only for small tilts) and
  the gyro bias decay within a few ``tau_s``, while the dynamic accelerations of walking are
  averaged out. One exception: a fall turns the trunk faster than the gyros' range, so after a
  gyro was saturated the accelerometer re-anchors the attitude for ``recover_s`` with the much
  shorter ``recover_tau_s`` (by then the trunk lies, and the accelerometer reads its tilt);
  without that the fall detector above would see the fall up to 0.35 s late (docs/design.md,
  Attitude). ``attitude_rate_rad_s`` is the gyros' x, y: the attitude's rate for small tilts.
- ``compass`` (in the head): ``heading_rad`` from magnetic north, counter-clockwise.
- ``camera`` (at the larynx): for each object kind (ball, goal_yellow, goal_blue, robot) a
  ``<kind>_seen`` flag, ``<kind>_angle_rad`` (bearing, counter-clockwise from straight ahead),
  ``<kind>_distance_m`` and ``<kind>_t_s`` (time of the image); for several robots the nearest.
  Values of an object not in the latest image are held (``_seen`` False), so a robot-layer
  filter can decide how long to trust them. ``horizon_rad`` (roll, pitch of the trunk from the
  horizon in the image, the latest seen) and ``horizon_seen``: the second, independent
  measurement of the trunk's tilt (the fall detector's fallback, the attitude monitor's check).

Every sensor agent also says whether its input can be trusted: ``valid`` and ``age_s`` (the
imu per sensor: ``accel_valid``, ``gyro_valid``; its ``valid`` = the attitude has a usable
source). agents/health.py has the tests (non-finite, stale, frozen, implausible step, noisy),
their bounds are the agents' params; each failure is logged once per episode. A non-finite
reading is still held, as before; the flags make the holding explicit.
"""

from __future__ import annotations

import math
from math import isfinite
from typing import ClassVar

import numpy as np
from pydantic import Field, PositiveFloat

from agents.attitude import ATTITUDE, ATTITUDE_RATE, tilt_from_accel
from agents.health import SETTLE_S, SignalHealth
from framework import Agent, AgentParams, Sensor, register_agent_kind
from framework.backend import DETECTION_KINDS
from framework.params import unit

# failures that leave a sensor in the attitude filter: valid, or a noise burst the filter
# averages (dropping it would change how the robot takes a fall)
_SOFT = ("", "noisy")


class ImuParams(AgentParams):
    # chosen: 1 s halves the walking error of 0.5 s (the accelerometer also measures the
    # trunk's sway: roll error rms 1.0 deg instead of 2.0 deg stepping in place) and keeps the
    # error of a gyro bias at 1 s times the bias (0.5 deg for 0.5 deg/s)
    tau_s: float = Field(1.0, gt=0, description="time constant of the complementary filter "
                         "(gyro against accelerometer)")
    # For recover_s after a gyro was at its range, the filter follows the accelerometer within
    # recover_tau_s: the integrated angle lags by an unknown amount (a fall turns the trunk
    # faster than Jupp's 150 / 300 deg/s gyros measure), and the trunk that stopped turning
    # that hard has typically hit the floor, where the accelerometer reads the lying tilt
    # (chosen: 0.3 s, 0.05 s: long enough that the bounces after the impact, when the
    # accelerometer reads near free fall for a few ms, average out; the robot layer's fall
    # detector holds 0.25 s anyway)
    recover_s: float = Field(0.3, ge=0, description="after a gyro was at its range: how long "
                             "the filter follows the accelerometer fast")
    recover_tau_s: float = Field(0.05, gt=0, description="the filter's time constant during "
                                 "recover_s")
    # the x and y gyros' range (robot.sensors.gyro.range); unset: never saturates
    gyro_range_rps: tuple[PositiveFloat, PositiveFloat] | None = Field(
        None, description="range of the x and y gyros (robot.sensors.gyro.range); default: "
        "never saturates")
    # fault detection (agents/health.py), chosen for Jupp's 180 Hz board cycle: a sample
    # older than max_age_s (6 ms latency + one 5.6 ms period + margin) is stale; bit-identical
    # samples for frozen_s (18 samples) are frozen. No step test: a push or a fall hitting the
    # floor steps the readings as much as a sensor fault would. Instead the roughness (median
    # |second difference| of the last 9 samples: a shock is one or two samples, the median
    # ignores it) above accel_rough or gyro_rough is a noise burst (measured maxima, walking
    # and playing: 3.5 m/s2, 0.09 rad/s; a fall and its get-up: 17.5 m/s2, 0.67 rad/s).
    # Only these hard failures drop a sensor from the filter; a noise burst is reported
    max_age_s: float = Field(0.03, gt=0, description="a sample older than this is stale")
    frozen_s: float = Field(0.1, gt=0, description="bit-identical samples this long are a frozen "
                            "sensor (18 samples)")
    # the accelerometer's range (robot.sensors.accelerometer.range); unset: never saturates.
    # A reading at a range is clipped, so its repeats are no sign of a frozen sensor
    accel_range_mps2: PositiveFloat | None = Field(
        None, description="the accelerometer's range (robot.sensors.accelerometer.range); "
        "default: never saturates")
    accel_rough_mps2: float = Field(22.0, gt=0, description="roughness (median |second "
                                    "difference|) above this is a noise burst")
    gyro_rough_rps: float = Field(1.0, gt=0, description="gyro roughness above this is a noise "
                                  "burst")


@register_agent_kind("imu")
class Imu(Agent):
    """Accelerometer and gyros of the attitude sensor, with a fused attitude estimate."""

    Params = ImuParams
    sensors_spec: ClassVar[dict] = {
        "accel_mps2": Sensor(shape=(3,), unit="m/s2", fields={"x": "m/s2", "y": "m/s2",
                                                              "z": "m/s2"},
                             doc="specific force, trunk frame"),
        "gyro_rps": Sensor(shape=(3,), unit="rad/s", fields={"x": "rad/s", "y": "rad/s",
                                                             "z": "rad/s"},
                           doc="angular rate, trunk frame"),
        "attitude_rad": ATTITUDE.spec(frame="trunk", doc="roll (left up), pitch (nose down)"),
        "attitude_rate_rad_s": ATTITUDE_RATE.spec(frame="trunk",
                                                  doc="roll and pitch rate (x, y gyros)"),
        "valid": Sensor(dtype="bool", initial=True,
                        doc="the attitude has a usable source (accelerometer or gyros)"),
        "accel_valid": Sensor(dtype="bool", initial=True, doc="accelerometer passes its checks"),
        "gyro_valid": Sensor(dtype="bool", initial=True, doc="gyros pass their checks"),
        "age_s": Sensor(unit="s", doc="age of the older of the two latest samples"),
    }

    def setup(self) -> None:
        """Once before t = 0: start the filter at the accelerometer's tilt."""
        p = self.params
        self._alpha = p.tau_s / (p.tau_s + self.dt)
        self._alpha_recover = p.recover_tau_s / (p.recover_tau_s + self.dt)
        lim = p.gyro_range_rps or (math.inf, math.inf)
        self._sat_x, self._sat_y = 0.99 * lim[0], 0.99 * lim[1]  # noise reaches the range
        self._recover_ticks = math.ceil(p.recover_s / self.dt - 1e-9)
        self._recover = 0  # ticks left in which the accelerometer re-anchors the attitude
        self._started = False
        self._acc_lim = 0.99 * (p.accel_range_mps2 or math.inf)
        self._acc_health = SignalHealth(self, "accel_mps2", p.max_age_s, p.frozen_s, math.inf,
                                        max_roughness=p.accel_rough_mps2)
        self._gyro_health = SignalHealth(self, "gyro_rps", p.max_age_s, p.frozen_s, math.inf,
                                         max_roughness=p.gyro_rough_rps)
        s = self.sensors  # the arrays stay for the run (scalars are rebound per tick)
        self._arrays = (s["accel_mps2"], s["gyro_rps"], s["attitude_rad"],
                        s["attitude_rate_rad_s"])

    def sense(self) -> None:
        """Sense phase of every tick: copy the readings, update the attitude filter."""
        # Python floats (tolist) instead of numpy scalar indexing: the same IEEE operations,
        # at a fraction of the per-call cost (this runs at 180 Hz)
        f, s = self.frame, self.sensors
        acc, gyro, att, rate = self._arrays
        fa = av = f.accel_mps2.tolist()
        ax, ay, az = av
        if isfinite(ax) and isfinite(ay) and isfinite(az):
            acc[0], acc[1], acc[2] = ax, ay, az
        else:  # a non-finite reading holds the previous one
            av = acc.tolist()
            ax, ay = av[0], av[1]
        fg = gv = f.gyro_rps.tolist()
        gx, gy, gz = gv
        if isfinite(gx) and isfinite(gy) and isfinite(gz):
            gyro[0], gyro[1], gyro[2] = gx, gy, gz
        else:
            gv = gyro.tolist()
            gx, gy = gv[0], gv[1]
        rate[0], rate[1] = gx, gy
        t = self.t
        # the checks see the axes Jupp has (x, y) as delivered; a clipped reading repeats
        # legitimately
        ah, gh = self._acc_health, self._gyro_health
        lim = self._acc_lim
        s["accel_valid"] = ah.update_xy(t, f.accel_t_s, fa[0], fa[1],
                                        abs(ax) < lim and abs(ay) < lim)
        s["gyro_valid"] = gh.update_xy(t, f.gyro_t_s, fg[0], fg[1],
                                       abs(gx) < self._sat_x and abs(gy) < self._sat_y)
        acc_ok, gyro_ok = ah.reason in _SOFT, gh.reason in _SOFT  # usable by the filter
        s["valid"] = acc_ok or gyro_ok
        s["age_s"] = max(self._acc_health.age_s, self._gyro_health.age_s)
        tilt_r, tilt_p = tilt_from_accel(av)
        if not self._started:
            att[0], att[1] = tilt_r, tilt_p
            self._started = True
            return
        a = self._alpha
        gv = (gx, gy)
        if not (acc_ok and gyro_ok):
            # degraded: integrate the gyros alone, or follow the accelerometer alone; with
            # neither, the attitude is held (``valid`` False tells the fall detector)
            if gyro_ok:
                a, tilt_r, tilt_p = 1.0, 0.0, 0.0
            elif acc_ok:
                gv, a = [0.0, 0.0], self._alpha_recover
            else:
                return
        elif abs(gv[0]) >= self._sat_x or abs(gv[1]) >= self._sat_y:
            # while saturated the gyro is still the better guess (a falling trunk's
            # accelerometer reads nearly free fall); afterwards the accelerometer re-anchors
            self._recover = self._recover_ticks
        elif self._recover:
            self._recover -= 1
            a = self._alpha_recover
        dt = self.dt
        r, p = att.tolist()
        att[0] = a * (r + gv[0] * dt) + (1 - a) * tilt_r
        att[1] = a * (p + gv[1] * dt) + (1 - a) * tilt_p


class CompassParams(AgentParams):
    # chosen for a 15 Hz module with 70 ms latency: older than max_age_s (latency + period +
    # the agent's period + margin) is stale; identical for frozen_s (7 samples, 2 deg noise) is
    # frozen; a heading step above max_step (rad, chord of the unit vector; walking: 0.16) is
    # implausible
    max_age_s: float = Field(0.3, gt=0, description="a heading older than this is stale")
    frozen_s: float = Field(0.5, gt=0, description="identical headings this long are a frozen "
                            "sensor (7 samples)")
    max_step: float = Field(0.5, gt=0, **unit("1"), description="a heading step above this "
                            "(chord of the unit vector) is implausible")


@register_agent_kind("compass")
class Compass(Agent):
    """The compass module: heading from magnetic north (rad, counter-clockwise)."""

    Params = CompassParams
    sensors_spec: ClassVar[dict] = {
        "heading_rad": Sensor(unit="rad", doc="heading from magnetic north, ccw"),
        "valid": Sensor(dtype="bool", initial=True, doc="the heading passes its checks"),
        "age_s": Sensor(unit="s", doc="age of the latest heading sample"),
    }

    def setup(self) -> None:
        """Once before t = 0: the fault checks (on the heading's unit vector: no wrap)."""
        p = self.params
        self._health = SignalHealth(self, "heading_rad", p.max_age_s, p.frozen_s, p.max_step)

    def sense(self) -> None:
        """Sense phase: the latest delivered compass reading (non-finite readings are held)."""
        f, s = self.frame, self.sensors
        h = f.compass_rad
        if math.isfinite(h):
            s["heading_rad"] = float(h)
        s["valid"] = self._health.update_xy(self.t, f.compass_t_s, math.cos(h), math.sin(h))
        s["age_s"] = self._health.age_s


def _camera_sensors() -> dict:
    out = {
        "horizon_rad": Sensor(shape=(2,), unit="rad", fields={"roll": "rad", "pitch": "rad"},
                              doc="(roll, pitch) of the trunk from the horizon (latest seen)"),
        "horizon_seen": Sensor(dtype="bool", doc="the horizon is in the latest image"),
        "valid": Sensor(dtype="bool", initial=True, doc="the camera passes its checks"),
        "age_s": Sensor(unit="s", doc="age of the latest image"),
    }
    for k in DETECTION_KINDS:
        out[f"{k}_seen"] = Sensor(dtype="bool", doc=f"{k} in the latest image")
        out[f"{k}_angle_rad"] = Sensor(unit="rad", doc=f"bearing of the {k}, ccw from ahead")
        out[f"{k}_distance_m"] = Sensor(unit="m", doc=f"ground distance to the {k}")
        out[f"{k}_t_s"] = Sensor(unit="s", initial=-1.0, doc=f"time of the image that saw the {k}")
    return out


class CameraParams(AgentParams):
    # chosen for 25 Hz images with 80 ms latency: an image older than max_age_s (latency +
    # period + the agent's period + margin; walking: 0.12 s) is stale; identical images with
    # content (horizon or objects; 2 deg angle noise) for frozen_s (7 images) are frozen; a
    # horizon or bearing step above max_step (rad) between two images is implausible
    max_age_s: float = Field(0.2, gt=0, description="an image older than this is stale")
    frozen_s: float = Field(0.3, gt=0, description="identical images with content this long are "
                            "a frozen camera (7 images)")
    max_step: float = Field(0.6, gt=0, **unit("rad"), description="a horizon or bearing step "
                            "above this between two images is implausible")
    step_hold_s: float = Field(0.5, ge=0, description="how long an implausible step keeps the "
                               "camera invalid")


@register_agent_kind("camera")
class Camera(Agent):
    """Field-object perception from the wide-angle camera (latest image's detections)."""

    Params = CameraParams
    sensors_spec: ClassVar[dict] = _camera_sensors()

    def setup(self) -> None:
        """Once before t = 0: name tables (no string formatting per tick), fault checks."""
        self._keys = {k: (f"{k}_seen", f"{k}_angle_rad", f"{k}_distance_m", f"{k}_t_s")
                      for k in DETECTION_KINDS}
        self._last_image = -1.0
        p = self.params
        # no step test on the horizon (it moves fast in a fall); bearings per kind in _check
        steps = np.full(2 + 2 * len(DETECTION_KINDS), math.inf)
        self._health = SignalHealth(self, "image", p.max_age_s, p.frozen_s, steps,
                                    p.step_hold_s)  # type: ignore[arg-type]
        self._v = np.zeros(2 + 2 * len(DETECTION_KINDS))
        self._bearing = dict.fromkeys(DETECTION_KINDS, math.nan)  # previous image's bearings
        self._step_t = self._step_prev = -math.inf
        self._judged = math.nan
        self._horizon_prev = np.full(2, math.nan)

    def _check(self) -> None:
        """Validity of the latest image: blank, stale, frozen, non-finite, implausible jump."""
        f, s, t = self.frame, self.sensors, self.t
        hz = f.horizon_rad.tolist()
        seen = hz[0] == hz[0] and hz[1] == hz[1]
        s["horizon_seen"] = seen
        if seen:
            s["horizon_rad"][...] = f.horizon_rad
        v = self._v
        v[...] = 0.0
        v[0], v[1] = (hz[0], hz[1]) if seen else (0.0, 0.0)
        # no step test on the first images (the robot settles onto its feet at t = 0)
        new = f.camera_t_s != self._judged and f.camera_t_s >= SETTLE_S
        for d in f.detections:
            i = 2 + 2 * DETECTION_KINDS.index(d.kind)
            v[i], v[i + 1] = d.angle_rad, d.distance_m
            if new and d.kind != "robot":  # several robots: the nearest may switch
                prev = self._bearing[d.kind]
                da = abs((d.angle_rad - prev + math.pi) % (2 * math.pi) - math.pi)
                if da > self.params.max_step:  # NaN (not seen before) compares False
                    self._step_t = t
        if new:
            # bearings jump while the robot tumbles: judge them only under a steady horizon
            if not (seen and self._horizon_prev[0] == self._horizon_prev[0]
                    and abs(hz[0] - self._horizon_prev[0]) + abs(hz[1] - self._horizon_prev[1])
                    < 0.1):
                self._step_t = self._step_prev
            self._horizon_prev[...] = hz
            self._step_prev = self._step_t
            self._judged = f.camera_t_s
            for k in DETECTION_KINDS:
                self._bearing[k] = math.nan
            for d in f.detections:
                self._bearing[d.kind] = d.angle_rad
        fault = ("blind" if f.camera_blank else
                 "implausible step" if t - self._step_t < self.params.step_hold_s else "")
        s["valid"] = self._health.update(t, f.camera_t_s, v, seen or bool(f.detections), fault)
        s["age_s"] = self._health.age_s

    def sense(self) -> None:
        """Sense phase: turn the latest image's detections into per-kind sensors."""
        self._check()
        dets = self.frame.detections
        image_t = dets[0].t_s if dets else self._last_image
        s = self.sensors
        if dets and image_t == self._last_image:
            return  # same image as last tick
        for k in DETECTION_KINDS:
            s[self._keys[k][0]] = False
        best: dict[str, float] = {}
        for d in dets:
            if not (math.isfinite(d.angle_rad) and math.isfinite(d.distance_m)):
                continue
            if d.kind in best and best[d.kind] <= d.distance_m:
                continue  # keep the nearest of several robots
            best[d.kind] = d.distance_m
            seen, ang, dist, ts = self._keys[d.kind]
            s[seen] = True
            s[ang] = float(d.angle_rad)
            s[dist] = float(d.distance_m)
            s[ts] = float(d.t_s)
        self._last_image = image_t
