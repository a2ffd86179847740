"""The layer tick: arbitration, inhibition DAG, lifecycle, non-interruptible, hysteresis."""

from __future__ import annotations

import numpy as np
import pytest
from fw_helpers import Const, compose, runtime

from framework import Behavior, BehaviorParams, register_behavior


def one_layer(tmp_path, behaviors: str, period: str = "0.01"):
    text = f"""
        agents:
          a:
            kind: t_node
            period_s: {period}
            behaviors:
{behaviors}
    """
    return runtime(compose(tmp_path, text))


def test_weighted_arbitration_is_activation_weighted_mean(tmp_path):
    rt = one_layer(tmp_path, """
              p: {type: t_const, params: {a: 0.25, value: 1.0}}
              q: {type: t_const, params: {a: 0.75, value: 3.0}}
    """)
    rt.step()
    assert rt.agents["a"].actuators["out"] == pytest.approx((0.25 * 1 + 0.75 * 3) / 1.0)


def test_single_writer_passes_value_bit_exact(tmp_path):
    rt = one_layer(tmp_path, "              p: {type: t_const, params: {a: 0.3, value: 0.1}}")
    rt.step()
    assert rt.agents["a"].actuators["out"] == 0.1


def test_priority_arbitration_highest_activation_then_declared_priority(tmp_path):
    rt = one_layer(tmp_path, """
              p: {type: t_const, params: {a: 0.5, mode: 1}, priority: 0}
              q: {type: t_const, params: {a: 0.9, mode: 2}, priority: 0}
              r: {type: t_const, params: {a: 0.9, mode: 3}, priority: 5}
              s: {type: t_const, params: {a: 0.9, mode: 4}, priority: 5}
    """)
    rt.step()
    # q and r, s tie at 0.9; r and s tie on priority 5 too: the earlier (r) wins
    assert rt.agents["a"].actuators["mode"] == 3


def test_weighted_arrays_and_kept_value_when_nobody_writes(tmp_path):
    rt = one_layer(tmp_path, """
              p: {type: t_sched, params: {schedule: [[0, 1.0], [0.02, 0.0]], value: 2.0}}
              q: {type: t_sched, params: {schedule: [[0, 0.5], [0.02, 0.0]], value: 5.0}}
    """)
    rt.step()
    np.testing.assert_allclose(rt.agents["a"].actuators["vec"], np.full(3, (2 + 2.5) / 1.5))
    rt.run(0.05)  # nobody writes from t = 0.02: values kept
    np.testing.assert_allclose(rt.agents["a"].actuators["vec"], np.full(3, (2 + 2.5) / 1.5))
    assert rt.agents["a"].actuators["out"] == pytest.approx(3.0)


def test_inhibition_chain_is_transitive(tmp_path):
    """a -| b -| c with a = 0.5: b = 1 * (1 - 0.5) = 0.5, c = 1 * (1 - 0.5) = 0.5."""
    rt = one_layer(tmp_path, """
              c: {type: t_const, params: {a: 1.0}}
              b: {type: t_const, params: {a: 1.0}, inhibits: [c]}
              a: {type: t_const, params: {a: 0.5}, inhibits: [b]}
              d: {type: t_const, params: {a: 0.8}, inhibits: [c]}
    """)
    rt.step()
    view = {b.name: b for b in rt.views["a"].behaviors}
    assert view["a"].activation == 0.5
    assert view["b"].activation_raw == 1.0 and view["b"].activation == 0.5
    assert view["c"].activation_raw == 1.0
    assert view["c"].activation == pytest.approx((1 - 0.5) * (1 - 0.8))
    # topological order: inhibitors before the inhibited, YAML order otherwise
    order = [b.name for b in rt.agents["a"].layer.behaviors]
    assert order.index("a") < order.index("b") < order.index("c")
    assert order.index("d") < order.index("c")


def test_full_inhibition_deactivates(tmp_path):
    Const.calls.clear()
    rt = one_layer(tmp_path, """
              walk: {type: t_const, params: {a: 1.0, value: 1.0}}
              kick: {type: t_sched, params: {schedule: [[0.0, 0.0], [0.02, 1.0], [0.04, 0.0]],
                                            value: 9.0}, inhibits: [walk]}
    """)
    rt.run(0.06)
    calls = [(c, round(t, 3)) for c, n, t in Const.calls if n == "walk"]
    assert ("on_activate", 0.0) in calls
    assert ("on_deactivate", 0.02) in calls
    assert ("execute", 0.02) not in calls and ("execute", 0.03) not in calls
    assert ("on_activate", 0.04) in calls and ("execute", 0.04) in calls
    assert [e.text for e in rt.events.of(source="a/walk")][:2] == ["activated (a=1)", "deactivated"]


def test_lifecycle_order(tmp_path):
    Const.calls.clear()
    rt = one_layer(tmp_path, "              p: {type: t_const, params: {a: 1.0}}")
    rt.run(0.025)
    assert [(c, round(t, 3)) for c, _, t in Const.calls] == [
        ("on_activate", 0.0), ("execute", 0.0), ("execute", 0.01), ("execute", 0.02)]


def test_non_interruptible_keeps_activation_until_done(tmp_path):
    """The kick drops its own activation at 0.02 but runs until done (0.05)."""
    rt = one_layer(tmp_path, """
              walk: {type: t_const, params: {a: 1.0, value: 1.0}}
              kick:
                type: t_motion
                params: {schedule: [[0.01, 0.8], [0.02, 0.0]], value: 7.0, duration_s: 0.04}
                inhibits: [walk]
    """)
    trace = []
    rt.add_observer(lambda i: trace.append(
        (round(i.t_s, 3), {b.name: (b.activation_raw, b.activation, b.executed)
                           for b in i.layers[0].behaviors})))
    rt.run(0.08)
    by_t = dict(trace)
    assert by_t[0.0]["kick"] == (0.0, 0.0, False)
    assert by_t[0.01]["kick"] == (0.8, 0.8, True)
    for t in (0.02, 0.03, 0.04):  # own activation 0, kept at 0.8 while running
        assert by_t[t]["kick"] == (0.0, 0.8, True)
        assert by_t[t]["walk"][1] == pytest.approx(0.2)
    assert by_t[0.05]["kick"] == (0.0, 0.0, False)  # done() at 0.05 releases it
    assert by_t[0.05]["walk"] == (1.0, 1.0, True)


def test_interruptible_variant_stops_at_once(tmp_path):
    rt = one_layer(tmp_path, """
              kick: {type: t_sched, params: {schedule: [[0.01, 0.8], [0.02, 0.0]]}}
    """)
    rt.run(0.03)
    assert rt.views["a"].behaviors[0].activation == 0.0


def test_hysteresis_switches_on_at_on_and_off_at_off(tmp_path):
    sched = [[0.00, 0.5], [0.01, 0.7], [0.02, 0.5], [0.03, 0.35], [0.04, 0.3], [0.05, 0.5]]
    rt = one_layer(tmp_path, f"""
              h:
                type: t_sched
                params: {{schedule: {sched}}}
                hysteresis: {{on_at: 0.6, off_at: 0.3}}
    """)
    acts = []
    rt.add_observer(lambda i: acts.append(i.layers[0].behaviors[0].activation))
    rt.run(0.065)
    # 0.5 (off, below on) -> 0.7 on -> 0.5 stays on -> 0.35 on -> 0.3 off -> 0.5 stays off
    assert acts == [0.0, 0.7, 0.5, 0.35, 0.0, 0.0, 0.0]


def test_activation_is_clamped_and_nan_is_zero(tmp_path):
    rt = one_layer(tmp_path, """
              big: {type: t_const, params: {a: 3.0}}
              neg: {type: t_const, params: {a: -1.0}}
              nan: {type: t_nan}
    """)
    rt.step()
    acts = {b.name: b.activation for b in rt.views["a"].behaviors}
    assert acts == {"big": 1.0, "neg": 0.0, "nan": 0.0}
    assert any("NaN" in e.text for e in rt.events.of(level="warning"))


def test_nan_activation_warns_once_per_episode(tmp_path):
    rt = one_layer(tmp_path, "              nan: {type: t_nan}")
    rt.run(0.5)
    warnings = [e for e in rt.events.of(level="warning") if "NaN" in e.text]
    assert len(warnings) == 1, warnings  # 50 NaN ticks, one warning
    rt.reset(0)
    rt.run(0.1)
    assert len([e for e in rt.events.of(level="warning") if "NaN" in e.text]) == 1


class NanWriteParams(BehaviorParams):
    a: float = 1.0
    value: float = 1.0
    nan_from_s: float = 0.0
    nan_until_s: float = 1e9
    inf: bool = False  # write inf instead of NaN


@register_behavior("t_nanwrite")
class NanWrite(Behavior):
    """Writes ``value`` to out/vec, NaN (or inf) from nan_from_s until nan_until_s."""

    Params = NanWriteParams
    writes = ("out", "vec")

    def activation(self) -> float:
        return self.params.a

    def execute(self) -> None:
        p = self.params
        bad = p.nan_from_s <= self.t + 1e-12 < p.nan_until_s
        x = (float("inf") if p.inf else float("nan")) if bad else p.value + self.t
        self.write("out", x)
        self.write("vec", [p.value, x, p.value])  # a list: converted by the port


def test_nonfinite_write_is_dropped_and_warned_once_until_finite_again(tmp_path):
    rt = one_layer(tmp_path, """
              w: {type: t_nanwrite, params: {value: 2.0, nan_from_s: 0.03, nan_until_s: 0.1}}
    """)
    a = rt.agents["a"]
    rt.run(0.03)  # ticks 0, 0.01, 0.02: finite
    assert a.actuators["out"] == pytest.approx(2.02)
    rt.run(0.07)  # NaN from 0.03 to 0.09: previous values kept, arrays too
    assert a.actuators["out"] == pytest.approx(2.02)
    np.testing.assert_array_equal(a.actuators["vec"], [2.0, 2.02, 2.0])

    def warned() -> list:
        return [e for e in rt.events.of(level="warning") if "non-finite" in e.text]

    assert len(warned()) == 2  # one per actuator (out, vec), not one per tick
    assert {("'out'" in e.text, e.source) for e in warned()} == {(True, "a/w"), (False, "a/w")}
    rt.run(0.05)  # finite again from 0.1: stored, and the warning re-arms
    assert a.actuators["out"] == pytest.approx(2.14)
    assert any("finite values to 'out' again" in e.text for e in rt.events.events)
    a.runtime.events.events.clear()
    w = rt.layers[0].behaviors[0]
    w.params = w.params.model_copy(update={"nan_until_s": 1e9, "inf": True})
    rt.run(0.05)
    assert len(warned()) == 2 and a.actuators["out"] == pytest.approx(2.14)  # inf too


def test_nonfinite_write_takes_no_part_in_arbitration(tmp_path):
    rt = one_layer(tmp_path, """
              bad: {type: t_nanwrite, params: {a: 0.9}}
              good: {type: t_nanwrite, params: {a: 0.3, value: 5.0, nan_from_s: 9}}
    """)
    rt.step()
    a = rt.agents["a"]
    assert a.actuators["out"] == 5.0  # the finite writer alone, bit exact
    np.testing.assert_array_equal(a.actuators["vec"], [5.0, 5.0, 5.0])


def test_nonfinite_priority_writes_are_dropped(tmp_path):
    text = """
        agents:
          a:
            kind: t_node
            period_s: 0.01
            actuators:
              out: {arbitration: priority}
              vec: {shape: [3], arbitration: priority}
            behaviors:
              bad: {type: t_nanwrite, params: {a: 0.9}}
              good: {type: t_nanwrite, params: {a: 0.3, value: 5.0, nan_from_s: 9}}
    """
    rt = runtime(compose(tmp_path, text))
    rt.step()
    a = rt.agents["a"]
    assert a.actuators["out"] == 5.0  # the lower activation wins: the higher one was NaN
    np.testing.assert_array_equal(a.actuators["vec"], [5.0, 5.0, 5.0])


@register_behavior("t_nan")
class NanBehavior(Behavior):
    def activation(self) -> float:
        return float("nan")


@register_behavior("t_boom")
class Boom(Behavior):
    writes = ("out",)

    def execute(self) -> None:
        if self.t >= 0.02:
            raise RuntimeError("servo table missing")
        self.write("out", 1.0)


def test_raising_behavior_is_logged_and_disabled_with_on_error_log(tmp_path):
    comp = compose(tmp_path, """
        run: {on_error: log}
        agents:
          a:
            kind: t_node
            period_s: 0.01
            behaviors:
              boom: {type: t_boom, inhibits: [other]}
              other: {type: t_const, params: {a: 1.0, value: 5.0}}
    """)
    rt = runtime(comp, on_error="log")
    rt.run(0.05)
    errors = rt.events.of(level="error")
    assert len(errors) == 1 and "servo table missing" in errors[0].text
    assert errors[0].t_s == pytest.approx(0.02) and errors[0].source == "a/boom"
    acts = {b.name: b.activation for b in rt.views["a"].behaviors}
    assert acts == {"boom": 0.0, "other": 1.0}  # released what it inhibited
    assert rt.agents["a"].actuators["out"] == 5.0


def test_raising_behavior_stops_the_run_with_on_error_raise(tmp_path):
    rt = one_layer(tmp_path, "              boom: {type: t_boom}")
    with pytest.raises(RuntimeError, match="servo table"):
        rt.run(0.05)


def test_write_of_undeclared_actuator_names_the_behavior(tmp_path):
    rt = one_layer(tmp_path, "              w: {type: t_bad_write}")
    with pytest.raises(KeyError, match=r"t_bad_write.*writes 'nope'"):
        rt.step()


@register_behavior("t_bad_write")
class BadWrite(Behavior):
    writes = ("out",)

    def execute(self) -> None:
        self.write("nope", 1.0)


@register_behavior("t_reset_on_exit")
class ResetOnExit(Behavior):
    """Writes 1.0 while active and -1.0 from on_deactivate (activation 0 then)."""

    writes = ("out",)

    def activation(self) -> float:
        return 1.0 if self.t < 0.015 else 0.0

    def execute(self) -> None:
        self.write("out", 1.0)

    def on_deactivate(self) -> None:
        self.write("out", -1.0)


def test_writes_from_on_deactivate_weigh_nothing_unless_alone(tmp_path):
    rt = one_layer(tmp_path, "              r: {type: t_reset_on_exit}")
    rt.run(0.03)
    assert rt.agents["a"].actuators["out"] == -1.0  # alone at 0.02: taken
    rt = one_layer(tmp_path, """
              r: {type: t_reset_on_exit}
              c: {type: t_const, params: {a: 0.5, value: 3.0}}
    """)
    rt.run(0.03)
    assert rt.agents["a"].actuators["out"] == 3.0  # beside an active writer: weight 0


def test_agent_hook_errors_are_contained_with_on_error_log(tmp_path):
    from framework import Agent, register_agent_kind

    @register_agent_kind("t_flaky")
    class Flaky(Agent):
        def actuate(self) -> None:
            raise ValueError("ik out of reach")

    try:
        comp = compose(tmp_path, "agents: {a: {kind: t_flaky, period_s: 0.001}}")
        rt = runtime(comp, on_error="log")
        rt.run(0.25)
        errors = rt.events.of(level="error")
        assert [e.t_s for e in errors] == pytest.approx([0.0, 0.099, 0.199])
        assert "actuate() raised ValueError: ik out of reach" in errors[0].text
        with pytest.raises(ValueError):
            runtime(comp).step()
    finally:
        from framework import registry

        registry.AGENT_KINDS.remove("t_flaky")


def test_done_releases_but_a_still_wanted_behavior_keeps_running(tmp_path):
    """Own activation stays 1: after done() it simply goes on (no second on_activate); it is
    interruptible again, so an inhibitor can now stop it."""
    rt = one_layer(tmp_path, """
              kick: {type: t_motion, params: {schedule: [[0.0, 1.0]], duration_s: 0.02}}
              stop:
                type: t_sched
                params: {schedule: [[0.0, 0.0], [0.01, 1.0]]}
                inhibits: [kick]
    """)
    acts = []
    rt.add_observer(lambda i: acts.append({b.name: b.activation for b in i.layers[0].behaviors}))
    rt.run(0.05)
    assert [a["kick"] for a in acts] == [1.0, 1.0, 0.0, 0.0, 0.0]  # latched 0..0.01, done 0.02
    edges = [(round(e.t_s, 3), e.text[:9]) for e in rt.events.of(source="a/kick")]
    assert edges == [(0.0, "activated"), (0.02, "deactivat")]


@pytest.mark.parametrize("seed", range(6))
def test_random_inhibition_dags_match_the_reference(tmp_path, seed):
    """a_final(b) = a_raw(b) * prod(1 - a_final(i)) over b's inhibitors, for random DAGs."""
    rng = np.random.default_rng(seed)
    n = 7
    order = list(rng.permutation(n))  # a hidden topological order
    edges = {i: [] for i in range(n)}
    for x in range(n):
        for y in range(x + 1, n):
            if rng.random() < 0.35:
                edges[order[x]].append(order[y])  # order[x] inhibits order[y]
    raw = {i: round(float(rng.random()), 3) for i in range(n)}
    lines = []
    for i in range(n):
        inh = ", ".join(f"b{j}" for j in edges[i])
        lines.append(f"              b{i}: {{type: t_const, params: {{a: {raw[i]}}}, "
                     f"inhibits: [{inh}]}}")
    rt = one_layer(tmp_path, "\n".join(lines))
    rt.step()
    final: dict[int, float] = {}
    for i in [int(k) for k in order]:
        a = raw[i]
        for j in range(n):
            if i in edges[j]:
                a *= 1.0 - final[j]
        final[i] = a
    got = {int(b.name[1:]): b.activation for b in rt.views["a"].behaviors}
    assert got == pytest.approx(final, abs=1e-12)


def test_frozen_layer_variants_tick_as_the_general_methods(tmp_path):
    """Layer.freeze() gives each layer the shortest sense/act for what it has (hook only,
    clock only, nothing, one always-active behavior); a run with them equals a run of the
    general Layer.sense/act, including a behavior disabled mid-run (on_error: log)."""
    from fw_helpers import Node

    from framework.layer import Layer

    comp = compose(tmp_path, """
        run: {on_error: log}
        agents:
          a:
            kind: t_node
            period_s: 0.01
            behaviors:
              boom: {type: t_boom}
            children:
              s: {kind: t_node, period_s: 0.005}
    """)

    def trace(general: bool):
        rt = runtime(comp, on_error="log")
        layer = rt.agents["a"].layer
        assert (layer.act.__name__, rt.agents["s"].layer.sense.__name__) == (
            "_act_single", "_sense_hook")
        if general:
            for ly in rt.layers:
                ly._frozen = False
                ly.__dict__.pop("sense", None)
                ly.__dict__.pop("act", None)
        Node.trace.clear()
        seen = []
        rt.add_observer(lambda inst: seen.append(
            (inst.t_s, rt.agents["a"].actuators["out"], repr([v.record() for v in inst.layers]))))
        rt.run(0.05)
        events = [(e.t_s, e.level, e.source, e.text) for e in rt.events.events]
        return seen, list(Node.trace), events, getattr(layer.act, "__func__", None)

    fast, general = trace(False), trace(True)
    assert fast[:3] == general[:3]
    assert fast[3] is Layer.act and general[3] is Layer.act  # the disabled one: general act
    assert [out for _, out, _ in fast[0]][:2] == [1.0, 1.0] and fast[2][-1][1] == "error"
