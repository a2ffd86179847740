"""Declared reads, per-child rows by reader, backend capabilities, registry declarations."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest
from fw_helpers import compose, runtime

from framework import (
    Actuator,
    Agent,
    Behavior,
    ConfigError,
    KinematicBackend,
    Read,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_behavior,
)
from framework.build import check_build
from framework.registry import declarations
from framework.runtime import Runtime


@register_agent_kind("t_boss")
class TBoss(Agent):
    actuators_spec: ClassVar = {
        "walk": Actuator(shape=(3,), unit="m/s|m/s|rad/s"),
        "row": Actuator(per_child=True, unit="rad"),
        "flag": Actuator(per_child=True, dtype="bool"),
    }


@register_agent_kind("t_worker")
class TWorker(Agent):
    """Reads its row of ``row`` and optionally ``flag``."""

    config_reads: ClassVar = {"row": ValueSpec(unit="rad"), "flag": Read(dtype="bool",
                                                                          optional=True)}


@register_agent_kind("t_idle")
class TIdle(Agent):
    """Reads nothing: gets no rows."""


@register_behavior("t_walker")
class TWalker(Behavior):
    config_reads: ClassVar = {"walk": ValueSpec(shape=(3,), unit="m/s|m/s|rad/s")}
    sensor_reads: ClassVar = {"speed": ValueSpec(), "extra": Read(shape=(2,), optional=True)}


@register_agent_kind("t_sensing")
class TSensing(Agent):
    sensors_spec: ClassVar = {"speed": Sensor()}


@register_agent_kind("t_wants_world")
class TWantsWorld(Agent):
    requires_capabilities: ClassVar = ("world",)


TREE = """
agents:
  boss:
    kind: t_boss
    period_s: 0.02
    children:
      a: {kind: t_worker, period_s: 0.01}
      idle: {kind: t_idle, period_s: 0.01}
      b: {kind: t_worker, period_s: 0.01}
"""


def test_per_child_rows_only_for_children_that_read_them(tmp_path):
    rt = runtime(compose(tmp_path, TREE), strict_reads=False)  # it looks at what idle lacks
    boss = rt.agents["boss"]
    assert boss.actuators["row"].shape == (2,)
    assert boss.slots("row") == {"a": 0, "b": 1}
    assert boss.slot_index("row", "b") == 1
    with pytest.raises(KeyError, match="no row for child 'idle'"):
        boss.slot_index("row", "idle")
    assert boss.slots("walk") == {}
    boss.actuators["row"][:] = (0.5, -0.5)
    assert rt.agents["a"].config["row"] == 0.5 and rt.agents["b"].config["row"] == -0.5
    idle = rt.agents["idle"].config
    assert "row" not in idle and "flag" not in idle and "walk" in idle
    with pytest.raises(KeyError):
        idle["row"]
    assert "row" not in list(idle) and len(idle) == 1


def test_missing_config_read_is_an_error_with_line(tmp_path):
    comp = compose(tmp_path, """
        agents:
          boss:
            kind: t_idle
            period_s: 0.02
            children:
              a:
                kind: t_worker
                period_s: 0.01
    """)
    msg = (r"comp\.yaml:7: agents\.boss\.children\.a: expected the parent agent 'boss' to have "
           r"actuator 'row' \(a scalar, rad\) that kind 't_worker' reads, found no such actuator "
           r"\(parent actuators: none\)")
    with pytest.raises(ConfigError, match=msg):
        runtime(comp)
    with pytest.raises(ConfigError, match=msg):  # jupp check reports the same
        check_build(comp)


def test_behavior_reads_are_checked_at_its_declaration(tmp_path):
    comp = compose(tmp_path, """
        agents:
          boss:
            kind: t_boss
            period_s: 0.02
            actuators:
              walk: {shape: [2]}
            children:
              a:
                kind: t_sensing
                period_s: 0.01
                behaviors:
                  go: {type: t_walker}
    """)
    with pytest.raises(ConfigError) as e:
        runtime(comp)
    text = str(e.value)
    assert ("comp.yaml:13: agents.boss.children.a.behaviors.go: expected actuator 'walk' of the "
            "parent 'boss' to be shape (3,), m/s|m/s|rad/s (what go reads), found shape (2,)"
            in text), text


def test_sensor_reads_missing_and_mismatched(tmp_path):
    base = """
        agents:
          a:
            kind: t_node
            period_s: 0.01
            {sensors}
            behaviors:
              go: {{type: t_reads_sensors}}
    """

    @register_behavior("t_reads_sensors")
    class TReads(Behavior):
        sensor_reads: ClassVar = {"x": ValueSpec(), "v": ValueSpec(shape=(3,)),
                                  "ball": ValueSpec(shape=(2,), unit="m")}

    with pytest.raises(ConfigError, match=r"agents\.a\.behaviors\.go: expected agent 'a' to have "
                       r"sensor 'ball' \(shape \(2,\), m\) that go reads, found no such sensor"):
        runtime(compose(tmp_path, base.format(sensors="")))
    bad = 'sensors: {ball: {function: t_vec2, inputs: [x], shape: [3], unit: m}}'
    from framework import register_sensor_function

    register_sensor_function("t_vec2")(lambda x: np.array([x, x, x]))
    with pytest.raises(ConfigError, match=r"expected sensor 'ball' of 'a' to be shape \(2,\), m "
                       r"\(what go reads\), found shape \(3,\)"):
        runtime(compose(tmp_path, base.format(sensors=bad)))
    good = 'sensors: {ball: {function: t_vec2b, inputs: [x], shape: [2], unit: m}}'
    register_sensor_function("t_vec2b")(lambda x: np.array([x, -x]))
    rt = runtime(compose(tmp_path, base.format(sensors=good)))
    rt.run(0.02)
    assert rt.agents["a"].sensors["ball"].shape == (2,)


def test_optional_reads_may_be_absent_and_are_checked_when_present(tmp_path):
    rt = runtime(compose(tmp_path, TREE))
    assert "flag" in rt.agents["a"].config  # the boss has it: a row for each reader
    assert rt.agents["boss"].slots("flag") == {"a": 0, "b": 1}
    comp = compose(tmp_path, """
        agents:
          boss:
            kind: t_node
            period_s: 0.02
            actuators:
              row: {per_child: true, unit: rad}
            children:
              a: {kind: t_worker, period_s: 0.01}
    """)
    rt = runtime(comp)
    assert "flag" not in rt.agents["a"].config
    bad = compose(tmp_path, """
        agents:
          boss:
            kind: t_node
            period_s: 0.02
            actuators:
              row: {per_child: true, unit: rad}
              flag: {per_child: true}
            children:
              a: {kind: t_worker, period_s: 0.01}
    """)
    with pytest.raises(ConfigError, match=r"per-child rows 'flag' of the parent 'boss' to be a "
                       r"scalar, bool .*found dtype float"):
        runtime(bad)


def test_units_must_agree_where_both_sides_declare_them(tmp_path):
    comp = compose(tmp_path, """
        agents:
          boss:
            kind: t_node
            period_s: 0.02
            actuators:
              row: {per_child: true, unit: deg}
            children:
              a: {kind: t_worker, period_s: 0.01}
    """)
    with pytest.raises(ConfigError, match=r"found unit 'deg'"):
        runtime(comp)


def test_capabilities_are_checked_against_the_backend(tmp_path):
    comp = compose(tmp_path, """
        agents:
          w: {kind: t_wants_world, period_s: 0.01}
    """)
    with pytest.raises(ConfigError, match=r"comp\.yaml:3: agents\.w: expected a backend with "
                       r"capability 'world' \(required by kind 't_wants_world' of 'w'\), found "
                       r"KinematicBackend, capabilities: none"):
        runtime(comp)
    check_build(comp)  # no robot at `jupp check`: not checked there

    class WorldBackend(KinematicBackend):
        capabilities: ClassVar = frozenset({"world"})

    Runtime(comp, WorldBackend(()), on_error="raise").run(0.02)


def test_registry_lists_declarations():
    by_name = {(d.what, d.name): d for d in declarations()}
    w = by_name[("agent kind", "t_worker")]
    assert set(w.config_reads) == {"row", "flag"} and w.config_reads["flag"].optional
    b = by_name[("behavior", "t_walker")]
    assert b.config_reads["walk"].shape == (3,) and set(b.sensor_reads) == {"speed", "extra"}
    assert by_name[("agent kind", "t_wants_world")].requires_capabilities == ("world",)
    assert by_name[("agent kind", "t_boss")].writes == ("walk", "row", "flag")

