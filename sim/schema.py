"""Schema of a robot file's ``robot:`` section (pydantic), registered with the framework.

The robot section describes the machine, not its control: segments (rigid bodies with one shape
and a mass each), joints (hinges between a segment and its parent, with axis, limits and the
servo type that drives them), servo types (datasheet figures), sensors (what the real robot
measures, with range, noise, rate and latency) and the standing pose. Control lives in the
composition's ``agents:`` section; the world (field, ball, goals, other robots) in ``world:``
(:mod:`sim.world_schema`).

Design choices:

- Every physical value is a string with a unit (:mod:`sim.units`), converted to SI here, so the
  builder and the servo model work in SI only.
- Segments form a tree through ``parent``; a segment moves relative to its parent through at
  most one joint (``joints.<name>.segment``), or is welded to it. Hip roll, pitch and thigh yaw
  are three joints whose axes meet at the hip point: three segments, the two inner ones small.
- ``mirror: true`` on a ``left_*`` segment or joint creates the ``right_*`` twin by reflecting
  the geometry in the sagittal (x-z) plane. A rotation axis is a pseudo-vector, so its mirror
  image is (-x, y, -z): this is exactly what makes "leg roll > 0 = outward" and "leg yaw > 0 =
  foot points outward" hold on both sides with the same formulas (eqs (1)-(2)).
- Cross references (a joint's segment, a segment's parent, a servo type, the humanoid's
  required joints, the totals of mass and height) are checked in
  :func:`sim.robot_checks.semantic_issues`, which returns key paths so the framework can point
  at the line.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    WithJsonSchema,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from framework.errors import invalid
from sim.units import UnitError, parse_vector, quantity_type, refuse_bool_numbers, vector_type

Length = quantity_type("length")
Mass = quantity_type("mass")
Angle = quantity_type("angle")
Torque = quantity_type("torque")
AngVel = quantity_type("angular_velocity")
Time = quantity_type("time")
Freq = quantity_type("frequency")
Accel = quantity_type("acceleration")
Inertia = quantity_type("inertia")
Ratio = quantity_type("ratio")
Vec3Length = vector_type("length", 3)
SizeLength = vector_type("length")
Vec3AngVel = vector_type("angular_velocity", 3)

# Physical bounds. Each is far outside any robot this simulator is for (a KidSize humanoid is
# 0.3-0.9 m and 1-10 kg) yet far inside what breaks the build or the physics, so a typo (a
# missing unit prefix, 1e300) is refused with its line instead of producing a model that
# explodes, allocates gigabytes or hangs.
MAX_EXTENT_M = 3.0  # any position, size or length: the largest humanoids stand ~2 m
MAX_SEGMENT_KG = 100.0  # one rigid body; the whole robot at most MAX_ROBOT_KG
MAX_ROBOT_KG = 500.0
MAX_JOINT_TURN = 6.2832  # rad, a full turn: a servo-driven hinge turns at most that either way
PI_BOUND = 3.1416  # rad, half a turn (a bound just above pi, printed short)
MAX_RATE_HZ = 100_000.0  # servo loops and sensors: a physics step per 10 us at the very most
MAX_LATENCY_S = 1.0  # delivery buffers hold rate x latency samples; a second-old reading is
# a broken sensor, and 1e6 s would allocate gigabytes
MAX_PLAY_RAD = 0.175  # rad, 10 deg: deadband, backlash; a servo with more holds no pose


def _within(limit: float, what: str):
    """AfterValidator: every component of a vector within +-limit (SI)."""

    def check(values: list[float]) -> list[float]:
        if any(abs(v) > limit for v in values):
            raise ValueError(f"{what} within +-{limit:g} (SI units)")
        return values

    return AfterValidator(check)


Position = Annotated[Vec3Length, _within(MAX_EXTENT_M, "a position")]


def _angle_pair(check, expected: str):
    """Two angles with one unit, checked on the values as written: the error then names the key
    itself (``...left_knee.range``) and shows the text the user wrote, in the user's unit."""
    schema = vector_type("angle", 2).__metadata__[-1]  # the WithJsonSchema of a 2-vector

    def parse(raw: object) -> list[float]:
        values = parse_vector(raw, "angle", 2)
        if not check(*values):
            raise UnitError(expected)
        return values

    return Annotated[list[float], BeforeValidator(parse), schema]


RangeAngle = _angle_pair(
    lambda lo, hi: lo < hi and lo >= -MAX_JOINT_TURN and hi <= MAX_JOINT_TURN,
    "a range 'min max' with min < max, within -360 .. 360 deg")
# a pinhole camera sees less than a half space along each axis
Fov = _angle_pair(lambda h, v: 0 < h < math.pi and 0 < v < math.pi,
                  "a field of view 'horizontal vertical', each angle in (0, 180) deg")


def _nonzero_axis(axis: list[float]) -> list[float]:
    if math.sqrt(sum(a * a for a in axis)) < 1e-9:
        raise ValueError("a non-zero rotation axis [x, y, z]")
    return axis


Axis = Annotated[list[float], Field(min_length=3, max_length=3), AfterValidator(_nonzero_axis),
                 WithJsonSchema({"type": "array", "items": {"type": "number"}, "minItems": 3,
                                 "maxItems": 3, "description": "rotation axis, non-zero"})]
Color = Annotated[list[Annotated[float, Field(ge=0, le=1)]], Field(min_length=4, max_length=4)]


class Strict(BaseModel):
    # NaN/inf in a robot file is always a mistake (YAML .nan/.inf, a copied overflow)
    model_config = ConfigDict(extra="forbid", frozen=False, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_numbers(cls, data: object) -> object:
        return refuse_bool_numbers(cls, data)


class ServoType(Strict):
    """A servo model's datasheet figures and its position controller (see :mod:`sim.servo`)."""

    stall_torque: Torque = Field(gt=0, le=1000.0)  # N m: an industrial arm's joint
    no_load_speed: AngVel = Field(gt=0, le=200.0)  # rad/s: ~20x the fastest hobby servo
    mass: Mass = Field(gt=0, le=MAX_SEGMENT_KG)
    control_rate: Freq = Field(gt=0, le=MAX_RATE_HZ)
    full_duty_error: Angle = Field(gt=0, le=1.6)  # rad: beyond ~90 deg nothing is "near"
    derivative_time: Time = Field(default=0.0, ge=0, le=1.0)  # D over a second is no D term
    deadband: Angle = Field(default=0.0, ge=0, le=MAX_PLAY_RAD)
    backlash: Angle = Field(default=0.0, ge=0, le=MAX_PLAY_RAD)
    armature: Inertia = Field(ge=0, le=10.0)  # kg m2: a flywheel, not a gearbox
    friction: Torque = Field(default=0.0, ge=0, le=1000.0)
    source: str = ""


class Segment(Strict):
    """A rigid body with one collision/visual shape and a mass at the shape's centre."""

    parent: str | None
    pos: Position
    shape: Literal["box", "capsule", "cylinder", "sphere"]
    size: SizeLength
    geom_pos: Position = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    mass: Mass = Field(gt=0, le=MAX_SEGMENT_KG)
    color: Color = Field(default_factory=lambda: [0.6, 0.6, 0.65, 1.0])
    mirror: bool = False

    @model_validator(mode="after")
    def _check_size(self) -> Segment:
        need = {"box": 3, "capsule": 2, "cylinder": 2, "sphere": 1}[self.shape]
        what = "x y z extents" if need == 3 else "radius length" if need == 2 else "radius"
        if len(self.size) != need:
            raise invalid(f"a {self.shape} needs {need} size value(s) ({what})",
                          f"{len(self.size)} value(s)", key="size")
        if any(not 0 < s <= MAX_EXTENT_M for s in self.size):
            raise invalid(f"sizes in (0, {MAX_EXTENT_M:g}] m ({what})",
                          " ".join(f"{s:g}" for s in self.size) + " m", key="size")
        return self


class JointSpec(Strict):
    """A hinge between ``segment`` and its parent, at the segment's origin, driven by a servo."""

    segment: str
    axis: Axis
    range: RangeAngle
    servo: str
    mirror: bool = False


class NoisySensor(Strict):
    """Common sensor timing: sampled at ``rate``, delivered ``latency`` later."""

    rate: Freq = Field(gt=0, le=MAX_RATE_HZ)
    latency: Time = Field(default=0.0, ge=0, le=MAX_LATENCY_S)


class JointSensors(NoisySensor):
    """Potentiometer readings and the duty estimate of Jupp's microcontrollers."""

    noise: Angle = Field(ge=0, le=PI_BOUND)
    resolution: Angle = Field(default=0.0, ge=0, le=PI_BOUND)
    # potentiometer travel: +-range, saturates beyond; at most a full turn, as a joint range
    range: Angle = Field(default=math.pi, gt=0, le=MAX_JOINT_TURN)
    duty_noise: float = Field(default=0.0, ge=0, le=1.0)  # duty is in [-1, 1]


MAX_ACCEL = 10_000.0  # m/s2, ~1000 g: beyond any MEMS part
MAX_ANG_VEL = 1_000.0  # rad/s, ~57 000 deg/s: beyond any gyro


class Accelerometer(NoisySensor):
    segment: str
    pos: Position
    axes: list[Literal["x", "y", "z"]]
    range: Accel = Field(gt=0, le=MAX_ACCEL)
    noise: Accel = Field(ge=0, le=MAX_ACCEL)


class Gyro(NoisySensor):
    segment: str
    pos: Position
    range: Annotated[Vec3AngVel, _within(MAX_ANG_VEL, "a range")]
    noise: AngVel = Field(ge=0, le=MAX_ANG_VEL)
    axes: list[Literal["x", "y", "z"]]


class Compass(NoisySensor):
    segment: str
    noise: Angle = Field(ge=0, le=PI_BOUND)


class CameraSpec(NoisySensor):
    """Perception of field objects: which lie inside the field of view, at what angle/distance."""

    segment: str
    pos: Position
    pitch: Angle = Field(ge=-PI_BOUND, le=PI_BOUND)
    fov: Fov  # horizontal, vertical
    angle_noise: Angle = Field(ge=0, le=PI_BOUND)
    distance_noise: Ratio = Field(ge=0, le=10.0)  # a relative error of 1000 % sees nothing
    max_distance: Length = Field(gt=0, le=1000.0)
    detection_probability: float = Field(default=1.0, ge=0, le=1)


class Sensors(Strict):
    joints: JointSensors
    accelerometer: Accelerometer
    gyro: Gyro
    compass: Compass
    camera: CameraSpec


class RobotSection(Strict):
    """The ``robot:`` section of a robot file."""

    name: str
    kind: Literal["humanoid"] = "humanoid"
    height: Length = Field(gt=0, le=MAX_EXTENT_M)
    mass: Mass = Field(gt=0, le=MAX_ROBOT_KG)
    leg_length: Length = Field(gt=0, le=MAX_EXTENT_M)
    servo_types: dict[str, ServoType] = Field(min_length=1)
    segments: dict[str, Segment] = Field(min_length=1)
    joints: dict[str, JointSpec] = Field(min_length=1)
    sensors: Sensors
    stand_pose: dict[str, Angle] = Field(default_factory=dict)  # inside the joint ranges
    color: Color = Field(default_factory=lambda: [0.25, 0.25, 0.3, 1.0])

    @model_validator(mode="after")
    def _semantics(self) -> RobotSection:
        from sim.robot_checks import semantic_issues

        issues = semantic_issues(self)
        if issues:
            raise ValidationError.from_exception_data("robot", [
                InitErrorDetails(
                    type=PydanticCustomError("robot_semantics", expected), loc=path, input=found
                )
                for path, expected, found in issues
            ])
        return self


# The joints every humanoid robot file must define (the agents and the leg interface use them).
# leg order = agents.leg_interface.LEG_JOINTS (thigh yaw first), the issue's listing order
LEG_JOINTS = ("thigh_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "elbow")
HUMANOID_JOINTS: tuple[str, ...] = (
    *(f"left_{j}" for j in LEG_JOINTS),
    *(f"right_{j}" for j in LEG_JOINTS),
    *(f"left_{j}" for j in ARM_JOINTS),
    *(f"right_{j}" for j in ARM_JOINTS),
    "trunk_pitch",
)


def mirror_name(name: str) -> str:
    return "right_" + name[len("left_"):]


def expand_mirrors(section: RobotSection) -> tuple[dict[str, Segment], dict[str, JointSpec]]:
    """Segments and joints with every ``mirror: true`` twin added (right side from left side)."""
    segs: dict[str, Segment] = {}
    for name, s in section.segments.items():
        segs[name] = s
        if s.mirror:
            parent = s.parent
            if parent is not None and parent.startswith("left_"):
                parent = mirror_name(parent)
            segs[mirror_name(name)] = s.model_copy(update={
                "parent": parent,
                "pos": [s.pos[0], -s.pos[1], s.pos[2]],
                "geom_pos": [s.geom_pos[0], -s.geom_pos[1], s.geom_pos[2]],
                "mirror": False,
            })
    joints: dict[str, JointSpec] = {}
    for name, j in section.joints.items():
        joints[name] = j
        if j.mirror:
            seg = mirror_name(j.segment) if j.segment.startswith("left_") else j.segment
            joints[mirror_name(name)] = j.model_copy(update={
                "segment": seg, "axis": [-j.axis[0], j.axis[1], -j.axis[2]], "mirror": False,
            })
    return segs, joints


def joint_order(section: RobotSection) -> tuple[str, ...]:
    """The robot's joint order: the humanoid canonical order, else the file's order."""
    _, joints = expand_mirrors(section)
    if section.kind == "humanoid":
        return HUMANOID_JOINTS + tuple(j for j in joints if j not in HUMANOID_JOINTS)
    return tuple(joints)
