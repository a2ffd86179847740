"""Loading a composition: YAML -> merged dict -> validated :class:`Composition`.

``load_composition(path)`` runs, in order:

1. :func:`framework.yamlio.load_yaml`: safe parse with line marks, ``!include``, ``extends``;
   then :func:`framework.adoption.adopt_roots` moves adopted root agents below their adopter;
2. plugins: the ``jupp.plugins`` entry points, then the file's ``plugins:`` modules, so every
   name the file uses is registered before it is checked. A ``plugins:`` module is looked up
   on ``sys.path`` (PYTHONPATH, installed packages) and then in the directory of the YAML
   file that lists it (appended to ``sys.path``, so it never shadows an installed module): a
   team keeps ``my_behaviors.py`` next to its composition and runs ``jupp run comp.yaml``
   from anywhere;
3. the top-level keys: framework keys (:mod:`framework.schema`) or registered sections;
   anything else is an error with the closest known key;
4. pydantic validation of the framework part and of every registered section;
5. semantic validation (:mod:`framework.validate`): registered names with suggestions, typed
   parameters, sensor sources, inhibition DAG, actuator writes; when step 4 refused entries,
   on the tree without them (:mod:`framework.hints`), so one run reports every error.

All issues of steps 3-5 are collected and raised together as one :class:`ConfigError`.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from framework import registry
from framework.adoption import adopt_roots
from framework.errors import (
    INVALID,
    ConfigError,
    Issue,
    KeyPath,
    SourceMap,
    closest,
    describe,
)
from framework.schema import FRAMEWORK_KEYS, CompositionDecl
from framework.yamlio import load_yaml


@dataclass
class Composition:
    """A loaded, validated composition. ``section(name)`` gives a registered section's model."""

    path: str
    data: dict[str, Any]
    source: SourceMap
    decl: CompositionDecl
    sections: dict[str, BaseModel] = field(default_factory=dict)

    @property
    def agents(self) -> dict[str, Any]:
        return self.decl.agents

    @property
    def world_agents(self) -> dict[str, Any]:
        """The world-level agents (``world_agents:``), built into a runtime of their own."""
        return self.decl.world_agents

    @property
    def run(self) -> Any:
        return self.decl.run

    def section(self, name: str) -> Any:
        """The validated model of a registered section (``robot``, ``world``, ``run.physics``),
        or None when the file does not have it."""
        return self.sections.get(name)


_BOUNDS = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")


def _raw_at(raw: Any, loc: tuple[Any, ...]) -> Any:
    for key in loc:
        try:
            raw = raw[key]
        except (KeyError, IndexError, TypeError):
            return None
    return raw


def pydantic_issues(
    exc: ValidationError, prefix: KeyPath, smap: SourceMap, model: type[BaseModel] | None = None,
    raw: Any = None,
) -> list[Issue]:
    """Turn pydantic errors into issues with marks, expected/found and key suggestions.

    ``raw``: the YAML value that was validated; a bound broken by a value written with a unit
    (``latency: 1e6 s``, converted to SI before the bound is checked) is reported with the text
    as written, and the bound said to be in SI units."""
    out = []
    for err in exc.errors():
        loc = tuple(err["loc"])
        path = (*prefix, *loc)
        etype = err["type"]
        found = "nothing" if etype == "missing" else describe(err.get("input"))
        written = _raw_at(raw, loc) if etype in _BOUNDS else None
        suggestion = None
        if etype == INVALID:  # framework.errors.invalid(): the validator wrote both halves
            ctx = err.get("ctx") or {}
            if "key" in ctx:
                path = (*path, ctx["key"])
            out.append(
                smap.issue(
                    path, str(ctx["expected"]), str(ctx["found"]), note=str(ctx.get("note", ""))
                )
            )
            continue
        if etype == "extra_forbidden":
            allowed = _fields_at(model, loc[:-1]) if model is not None else []
            expected = "one of the keys " + ", ".join(allowed) if allowed else "no such key"
            found = f"unknown key {loc[-1]!r}"
            suggestion = closest(str(loc[-1]), allowed)
        elif etype == "missing":
            expected = f"the required key {loc[-1]!r}" if loc else "a value"
        else:
            msg = err["msg"]
            for lead in ("Input should be ", "Value error, ", "Assertion failed, "):
                if msg.startswith(lead):
                    msg = msg[len(lead) :]
            expected = msg
            if isinstance(written, str) and not isinstance(err.get("input"), str):
                expected, found = f"{msg} (SI units)", repr(written)
        out.append(smap.issue(path, expected, found, suggestion))
    return out


def _fields_at(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> list[str]:
    """Field names of the model reached by walking ``loc`` through a model's annotations."""
    tp: Any = model
    i = 0
    while i <= len(loc):
        origin = typing.get_origin(tp)
        if origin is typing.Union or str(origin) == "<class 'types.UnionType'>":
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            tp = args[0] if args else None
            continue
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            if i == len(loc):
                return sorted(tp.model_fields)
            f = tp.model_fields.get(str(loc[i]))
            if f is None:
                return []
            tp = f.annotation
            i += 1
            continue
        if origin in (dict, list, tuple):
            args = typing.get_args(tp)
            tp = args[-1] if args else None
            if i == len(loc):
                return []
            i += 1
            continue
        return []
    return []


def load_composition(path: str | Path, *, entry_points: bool = True) -> Composition:
    """Load and validate a composition (or robot) file; raises :class:`ConfigError`."""
    data, smap = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError([smap.issue((), "a mapping of top-level keys", describe(data))])
    if not data:  # nothing to check or run: refused, so `jupp check` and `jupp run` agree
        raise ConfigError([smap.issue((), "a composition with at least one top-level key",
                                      "an empty file")])
    issues: list[Issue] = adopt_roots(data, smap)
    if entry_points:
        try:
            registry.load_entry_point_plugins()
        except registry.PluginError as exc:
            issues.append(smap.issue((), "importable jupp.plugins entry points", str(exc)))
    plugins = data.get("plugins", [])
    if isinstance(plugins, list):
        for i, mod in enumerate(plugins):
            if not isinstance(mod, str):
                continue  # the schema reports it
            m = smap.mark(("plugins", i))
            here = Path(m.file).resolve().parent if m else Path(path).resolve().parent
            try:
                registry.load_module(mod, search_dir=here)
            except registry.PluginError as exc:
                cause = exc.__cause__
                missing = isinstance(cause, ModuleNotFoundError) and cause.name is not None
                missing = missing and mod.split(".")[0] == str(cause.name).split(".")[0]
                issues.append(
                    smap.issue(
                        ("plugins", i),
                        "an importable module",
                        registry.exit_text(cause) if cause is not None else str(exc),
                        note=f"plugins are imported from sys.path (PYTHONPATH, installed "
                        f"packages) and the directory of the file that lists them ({here})"
                        if missing
                        else "",
                    )
                )

    top_sections = {n.split(".")[0] for n in registry.SECTIONS.names()}
    known = sorted(set(FRAMEWORK_KEYS) | top_sections)
    fw_part: dict[str, Any] = {}
    section_parts: dict[str, Any] = {}
    for key, value in data.items():
        if key in FRAMEWORK_KEYS:
            fw_part[key] = value
        elif key in top_sections:
            section_parts[key] = value
        else:
            issues.append(
                smap.issue(
                    (key,),
                    "one of the top-level keys " + ", ".join(known),
                    f"unknown key {key!r}",
                    closest(str(key), known),
                )
            )

    decl = None
    try:
        decl = CompositionDecl.model_validate(fw_part)
    except ValidationError as exc:
        from framework.hints import hint, not_an_echo, prune_invalid
        from framework.validate import validate_agents

        issues += [hint(i, data) for i in pydantic_issues(exc, (), smap, CompositionDecl)]
        # the rest of the tree is checked in the same run (framework/hints.py)
        partial, pruned = prune_invalid(CompositionDecl, fw_part, exc)
        if partial is not None:
            issues += filter(not_an_echo(pruned), validate_agents(partial, smap))

    sections: dict[str, BaseModel] = {}
    for name, model in registry.SECTIONS.items():
        parts = name.split(".")
        value: Any = section_parts if parts[0] in section_parts else fw_part
        for p in parts:
            value = value.get(p) if isinstance(value, dict) else None
        if value is None:
            continue
        try:
            sections[name] = model.model_validate(value)
        except ValidationError as exc:
            issues += pydantic_issues(exc, tuple(parts), smap, model, raw=value)
    if decl is not None and decl.run.physics and "run.physics" not in registry.SECTIONS:
        issues.append(
            smap.issue(
                ("run", "physics"),
                "no physics options (no plugin registered a run.physics schema)",
                describe(decl.run.physics),
            )
        )
    if decl is not None:
        from framework.validate import validate_agents

        issues += validate_agents(decl, smap)
    if issues:
        raise ConfigError(issues)
    assert decl is not None
    return Composition(path=str(path), data=data, source=smap, decl=decl, sections=sections)
