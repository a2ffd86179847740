"""Schema of a composition's ``faults:`` section: faults the simulation injects at given times.

Faults are part of the simulated world, like a push: a sensor that reads NaN, a servo that
jams. They are declared by name, so the log and the fault bench can say which one started::

    faults:
      imu_dead: {sensor: accelerometer, kind: nan, start_s: 2.0}
      knee:     {servo: left_knee, kind: weak, scale: 0.3, start_s: 2.0, duration_s: 3.0}

Kinds, per target:

- sensors (``joints`` (optionally one ``joint``), ``accelerometer``, ``gyro``, ``compass``,
  ``camera``): ``nan`` (reads NaN), ``freeze`` (repeats the sample taken at the start, with a
  fresh time stamp), ``dropout`` (no new sample is delivered), ``bias`` (adds ``value``, in
  the sensor's SI unit; the camera: to its bearings), ``noise`` (adds Gaussian noise of std
  ``std``), ``latency`` (delivers samples ``delay_s`` older than the configured latency);
  the camera also ``blind`` (images without texture: a covered or failed lens);
- servos (``servo``: a joint name): ``stuck`` (the gear jams: holds its position whatever the
  target), ``limp`` (no torque), ``weak`` (torque scaled by ``scale``).

A fault lasts from ``start_s`` to ``end_s`` (or ``start_s + duration_s``; neither: to the end of
the run). ``robot`` names the instance (default: the first robot of the world). The team
network is not a sensor of the robot model: its loss belongs beside these kinds once a team
layer carries messages (a ``network`` target next to ``sensor`` and ``servo``).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, RootModel, model_validator

SENSORS = ("joints", "accelerometer", "gyro", "compass", "camera")
SENSOR_KINDS = ("nan", "freeze", "dropout", "bias", "noise", "latency", "blind")
SERVO_KINDS = ("stuck", "limp", "weak")
# a latency spike longer than this is a dropout; bounded so the delay buffers stay small
MAX_DELAY_S = 2.0


class FaultSpec(BaseModel):
    """One injected fault (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")

    sensor: Literal["joints", "accelerometer", "gyro", "compass", "camera"] | None = None
    joint: str | None = None  # joints sensor: only this joint (default: all)
    servo: str | None = None  # servo faults: the joint whose servo fails
    kind: Literal["nan", "freeze", "dropout", "bias", "noise", "latency", "blind",
                  "stuck", "limp", "weak"]
    robot: str | None = None
    start_s: float = Field(ge=0.0, allow_inf_nan=False)
    end_s: float | None = Field(None, ge=0.0, allow_inf_nan=False)
    duration_s: float | None = Field(None, gt=0.0, allow_inf_nan=False)
    value: float | None = Field(None, allow_inf_nan=False)  # bias, SI unit of the sensor
    std: float | None = Field(None, gt=0.0, allow_inf_nan=False)  # noise burst
    delay_s: float | None = Field(None, gt=0.0, le=MAX_DELAY_S, allow_inf_nan=False)
    scale: float | None = Field(None, ge=0.0, lt=1.0, allow_inf_nan=False)  # weak servo

    @model_validator(mode="after")
    def _consistent(self) -> FaultSpec:
        k = self.kind
        if k in SERVO_KINDS:
            if self.servo is None or self.sensor is not None:
                raise ValueError(f"a {k!r} fault names a servo (servo: <joint>), not a sensor")
        elif self.sensor is None or self.servo is not None:
            raise ValueError(f"a {k!r} fault names a sensor (sensor: one of {', '.join(SENSORS)})")
        if k == "blind" and self.sensor != "camera":
            raise ValueError("only the camera goes blind (sensor: camera)")
        if self.joint is not None and self.sensor != "joints":
            raise ValueError("joint: selects one joint of sensor: joints")
        need = {"bias": "value", "noise": "std", "latency": "delay_s", "weak": "scale"}
        for kind, key in need.items():
            if (k == kind) != (getattr(self, key) is not None):
                raise ValueError(f"{key}: belongs to (and is required by) a {kind!r} fault"
                                 if k == kind else f"{key}: is only for a {kind!r} fault")
        if self.end_s is not None and self.duration_s is not None:
            raise ValueError("give end_s or duration_s, not both")
        if self.end_s is not None and self.end_s <= self.start_s:
            raise ValueError(f"end_s ({self.end_s:g}) must be after start_s ({self.start_s:g})")
        return self

    @property
    def stop_s(self) -> float:
        """When the fault ends (inf: never)."""
        if self.end_s is not None:
            return self.end_s
        if self.duration_s is not None:
            return self.start_s + self.duration_s
        return math.inf

    @property
    def target(self) -> str:
        """``sensor accelerometer``, ``sensor joints[left_knee]``, ``servo left_knee``."""
        if self.servo is not None:
            return f"servo {self.servo}"
        return f"sensor {self.sensor}" + (f"[{self.joint}]" if self.joint else "")


class FaultsSection(RootModel[dict[str, FaultSpec]]):
    """The ``faults:`` section: fault name -> :class:`FaultSpec`."""
