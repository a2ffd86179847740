"""The robot layer's ``sequence``: scripted steps that walk themselves or hand over to skills.

The mechanism (timers, completion, sensor predicates, gating, interruption) is the
framework's (framework/sequence.py); this module adds what a step *does* at the robot layer:

* ``walk: [forward m/s, left m/s, ccw rad/s]``: the step writes that walking command (the
  ``walk`` actuator's own order and REP-103 signs) and ``gait_enable`` = True, like a skill;
* ``release: [approach_ball, kick, ...]``: the step writes nothing and lets those skills act
  with their own activations (the soccer layer's arbitration, inhibitions and non-interruptible
  kick unchanged).

A step has exactly one of the two. After the end (``after: stop``) the robot stands still:
``walk`` = 0 with the gait on. Every executed tick writes the step number to the actuator
``sequence_step`` (int: 0 before the start, 1..n the active step, n + 1 after the end), so
the recording shows it as a series beside the step events of the text log; the composition
declares that actuator (demos/sequence.yaml).

Why a separate step action instead of a "walk for N s" skill: the steps that need measuring
("turn 90 deg") end by a predicate on a percept (``heading_rad``: compass and goals), not by
time, and the same mechanism ends a delegated step by its skill's completion.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field, model_validator

from framework import register_behavior
from framework.errors import invalid
from framework.params import bounded
from framework.sequence import Sequence, SequenceParams, Step

_V = bounded(-1.0, 1.0)  # a walking speed (m/s): a kid-size robot walks well below 1 m/s


class RobotStep(Step):
    """A step of the robot layer: walk itself, or release skills."""

    walk: tuple[_V, _V, bounded(-math.pi, math.pi)] | None = Field(
        default=None, description="walking command (forward m/s, left m/s, ccw rad/s)")

    @model_validator(mode="after")
    def _one_action(self) -> RobotStep:
        if (self.walk is None) == (not self.release):
            raise invalid("a step with one action: `walk` or `release`",
                          "both" if self.walk is not None else "neither", key="name")
        return self


class RobotSequenceParams(SequenceParams):
    steps: list[RobotStep] = Field(min_length=1, description="the steps, in order")


@register_behavior("sequence")
class RobotSequence(Sequence):
    """Steps in order: walk commands and released skills, each until a sensor predicate, a
    skill's completion or a time (framework/sequence.py).

    Activation: 1 while running (and after the end with ``after: stop``). Writes: ``walk`` and
    ``gait_enable`` in ``walk`` steps and after the end, ``sequence_step`` every tick.
    """

    Params = RobotSequenceParams
    writes: ClassVar[tuple[str, ...]] = ("walk", "gait_enable", "sequence_step")

    def setup(self) -> None:
        """Once before t = 0: the framework's binding, the command buffers."""
        super().setup()
        self._v = np.zeros(3)
        self._walks = [None if s.walk is None else np.array(s.walk) for s in self._steps]

    def act(self, step: Step) -> None:
        """A ``walk`` step writes its command; a ``release`` step leaves it to the skills."""
        v = self._walks[self.step]
        if v is not None:
            self.write("walk", v)
            self.write("gait_enable", True)

    def idle(self) -> None:
        """After the end: stand still, the gait on."""
        self._v[:] = 0.0
        self.write("walk", self._v)
        self.write("gait_enable", True)

    def show(self, index: int) -> None:
        """The step number for the recording: 0 before, 1..n, n + 1 after the end."""
        self.write("sequence_step", index + 1)
