"""Safe answers of the framework to run-time faults: a disabled behavior's actuators return to
their initial value, and control that cannot keep real time is reported."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from fw_helpers import compose, runtime

from framework import Behavior, BehaviorParams, register_behavior


class CrashParams(BehaviorParams):
    at_s: float = 0.03


@register_behavior("t_crash_walker")
class CrashWalker(Behavior):
    """Writes a walking-like command every tick, then raises (after writing) from ``at_s``."""

    Params = CrashParams
    writes: ClassVar[tuple[str, ...]] = ("vec", "out")

    def execute(self) -> None:
        self.write("vec", np.array([0.3, 0.0, 0.1]))
        self.write("out", 2.0)
        if self.t >= self.params.at_s - 1e-12:
            raise RuntimeError("skill crashed")


@register_behavior("t_writes_out")
class WritesOut(Behavior):
    writes: ClassVar[tuple[str, ...]] = ("out",)

    def activation(self) -> float:
        return 1.0 if self.t >= 0.05 - 1e-12 else 0.0

    def execute(self) -> None:
        self.write("out", 7.0)


def test_a_crashed_behaviors_actuators_return_to_their_initial_value(tmp_path):
    comp = compose(tmp_path, """
        agents:
          a:
            kind: t_node
            period_s: 0.01
            behaviors:
              walker: {type: t_crash_walker}
              other: {type: t_writes_out}
    """)
    rt = runtime(comp, on_error="log")
    rt.run(0.025)
    acts = rt.agents["a"].actuators
    assert acts["vec"].tolist() == [0.3, 0.0, 0.1]
    rt.run(0.01)  # the tick at 0.03 writes, then raises
    (err,) = rt.events.of(level="error")
    assert "skill crashed" in err.text and "vec back to the initial value" in err.text
    assert acts["vec"].tolist() == [0.0, 0.0, 0.0]  # its writes of the crashing tick dropped
    assert acts["out"] == 2.0  # another behavior writes `out`: it is not released ...
    rt.run(0.03)
    assert acts["out"] == 7.0  # ... and follows that behavior once it writes
    assert acts["vec"].tolist() == [0.0, 0.0, 0.0]


@register_behavior("t_slow")
class Slow(Behavior):
    """Takes ``cost_s`` of (injected) wall time per tick."""

    class Params(BehaviorParams):
        cost_s: float = 1.0

    clock: ClassVar[list[float]] = [0.0]

    def execute(self) -> None:
        Slow.clock[0] += self.params.cost_s


def _timed(tmp_path, cost_s: float, duration_s: float):
    comp = compose(tmp_path, f"""
        agents:
          robot:
            kind: t_node
            period_s: 0.024
            behaviors: {{slow: {{type: t_slow, params: {{cost_s: {cost_s}}}}}}}
            children:
              fast: {{kind: t_node, period_s: 0.006}}
    """)
    rt = runtime(comp)
    Slow.clock[0] = 0.0
    rt.clock = lambda: Slow.clock[0]
    rt.run(duration_s)
    return rt


def test_a_behavior_that_takes_one_second_per_tick_is_reported_once(tmp_path):
    rt = _timed(tmp_path, 1.0, 2.0)
    (w,) = rt.events.of(level="warning", source="runtime")
    assert "slowest layer robot" in w.text and "reported once per episode" in w.text
    # 1 s per 24 ms robot tick: about 42x real time over the timed window
    factor = float(w.text.split("(")[1].split("x real time")[0])
    assert 35.0 < factor < 45.0
    rt.reset(0)
    Slow.clock[0] = 0.0
    rt.run(1.0)
    assert len(rt.events.of(level="warning", source="runtime")) == 1  # once per episode


def test_control_within_its_budget_and_a_single_hiccup_are_not_reported(tmp_path):
    assert not _timed(tmp_path, 0.001, 2.0).events.of(level="warning")

    rt = _timed(tmp_path, 0.0, 0.1)
    orig = rt.clock
    calls = [0]

    def hiccup() -> float:  # the wall clock jumps by 0.5 s during one instant
        calls[0] += 1
        return orig() + (0.5 if calls[0] >= 2 else 0.0)

    rt.clock = hiccup
    rt.run(1.0)
    assert not rt.events.of(level="warning")
