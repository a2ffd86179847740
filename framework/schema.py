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

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from framework.errors import invalid
from framework.values import ActuatorSpec, ValueSpec

BUILTIN_AGGREGATES = ("last", "mean", "min", "max")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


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

    on_at: float = Field(ge=0.0, le=1.0)
    off_at: float = Field(ge=0.0, le=1.0)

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
    priority: int = Field(default=0, description="tie-break for priority arbitration (higher wins)")
    inhibits: list[str] = Field(default_factory=list, description="behaviors of this layer")
    hysteresis: Hysteresis | None = None
    enabled: bool = Field(default=True, description="false drops it (for overrides)")


class AgentDecl(_Strict):
    """An agent: kind, rate, layer content and children."""

    kind: str = Field(description="registered agent kind")
    rate_hz: float | None = Field(default=None, gt=0, description="tick rate (exact decimal)")
    period_s: float | None = Field(default=None, gt=0, description="tick period (exact decimal)")
    params: dict[str, Any] = Field(
        default_factory=dict, description="validated by the kind's Params"
    )
    sensors: dict[str, SensorDecl] = Field(default_factory=dict)
    actuators: dict[str, ActuatorDecl] = Field(default_factory=dict)
    behaviors: dict[str, BehaviorDecl] = Field(default_factory=dict)
    children: dict[str, AgentDecl] = Field(default_factory=dict)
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

    duration_s: float = Field(default=10.0, gt=0)
    seed: int = Field(default=0, ge=0, description="random seed (numpy SeedSequence: >= 0)")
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
