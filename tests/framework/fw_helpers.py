"""Shared helpers for the framework tests: write + load a composition, small test kinds.

Test kinds and behaviors are registered under names starting with ``t_`` so they never clash
with the real ones (agents/, behaviors/), and compositions load with ``entry_points=False`` so
these tests exercise the framework alone.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import ClassVar

import numpy as np

from framework import (
    Actuator,
    Agent,
    AgentParams,
    Behavior,
    BehaviorParams,
    KinematicBackend,
    Sensor,
    register_agent_kind,
    register_behavior,
)
from framework.composition import Composition, load_composition
from framework.runtime import Runtime


def compose(tmp_path: Path, text: str, name: str = "comp.yaml") -> Composition:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return load_composition(path, entry_points=False)


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


def runtime(comp: Composition, joints: tuple[str, ...] = (), **kw) -> Runtime:
    kw.setdefault("on_error", "raise")
    return Runtime(comp, KinematicBackend(joints), **kw)


class SignalParams(AgentParams):
    """``x`` follows ``signal`` at every tick: ramp = t/s, const = value, nan_at = NaN then."""

    signal: str = "ramp"
    value: float = 0.0
    nan_from_s: float = 1e9
    nan_until_s: float = 1e9


@register_agent_kind("t_node")
class Node(Agent):
    """A test agent: ``x`` (scalar) and ``v`` (3,) sensors from a signal, a few actuators."""

    Params = SignalParams
    sensors_spec: ClassVar = {"x": Sensor(), "v": Sensor(shape=(3,)), "n": Sensor(dtype="int")}
    actuators_spec: ClassVar = {
        "out": Actuator(),
        "vec": Actuator(shape=(3,)),
        "mode": Actuator(dtype="int"),
    }
    trace: ClassVar[list] = []  # (phase, agent, t) of every hook call, for order tests

    def sense(self) -> None:
        p = self.params
        t = self.t
        x = t if p.signal == "ramp" else p.value
        if p.nan_from_s <= t < p.nan_until_s:
            x = float("nan")
        self.sensors["x"] = x
        self.sensors["v"][:] = (x, 2 * x, -x)
        self.sensors["n"] = self.sensors["n"] + 1
        Node.trace.append(("sense", self.name, t))

    def actuate(self) -> None:
        Node.trace.append(("act", self.name, self.t))


class ConstParams(BehaviorParams):
    a: float = 1.0  # activation
    value: float = 0.0  # written to `out`
    mode: int = 0


@register_behavior("t_const")
class Const(Behavior):
    """Activation ``a``; writes ``value`` to ``out`` and ``mode``; records its lifecycle."""

    Params = ConstParams
    writes = ("out", "mode", "vec")
    calls: ClassVar[list] = []

    def activation(self) -> float:
        return self.params.a

    def on_activate(self) -> None:
        Const.calls.append(("on_activate", self.name, self.t))

    def execute(self) -> None:
        Const.calls.append(("execute", self.name, self.t))
        self.write("out", self.params.value)
        self.write("mode", self.params.mode)

    def on_deactivate(self) -> None:
        Const.calls.append(("on_deactivate", self.name, self.t))


class ScheduleParams(BehaviorParams):
    """Activation from a piecewise-constant schedule: [[t0, a0], [t1, a1], ...]."""

    schedule: list[tuple[float, float]]
    value: float = 1.0
    duration_s: float = 0.0  # non-interruptible variant: done after this long


@register_behavior("t_sched")
class Sched(Behavior):
    Params = ScheduleParams
    writes = ("out", "vec")

    def activation(self) -> float:
        a = 0.0
        for t0, a0 in self.params.schedule:
            if self.t >= t0 - 1e-12:
                a = a0
        return a

    def on_activate(self) -> None:
        self.t_on = self.t

    def execute(self) -> None:
        self.write("out", self.params.value)
        self.write("vec", np.full(3, self.params.value))


@register_behavior("t_motion")
class Motion(Sched):
    """Non-interruptible: once started, runs for ``duration_s``."""

    interruptible = False

    def done(self) -> bool:
        return self.t - self.t_on >= self.params.duration_s - 1e-12


@register_agent_kind("t_bare")
class Bare(Agent):
    """An agent kind with no default sensors or actuators."""
