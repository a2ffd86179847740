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
  filter can decide how long to trust them.
"""

from __future__ import annotations

import math
from typing import ClassVar

from pydantic import Field, PositiveFloat

from agents.attitude import ATTITUDE, ATTITUDE_RATE, tilt_from_accel
from framework import Agent, AgentParams, Sensor, register_agent_kind
from framework.backend import DETECTION_KINDS


class ImuParams(AgentParams):
    # chosen: 1 s halves the walking error of 0.5 s (the accelerometer also measures the
    # trunk's sway: roll error rms 1.0 deg instead of 2.0 deg stepping in place) and keeps the
    # error of a gyro bias at 1 s times the bias (0.5 deg for 0.5 deg/s)
    tau_s: float = Field(1.0, gt=0)
    # For recover_s after a gyro was at its range, the filter follows the accelerometer within
    # recover_tau_s: the integrated angle lags by an unknown amount (a fall turns the trunk
    # faster than Jupp's 150 / 300 deg/s gyros measure), and the trunk that stopped turning
    # that hard has typically hit the floor, where the accelerometer reads the lying tilt
    # (chosen: 0.3 s, 0.05 s: long enough that the bounces after the impact, when the
    # accelerometer reads near free fall for a few ms, average out; the robot layer's fall
    # detector holds 0.25 s anyway)
    recover_s: float = Field(0.3, ge=0)
    recover_tau_s: float = Field(0.05, gt=0)
    # the x and y gyros' range (robot.sensors.gyro.range); unset: never saturates
    gyro_range_rps: tuple[PositiveFloat, PositiveFloat] | None = None


@register_agent_kind("imu")
class Imu(Agent):
    """Accelerometer and gyros of the attitude sensor, with a fused attitude estimate."""

    Params = ImuParams
    sensors_spec: ClassVar[dict] = {
        "accel_mps2": Sensor(shape=(3,), unit="m/s2", doc="specific force, trunk frame"),
        "gyro_rps": Sensor(shape=(3,), unit="rad/s", doc="angular rate, trunk frame"),
        "attitude_rad": ATTITUDE.spec(frame="trunk", doc="roll (left up), pitch (nose down)"),
        "attitude_rate_rad_s": ATTITUDE_RATE.spec(frame="trunk",
                                                  doc="roll and pitch rate (x, y gyros)"),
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

    def sense(self) -> None:
        """Sense phase of every tick: copy the readings, update the attitude filter."""
        # Python floats (tolist) instead of numpy scalar indexing: the same IEEE operations,
        # at a fraction of the per-call cost (this runs at 180 Hz)
        f, s = self.frame, self.sensors
        acc, gyro, att, rate = (s["accel_mps2"], s["gyro_rps"], s["attitude_rad"],
                                s["attitude_rate_rad_s"])
        av = f.accel_mps2.tolist()
        if math.isfinite(av[0]) and math.isfinite(av[1]) and math.isfinite(av[2]):
            acc[:] = f.accel_mps2
        else:  # a non-finite reading holds the previous one
            av = acc.tolist()
        gv = f.gyro_rps.tolist()
        if math.isfinite(gv[0]) and math.isfinite(gv[1]) and math.isfinite(gv[2]):
            gyro[:] = f.gyro_rps
        else:
            gv = gyro.tolist()
        rate[0], rate[1] = gv[0], gv[1]
        tilt_r, tilt_p = tilt_from_accel(av)
        if not self._started:
            att[0], att[1] = tilt_r, tilt_p
            self._started = True
            return
        a = self._alpha
        if abs(gv[0]) >= self._sat_x or abs(gv[1]) >= self._sat_y:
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


@register_agent_kind("compass")
class Compass(Agent):
    """The compass module: heading from magnetic north (rad, counter-clockwise)."""

    sensors_spec: ClassVar[dict] = {
        "heading_rad": Sensor(unit="rad", doc="heading from magnetic north, ccw"),
    }

    def sense(self) -> None:
        """Sense phase: the latest delivered compass reading (non-finite readings are held)."""
        h = self.frame.compass_rad
        if math.isfinite(h):
            self.sensors["heading_rad"] = float(h)


def _camera_sensors() -> dict:
    out = {}
    for k in DETECTION_KINDS:
        out[f"{k}_seen"] = Sensor(dtype="bool", doc=f"{k} in the latest image")
        out[f"{k}_angle_rad"] = Sensor(unit="rad", doc=f"bearing of the {k}, ccw from ahead")
        out[f"{k}_distance_m"] = Sensor(unit="m", doc=f"ground distance to the {k}")
        out[f"{k}_t_s"] = Sensor(unit="s", initial=-1.0, doc=f"time of the image that saw the {k}")
    return out


@register_agent_kind("camera")
class Camera(Agent):
    """Field-object perception from the wide-angle camera (latest image's detections)."""

    sensors_spec: ClassVar[dict] = _camera_sensors()

    def setup(self) -> None:
        """Once before t = 0: name tables (no string formatting per tick)."""
        self._keys = {k: (f"{k}_seen", f"{k}_angle_rad", f"{k}_distance_m", f"{k}_t_s")
                      for k in DETECTION_KINDS}
        self._last_image = -1.0

    def sense(self) -> None:
        """Sense phase: turn the latest image's detections into per-kind sensors."""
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
