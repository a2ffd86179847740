"""The composition format as pydantic models (one source for validation and the JSON Schema).

A composition file has these top-level keys (unknown keys are errors):

``agents``   mapping root-name -> agent; each agent has ``kind``, ``rate_hz`` or ``period_s``,
             ``params``, ``sensors``, ``actuators``, ``behaviors``, ``children``.
``world_agents`` mapping name -> agent, the same format: agents of the *world* rather than of a
             robot (a demo's referee, a game controller). They run in a runtime of their own on
             a world-level backend, beside the robots; only kinds that declare
             ``world_level = True`` belong here, and those kinds belong nowhere else.
``run``      ``duration_s``, ``seed``, ``on_error``, ``physics`` (schema registered as
             ``run.physics`` by the simulator package).
``plugins``  dotted module names imported before validation (they register names).
``extends``  base file(s) this one deep-merges over (consumed by the loader).
``description`` free text.
``templates`` a home for YAML anchors (``&joint``) reused with ``*joint`` / ``<<: *joint``.
plus every section a package registered (``register_section``): sim/ owns ``robot``, ``world``.

Models here check structure and types; names (kinds, behavior types, aggregators, sensor
sources, inhibitions) are checked against the registries and the tree in
:mod:`framework.validate`, which has the context to suggest the closest name.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from framework.errors import invalid
from framework.values import ActuatorSpec, ValueSpec

BUILTIN_AGGREGATES = ("last", "mean", "min", "max")

#: bounds of the framework's own numbers, each a mistake beyond it rather than a wish
MAX_RATE_HZ = 1e6  # a tick per microsecond: far above any controller, and the step limit
MIN_RATE_HZ = 1e-6  # one tick per ~11 days: below this the agent never ticks in a run
MAX_DURATION_S = 86_400.0  # a simulated day: longer than any match or benchmark; 1e308 or
# .inf would run for ever

#: agent, behavior, sensor and actuator names: identifiers, because ``a.b`` addresses sensor b
#: of child a, ``*.b`` stacks over children, ``/`` joins recording paths, and an empty name
#: prints as nothing in every message
NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")
NAME_RULE = "a name of letters, digits, '_' and '-', starting with a letter or '_'"


def _no_bool(v: Any) -> Any:
    """YAML reads ``true`` as a bool and Python a bool as 1: refuse it where a number goes."""
    if isinstance(v, bool):
        raise invalid("a number (not true/false)", f"the boolean {str(v).lower()}")
    return v


def number(**bounds: float) -> Any:
    """A finite float written as a number (not a boolean), with pydantic bounds (ge, le, ...)
    on the float itself, so the JSON Schema shows them as minimum/maximum."""
    return Annotated[float, Field(allow_inf_nan=False, **bounds), BeforeValidator(_no_bool)]


Number = number()
Integer = Annotated[int, BeforeValidator(_no_bool)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class SensorDecl(ValueSpec):
    """An abstract sensor of a layer: an aggregation over time or a function of sensors.

    ``aggregate: last|mean|min|max|<registered aggregator>`` with ``source``: ``child.sensor``
    (one child's sensor), ``*.sensor`` (that sensor of every child that has it, stacked in YAML
    order), or a list of such references (a registered aggregator then gets a tuple of samples).
    ``function: <registered sensor function>`` with ``inputs``: names of sensors of this layer.
    """

    aggregate: str | None = Field(default=None, description="last | mean | min | max | registered")
    source: str | list[str] | None = Field(
        default=None, description="child.sensor, *.sensor, or a list of them"
    )
    function: str | None = Field(default=None, description="registered sensor function")
    inputs: list[str] = Field(default_factory=list, description="sensors of this layer")
    params: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _one_kind(self) -> SensorDecl:
        if (self.aggregate is None) == (self.function is None):
            raise invalid(
                "exactly one of `aggregate` (with `source`) or `function` (with `inputs`)",
                "neither" if self.aggregate is None else "both",
            )
        if self.aggregate is not None and self.source is None:
            raise invalid("a `source` (child.sensor or *.sensor) for `aggregate`", "none")
        if self.function is not None and self.source is not None:
            raise invalid(
                "`inputs` for a `function` (`source` belongs to `aggregate`)",
                "a `source`",
                key="source",
            )
        return self


class ActuatorDecl(ActuatorSpec):
    """An actuator added to (or overriding) a layer's actuators."""


class Hysteresis(_Strict):
    """Schmitt trigger on the clamped activation: an inactive behavior switches on when its
    activation reaches ``on_at``, an active one switches off when it falls to ``off_at``
    (not ``on``/``off``: YAML 1.1 reads those words as booleans)."""

    on_at: number(ge=0.0, le=1.0)  # type: ignore[valid-type]
    off_at: number(ge=0.0, le=1.0)  # type: ignore[valid-type]

    @model_validator(mode="after")
    def _order(self) -> Hysteresis:
        if not self.off_at < self.on_at:
            raise invalid(
                "off_at < on_at",
                f"off_at {self.off_at:g} >= on_at {self.on_at:g}",
                key="off_at",
            )
        return self


class BehaviorDecl(_Strict):
    """A behavior instance in a layer."""

    type: str = Field(description="registered behavior name")
    params: dict[str, Any] = Field(
        default_factory=dict, description="validated by the type's Params"
    )
    priority: Integer = Field(
        default=0, description="tie-break for priority arbitration (higher wins)")
    inhibits: list[str] = Field(default_factory=list, description="behaviors of this layer")
    hysteresis: Hysteresis | None = None
    enabled: bool = Field(default=True, description="false drops it (for overrides)")


class AgentDecl(_Strict):
    """An agent: kind, rate, layer content and children."""

    kind: str = Field(description="registered agent kind")
    rate_hz: number(ge=MIN_RATE_HZ, le=MAX_RATE_HZ) | None = Field(  # type: ignore[valid-type]
        default=None, description="tick rate (exact decimal)")
    period_s: number(ge=1 / MAX_RATE_HZ, le=1 / MIN_RATE_HZ) | None = Field(  # type: ignore[valid-type]
        default=None, description="tick period (exact decimal)")
    params: dict[str, Any] = Field(
        default_factory=dict, description="validated by the kind's Params"
    )
    sensors: dict[str, SensorDecl] = Field(default_factory=dict)
    actuators: dict[str, ActuatorDecl] = Field(default_factory=dict)
    behaviors: dict[str, BehaviorDecl] = Field(default_factory=dict)
    children: dict[str, AgentDecl] = Field(default_factory=dict)
    adopts: list[str] = Field(
        default_factory=list, description="root agents of this file that become children of "
        "this root agent (a layer above a whole robot; framework/adoption.py)")
    enabled: bool = Field(default=True, description="false drops the agent and its subtree")

    @model_validator(mode="after")
    def _one_rate(self) -> AgentDecl:
        if (self.rate_hz is None) == (self.period_s is None):
            both = self.rate_hz is not None
            raise invalid(
                "exactly one of `rate_hz` or `period_s` for an agent",
                f"both (rate_hz {self.rate_hz:g} and period_s {self.period_s:g})"
                if both
                else "neither",
                note="to override a base file's rate, also write the other key as !delete"
                if both
                else "",
            )
        return self


class RunDecl(_Strict):
    """How a composition runs by default (CLI flags override)."""

    duration_s: number(gt=0, le=MAX_DURATION_S) = 10.0  # type: ignore[valid-type]
    seed: Integer = Field(default=0, ge=0, description="random seed (numpy SeedSequence: >= 0)")
    on_error: Literal["raise", "log"] = Field(
        default="log", description="a behavior raising: stop the run, or log and disable it"
    )
    physics: dict[str, Any] = Field(default_factory=dict, description="schema: run.physics")


class CompositionDecl(_Strict):
    """The framework-owned top-level keys (registered sections are validated beside it)."""

    description: str = ""
    templates: dict[str, Any] = Field(
        default_factory=dict,
        description="a home for YAML anchors (&name) reused with *name or <<: *name; not read",
    )
    plugins: list[str] = Field(default_factory=list, description="dotted modules to import")
    agents: dict[str, AgentDecl] = Field(default_factory=dict)
    world_agents: dict[str, AgentDecl] = Field(
        default_factory=dict, description="world-level agents (referee, game controller)"
    )
    run: RunDecl = Field(default_factory=RunDecl)


FRAMEWORK_KEYS = (
    "description", "templates", "plugins", "agents", "world_agents", "run", "extends"
)
#: the top-level keys that hold agent trees (each one a root set a Runtime builds)
AGENT_ROOTS = ("agents", "world_agents")
