"""``scenario``: the referee of a demo or test -- ball placement and pushes, from the composition.

Not part of a robot's control: ``scenario`` is a world-level kind (``world_level = True``), so
its agents are declared under the top-level ``world_agents:``, beside the robots, and run in the
world's own runtime on the simulator's world backend (:mod:`sim.world_backend`:
``backend.world.set_ball``, ``backend.push(force, duration, robot)``). A demo file thus says
everything about its run (where the ball lies for this seed, when which robot is pushed) and
``jupp run demos/get_up.yaml`` needs no scenario code in the runner::

    world_agents:
      referee:
        kind: scenario
        rate_hz: 25
        params: {ball_box: [[-2.0, -1.5], [2.4, 1.5]], pushes: [[3.0, 40.0, 0.0, 0.0, 0.15]]}

It has no behaviors and no actuators; its sensors ``pushes_done`` and ``ball_start`` show what
it did in the recording (entity ``world/agents/<name>``).

Determinism: the random ball position is drawn in ``setup()`` from a generator seeded with the
run's seed (``runtime.seed``) and the agent's ``seed_offset``, so the same seed gives the same
ball, and ``Runtime.reset(seed)`` draws again.

Params:
- ``ball_box`` [[x_min, y_min], [x_max, y_max]] m (field frame): put the ball at a uniform
  random point of the box at t = 0 (omit: keep ``world.ball.pos``).
- ``pushes`` [[t_s, f_x N, f_y N, f_z N, duration_s, robot], ...]: world-frame forces on a
  robot's root body (its pelvis); ``robot`` (a ``world.robots`` name) is optional, default the
  first robot of the world. The names are checked with the file (``jupp check``).
- ``push_random_yaw``: rotate each push by a random angle in [-v, v] rad (seeded).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import BeforeValidator, Field

from framework import Agent, AgentParams, Sensor, register_agent_kind
from framework.errors import describe, invalid
from framework.params import bounded, unit


def _push_row(v: Any) -> Any:
    """A push row of 5 items gets robot None (the first robot); other lengths are one clean
    error instead of one per alternative of a union."""
    if isinstance(v, list | tuple):
        if len(v) == 5:
            return (*v, None)
        if len(v) == 6:
            return v
    raise invalid("a push [t_s, f_x N, f_y N, f_z N, duration_s] with an optional robot name "
                  "as a sixth item", describe(v))


# a push: t (s), force x, y, z (N), duration (s). A few hundred newtons fell any kid-size
# robot, but a push is also the tests' tool to make the physics diverge on purpose (1e7 N):
# the force's bound only catches a mistyped exponent
_T, _F, _D = bounded(0.0, 1e6), bounded(-1e8, 1e8), bounded(0.0, 10.0, open_lo=True)
_Push5 = tuple[_T, _F, _F, _F, _D]
Push = Annotated[tuple[_T, _F, _F, _F, _D, str | None],
                 BeforeValidator(_push_row, json_schema_input_type=_Push5 | tuple[
                     _T, _F, _F, _F, _D, str])]


_XY = bounded(-100.0, 100.0)  # a field coordinate (m): larger than any field


class ScenarioParams(AgentParams):
    ball_box: tuple[tuple[_XY, _XY], tuple[_XY, _XY]] | None = Field(
        None, **unit("m"), description="[[x_min, y_min], [x_max, y_max]] (field frame): the ball "
        "at a seeded uniform point of the box at t = 0; default: world.ball.pos")
    pushes: list[Push] = Field(default_factory=list, description="rows [t s, f_x N, f_y N, f_z N, "
                               "duration s, robot]: world-frame forces on a robot's pelvis")
    push_random_yaw: float = Field(
        0.0, ge=0.0, le=math.pi, **unit("rad"),
        description="rotate each push by a seeded random angle in [-v, v]")
    seed_offset: int = Field(
        0, ge=0, le=2**31 - 1, **unit("1"),
        description="added to the run's seed for this agent's random draws")


@register_agent_kind("scenario")
class Scenario(Agent):
    """Places the ball and pushes the robot as the composition says (see module docstring)."""

    Params = ScenarioParams
    world_level: ClassVar[bool] = True  # declared under world_agents:, runs on the world backend
    requires_capabilities: ClassVar[tuple] = ("world", "push")  # backend.world, backend.push
    sensors_spec: ClassVar[dict] = {
        "pushes_done": Sensor(dtype="int", doc="pushes applied so far"),
        "ball_start": Sensor(shape=(2,), unit="m", doc="where the ball was put at t = 0"),
    }

    def setup(self) -> None:
        """Once before t = 0 (after the backend reset): place the ball, plan the pushes."""
        p = self.params
        rng = np.random.default_rng([int(self.runtime.seed), 7919, p.seed_offset])
        if p.ball_box is not None:
            world = self.backend.world  # type: ignore[attr-defined]  # capability "world"
            (x0, y0), (x1, y1) = p.ball_box
            xy = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1)])
            world.set_ball(xy)
            self.sensors["ball_start"][:] = xy
        self._pushes = []
        # by time (then force: the order of the seeded yaw draws, as it always was)
        for t, fx, fy, fz, dur, robot in sorted(p.pushes, key=lambda r: (r[:5], r[5] or "")):
            a = rng.uniform(-p.push_random_yaw, p.push_random_yaw) if p.push_random_yaw else 0.0
            c, s = math.cos(a), math.sin(a)
            f = np.array([c * fx - s * fy, s * fx + c * fy, fz])
            self._pushes.append((t, f, dur, robot))
        # a push at t_s (the YAML decimal, exactly) is due at the first tick at or after it: in
        # the scheduler's integer units, so a push written on a tick fires on that tick
        per_s = self.runtime.scheduler.units_per_s
        self._due = [math.ceil(Fraction(repr(float(t))) * per_s) for t, *_ in self._pushes]
        self._next = 0

    def sense(self) -> None:
        """Sense phase of every tick: apply the pushes that are due."""
        while self._next < len(self._due) and self._due[self._next] <= self.tick_units:
            _, f, dur, robot = self._pushes[self._next]
            self.backend.push(f, dur, robot)  # type: ignore[attr-defined]
            self._next += 1
            self.sensors["pushes_done"] = self._next
            who = f"{robot} " if robot else ""
            self.log("info", f"push {who}{f.round(1).tolist()} N for {dur} s")
