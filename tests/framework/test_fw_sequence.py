"""Sequences in a layer (framework/sequence.py): exact timers, predicates, completion, timeouts,
gating, interruption, declared reads and the errors of bad step YAML, on test kinds only."""

from __future__ import annotations

import math
import re
from fractions import Fraction
from typing import ClassVar

import pytest
from fw_helpers import compose, runtime
from pydantic import Field

from framework import Agent, ConfigError, Fields, register_agent_kind, register_behavior
from framework.build import check_build
from framework.sequence import Sequence, SequenceParams, Step, ticks_for
from framework.strict_reads import UndeclaredReadError

POSE = Fields(x_m="m", heading_rad="rad")


class TStep(Step):
    out: float | None = None  # written to `out` while the step runs


class TSeqParams(SequenceParams):
    steps: list[TStep] = Field(min_length=1)


@register_behavior("t_seq")
class TSeq(Sequence):
    """The framework's sequence with one action: write ``out``; the step number to ``mode``."""

    Params = TSeqParams
    writes: ClassVar = ("out", "mode")

    def act(self, step: TStep) -> None:
        if step.out is not None:
            self.write("out", step.out)

    def idle(self) -> None:
        self.write("out", -1.0)

    def show(self, index: int) -> None:
        self.write("mode", index + 1)


@register_agent_kind("t_pose")
class TPose(Agent):
    """``pose`` (x_m = t, heading_rad = 1.5 t wrapped to [-pi, pi)), actuators of t_node."""

    sensors_spec: ClassVar = {"pose": POSE.spec()}
    actuators_spec: ClassVar = {}

    def sense(self) -> None:
        h = (1.5 * self.t + math.pi) % (2 * math.pi) - math.pi
        self.sensors["pose"][:] = (self.t, h)


HEAD = """
agents:
  a:
    kind: t_node
    period_s: {period}
    behaviors:
{behaviors}
"""


def make(tmp_path, behaviors: str, period: str = "0.024", **kw):
    comp = compose(tmp_path, HEAD.format(period=period, behaviors=behaviors))
    return runtime(comp, **kw)


def seq(rt):
    return next(b for ly in rt.layers for b in ly.behaviors if isinstance(b, Sequence))


def steps(rt) -> list[tuple]:
    return [(r.name, r.outcome, round(r.start_s, 9), None if r.end_s is None else
             round(r.end_s, 9)) for r in seq(rt).history]


def test_timed_steps_take_exact_tick_counts(tmp_path):
    # 0.06 s at 12 ms: 5 ticks exactly (0.06 / 0.012 in floats is 5.000000000000001)
    assert ticks_for(0.06, Fraction(12, 1000)) == 5
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - {name: one, out: 1.0, for_s: 0.06}
            - {name: two, out: 2.0, for_s: 0.06}
    """, period="0.012")
    rt.run(0.2)
    assert steps(rt) == [("one", "done", 0.0, 0.06), ("two", "done", 0.06, 0.12)]
    assert seq(rt).status == "done"
    a = rt.agents["a"]
    assert a.actuators["out"] == -1.0 and a.actuators["mode"] == 3  # after the end: idle


def test_outputs_and_step_numbers_tick_by_tick(tmp_path):
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - {name: one, out: 1.0, for_s: 0.048}
            - {name: two, out: 2.0, for_s: 0.024}
    """)
    seen = []
    for _ in range(5):
        rt.step()
        a = rt.agents["a"]
        seen.append((a.actuators["out"], a.actuators["mode"]))
    assert seen == [(1.0, 1), (1.0, 1), (2.0, 2), (-1.0, 3), (-1.0, 3)]


def test_until_predicates_plain_and_as_change(tmp_path):
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - {name: ramp, out: 1.0, until: {sensor: x, above: 0.1}}
            - {name: rise, out: 2.0, until: {sensor: x, change: true, above: 0.07}}
            - {name: count, out: 3.0, until: [{sensor: n, above: 20}, {sensor: x, below: 1}]}
    """)
    rt.run(1.0)
    # x = t: above 0.1 first at 0.12 (5 ticks); then 0.07 more: 0.192 (0.072 > 0.07);
    # n = tick + 1 (t_node counts its ticks): above 20 at tick 20
    assert steps(rt) == [("ramp", "done", 0.0, 0.12), ("rise", "done", 0.12, 0.192),
                         ("count", "done", 0.192, 0.48)]


def test_fields_and_wrapped_angle_change(tmp_path):
    comp = compose(tmp_path, """
agents:
  a:
    kind: t_pose
    period_s: 0.02
    actuators: {out: {}, mode: {dtype: int}}
    behaviors:
      s:
        type: t_seq
        params:
          steps:
            - {name: go, out: 1.0, until: {sensor: pose, field: x_m, above: 1.51}}
            - name: turn
              out: 2.0
              until: {sensor: pose, field: heading_rad, change: true, wrap: true, below: -2.0}
    """)
    rt = runtime(comp)
    rt.run(4.0)
    # the change 1.5 (t - 1.52), wrapped, passes pi at 3.61 s and is below -2 rad from then
    # on: an unwrapped difference would never be below -2 rad
    (_, _, _, t_go), (_, outcome, _, t_turn) = steps(rt)
    assert t_go == pytest.approx(1.52) and outcome == "done"
    assert t_turn == pytest.approx(3.62)
    change = (1.5 * t_turn - 1.5 * 1.52 + math.pi) % (2 * math.pi) - math.pi
    before = (1.5 * (t_turn - 0.02) - 1.5 * 1.52 + math.pi) % (2 * math.pi) - math.pi
    assert change < -2.0 <= before


def test_timeouts_go_on_or_fail(tmp_path):
    body = """
      s:
        type: t_seq
        params:
          after: {after}
          steps:
            - {{name: never, out: 1.0, until: {{sensor: x, below: -1}}, timeout_s: 0.1,
               on_timeout: {how}}}
            - {{name: then, out: 2.0, for_s: 0.024}}
    """
    rt = make(tmp_path, body.format(after="stop", how="next"))
    rt.run(0.5)
    assert steps(rt) == [("never", "timeout", 0.0, 0.12), ("then", "done", 0.12, 0.144)]
    assert seq(rt).status == "done"
    assert any("timed out after 0.120 s active" in e.text for e in rt.events.of(level="warning"))
    rt = make(tmp_path, body.format(after="release", how="fail"))
    rt.run(0.5)
    assert steps(rt) == [("never", "timeout", 0.0, 0.12)]
    assert seq(rt).status == "failed" and seq(rt).a == 0.0  # after: release deactivates it


def test_release_gates_behaviors_and_completion_ends_the_step(tmp_path):
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          after: release
          steps:
            - {name: first, out: 1.0, for_s: 0.048}
            - {name: move, release: [m, c], until: {completed: m}, timeout_s: 1}
            - {name: last, release: [c], for_s: 0.048}
      m: {type: t_motion, params: {schedule: [[0, 1], [0.06, 0], [0.3, 1]], duration_s: 0.096}}
      c: {type: t_const, params: {a: 0.5, value: 7}}
      free: {type: t_const, params: {a: 1.0, value: 9}}
    """)
    log = []
    for _ in range(16):
        rt.step()
        b = {x.name: x for x in rt.layers[0].behaviors}
        log.append((round(rt.agents["a"].t, 3), b["m"].a, b["c"].a, b["free"].a))
    s = steps(rt)
    assert [r[:2] for r in s] == [("first", "done"), ("move", "done"), ("last", "done")]
    # m runs 0.096 s from its release; the sequence sees it stopped one tick later
    t_move, t_last = s[1][2], s[2][2]
    for t, am, ac, af in log:
        assert af == 1.0  # never gated
        if t < t_move:
            assert am == ac == 0.0
        elif t < t_last:
            assert ac == 0.5
        elif t < s[2][3]:
            assert am == 0.0 and ac == 0.5
    assert seq(rt).status == "done"
    assert log[-1][1:] == (1.0, 0.5, 1.0)  # after: release opens every gate


def test_completion_is_an_edge_that_waits_for_an_episode_that_ended_well(tmp_path):
    # m runs twice (0-0.096 s and from 0.24 s); at the first end x = 0.12 (< 0.2): not done
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - name: move
              release: [m]
              until: [{sensor: x, above: 0.2}, {completed: m}]
              timeout_s: 2
      m: {type: t_motion, params: {schedule: [[0, 1], [0.1, 0], [0.24, 1], [0.3, 0]],
                                   duration_s: 0.096}}
    """)
    rt.run(1.0)
    ((_, outcome, _, end),) = steps(rt)
    assert outcome == "done" and 0.336 <= end <= 0.36


@pytest.mark.parametrize("how,expect", [
    # inhibited 0.096..0.192 s (4 ticks): the 0.24 s step ends 4 ticks late (resume), or
    # 0.24 s after it began again (restart_step / restart: the history gets a new record)
    ("resume", [("long", "done", 0.0, 0.336), ("end", "done", 0.336, 0.36)]),
    ("restart_step", [("long", "", 0.0, None), ("long", "done", 0.192, 0.432),
                      ("end", "done", 0.432, 0.456)]),
    ("restart", [("long", "", 0.0, None), ("long", "done", 0.192, 0.432),
                 ("end", "done", 0.432, 0.456)]),
])
def test_interruption_by_inhibition(tmp_path, how, expect):
    rt = make(tmp_path, f"""
      guard:
        type: t_sched
        inhibits: [s]
        params: {{schedule: [[0, 0], [0.096, 1], [0.192, 0]]}}
      s:
        type: t_seq
        params:
          on_interrupt: {how}
          steps:
            - {{name: long, out: 1.0, for_s: 0.24}}
            - {{name: end, out: 2.0, for_s: 0.024}}
    """)
    rt.run(1.0)
    assert steps(rt) == expect
    texts = [e.text for e in rt.events]
    assert "sequence interrupted in step 1/2 'long'" in texts
    assert f"sequence active again: {how} in step 1/2 'long'" in texts


def test_interruption_closes_the_gates_and_restart_starts_over(tmp_path):
    rt = make(tmp_path, """
      guard: {type: t_sched, inhibits: [s], params: {schedule: [[0, 0], [0.12, 1], [0.24, 0]]}}
      s:
        type: t_seq
        params:
          on_interrupt: restart
          steps:
            - {name: one, out: 1.0, for_s: 0.048}
            - {name: two, release: [c], for_s: 0.5}
      c: {type: t_const, params: {a: 1.0, value: 7}}
    """)
    gated = []
    for _ in range(20):
        rt.step()
        gated.append(next(b for b in rt.layers[0].behaviors if b.name == "c").a)
    # c released at 0.048 s (tick 2), closed while inhibited (0.12-0.24 s, ticks 5-9), the
    # sequence restarts at step one (ticks 10-11), releases c again from tick 12
    assert gated == [0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1]
    assert [r.name for r in seq(rt).history] == ["one", "two", "one", "two"]


def test_same_run_after_reset(tmp_path):
    rt = make(tmp_path, """
      guard: {type: t_sched, inhibits: [s], params: {schedule: [[0, 0], [0.1, 1], [0.2, 0]]}}
      s:
        type: t_seq
        params:
          steps:
            - {name: a, out: 1.0, until: {sensor: x, change: true, above: 0.3}}
            - {name: b, out: 2.0, for_s: 0.2}
    """)
    rt.run(1.0)
    first = steps(rt)
    rt.reset(0)
    rt.run(1.0)
    assert steps(rt) == first and len(first) == 2


def test_strict_reads_allow_the_predicate_sensors_only(tmp_path):
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - {name: a, out: 1.0, until: {sensor: x, above: 0.1}}
    """, strict_reads=True)
    rt.run(0.5)
    s = seq(rt)
    assert s.status == "done"
    assert s.sensors["x"] is not None
    with pytest.raises(UndeclaredReadError):
        s.sensors["v"]


BAD = [
    ("- {name: a, out: 1.0, for_s: -1}", "steps[0].for_s: expected greater than 0, found"),
    ("- {name: a, out: 1.0, for_s: 0}", "steps[0].for_s: expected greater than 0, found"),
    ("- {name: a, out: 1.0}", "steps[0].name: expected a step that ends by `for_s` or by "
                              "`until` (one of them), found neither"),
    ("- {name: a, out: 1.0, for_s: 1, timeout_s: 2}", "steps[0].timeout_s: expected timeout_s "
                                                      "only on an `until` step"),
    ("- {name: a, out: 1.0, for_s: 1, untill: {sensor: x, above: 1}}",
     "steps[0].untill: expected one of the keys"),
    ("- {name: a, for_s: 1}\n            - {name: a, for_s: 1}",
     "params.steps: expected unique step names, found 'a' twice"),
    ("- {name: a, until: {sensor: x, above: 1, below: 2}}",
     "steps[0].until[0].sensor: expected exactly one of above, below, equals, found above, below"),
    ("- {name: a, until: {sensor: xx, above: 1}}",
     r"steps\[0\].until\[0\].sensor: expected a sensor of agent 'a' \(.*\), found 'xx' \(did you "
     "mean 'x'"),
    ("- {name: a, until: [{sensor: n, above: 1}, {sensor: vv, above: 1}]}",
     r"steps\[0\].until\[1\].sensor: expected a sensor of agent 'a'.*found 'vv' \(did you "
     "mean 'v'"),
    ("- {name: a, until: {sensor: v, above: 1}}",
     r"steps\[0\].until\[0\].sensor: expected a scalar sensor, or a `field` of 'v', found shape "
     r"\(3,\) and no field"),
    ("- {name: a, until: {sensor: x, field: y_m, above: 1}}",
     r"steps\[0\].until\[0\].field: expected a field of 'x' \(none\), found 'y_m'"),
    ("- {name: a, release: [cc], for_s: 1}",
     r"steps\[0\].release\[0\]: expected an enabled behavior of the same agent \(c\), found "
     "'cc' \\(did you mean 'c'"),
    ("- {name: a, until: {sensor: x, above: 1, min_s: 1}}",
     "steps[0].until[0].min_s: expected min_s only with `completed`"),
    ("- {name: a, until: {completed: c, min_s: -1}}",
     "steps[0].until[0].min_s: expected greater than 0"),
    ("- {name: a, until: {completed: c, above: 1}}",
     "steps[0].until[0].completed: expected `completed` alone, found above"),
    ("- {name: a, until: {field: x_m, above: 1}}",
     "steps[0].until[0]: expected a condition with `sensor` or `completed` (one of them)"),
    ("- {name: a, until: {completed: s}}",
     r"steps\[0\].until\[0\].completed: expected an enabled behavior of the same agent \(c\), "
     "found 's'"),
]


@pytest.mark.parametrize("step,msg", BAD)
def test_bad_steps_are_errors_at_their_line(tmp_path, step, msg):
    text = f"""
agents:
  a:
    kind: t_node
    period_s: 0.024
    behaviors:
      c: {{type: t_const}}
      s:
        type: t_seq
        params:
          steps:
            {step}
"""
    with pytest.raises(ConfigError) as e:
        comp = compose(tmp_path, text)
        check_build(comp)  # what `jupp check` runs: the composition checks, then the build
        runtime(comp)  # setup: the field and shape of each predicate
    got = str(e.value)
    assert re.search(r"comp\.yaml:1[12]: agents\.a\.behaviors\.s\.params\.", got), got
    assert re.search(msg if "\\" in msg else re.escape(msg), got), got


def test_a_runtime_without_the_checks_reports_an_unknown_sensor_at_its_line(tmp_path):
    comp = compose(tmp_path, HEAD.format(period="0.024", behaviors="""
      s:
        type: t_seq
        params:
          steps:
            - {name: a, out: 1.0, until: {sensor: y, above: 1}}
    """))
    with pytest.raises(ConfigError, match=r"comp\.yaml:12: agents\.a\.behaviors\.s\.params\."
                                          r"steps\[0\]\.until\[0\]\.sensor: expected a sensor of "
                                          r"agent 'a'"):
        runtime(comp)


def test_describe_says_what_ran(tmp_path):
    rt = make(tmp_path, """
      guard: {type: t_sched, inhibits: [s], params: {schedule: [[0, 0], [0.05, 1], [0.1, 0]]}}
      s:
        type: t_seq
        params:
          on_interrupt: restart_step
          steps:
            - {name: one, out: 1.0, for_s: 0.1}
            - {name: two, out: 2.0, until: {sensor: x, below: -1}, timeout_s: 0.1}
    """)
    rt.run(0.3)
    assert seq(rt).describe() == (
        "running, 1/2 steps done: one 0.00- s (restarted), one 0.12-0.24 s, two 0.24- s "
        "(running)")
    rt.run(0.2)
    assert seq(rt).describe() == (
        "failed, 1/2 steps done: one 0.00- s (restarted), one 0.12-0.24 s, two 0.24-0.36 s "
        "(timeout)")


def test_completion_with_min_s_counts_only_long_episodes(tmp_path):
    # m's first episode lasts 4 ticks (0-0.072 s), its second 8 (0.24-0.408 s); min_s 0.15 s
    # is 7 ticks; the sequence, before m in the order, sees it stopped one tick after it did
    rt = make(tmp_path, """
      s:
        type: t_seq
        params:
          steps:
            - {name: move, release: [m], until: {completed: m, min_s: 0.15}, timeout_s: 2}
      m: {type: t_sched, params: {schedule: [[0, 1], [0.096, 0], [0.24, 1], [0.432, 0]]}}
    """)
    rt.run(1.0)
    ((_, outcome, _, end),) = steps(rt)
    assert outcome == "done" and end == pytest.approx(0.456)
