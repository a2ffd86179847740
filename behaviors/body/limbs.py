"""Which child of the trunk is the left leg: declared data of the behaviors that write the limbs.

The gait equations and the keyframe motions compute a pair of legs and a pair of arms in
(left, right) order. The trunk's per-child actuators ``leg_command`` / ``arm_command`` have one
row per child that reads them, in YAML order, and say nothing about sides. So a behavior that
writes limbs by side names its children in its params (:class:`LegNames`, :class:`ArmNames`,
``legs: {left: left_leg, right: right_leg}``) and declares which params these are in
``limb_params`` (param -> per-child actuator). The limbs themselves carry no ``side``.

A name that is not a child of the behavior's agent reading that actuator is a composition error
at the param's YAML line: :func:`check_limb_names` is a registered composition check
(``jupp check`` and every run path that calls :func:`framework.build.run_checks`), and
:func:`side_rows` raises the same error at setup for a build that skipped the checks.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from framework import register_check, registry
from framework.errors import ConfigError, Issue, KeyPath, closest

SIDES = ("left", "right")


class _SideNames(BaseModel):
    model_config = ConfigDict(extra="forbid")
    left: str
    right: str


class LegNames(_SideNames):
    """The trunk's children that are the left and the right leg."""

    left: str = Field("left_leg", description="the trunk's child agent that is the left leg")
    right: str = Field("right_leg", description="the trunk's child agent that is the right leg")


class ArmNames(_SideNames):
    """The trunk's children that are the left and the right arm."""

    left: str = Field("left_arm", description="the trunk's child agent that is the left arm")
    right: str = Field("right_arm", description="the trunk's child agent that is the right arm")


class WritesLimbs:
    """Mixin of a behavior whose params name limbs: param name -> per-child actuator."""

    limb_params: ClassVar[dict[str, str]] = {}


def _registered(reg: registry.Registry, name: str) -> Any:
    """The registered class, or None (an unknown name is reported by the validation)."""
    return reg.get(name) if name in reg else None


def _readers_of(decl: Any, actuator: str) -> list[str]:
    """Children of an agent declaration that read ``actuator`` (kind or enabled behaviors)."""
    out = []
    for name, child in decl.children.items():
        if not child.enabled:
            continue
        classes = [_registered(registry.AGENT_KINDS, child.kind)]
        classes += [_registered(registry.BEHAVIORS, b.type)
                    for b in child.behaviors.values() if b.enabled]
        if any(c is not None and actuator in c.config_reads for c in classes):
            out.append(name)
    return out


def _issue(comp: Any, path: KeyPath, actuator: str, name: str, readers: list[str]) -> Issue:
    return comp.source.issue(
        path, f"a child agent that reads {actuator!r} ({', '.join(readers) or 'none'})",
        repr(name), suggestion=closest(name, readers))


def _walk(agents: dict[str, Any], path: KeyPath) -> Any:
    for name, decl in agents.items():
        p = (*path, name)
        yield p, decl
        yield from _walk(decl.children, (*p, "children"))


@register_check
def check_limb_names(comp: Any) -> list[Issue]:
    """Every ``limb_params`` name of every enabled behavior is a child reading the actuator."""
    issues: list[Issue] = []
    for path, decl in _walk(comp.agents, ("agents",)):
        if not decl.enabled:
            continue
        for bname, bdecl in decl.behaviors.items():
            cls = _registered(registry.BEHAVIORS, bdecl.type) if bdecl.enabled else None
            limb_params = getattr(cls, "limb_params", None)
            if not limb_params:
                continue
            try:
                params = cls.Params(**bdecl.params)
            except ValidationError:
                continue  # reported by the params validation itself
            for param, actuator in limb_params.items():
                readers = _readers_of(decl, actuator)
                for side in SIDES:
                    name = getattr(getattr(params, param), side)
                    if name not in readers:
                        issues.append(_issue(comp, (*path, "behaviors", bname, "params", param,
                                                    side), actuator, name, readers))
    return issues


def side_rows(behavior: Any, param: str) -> np.ndarray:
    """Rows of the named limbs in the per-child actuator, (left, right) order.

    Raises ConfigError (the param's YAML line) for a name without a row."""
    actuator = type(behavior).limb_params[param]
    agent = behavior.agent
    slots = agent.slots(actuator)
    names = getattr(behavior.params, param)
    rows = []
    for side in SIDES:
        name = getattr(names, side)
        if name not in slots:
            comp = agent.runtime.composition
            path = (*_decl_path(comp.agents, agent.name), "behaviors", behavior.name, "params",
                    param, side)
            raise ConfigError([_issue(comp, path, actuator, name, list(slots))])
        rows.append(slots[name])
    return np.array(rows, dtype=np.int64)


def _decl_path(agents: dict[str, Any], name: str) -> KeyPath:
    for path, _ in _walk(agents, ("agents",)):
        if path[-1] == name:
            return path
    return ("agents",)
