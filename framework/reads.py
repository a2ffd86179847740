"""Declared reads and backend capabilities, resolved at build time (part of :mod:`framework.build`).

Agent kinds and behaviors declare what they read: ``config_reads`` (the parent agent's
actuators, ``self.config[name]``) and ``sensor_reads`` (their own layer's sensors), each a
:class:`framework.values.ValueSpec` or an optional :class:`framework.values.ReadSpec`. The
builder checks every declaration once, against the value specs the composition builds (kind
defaults plus YAML), before any storage is wired:

* the value exists (an optional read may be absent),
* shape and dtype are equal (for a parent's ``per_child`` actuator: the shape of one row),
* unit, frame and field names agree where both sides declare them.

A mismatch is a :class:`framework.errors.ConfigError` at the YAML declaration of the reader
(the agent, or ``behaviors.<name>`` of its agent), so ``jupp check`` reports it with file and
line. Reading a value declared nowhere still works (``self.config`` is the parent's dict); only
what is declared is checked, and only per-child rows depend on the declarations: a parent's
per-child actuator has a row for each child that declares it in ``config_reads`` (its kind or
one of its behaviors), in YAML order.

``requires_capabilities`` names backend features beyond the :class:`framework.backend.Backend`
contract (``"world"``, ``"push"``); the builder checks them against ``backend.capabilities``
when it builds for a real run (``jupp check`` builds without a robot and skips this check).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from framework import registry
from framework.errors import KeyPath
from framework.values import ReadSpec, ValueSpec

if TYPE_CHECKING:
    from framework.build import Node
    from framework.runtime import Runtime


def describe_spec(spec: ValueSpec) -> str:
    """``shape (3,), m/s|m/s|rad/s``: what a value is, for error messages."""
    parts = [f"shape {tuple(spec.shape)}" if spec.shape else "a scalar"]
    if spec.dtype != "float":
        parts.append(spec.dtype)
    unit = spec.unit or (
        "|".join(spec.fields.values()) if spec.fields and any(spec.fields.values()) else ""
    )
    if unit:
        parts.append(unit)
    if spec.frame:
        parts.append(f"frame {spec.frame}")
    if spec.fields:
        parts.append("fields " + ", ".join(spec.fields))
    return ", ".join(parts)


def mismatch(want: ValueSpec, have: ValueSpec, row_shape: tuple[int, ...]) -> str | None:
    """Why ``have`` (row shape ``row_shape``) does not satisfy the read ``want``, or None."""
    if tuple(want.shape) != tuple(row_shape):
        return f"shape {tuple(row_shape)}"
    if want.dtype != have.dtype:
        return f"dtype {have.dtype}"
    if want.unit and have.unit and want.unit != have.unit:
        return f"unit {have.unit!r}"
    if want.frame and have.frame and want.frame != have.frame:
        return f"frame {have.frame!r}"
    if want.fields and have.fields and list(want.fields) != list(have.fields):
        return "fields " + ", ".join(have.fields)
    if want.fields and have.fields:
        for f, u in want.fields.items():
            if u and have.fields[f] and u != have.fields[f]:
                return f"field {f!r} in {have.fields[f]!r}"
    return None


def is_optional(spec: ValueSpec) -> bool:
    return isinstance(spec, ReadSpec) and spec.optional


class Reads:
    """Builder mixin: who reads what, checked once per build (see the module docstring)."""

    # provided by Builder
    nodes: list[Node]
    rt: Runtime
    fail: Callable[[KeyPath, str, str], None]
    check_capabilities: bool

    def _readers(self, node: Node) -> list[tuple[KeyPath, str, Any]]:
        """(YAML path of the declaration, reader name, class) of the node's kind and behaviors."""
        cls = registry.AGENT_KINDS.get(node.decl.kind)
        out: list[tuple[KeyPath, str, Any]] = [(node.path, f"kind {node.decl.kind!r}", cls)]
        for bname, d in node.decl.behaviors.items():
            if d.enabled:
                out.append(
                    ((*node.path, "behaviors", bname), bname, registry.BEHAVIORS.get(d.type))
                )
        return out

    @staticmethod
    def _sensor_reads(node: Node, path: KeyPath, cls: Any) -> Mapping[str, ValueSpec | None]:
        """A kind's ``sensor_reads``; a behavior's ``sensor_reads_for`` its params."""
        if path == node.path:
            return cls.sensor_reads
        return cls.sensor_reads_for(cls.Params.model_validate(node.decl.behaviors[path[-1]].params))

    def config_reads_of(self, node: Node) -> dict[str, ValueSpec]:
        """Every parent actuator the node's kind or behaviors read (first declaration wins)."""
        out: dict[str, ValueSpec] = {}
        for _, _, cls in self._readers(node):
            for k, spec in cls.config_reads.items():
                out.setdefault(k, spec)
        return out

    def _check_reads(self) -> None:
        for node in self.nodes:
            for path, who, cls in self._readers(node):
                for name, want in cls.config_reads.items():
                    self._check_config_read(node, path, who, name, want)
                for name, want in self._sensor_reads(node, path, cls).items():
                    have = node.sensor_specs.get(name)
                    if want is None:  # the behavior checks it itself (setup)
                        continue
                    if have is None:
                        if not is_optional(want):
                            self.fail(
                                path,
                                f"agent {node.name!r} to have sensor {name!r} "
                                f"({describe_spec(want)}) that {who} reads",
                                "no such sensor (sensors: "
                                + (", ".join(node.sensor_specs) or "none")
                                + "); declare it under `sensors:`",
                            )
                        continue
                    why = mismatch(want, have, tuple(have.shape))
                    if why:
                        self.fail(
                            path,
                            f"sensor {name!r} of {node.name!r} to be {describe_spec(want)} "
                            f"(what {who} reads)",
                            f"{why} ({describe_spec(have)})",
                        )
            if self.check_capabilities:
                self._check_caps(node)

    def _check_config_read(
        self, node: Node, path: KeyPath, who: str, name: str, want: ValueSpec
    ) -> None:
        p = node.parent
        if p is None:
            if not is_optional(want):
                self.fail(
                    path,
                    f"a parent agent with actuator {name!r} ({describe_spec(want)}) that "
                    f"{who} reads",
                    f"{node.name!r} is a root agent (no parent)",
                )
            return
        have = p.actuator_specs.get(name)
        if have is None:
            if not is_optional(want):
                self.fail(
                    path,
                    f"the parent agent {p.name!r} to have actuator {name!r} "
                    f"({describe_spec(want)}) that {who} reads",
                    "no such actuator (parent actuators: "
                    + (", ".join(p.actuator_specs) or "none")
                    + ")",
                )
            return
        why = mismatch(want, have, tuple(have.shape))
        if why:
            kind = "per-child rows" if getattr(have, "per_child", False) else "actuator"
            self.fail(
                path,
                f"{kind} {name!r} of the parent {p.name!r} to be {describe_spec(want)} "
                f"(what {who} reads)",
                f"{why} ({describe_spec(have)})",
            )

    def _check_caps(self, node: Node) -> None:
        backend = self.rt.backend
        caps = backend.capabilities
        for path, who, cls in self._readers(node):
            for cap in cls.requires_capabilities:
                if cap not in caps:
                    self.fail(
                        path,
                        f"a backend with capability {cap!r} (required by {who} of "
                        f"{node.name!r})",
                        f"{type(backend).__name__}, capabilities: "
                        + (", ".join(sorted(caps)) or "none"),
                    )
