"""Schema of the ``world:`` section (field, goals, ball, robots) and of ``run.physics``.

Field dimensions default to the RoboCup Humanoid League KidSize field of the rules editions that
Jupp's successors played under with coloured goals (see robots/jupp.yaml, ``world.field.source``
for the exact edition and figures); a composition may override any of them. Several robots share
one world: ``world.robots`` lists instances, each with a name, a robot file (default: the robot of
this composition), a pose on the field and a posture to start in; ``world.teams`` groups them
into teams (:mod:`sim.world_teams`).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from framework.errors import invalid
from framework.schema import NAME_PATTERN, NAME_RULE
from sim.units import quantity_type, refuse_bool_numbers, vector_type
from sim.world_teams import TeamSpec, team_problems

Length = quantity_type("length")
Mass = quantity_type("mass")
Angle = quantity_type("angle")
Time = quantity_type("time")
Freq = quantity_type("frequency")
Vec2Length = vector_type("length", 2)

# Bounds, each a mistake beyond it: a field is a room-sized carpet (the KidSize field is 6 x 4 m,
# the largest RoboCup field 22 x 14 m), a ball something a humanoid kicks; beyond them the
# model is nonsense and a 1e300 m field overflows the geometry.
MAX_FIELD_M = 100.0
MAX_BALL_M = 1.0
MAX_PHYSICS_HZ = 100_000.0  # a step per 10 us; 1e308 Hz overflows the step arithmetic
MIN_PHYSICS_HZ = 10.0  # below, no servo loop or sensor fits in whole steps
Color = Annotated[list[Annotated[float, Field(ge=0, le=1)]], Field(min_length=4, max_length=4)]


class Strict(BaseModel):
    # NaN/inf is always a mistake here (YAML .nan/.inf)
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_numbers(cls, data: object) -> object:
        return refuse_bool_numbers(cls, data)


def _identifier(name: str) -> str:
    if not NAME_PATTERN.match(name):
        raise invalid(NAME_RULE, repr(name))
    return name


class Carpet(Strict):
    """Carpet contact: friction and a soft, damped contact (MuJoCo solref/solimp)."""

    friction: float = Field(default=1.0, gt=0, le=10.0)  # rubber on carpet ~1
    contact_time_constant: Time = Field(default=0.02, gt=0, le=1.0)  # a second: no contact
    contact_damping_ratio: float = Field(default=1.0, gt=0, le=100.0)
    color: Color = Field(default_factory=lambda: [0.1, 0.45, 0.15, 1.0])


class FieldSpec(Strict):
    length: Length = Field(default=6.0, gt=0, le=MAX_FIELD_M)
    width: Length = Field(default=4.0, gt=0, le=MAX_FIELD_M)
    border: Length = Field(default=0.7, ge=0, le=MAX_FIELD_M)
    line_width: Length = Field(default=0.05, gt=0, le=1.0)
    center_circle_diameter: Length = Field(default=1.2, gt=0, le=MAX_FIELD_M)
    source: str = ""
    carpet: Carpet = Field(default_factory=Carpet)


class GoalSpec(Strict):
    width: Length = Field(default=1.5, gt=0, le=MAX_FIELD_M)
    height: Length = Field(default=0.9, gt=0, le=10.0)
    depth: Length = Field(default=0.5, gt=0, le=10.0)
    post_diameter: Length = Field(default=0.1, gt=0, le=1.0)
    wall_height: Length = Field(default=0.4, gt=0, le=10.0)
    colors: dict[Literal["yellow", "blue"], Color] = Field(
        default_factory=lambda: {"yellow": [0.95, 0.85, 0.1, 1.0], "blue": [0.1, 0.3, 0.9, 1.0]}
    )


class BallSpec(Strict):
    radius: Length = Field(default=0.0325, gt=0, le=MAX_BALL_M)
    mass: Mass = Field(default=0.057, gt=0, le=10.0)
    pos: Vec2Length = Field(default_factory=lambda: [0.5, 0.0])
    rolling_friction: Length = Field(default=0.0015, ge=0, le=MAX_BALL_M)
    sliding_friction: float = Field(default=0.8, gt=0, le=10.0)
    color: Color = Field(default_factory=lambda: [1.0, 0.45, 0.0, 1.0])


class RobotInstance(Strict):
    # an identifier, as agent names: it addresses the robot in pushes and recording paths
    name: Annotated[str, AfterValidator(_identifier)]
    file: str | None = None
    pos: Vec2Length = Field(default_factory=lambda: [0.0, 0.0])
    yaw: Angle = 0.0
    posture: Literal["standing", "face_down", "face_up"] = "standing"
    # welded to the world ``lift`` above its standing height (a test stand: servo step
    # responses without the robot falling over)
    fixed: bool = False
    lift: Length = Field(default=0.3, ge=0, le=10.0)


class WorldSection(Strict):
    """The world. It holds a ball only where ``ball:`` is written (``ball: {}`` = the standard
    tennis ball): absent, ``null`` and ``!delete`` (removing an inherited ball) all mean no ball.
    Absent means none, not a default ball, so that ``!delete`` -- which removes the key -- does
    what it says instead of silently bringing the default back."""

    field: FieldSpec = Field(default_factory=FieldSpec)
    goals: GoalSpec = Field(default_factory=GoalSpec)
    ball: BallSpec | None = None
    robots: list[RobotInstance] = Field(default_factory=list)
    teams: dict[str, TeamSpec] = Field(default_factory=dict)  # sim/world_teams.py
    magnetic_north: Angle = 0.0

    @model_validator(mode="after")
    def _on_the_carpet(self) -> WorldSection:
        """Robots and ball start on the carpet (inside the lines plus the border)."""
        fs = self.field
        hx, hy = fs.length / 2 + fs.border, fs.width / 2 + fs.border
        where = f"a position on the carpet, |x| <= {hx:g} m and |y| <= {hy:g} m"
        bad = []
        for i, r in enumerate(self.robots):
            if abs(r.pos[0]) > hx or abs(r.pos[1]) > hy:
                bad.append((("robots", i, "pos"), where, r.pos))
        if self.ball is not None and (abs(self.ball.pos[0]) > hx or abs(self.ball.pos[1]) > hy):
            bad.append((("ball", "pos"), where, self.ball.pos))
        if self.goals.width >= fs.width:
            bad.append((("goals", "width"), f"a goal narrower than the field ({fs.width:g} m)",
                        [self.goals.width]))
        if bad:
            raise ValidationError.from_exception_data("world", [
                InitErrorDetails(type=PydanticCustomError("world_bounds", expected), loc=loc,
                                 input=" ".join(f"{v:g}" for v in value) + " m")
                for loc, expected, value in bad
            ])
        return self

    @model_validator(mode="after")
    def _teams_consistent(self) -> WorldSection:
        """Teams name robots of this world, each robot once, each goal attacked by one team."""
        bad = team_problems(self.teams, [r.name for r in self.robots])
        if bad:
            raise ValidationError.from_exception_data("world", [
                InitErrorDetails(type=PydanticCustomError("world_teams", expected), loc=loc,
                                 input=found)
                for loc, expected, found in bad
            ])
        return self


class PhysicsSection(Strict):
    """``run.physics``: the physics step and solver (the servo loop must be a whole multiple)."""

    rate: Freq = Field(default=900.0, ge=MIN_PHYSICS_HZ, le=MAX_PHYSICS_HZ)
    integrator: Literal["implicitfast", "implicit", "euler", "rk4"] = "implicitfast"
    # strict: `true` is not 1 iteration; 10 000 iterations per step would stall every run
    solver_iterations: int = Field(default=50, gt=0, le=10_000, strict=True)
    cone: Literal["pyramidal", "elliptic"] = "pyramidal"
