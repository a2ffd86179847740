"""jupp's robot-agnostic core: the Behnke–Rojas hierarchy of reactive layers.

An agent tree (robot -> body parts -> joints) is composed in YAML; every agent owns a layer of
sensors, behaviors and actuators and ticks at its own rate on exact simulated time; one
deterministic scheduler drives all of them in one process. See docs/design.md for the contract
and framework/README.md for the how-to. Public names are re-exported here.

This package never imports a simulator, nor the ``agents``/``behaviors``/``sim`` packages.
"""

import framework.functions  # noqa: F401  (registers the built-in sensor function `field`)
from framework.agent import Agent, AgentGroup, AgentParams, Member
from framework.backend import Backend, Detection, KinematicBackend, SensorFrame
from framework.behavior import Behavior, BehaviorParams
from framework.errors import ConfigError, Issue
from framework.registry import (
    register_agent_kind,
    register_aggregator,
    register_behavior,
    register_build,
    register_check,
    register_section,
    register_sensor_function,
)
from framework.sensors import Aggregator
from framework.values import Actuator, ActuatorSpec, Fields, Read, ReadSpec, Sensor, ValueSpec

__all__ = [
    "Actuator",
    "ActuatorSpec",
    "Agent",
    "AgentGroup",
    "AgentParams",
    "Aggregator",
    "Backend",
    "Behavior",
    "BehaviorParams",
    "Composition",
    "ConfigError",
    "Detection",
    "Fields",
    "Issue",
    "KinematicBackend",
    "Member",
    "Read",
    "ReadSpec",
    "Runtime",
    "Sensor",
    "SensorFrame",
    "ValueSpec",
    "load_composition",
    "register_agent_kind",
    "register_aggregator",
    "register_behavior",
    "register_build",
    "register_check",
    "register_section",
    "register_sensor_function",
]


def __getattr__(name: str):  # lazy: keep `import framework` light for kind/behavior modules
    if name in ("Runtime",):
        from framework.runtime import Runtime

        return Runtime
    if name in ("Composition", "load_composition"):
        from framework import composition

        return getattr(composition, name)
    raise AttributeError(name)
