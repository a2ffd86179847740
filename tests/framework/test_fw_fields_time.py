"""Named fields, the `field` function, hold=False actuators, exact parent ticks, aggregator
time, run-scoped resources, backend contract defaults."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest
from fw_helpers import compose, runtime
from pydantic import ValidationError

from framework import (
    Actuator,
    Agent,
    Aggregator,
    Behavior,
    ConfigError,
    Fields,
    KinematicBackend,
    ValueSpec,
    register_agent_kind,
    register_aggregator,
    register_behavior,
)
from framework.recording.layout import describe
from framework.values import component_names

BALL = Fields(seen="1", angle_rad="rad", distance_m="m")


def test_fields_helper_indexes_and_declares():
    assert (BALL.seen, BALL.angle_rad, BALL.distance_m) == (0, 1, 2)
    assert BALL.names == ("seen", "angle_rad", "distance_m") and BALL.units == ("1", "rad", "m")
    spec = BALL.spec(doc="ball", initial=[0, 0, 1])
    assert spec.shape == (3,) and spec.fields == {"seen": "1", "angle_rad": "rad",
                                                  "distance_m": "m"}
    assert spec.field_index("distance_m") == 2 and spec.doc == "ball"
    act = BALL.actuator(hold=False)
    assert act.shape == (3,) and not act.hold and act.fields == spec.fields
    with pytest.raises(AttributeError, match="no field 'dist'"):
        BALL.dist  # noqa: B018
    with pytest.raises(AttributeError):
        BALL.seen = 3


def test_fields_must_fit_the_shape():
    assert ValueSpec(shape=(2,), fields=["x", "y"]).fields == {"x": "", "y": ""}
    with pytest.raises(ValidationError, match="one field per component"):
        ValueSpec(shape=(3,), fields=["x", "y"])
    with pytest.raises(ValidationError, match="no `fields` on a scalar"):
        ValueSpec(fields=["x"])


def test_fields_mismatch_in_yaml_is_a_load_error(tmp_path):
    with pytest.raises(ConfigError, match=r"comp\.yaml:\d+: agents\.a\.actuators\.ball.*one field "
                       r"per component of the last axis \(2\)"):
        compose(tmp_path, """
            agents:
              a:
                kind: t_node
                period_s: 0.01
                actuators:
                  ball: {shape: [2], fields: {seen: "1", angle_rad: rad, distance_m: m}}
        """)


@register_agent_kind("t_ball")
class TBall(Agent):
    sensors_spec: ClassVar = {"ball": BALL.spec(), "balls": ValueSpec(shape=(2, 3),
                                                                      fields=list(BALL.names))}

    def sense(self) -> None:
        self.sensors["ball"][:] = (1.0, 0.5, self.t)
        self.sensors["balls"][:] = [(0, 1, 2), (3, 4, 5)]


def test_field_function_picks_a_named_component(tmp_path):
    rt = runtime(compose(tmp_path, """
        agents:
          a:
            kind: t_ball
            period_s: 0.01
            sensors:
              d: {function: field, inputs: [ball], params: {name: distance_m}}
              angles: {function: field, inputs: [balls], params: {name: angle_rad}, shape: [2]}
    """))
    rt.run(0.035)
    s = rt.agents["a"].sensors
    assert s["d"] == pytest.approx(0.03) and isinstance(s["d"], float)
    np.testing.assert_array_equal(s["angles"], [1, 4])


def test_field_function_unknown_name_suggests_the_closest(tmp_path):
    comp = compose(tmp_path, """
        agents:
          a:
            kind: t_ball
            period_s: 0.01
            sensors:
              d: {function: field, inputs: [ball], params: {name: distance}}
    """)
    with pytest.raises(ConfigError, match=r"comp\.yaml:7: agents\.a\.sensors\.d\.params\.name: "
                       r"expected a field of the input \(seen, angle_rad, distance_m\), found "
                       r"'distance'.*distance_m"):
        runtime(comp)


def test_recording_names_series_by_field_with_unit(tmp_path):
    assert component_names("ball", BALL.spec(), (3,)) == (
        "ball/seen [1]", "ball/angle_rad [rad]", "ball/distance_m [m]")
    assert component_names("v", ValueSpec(shape=(3,)), (3,)) == ("v[0]", "v[1]", "v[2]")
    rt = runtime(compose(tmp_path, "agents: {a: {kind: t_ball, period_s: 0.01}}"))
    (info,) = describe(rt)
    by = {v.name: v.components for v in info.sensors}
    assert by["ball"] == ("ball/seen [1]", "ball/angle_rad [rad]", "ball/distance_m [m]")
    assert by["balls"][:3] == ("balls[0]/seen", "balls[0]/angle_rad", "balls[0]/distance_m")


# ---------------------------------------------------------------- hold=False

@register_agent_kind("t_cmd")
class TCmd(Agent):
    actuators_spec: ClassVar = {
        "held": Actuator(),
        "safe": Actuator(hold=False, initial=-1.0),
        "safe_vec": Actuator(shape=(2,), hold=False),
        "safe_mode": Actuator(dtype="int", hold=False, initial=7),
    }


@register_behavior("t_sometimes")
class TSometimes(Behavior):
    """Writes every actuator on ticks 0 and 1 only."""

    writes = ("held", "safe", "safe_vec", "safe_mode")

    def execute(self) -> None:
        if self.t < 0.015:
            for w in ("held", "safe", "safe_mode"):
                self.write(w, 3)
            self.write("safe_vec", np.array([1.0, 2.0]))


def test_unheld_actuator_returns_to_its_initial_value(tmp_path):
    rt = runtime(compose(tmp_path, """
        agents:
          a: {kind: t_cmd, period_s: 0.01, behaviors: {b: {type: t_sometimes}}}
    """))
    a = rt.agents["a"].actuators
    rt.run(0.015)  # ticks at 0 and 0.01 wrote
    assert (a["held"], a["safe"], a["safe_mode"]) == (3.0, 3.0, 3)
    np.testing.assert_array_equal(a["safe_vec"], [1, 2])
    rt.step()  # nobody writes at 0.02
    assert (a["held"], a["safe"], a["safe_mode"]) == (3.0, -1.0, 7)
    np.testing.assert_array_equal(a["safe_vec"], [0, 0])


# ---------------------------------------------------------------- exact time

@register_agent_kind("t_clock")
class TClock(Agent):
    seen: ClassVar[list] = []

    def actuate(self) -> None:
        TClock.seen.append((self.tick_units, self.parent_tick, self.parent_ticked))


def test_parent_tick_is_exact_integer_arithmetic(tmp_path):
    TClock.seen.clear()
    rt = runtime(compose(tmp_path, """
        agents:
          p:
            kind: t_node
            period_s: 0.012
            children:
              c: {kind: t_clock, rate_hz: 180}
    """))
    rt.run(0.1)
    ups = rt.scheduler.units_per_s
    assert rt.agents["c"].parent_period_units == 3 * ups // 250
    assert rt.agents["p"].parent_period_units is None
    for k, (units, ptick, ticked) in enumerate(TClock.seen):
        t_exact = k / 180
        assert units * 180 == k * ups
        assert ptick == int(t_exact // 0.012 + 1e-9) and ptick == (k * 250) // (180 * 3)
        prev = ((k - 1) * 250) // (180 * 3)
        assert ticked == (k == 0 or ptick != prev)  # the parent ticked in (t - dt, t]
    # parent ticks at 0, 12, ..., 84 ms reach the child; the one at 96 ms comes after its last
    assert sum(ticked for *_, ticked in TClock.seen) == 8


# ---------------------------------------------------------------- aggregator time

@register_aggregator("t_stamp")
class TStamp(Aggregator):
    times: ClassVar[list] = []

    def add(self, sample, t_s: float) -> None:
        pass

    def value(self, t_s: float):
        TStamp.times.append(t_s)
        return t_s


def test_aggregator_value_gets_the_consumer_time(tmp_path):
    TStamp.times.clear()
    rt = runtime(compose(tmp_path, """
        agents:
          p:
            kind: t_node
            rate_hz: 41.7
            sensors:
              stamp: {aggregate: t_stamp, source: c.x}
            children:
              c: {kind: t_node, rate_hz: 180}
    """))
    ticks = []
    rt.add_observer(lambda i: ticks.extend(i.t_s for v in i.layers if v.agent == "p"))
    rt.run(0.2)
    assert len(ticks) == 9 and TStamp.times == ticks  # the consumer's exact tick times
    assert rt.agents["p"].sensors["stamp"] == ticks[-1]


# ---------------------------------------------------------------- resources, backend

@register_agent_kind("t_shares")
class TShares(Agent):
    def setup(self) -> None:
        self.bus = self.runtime.resource("t_bus", lambda: {"made_by": self.name})


def test_resource_is_one_object_per_build(tmp_path):
    rt = runtime(compose(tmp_path, """
        agents:
          a: {kind: t_shares, period_s: 0.01, children: {b: {kind: t_shares, period_s: 0.01}}}
    """))
    a, b = rt.agents["a"], rt.agents["b"]
    assert a.bus is b.bus and a.bus["made_by"] == "b"  # children set up first
    first = a.bus
    rt.reset(0)
    assert rt.agents["a"].bus is not first and rt.agents["a"].bus is rt.agents["b"].bus


def test_backend_contract_defaults():
    be = KinematicBackend(("a", "b"))
    lo, hi, v = be.joint_limits()
    assert np.all(lo == -np.inf) and np.all(hi == np.inf) and np.all(v == np.inf)
    be.reset(0)
    be.write_joint_targets(np.array([0.5, -0.5]))
    be.advance_to(0.01)
    t = be.joint_targets()
    np.testing.assert_array_equal(t, [0.5, -0.5])
    t[:] = 9
    assert be.frame.joint_pos_rad[0] == 0.5  # a copy
    assert be.capabilities == frozenset()


def test_aggregated_sensors_carry_the_source_fields(tmp_path):
    rt = runtime(compose(tmp_path, """
        agents:
          p:
            kind: t_node
            period_s: 0.02
            sensors:
              ball: {aggregate: last, source: c.ball}
              d: {function: field, inputs: [ball], params: {name: distance_m}}
              balls: {aggregate: last, source: "*.ball"}
            children:
              c: {kind: t_ball, period_s: 0.01}
    """))
    p = rt.agents["p"]
    assert p.sensor_specs["ball"].fields == BALL.spec().fields
    assert p.sensor_specs["balls"].shape == (1, 3) and p.sensor_specs["balls"].fields
    rt.run(0.05)
    assert p.sensors["d"] == pytest.approx(0.04)
