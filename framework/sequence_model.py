"""The YAML of a sequence (framework/sequence.py): its steps, their conditions, and the
composition check that names what the steps refer to.

Why models of their own: a step is validated like any behavior param (pydantic, so an unknown
key, a non-positive duration or a step without an end is a ``file:line: key: expected ...,
found ...`` error at load), while what a step names (sensors of its agent, behaviors of its
layer) is only known from the whole composition: :func:`check_sequences` is a registered
composition check, run by ``jupp check`` and before every run, that reports each unknown name
at its own line with the closest known one.

A condition is one mapping: a sensor predicate (``sensor``, ``field``, exactly one of
``above`` / ``below`` / ``equals``, optionally ``change`` and ``wrap``) or a completion
(``completed``, optionally ``min_s``); ``until`` takes one or a list (all must hold).
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from framework import registry
from framework.behavior import BehaviorParams
from framework.errors import Issue, invalid


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


_SENSORS = {"json_schema_extra": {"range": "the sensor's", "unit": "the sensor's"}}


class Condition(_Strict):
    """One condition of ``until``: a sensor predicate (``sensor``, ``field``, one of ``above`` /
    ``below`` / ``equals``, optionally ``change`` and ``wrap``) or a completion
    (``completed``: a behavior of the layer)."""

    sensor: str | None = Field(default=None, description="a sensor of the sequence's layer")
    field: str | None = Field(default=None, description="component of a vector sensor")
    # a threshold is in the unit and range of the sensor it is compared with
    above: float | None = Field(default=None, **_SENSORS,
                                description="holds when the value is > this")
    below: float | None = Field(default=None, **_SENSORS,
                                description="holds when the value is < this")
    equals: float | bool | None = Field(default=None, **_SENSORS,
                                        description="holds when equal")
    change: bool = Field(default=False, description="compare the change since the step began")
    wrap: bool = Field(default=False, description="an angle: the change wrapped to [-pi, pi)")
    completed: str | None = Field(default=None,
                                  description="a behavior of the layer: holds when it ended")
    min_s: float | None = Field(default=None, gt=0, le=1e6,
                                description="with completed: only an episode this long, s")

    @model_validator(mode="after")
    def _one_kind(self) -> Condition:
        if (self.sensor is None) == (self.completed is None):
            raise invalid("a condition with `sensor` or `completed` (one of them)",
                          "both" if self.sensor is not None else "neither")
        given = [k for k in ("above", "below", "equals") if getattr(self, k) is not None]
        if self.completed is None and self.min_s is not None:
            raise invalid("min_s only with `completed`", "min_s on a sensor predicate",
                          key="min_s")
        if self.completed is not None:
            extra = [*given, *(k for k in ("field", "change", "wrap") if getattr(self, k))]
            if extra:
                raise invalid("`completed` alone", ", ".join(extra), key="completed")
            return self
        if len(given) != 1:
            raise invalid("exactly one of above, below, equals", ", ".join(given) or "none",
                          key="sensor")
        if self.wrap and not self.change:
            raise invalid("wrap only with change: true", "wrap without change", key="wrap")
        return self


def _one_or_list(schema: dict[str, Any]) -> None:
    """The JSON Schema of ``until`` as written: one condition (``_as_list`` wraps it) or a
    list; pydantic shows only the list."""
    alts = schema.get("anyOf", [])
    items = next((a["items"] for a in alts if a.get("type") == "array"), None)
    if items is not None:
        alts.insert(0, dict(items))


class Step(_Strict):
    """One step: how it ends (``for_s`` or ``until``, ``timeout_s``) and whom it releases."""

    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", description="shown in the log")
    for_s: float | None = Field(default=None, gt=0, le=1e6, description="s of active time")
    until: list[Condition] | None = Field(
        default=None, description="sensor predicates or completions (one, or a list: all)",
        json_schema_extra=_one_or_list)
    timeout_s: float | None = Field(default=None, gt=0, le=1e6,
                                    description="s of active time an `until` step may last")
    on_timeout: Literal["fail", "next"] = Field(default="fail",
                                                description="after a timeout: fail or go on")
    release: list[str] = Field(default_factory=list,
                               description="behaviors of the layer active only in this step")

    @field_validator("until", mode="before")
    @classmethod
    def _as_list(cls, v: Any) -> Any:
        return [v] if isinstance(v, Mapping) else v

    @model_validator(mode="after")
    def _one_end(self) -> Step:
        if (self.for_s is None) == (self.until is None):
            raise invalid("a step that ends by `for_s` or by `until` (one of them)",
                          "both" if self.for_s is not None else "neither", key="name")
        if self.timeout_s is not None and self.until is None:
            raise invalid("timeout_s only on an `until` step", "timeout_s with for_s",
                          key="timeout_s")
        return self

    def conditions(self) -> list[Condition]:
        """``until`` (empty for a timed step)."""
        return self.until or []


class SequenceParams(BehaviorParams):
    """A subclass narrows ``steps`` to its own step model (with its actions)."""

    steps: list[Step] = Field(min_length=1, description="the steps, in order")
    on_interrupt: Literal["resume", "restart_step", "restart"] = Field(
        default="resume", description="what an inhibited sequence does when active again")
    after: Literal["stop", "release"] = Field(
        default="stop", description="after the last step: stay active idle, or open all gates")

    @model_validator(mode="after")
    def _unique_names(self) -> SequenceParams:
        seen: set[str] = set()
        for s in self.steps:
            if s.name in seen:
                raise invalid("unique step names", f"{s.name!r} twice", key="steps")
            seen.add(s.name)
        return self


def closest(name: str, options: list[str]) -> str | None:
    """The option most like ``name`` (for "did you mean"), or None."""
    m = difflib.get_close_matches(name, options, n=1)
    return m[0] if m else None


@registry.register_check
def check_sequences(comp: Any) -> list[Issue]:
    """Sequence names against the composition: predicate sensors, released and completed
    behaviors, each reported at its own line (``jupp check`` and every run)."""
    issues: list[Issue] = []
    for root in ("agents", "world_agents"):
        stack = [((root, n), d) for n, d in getattr(comp, root, {}).items()]
        while stack:
            path, decl = stack.pop()
            stack += [((*path, "children", n), d) for n, d in decl.children.items()]
            issues += _check_agent(comp, path, decl)
    return issues


def _check_agent(comp: Any, path: tuple, decl: Any) -> list[Issue]:
    from framework.sequence import Sequence  # the behavior module imports these models

    kind = registry.AGENT_KINDS.get(decl.kind) if decl.kind in registry.AGENT_KINDS else None
    sensors = sorted({*decl.sensors, *(getattr(kind, "sensors_spec", None) or {})})
    enabled = [n for n, d in decl.behaviors.items() if d.enabled]
    out: list[Issue] = []
    for bname, d in decl.behaviors.items():
        if not d.enabled or d.type not in registry.BEHAVIORS:
            continue
        cls = registry.BEHAVIORS.get(d.type)
        if not (isinstance(cls, type) and issubclass(cls, Sequence)):
            continue
        try:
            params = cls.Params.model_validate(d.params)
        except Exception:
            continue  # reported by the params validation
        base = (*path, "behaviors", bname, "params", "steps")
        others = [n for n in enabled if n != bname]
        for i, s in enumerate(params.steps):
            for r, name in enumerate(s.release):
                if name not in others:
                    out.append(comp.source.issue(
                        (*base, i, "release", r), "an enabled behavior of the same agent "
                        f"({', '.join(others) or 'none'})", repr(name), closest(name, others)))
            for j, c in enumerate(s.conditions()):
                at = (*base, i, "until", j)  # a single mapping: the line of `until`
                if c.completed is not None and c.completed not in others:
                    out.append(comp.source.issue(
                        (*at, "completed"), "an enabled behavior of the same agent "
                        f"({', '.join(others) or 'none'})", repr(c.completed),
                        closest(c.completed, others)))
                elif c.sensor is not None and c.sensor not in sensors:
                    out.append(comp.source.issue(
                        (*at, "sensor"), f"a sensor of agent {path[-1]!r} "
                        f"({', '.join(sensors) or 'none'})", repr(c.sensor),
                        closest(c.sensor, sensors)))
    return out
