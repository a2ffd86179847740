"""``adopts:``: a root agent that puts other root agents of the same file below itself.

A layer above a whole robot (a team layer: Behnke-Rojas' top level, which configures the robot
agent as the robot agent configures its body parts) would otherwise need a copy of the robot's
entire tree under its ``children:``, because merging (``extends:``) combines mappings at the same
key path and never moves one. With ``adopts`` the robot file keeps its tree where it is and a
fragment adds the level above it::

    agents:
      team:
        kind: team
        period_s: 0.096
        adopts: [jupp]        # jupp (from robots/jupp.yaml) becomes team's child

Done on the merged YAML, before validation: the adopted roots move under the adopter's
``children:`` and their source marks move with them, so every later step (validation, build,
checks, recording) sees one ordinary tree, and a mistake inside the robot's tree is still
reported at the line the user wrote (under the key path of its new place). Only a root adopts,
only roots are adopted, and an adopted root adopts nothing itself (one level, no cycles).
"""

from __future__ import annotations

from typing import Any

from framework.errors import Issue, SourceMap, closest, describe

KEY = "adopts"


def adopt_roots(data: dict[str, Any], smap: SourceMap, section: str = "agents") -> list[Issue]:
    """Move the roots that a root of ``data[section]`` adopts below it (in place, marks too);
    returns the problems (each at the ``adopts`` entry that caused it)."""
    roots = data.get(section)
    if not isinstance(roots, dict):
        return []
    issues: list[Issue] = []
    moves: list[tuple[str, str]] = []
    taken: dict[str, str] = {}
    for name, decl in roots.items():
        if not isinstance(decl, dict) or KEY not in decl:
            continue
        wanted = decl[KEY]
        if not isinstance(wanted, list) or not all(isinstance(w, str) for w in wanted):
            continue  # the schema reports the type (a list of agent names)
        for i, child in enumerate(wanted):
            where = (section, name, KEY, i)
            others = [n for n in roots if n != name]
            if child == name or child not in roots:
                issues.append(smap.issue(where, f"another root agent of {section}: ("
                                         + (", ".join(others) or "none") + ")", repr(child),
                                         closest(child, others)))
            elif child in taken:
                issues.append(smap.issue(where, "a root no other agent adopts ("
                                         f"{taken[child]!r} adopts {child!r})", repr(child)))
            elif isinstance(roots[child], dict) and roots[child].get(KEY):
                issues.append(smap.issue(where, "a root that adopts nothing itself (one level "
                                         "above a tree)", f"{child!r}, which adopts "
                                         + describe(roots[child][KEY])))
            elif isinstance(decl.get("children"), dict) and child in decl["children"]:
                issues.append(smap.issue(where, f"a name that is not already a child of {name!r}",
                                         repr(child)))
            else:
                taken[child] = name
                moves.append((name, child))
    if issues:
        return issues
    for parent, child in moves:
        decl = roots[parent]
        kids = decl.get("children")
        if not isinstance(kids, dict):
            kids = decl["children"] = {}
        kids[child] = roots.pop(child)
        old, new = (section, child), (section, parent, "children", child)
        for path in [p for p in smap.marks if p[:2] == old]:
            smap.marks[new + path[2:]] = smap.marks.pop(path)
    return []
