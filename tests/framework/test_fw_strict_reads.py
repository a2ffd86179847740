"""Strict runs: an undeclared read is an error that no layer contains; declared reads pass."""

from __future__ import annotations

from typing import ClassVar

import pytest
from fw_helpers import compose, runtime

from framework import (
    Actuator,
    Agent,
    Behavior,
    Sensor,
    ValueSpec,
    register_agent_kind,
    register_behavior,
)
from framework.strict_reads import ENV, UndeclaredReadError, strict_by_default


@register_agent_kind("sr_boss")
class SrBoss(Agent):
    actuators_spec: ClassVar = {"walk": Actuator(shape=(3,)), "mode": Actuator(dtype="int")}
    sensors_spec: ClassVar = {"speed": Sensor(), "secret": Sensor()}


@register_agent_kind("sr_worker")
class SrWorker(Agent):
    config_reads: ClassVar = {"walk": ValueSpec(shape=(3,))}

    def actuate(self) -> None:
        self.seen = float(self.config["walk"][0])


@register_agent_kind("sr_peeker")
class SrPeeker(Agent):
    """Reads a parent actuator it does not declare."""

    def actuate(self) -> None:
        self.seen = self.config["mode"]


@register_behavior("sr_honest")
class SrHonest(Behavior):
    sensor_reads: ClassVar = {"speed": ValueSpec()}

    def execute(self) -> None:
        self.got = self.sensors["speed"]


@register_behavior("sr_sneaky")
class SrSneaky(Behavior):
    sensor_reads: ClassVar = {"speed": ValueSpec()}

    def execute(self) -> None:
        self.got = self.sensors["secret"]


def _comp(tmp_path, behavior: str = "sr_honest", child: str = "sr_worker"):
    return compose(tmp_path, f"""
        agents:
          boss:
            kind: sr_boss
            rate_hz: 10
            behaviors: {{b: {{type: {behavior}}}}}
            children:
              kid: {{kind: {child}, rate_hz: 10}}
        """)


def test_declared_reads_pass_in_a_strict_run(tmp_path):
    rt = runtime(_comp(tmp_path), strict_reads=True)
    rt.run(0.3)
    assert rt.agents["kid"].seen == 0.0
    b = rt.layers[-1].behaviors[0]
    assert b.got == 0.0 and "speed" in b.sensors and list(b.sensors) == ["speed"]


def test_an_undeclared_sensor_read_raises_even_when_errors_are_logged(tmp_path):
    rt = runtime(_comp(tmp_path, behavior="sr_sneaky"), strict_reads=True, on_error="log")
    with pytest.raises(UndeclaredReadError, match=r"boss/b \(sr_sneaky\) reads 'secret'.*"
                                                   r"sensor_reads.*declared: speed"):
        rt.run(0.3)


def test_an_undeclared_config_read_of_an_agent_raises(tmp_path):
    rt = runtime(_comp(tmp_path, child="sr_peeker"), strict_reads=True, on_error="log")
    with pytest.raises(UndeclaredReadError, match=r"agent 'kid'.*reads 'mode'.*config_reads"):
        rt.run(0.3)


def test_presence_tests_count_as_reads(tmp_path):
    rt = runtime(_comp(tmp_path), strict_reads=True)
    b = rt.layers[-1].behaviors[0]
    with pytest.raises(UndeclaredReadError):
        _ = "secret" in b.sensors
    assert b.sensors.get("speed") == 0.0


def test_a_normal_run_reads_anything(tmp_path):
    rt = runtime(_comp(tmp_path, behavior="sr_sneaky"), strict_reads=False)
    rt.run(0.3)
    assert rt.layers[-1].behaviors[0].got == 0.0


def test_strict_default_from_the_environment(monkeypatch):
    monkeypatch.setenv(ENV, "1")
    assert strict_by_default()
    monkeypatch.setenv(ENV, "0")
    assert not strict_by_default()
    monkeypatch.delenv(ENV)
    assert not strict_by_default()
