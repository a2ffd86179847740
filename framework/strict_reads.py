"""Strict reads: a run in which reading an undeclared value is an error.

The builder checks every *declared* read (:mod:`framework.reads`), but a declaration that
forgets a value it reads would go unnoticed: ``self.sensors`` and ``self.config`` are the
layer's plain dicts, chosen for the hot path. A strict run closes that gap. Each behavior's
``sensors`` and ``config``, and each agent's ``config``, become a :class:`DeclaredValues`
mapping that lets through only the names its class declares in ``sensor_reads`` /
``config_reads``; anything else raises :class:`UndeclaredReadError`, which the layer never
contains (it is a defect of the code, not a runtime fault).

Strict mode costs one Python call per read, so it is off by default; ``Runtime(...,
strict_reads=True)`` turns it on, and so does the environment variable ``JUPP_STRICT_READS=1``
(the test suite sets it, so every scenario test also checks that the code it runs declares
what it reads). What is not checked: an agent's own ``sensors`` (it fills them itself) and a
layer's ``actuators`` (its own values, current).
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from framework.layer import Layer

#: environment variable that makes ``Runtime`` strict by default
ENV = "JUPP_STRICT_READS"


def strict_by_default() -> bool:
    """True when ``JUPP_STRICT_READS`` is set to 1/true/yes."""
    return os.environ.get(ENV, "").strip().lower() in ("1", "true", "yes")


class UndeclaredReadError(RuntimeError):
    """Code read a value its class does not declare (strict runs only)."""


class DeclaredValues(Mapping[str, Any]):
    """A read-through view of ``live`` restricted to the declared names."""

    __slots__ = ("_decl", "_live", "_names", "_who")

    def __init__(self, live: Mapping[str, Any], names: frozenset[str], who: str, decl: str):
        self._live = live
        self._names = names
        self._who = who
        self._decl = decl

    def _refuse(self, key: object) -> UndeclaredReadError:
        declared = ", ".join(sorted(self._names)) or "nothing"
        return UndeclaredReadError(
            f"{self._who} reads {key!r}, which it does not declare in `{self._decl}` "
            f"(declared: {declared})"
        )

    def __getitem__(self, key: str) -> Any:
        if key not in self._names:
            raise self._refuse(key)
        return self._live[key]

    def __contains__(self, key: object) -> bool:
        if key not in self._names:
            raise self._refuse(key)
        return key in self._live

    def __iter__(self) -> Iterator[str]:
        return (k for k in self._live if k in self._names)

    def __len__(self) -> int:
        return sum(1 for k in self._live if k in self._names)


def restrict(layers: list[Layer]) -> None:
    """Give every agent and behavior of ``layers`` its declared view (after the build)."""
    for ly in layers:
        agent = ly.agent
        kind = type(agent)
        agent.config = DeclaredValues(  # type: ignore[assignment]
            agent.config, frozenset(kind.config_reads), f"agent {agent.name!r} ({kind.__name__})",
            "config_reads")
        for b in ly.behaviors:
            cls = type(b)
            who = f"behavior {agent.name}/{b.name} ({b.type_name})"
            b.config = DeclaredValues(b.config, frozenset(cls.config_reads), who, "config_reads")
            b.sensors = DeclaredValues(  # type: ignore[assignment]
                b.sensors, frozenset(cls.sensor_reads_for(b.params)), who, "sensor_reads")
