"""Where a thing belongs, and every error at once: the loader's help beyond "expected X".

Two mistakes of a newcomer produce errors whose text is true but does not help:

* an override in the wrong place (``gait:`` under the robot, where the robot file has it under
  the trunk) merges into a new, incomplete entry: "expected the required key 'type'". The
  note says where the name lives in the merged composition and which layer its type belongs
  in (:func:`framework.describe.behavior_home`, from what the behavior writes);
* one structural error (a missing ``type``) made the whole tree unusable, so the semantic
  checks (names, sources, inhibitions) never ran and their errors appeared one fix later.
  :func:`prune_invalid` drops the entries pydantic refused, so the loader validates the rest
  and reports its errors in the same run; errors that only echo a dropped entry (an
  inhibition of it) are left out.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterator
from typing import Any

from pydantic import BaseModel, ValidationError

from framework.errors import Issue, KeyPath, format_path

#: keys whose values map names to entries (an entry is what an error is pruned at)
CONTAINERS = ("agents", "world_agents", "children", "behaviors", "sensors", "actuators")


def _entries(data: Any, container: str, name: str, path: KeyPath = ()) -> Iterator[KeyPath]:
    """Paths ``(..., container, name)`` in the merged data, top-down."""
    if isinstance(data, dict):
        for k, v in data.items():
            here = (*path, k)
            if k == container and isinstance(v, dict) and name in v:
                yield (*here, name)
            yield from _entries(v, container, name, here)


def layer_note(type_name: str) -> str:
    """``'`gait` is a trunk-layer behavior'`` (its layer from what it writes), or ''."""
    from framework import registry
    from framework.describe import behavior_home

    if type_name not in registry.BEHAVIORS:
        return ""
    home = behavior_home(registry.BEHAVIORS.get(type_name))
    if not home:
        return ""
    return f"`{type_name}` is a {' or '.join(home)}-layer behavior"


def hint(issue: Issue, data: dict[str, Any]) -> Issue:
    """``issue`` with a note on where its entry belongs, when it is a missing ``type`` or
    ``kind`` of an entry that exists elsewhere in the tree or names a registered type."""
    path = issue.path
    if issue.note or len(path) < 3 or path[-1] not in ("type", "kind"):
        return issue
    container, name, key = path[-3], path[-2], path[-1]
    if container not in CONTAINERS or not isinstance(name, str):
        return issue
    here = tuple(path[:-1])
    elsewhere = []
    for p in _entries(data, container, name):
        entry = _at(data, p)
        if p != here and isinstance(entry, dict) and key in entry:
            elsewhere.append((p, entry[key]))
    notes = []
    if elsewhere:
        p, type_name = elsewhere[0]
        what = layer_note(str(type_name)) if key == "type" else ""
        where = f"the composition has `{name}` at {format_path(p)}"
        notes.append(f"{what}; {where}: override it there" if what else
                     f"{where}: override it there")
    elif key == "type":
        what = layer_note(name)
        if what:
            notes.append(f"{what}; a new behavior here needs `type: {name}` and a layer with "
                         "its actuators")
    if not notes:
        return issue
    issue.note = notes[0]
    return issue


def _at(data: Any, path: KeyPath) -> Any:
    for k in path:
        data = data[k]
    return data


def _entry_of(loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """The entry an error at ``loc`` is pruned at: the deepest (container, name) of it, else
    its top-level key."""
    for i in range(len(loc) - 1, 0, -1):
        if loc[i - 1] in CONTAINERS and isinstance(loc[i], str):
            return tuple(loc[: i + 1])
    return tuple(loc[:1])


def prune_invalid(model: type[BaseModel], data: dict[str, Any], exc: ValidationError,
                  rounds: int = 8) -> tuple[BaseModel | None, list[tuple[Any, ...]]]:
    """``model`` validated from ``data`` without the entries its errors are in (and those
    of later rounds), with the pruned paths; (None, paths) if that does not converge."""
    pruned: list[tuple[Any, ...]] = []
    data = copy.deepcopy(data)
    for _ in range(rounds):
        for err in exc.errors():
            loc = _entry_of(tuple(err["loc"]))
            if not loc or any(loc[: len(p)] == p for p in pruned):
                continue
            parent = data
            try:
                for k in loc[:-1]:
                    parent = parent[k]
                del parent[loc[-1]]
            except (KeyError, IndexError, TypeError):
                continue
            pruned.append(loc)
        try:
            return model.model_validate(data), pruned
        except ValidationError as again:
            exc = again
    return None, pruned


def not_an_echo(pruned: list[tuple[Any, ...]]) -> Callable[[Issue], bool]:
    """A filter: False for an issue inside a pruned entry or naming one (``'gait'``)."""
    names = {f"{p[-1]!r}" for p in pruned if p}

    def keep(issue: Issue) -> bool:
        path = tuple(issue.path)
        if any(path[: len(p)] == p for p in pruned):
            return False
        return not any(n in issue.expected or n in issue.found for n in names)

    return keep
