"""Configuration errors that point at the YAML text.

Every problem found while loading, validating or building a composition becomes one
:class:`Issue`: the file and line it comes from, the key path inside the document, what was
expected, what was found and, for a misspelt name, the closest registered name. A
:class:`ConfigError` carries all issues found in one pass, so `jupp check` reports every mistake
at once instead of one per run. Line information comes from :mod:`framework.yamlio`, which
records a mark for every key while parsing; code that builds on a loaded composition reports a
problem with :meth:`SourceMap.issue`, and the mark is looked up for it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

KeyPath = tuple[str | int, ...]


def format_path(path: KeyPath) -> str:
    """``("agents", "robot", "behaviors", 0)`` -> ``agents.robot.behaviors[0]``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<document>"


def closest(name: str, candidates: Iterable[str]) -> str | None:
    """The registered name closest to a typo, or None when nothing is reasonably close."""
    matches = difflib.get_close_matches(str(name), sorted(set(candidates)), n=1, cutoff=0.6)
    return matches[0] if matches else None


@dataclass(frozen=True)
class Mark:
    """Where a key or value stands in a YAML file (line is 1-based)."""

    file: str
    line: int
    column: int = 1


@dataclass
class Issue:
    """One configuration problem; ``str(issue)`` is the line `jupp check` prints."""

    path: KeyPath
    expected: str
    found: str
    file: str = "<unknown>"
    line: int = 0
    suggestion: str | None = None
    note: str = ""
    column: int = 0  # 1-based; set where it helps (YAML syntax errors), 0 = not shown

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        if self.line and self.column:
            where += f":{self.column}"
        text = f"{where}: {format_path(self.path)}: expected {self.expected}, found {self.found}"
        if self.suggestion:
            text += f" (did you mean {self.suggestion!r}?)"
        if self.note:
            text += f" [{self.note}]"
        return text


class ConfigError(Exception):
    """A composition (or robot file) is invalid; ``issues`` lists every problem found."""

    def __init__(self, issues: Sequence[Issue]):
        self.issues = list(issues)
        super().__init__("\n".join(str(i) for i in self.issues))


@dataclass
class SourceMap:
    """Key path -> :class:`Mark`, merged over all files of a composition (later files win).

    ``issue()`` attaches the mark of the deepest known prefix of the path, so an error about a
    value that a default filled in still points at the nearest key the user wrote.
    """

    marks: dict[KeyPath, Mark] = field(default_factory=dict)
    default_file: str = "<unknown>"

    def mark(self, path: KeyPath) -> Mark | None:
        path = tuple(path)
        while True:
            m = self.marks.get(path)
            if m is not None or not path:
                return m
            path = path[:-1]

    def issue(
        self,
        path: KeyPath,
        expected: str,
        found: str,
        suggestion: str | None = None,
        note: str = "",
    ) -> Issue:
        m = self.mark(path)
        return Issue(
            path=tuple(path),
            expected=expected,
            found=found,
            file=m.file if m else self.default_file,
            line=m.line if m else 0,
            suggestion=suggestion,
            note=note,
        )


INVALID = "jupp_invalid"


def invalid(
    expected: str, found: str, key: str | int | None = None, note: str = ""
) -> Exception:
    """An error to raise inside a pydantic validator that states expected and found itself.

    ``raise invalid("off_at < on_at", "off_at 0.6 >= on_at 0.3", key="off_at")`` in a model
    validator becomes the issue ``...hysteresis.off_at: expected off_at < on_at, found off_at
    0.6 >= on_at 0.3`` (``key`` extends the key path so the line is the key's own; ``note`` is
    printed in brackets after it), instead of pydantic's message with the input dict as "found".
    """
    from pydantic_core import PydanticCustomError

    ctx: dict[str, object] = {"expected": expected, "found": found}
    if key is not None:
        ctx["key"] = key
    if note:
        ctx["note"] = note
    return PydanticCustomError(INVALID, "{expected} (found {found})", ctx)


def describe(value: object) -> str:
    """A short rendering of a found value for an error message."""
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{type(value).__name__} {text}" if not isinstance(value, str) else text
