"""Name registries: how YAML names become Python classes and functions.

Every package that provides behaviors, agent kinds, aggregators or sensor functions registers
them at import time with the decorators below; a composition then refers to them by name.
Plugins (user modules) register the same way: :func:`load_plugins` imports every module named
under the entry-point group ``jupp.plugins`` and every dotted module listed in a composition's
``plugins:`` key, so user code never has to edit the framework.

Registering a second object under a taken name is an error unless it is the same object (a
module imported twice, e.g. under pytest), because silently replacing a behavior would make
the meaning of a composition depend on import order.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel

T = TypeVar("T")


class Registry:
    """One namespace of registered names (``what`` names it in error messages)."""

    def __init__(self, what: str):
        self.what = what
        self._items: dict[str, Any] = {}

    def add(self, name: str, obj: Any) -> None:
        old = self._items.get(name)
        if old is not None and old is not obj and _qualname(old) != _qualname(obj):
            raise ValueError(f"{self.what} {name!r} is already registered by {_qualname(old)}")
        self._items[name] = obj

    def get(self, name: str) -> Any:
        return self._items[name]

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def names(self) -> list[str]:
        return sorted(self._items)

    def items(self) -> list[tuple[str, Any]]:
        return sorted(self._items.items())

    def remove(self, name: str) -> None:
        """Unregister (tests use this to clean up local registrations)."""
        self._items.pop(name, None)


def _qualname(obj: Any) -> str:
    return f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', repr(obj))}"


BEHAVIORS = Registry("behavior")
AGENT_KINDS = Registry("agent kind")
AGGREGATORS = Registry("aggregator")
SENSOR_FUNCTIONS = Registry("sensor function")
SECTIONS = Registry("composition section")
#: composition checks, in registration order (see :func:`register_check`)
CHECKS: list[Callable[[Any], Any]] = []
#: full builds `jupp check` runs after the checks pass (see :func:`register_build`)
BUILDS: list[Callable[[Any], Any]] = []


def register_behavior(name: str) -> Callable[[type[T]], type[T]]:
    """Class decorator: make a :class:`framework.behavior.Behavior` usable as ``type: name``."""

    def deco(cls: type[T]) -> type[T]:
        from framework.behavior import Behavior

        if not (isinstance(cls, type) and issubclass(cls, Behavior)):
            raise TypeError(f"@register_behavior({name!r}) needs a Behavior subclass, got {cls!r}")
        cls.type_name = name  # type: ignore[attr-defined]
        BEHAVIORS.add(name, cls)
        return cls

    return deco


def register_agent_kind(name: str) -> Callable[[type[T]], type[T]]:
    """Class decorator: make an :class:`framework.agent.Agent` subclass usable as ``kind: name``.

    Subclasses of :class:`framework.agent.AgentGroup` are batched: YAML agents of that kind with
    the same period (and depth, except leaves) become members of one group that ticks in one
    call (framework/grouping.py).
    """

    def deco(cls: type[T]) -> type[T]:
        from framework.agent import Agent

        if not (isinstance(cls, type) and issubclass(cls, Agent)):
            raise TypeError(f"@register_agent_kind({name!r}) needs an Agent subclass, got {cls!r}")
        cls.kind_name = name  # type: ignore[attr-defined]
        AGENT_KINDS.add(name, cls)
        return cls

    return deco


def register_aggregator(name: str) -> Callable[[type[T]], type[T]]:
    """Class decorator: an :class:`framework.sensors.Aggregator` usable as ``aggregate: name``."""

    def deco(cls: type[T]) -> type[T]:
        from framework.sensors import Aggregator

        if not (isinstance(cls, type) and issubclass(cls, Aggregator)):
            raise TypeError(f"@register_aggregator({name!r}) needs an Aggregator subclass")
        AGGREGATORS.add(name, cls)
        return cls

    return deco


def register_sensor_function(
    name: str,
    params: type[BaseModel] | None = None,
    bind: Callable[[list[Any], Any, Any], Any] | None = None,
    output: Any = None,
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Function decorator: ``function: name`` computes a sensor from other sensors of its layer.

    The function is called as ``fn(*inputs)``, or ``fn(*inputs, params=p)`` when a pydantic
    ``params`` model is given (the YAML ``params:`` are validated against it at load time).
    ``bind(input_specs, params, composition) -> params`` runs once at build time (see
    :mod:`framework.functions`); it may raise :class:`framework.functions.BindError`.
    ``output``: the :class:`framework.values.ValueSpec` of the result when it is fixed (the
    YAML sensor then needs no shape/dtype/unit/fields, and what it states must agree).
    """

    def deco(fn: Callable[..., Any]) -> Callable[..., Any]:
        fn.params_model = params  # type: ignore[attr-defined]
        fn.output = output  # type: ignore[attr-defined]
        if bind is not None:
            fn.bind = bind  # type: ignore[attr-defined]
        SENSOR_FUNCTIONS.add(name, fn)
        return fn

    return deco


def register_section(name: str, model: type[BaseModel]) -> None:
    """Let a package own the schema of a top-level composition key (sim/ owns robot, world).

    ``name`` may be dotted (``run.physics``) for a key nested in a framework-owned section.
    Unknown top-level keys stay errors: a key is accepted only if the framework or a registered
    section defines it.
    """
    SECTIONS.add(name, model)


def register_check(fn: Callable[[Any], Any]) -> Callable[[Any], Any]:
    """Register a composition check: ``fn(comp)`` -> an iterable of :class:`~framework.errors.Issue`
    (or None), or raise :class:`~framework.errors.ConfigError`.

    A package that registers sections uses it for validation that needs the whole composition
    but no running robot (duplicate robot names, physics rate vs control rates, joint names of
    joint agents against the robot file). :func:`framework.build.run_checks` runs every check
    and collects all their issues; ``jupp check`` (``check_build``) calls it after the
    robot-less build, and a run path calls it before building, so both report the same errors.
    A check must return quietly when the sections it looks at are absent. Usable as a
    decorator; registering the same function twice is a no-op (modules imported twice).
    """
    if not callable(fn):
        raise TypeError(f"register_check needs a callable, got {fn!r}")
    if all(_qualname(f) != _qualname(fn) for f in CHECKS):
        CHECKS.append(fn)
    return fn


def register_build(fn: Callable[[Any], Any]) -> Callable[[Any], Any]:
    """Register a full build: ``fn(comp)`` builds what a run of the composition would build
    (a simulator: the physics model, the backends, every runtime with its ``setup()``) and
    raises :class:`~framework.errors.ConfigError` for what fails, then discards it.

    ``jupp check`` runs every registered build after the robot-less build and the checks
    passed, so a file it accepts never fails ``jupp run`` on configuration grounds; the checks
    stay the fast path that needs no physics. A build must return quietly for a composition it
    does not run (no sections of its package). Registering the same function twice is a no-op.
    """
    if not callable(fn):
        raise TypeError(f"register_build needs a callable, got {fn!r}")
    if all(_qualname(f) != _qualname(fn) for f in BUILDS):
        BUILDS.append(fn)
    return fn


_loaded_plugins: set[str] = set()
PLUGIN_GROUP = "jupp.plugins"


class PluginError(ImportError):
    """A plugin module could not be imported (the message names it and the cause).

    A plugin that calls ``sys.exit()`` or raises ``KeyboardInterrupt`` while it is imported is
    a failed import too: letting ``SystemExit`` through would end ``jupp check`` or ``jupp run``
    with the plugin's exit status and not a word about which plugin did it.
    """


def exit_text(exc: BaseException) -> str:
    """What an exception from plugin code says, in one line; ``SystemExit`` and
    ``KeyboardInterrupt`` (which carry no message of their own) say what the code did."""
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r})"
    if isinstance(exc, KeyboardInterrupt):
        return "raised KeyboardInterrupt"
    return f"{type(exc).__name__}: {exc}"


def load_module(dotted: str, search_dir: str | Path | None = None) -> None:
    """Import one plugin module by dotted name (idempotent).

    ``search_dir`` (the directory of the composition that lists the plugin) is appended to
    ``sys.path`` first if it is not there yet: appended, not prepended, so a module of that
    name on PYTHONPATH or installed still wins and the directory only adds new names."""
    if dotted in _loaded_plugins:
        return
    if search_dir is not None:
        d = str(search_dir)
        if d not in sys.path:
            sys.path.append(d)
    try:
        importlib.import_module(dotted)
    except Exception as exc:
        raise PluginError(
            f"plugin {dotted!r} failed to import: {type(exc).__name__}: {exc}"
        ) from exc
    except (SystemExit, KeyboardInterrupt) as exc:
        raise PluginError(f"plugin {dotted!r} failed to import: {exit_text(exc)}") from exc
    _loaded_plugins.add(dotted)


def load_entry_point_plugins() -> list[str]:
    """Import every module registered under the ``jupp.plugins`` entry-point group.

    Returns the names loaded. A plugin whose import fails raises :class:`PluginError`.
    """
    loaded = []
    for ep in sorted(importlib.metadata.entry_points(group=PLUGIN_GROUP), key=lambda e: e.name):
        if ep.value in _loaded_plugins:
            continue
        try:
            ep.load()
        except (Exception, SystemExit, KeyboardInterrupt) as exc:
            raise PluginError(
                f"plugin {ep.name!r} ({ep.value}) from entry-point group {PLUGIN_GROUP!r} "
                f"failed to import: {exit_text(exc)}"
            ) from exc
        _loaded_plugins.add(ep.value)
        loaded.append(ep.value)
    return loaded


@dataclass(frozen=True)
class Declaration:
    """What one registered agent kind or behavior declares it reads, writes and requires."""

    what: str  # "agent kind" | "behavior"
    name: str
    cls: type
    config_reads: dict[str, Any]
    sensor_reads: dict[str, Any]
    writes: tuple[str, ...]  # behaviors: ``writes``; agent kinds: their default actuators
    requires_capabilities: tuple[str, ...]


def declarations() -> list[Declaration]:
    """Every registered agent kind and behavior with its declared reads and writes (kinds
    first, each sorted by name): lets a test walk all of them, e.g. to check that what one
    layer reads is what another declares."""
    out = []
    for name, cls in AGENT_KINDS.items():
        out.append(Declaration("agent kind", name, cls, dict(cls.config_reads),
                               dict(cls.sensor_reads), tuple(cls.actuators_spec),
                               tuple(cls.requires_capabilities)))
    for name, cls in BEHAVIORS.items():
        out.append(Declaration("behavior", name, cls, dict(cls.config_reads),
                               dict(cls.sensor_reads), tuple(cls.writes),
                               tuple(cls.requires_capabilities)))
    return out
