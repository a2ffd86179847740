"""Cross-reference checks of a robot section: the problems no single field's schema can see.

:func:`semantic_issues` runs as the last validator of :class:`sim.schema.RobotSection` and
returns (key path inside ``robot``, expected, found) triples, which the framework turns into
issues with file and line. Rules for readable reports:

- one problem per mistake: a segment cycle is one problem (at its first member in file order,
  listing the loop), not one per segment above it; a missing root is not reported when a cycle
  explains it;
- a ``mirror: true`` entry's generated ``right_*`` twin repeats its original's mistake; that
  repeat is dropped (the original's key is already reported). A problem only the twin has (its
  mirrored name is missing) is reported at the original's key, saying which twin it is, since
  the user never wrote that name.
"""

from __future__ import annotations

import math

from sim.schema import HUMANOID_JOINTS, RobotSection, Segment, expand_mirrors

Problem = tuple[tuple[str | int, ...], str, object]


def semantic_issues(section: RobotSection) -> list[Problem]:
    """Cross-reference problems as (key path inside ``robot``, expected, found); empty = valid."""
    from framework.errors import closest

    out: list[Problem] = []

    def hint(name: str, names: object) -> str:
        best = closest(name, names)  # type: ignore[arg-type]
        return f" (did you mean {best!r}?)" if best else ""

    for table, items in (("segments", section.segments), ("joints", section.joints)):
        for name, item in items.items():
            if item.mirror and not name.startswith("left_"):
                out.append(((table, name, "mirror"),
                            "mirror: true only on a name starting 'left_'", name))
    for table, items in (("segments", section.segments), ("joints", section.joints)):
        for name, item in items.items():
            twin = "right_" + name[len("left_"):]
            if item.mirror and name.startswith("left_") and twin in items:
                # the generated twin would silently replace the written one (or the reverse)
                out.append(((table, twin), f"either mirror: true on {name!r} or an explicit "
                            f"{twin!r}, not both (set mirror: false on {name!r} to write "
                            "both sides)", twin))
    segs, joints = expand_mirrors(section)
    twins: list[tuple[Problem, str]] = []  # problems of generated right_* twins, with the name

    def add(table: str, name: str, key: str, expected: str, found: str) -> None:
        path = (*_origin(section, table, name), key)
        items = section.segments if table == "segments" else section.joints
        if name in items:
            out.append((path, expected, found))
        else:
            twins.append(((path, expected, found), name))

    cycles = _cycles(segs)
    roots = [n for n, s in segs.items() if s.parent is None]
    if len(roots) > 1 or (not roots and not cycles):  # no root at all: the cycle says why
        out.append((("segments",), "exactly one root segment (parent: null)",
                    f"roots {roots}" if roots else "none"))
    for name, s in segs.items():
        if s.parent is not None and s.parent not in segs:
            add("segments", name, "parent",
                "the name of a segment in robot.segments" + hint(s.parent, segs), s.parent)
    for cycle in cycles:  # one problem per cycle, at its first member in file order
        add("segments", cycle[0], "parent", "a parent chain that ends at the root segment "
            "(this one loops: " + " -> ".join((*cycle, cycle[0])) + ")",
            f"{segs[cycle[0]].parent!r}, a cycle of {len(cycle)} segment(s)")
    moved: dict[str, str] = {}
    for name, j in joints.items():
        if j.segment not in segs:
            add("joints", name, "segment",
                "the segment the joint moves, a name in robot.segments" + hint(j.segment, segs),
                j.segment)
        elif segs[j.segment].parent is None:
            add("joints", name, "segment",
                "a segment with a parent (the root cannot carry a joint)", j.segment)
        elif j.segment in moved:
            add("joints", name, "segment",
                f"a segment no other joint moves (joint {moved[j.segment]!r} already moves it)",
                j.segment)
        else:
            moved[j.segment] = name
        if j.servo not in section.servo_types:
            known = ", ".join(sorted(section.servo_types))
            add("joints", name, "servo", f"a servo type of robot.servo_types ({known})"
                + hint(j.servo, section.servo_types), j.servo)
    # A twin repeats its left original's mistake (left_shin -> right_shin): that problem is
    # already reported at the same key. A twin's own problem (its mirrored name is missing) is
    # reported, saying which twin it is, since the user never wrote that name.
    reported = {p[0] for p in out}
    for (path, expected, found), name in twins:
        if path not in reported:
            reported.add(path)
            out.append((path, f"(for {name!r}, the mirrored twin of {path[1]!r}) {expected}",
                        found))
    if section.kind == "humanoid":
        missing = [n for n in HUMANOID_JOINTS if n not in joints]
        if missing:
            out.append((("joints",), f"the 19 joints of a humanoid ({', '.join(HUMANOID_JOINTS)})",
                        f"missing {', '.join(missing)}"))
    for jname, q in section.stand_pose.items():
        if jname not in joints:
            out.append((("stand_pose", jname), "a joint name" + hint(jname, joints), jname))
        else:
            lo, hi = joints[jname].range
            if not lo <= q <= hi:
                out.append((("stand_pose", jname), f"an angle inside the joint range "
                            f"[{math.degrees(lo):.4g}, {math.degrees(hi):.4g}] deg",
                            f"{math.degrees(q):.4g} deg"))
    for key in ("accelerometer", "gyro", "compass", "camera"):
        seg = getattr(section.sensors, key).segment
        if seg not in segs:
            out.append((("sensors", key, "segment"), "a segment name" + hint(seg, segs), seg))
    total = sum(s.mass for s in segs.values())
    out = list(dict.fromkeys(out))  # a mirrored twin repeats its left original's problem
    if abs(total - section.mass) > 0.02 * section.mass:
        out.append((("mass",), f"the sum of the segment masses ({total:.3f} kg) within 2 %",
                    f"{section.mass:.3f} kg"))
    return out


def _cycles(segs: dict[str, Segment]) -> list[tuple[str, ...]]:
    """Each distinct cycle of the parent relation once, members in parent order, starting at the
    member that comes first in ``segs`` (file order). Segments that merely hang below a cycle
    are not cycles themselves."""
    order = {n: i for i, n in enumerate(segs)}
    found: dict[frozenset[str], tuple[str, ...]] = {}
    for name in segs:
        chain: list[str] = []
        at: dict[str, int] = {}
        p: str | None = name
        while p is not None and p in segs and p not in at:
            at[p] = len(chain)
            chain.append(p)
            p = segs[p].parent
        if p is None or p not in at:
            continue
        cyc = chain[at[p]:]
        key = frozenset(cyc)
        if key not in found:
            k = min(range(len(cyc)), key=lambda i: order[cyc[i]])
            found[key] = tuple(cyc[k:] + cyc[:k])
    return list(found.values())


def _origin(section: RobotSection, table: str, name: str) -> tuple[str, str]:
    """The key path a (possibly mirrored) entry was written under."""
    items = section.segments if table == "segments" else section.joints
    if name in items:
        return (table, name)
    left = "left_" + name[len("right_"):] if name.startswith("right_") else name
    return (table, left)
