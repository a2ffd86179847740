"""Safe YAML loading with line tracking, ``!include`` and ``extends:`` deep merging.

Parsing uses ``yaml.SafeLoader`` only (no Python object tags). While constructing, every
mapping key and sequence item records a :class:`Mark` under its key path, so later validation
can name the file and line of any value. Two composition mechanisms:

``extends: base.yaml`` (or a list)
    the named files (relative to this file) are loaded first, merged left to right, and this
    file is deep-merged over them: mappings merge key by key, any other value (scalars, lists)
    replaces. ``!delete`` as a value removes the key inherited from a base. The merged marks
    keep, for each key, the file that last set it.
``!include other.yaml``
    the value is the whole content of another file (its own ``extends`` resolved), e.g. a
    shared leg subtree.

Cycles through ``extends``/``!include`` are errors (reported at the ``extends`` line or the
``!include`` value that closes them). Duplicate keys in one mapping are errors (YAML would
silently keep the last).

Aliases. ``*a`` inserts the anchored node again, so a few lines of nested aliases can expand to
billions of nodes (the "billion laughs" bomb). Before anything is constructed, the expanded size
of the document is computed from the composed node graph (memoized per node, so this costs one
pass over the text's nodes); above :data:`MAX_EXPANDED_NODES` the file is refused, naming the
alias use that expands most. A node that contains an alias of itself is refused too.

Bounds on the input itself, checked before the work they would cost: a file larger than
:data:`MAX_FILE_BYTES` is refused from its size alone (``stat``, then a read of at most that
many bytes, so a device that never ends, ``/dev/zero``, costs nothing either); only regular
files are read (a directory, a FIFO or a device named by ``extends:`` or ``!include`` is
reported at the line that names it); nesting deeper than :data:`MAX_DEPTH` is refused by the
composer at the node that goes too deep, long before the recursive composer and constructor
would exhaust the Python stack; ``extends:`` chains are at most :data:`MAX_EXTENDS_DEPTH` files
deep. A base named by ``extends:`` must hold a mapping (a list or plain text would otherwise
replace the whole composition).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from framework.errors import ConfigError, Issue, KeyPath, Mark, SourceMap


class Delete:
    """Value of a ``!delete`` tag: remove the inherited key when merging."""

    _inst: Delete | None = None

    def __new__(cls) -> Delete:
        if cls._inst is None:
            cls._inst = super().__new__(cls)
        return cls._inst

    def __repr__(self) -> str:
        return "!delete"


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")

#: expanded nodes (mapping keys, values and list items counted once per occurrence) a document
#: may have after aliases are expanded; the largest real composition has ~5 000
MAX_EXPANDED_NODES = 1_000_000
#: bytes a YAML file may have; the largest shipped file has ~25 kB, so this leaves room for
#: generated compositions while a runaway file is refused in microseconds, before parsing
MAX_FILE_BYTES = 2 * 1024 * 1024
#: mapping/list nesting a document may have; real compositions nest ~20 levels (agent trees
#: inside ``children:``), and the recursive composer would hit Python's stack near 330
MAX_DEPTH = 100
#: files in one ``extends:``/``!include`` chain (each level is one recursive load)
MAX_EXTENDS_DEPTH = 32


class _Recursive(Exception):
    def __init__(self, node: yaml.Node):
        self.node = node


class _Include:
    def __init__(self, target: str, mark: Mark):
        self.target, self.mark = target, mark


class _Loader(yaml.SafeLoader):
    """SafeLoader that records marks per key path and rejects duplicate keys."""

    def __init__(self, stream: str, filename: str):
        super().__init__(stream)
        self.filename = filename
        self.key_marks: dict[KeyPath, Mark] = {}
        self.issues: list[Issue] = []
        self.alias_uses: list[tuple[str, yaml.Mark, yaml.Node]] = []  # (anchor, where, node)
        self.depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        """Composer hook: remember where each alias is used (the node keeps only the anchor's
        position) so an oversized expansion can be reported at the alias; refuse nesting
        deeper than :data:`MAX_DEPTH` at the node that goes too deep."""
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            node = super().compose_node(parent, index)
            self.alias_uses.append((event.anchor, event.start_mark, node))
            return node
        if self.check_event(yaml.MappingStartEvent, yaml.SequenceStartEvent):
            if self.depth >= MAX_DEPTH:
                where = self.peek_event().start_mark
                raise ConfigError([Issue(
                    (), f"mappings and lists nested at most {MAX_DEPTH} deep",
                    f"a mapping or list at depth {self.depth + 1}", self.filename,
                    where.line + 1, column=where.column + 1)])
            self.depth += 1
            try:
                return super().compose_node(parent, index)
            finally:
                self.depth -= 1
        return super().compose_node(parent, index)

    def check_expansion(self, root: yaml.Node) -> None:
        """Refuse a document whose alias expansion exceeds :data:`MAX_EXPANDED_NODES` nodes
        or that is recursive, before constructing anything (see the module docstring)."""
        if not self.alias_uses:
            return
        size: dict[int, int] = {}
        active: set[int] = set()

        def expanded(node: yaml.Node) -> int:
            k = id(node)
            if k in size:
                return size[k]
            if k in active:
                raise _Recursive(node)
            n = 1
            if isinstance(node, yaml.SequenceNode | yaml.MappingNode):
                active.add(k)
                if isinstance(node, yaml.SequenceNode):
                    for item in node.value:
                        n += expanded(item)
                else:
                    for knode, vnode in node.value:
                        n += expanded(knode) + expanded(vnode)
                active.discard(k)
            size[k] = n
            return n

        try:
            total = expanded(root)
        except _Recursive as exc:
            anchor, where = next(
                ((a, m) for a, m, n in self.alias_uses if n is exc.node), ("?", None)
            )
            raise ConfigError(
                [
                    Issue(
                        (),
                        "no alias inside the node it refers to",
                        f"the alias *{anchor} used within &{anchor} itself",
                        self.filename,
                        where.line + 1 if where else 0,
                        column=where.column + 1 if where else 0,
                    )
                ]
            ) from None
        if total <= MAX_EXPANDED_NODES:
            return
        anchor, where, node = max(self.alias_uses, key=lambda u: size.get(id(u[2]), 0))
        raise ConfigError(
            [
                Issue(
                    (),
                    f"a document of at most {MAX_EXPANDED_NODES:,} nodes once aliases are "
                    "expanded",
                    f"{total:,} nodes; this alias *{anchor} alone expands to "
                    f"{size[id(node)]:,}",
                    self.filename,
                    where.line + 1,
                    column=where.column + 1,
                )
            ]
        )

    def _mark(self, node: yaml.Node) -> Mark:
        return Mark(self.filename, node.start_mark.line + 1, node.start_mark.column + 1)

    def build(self, node: yaml.Node, path: KeyPath) -> Any:
        if isinstance(node, yaml.MappingNode | yaml.SequenceNode) and node.tag not in _PLAIN_TAGS:
            if node.tag == "!delete":
                return Delete()
            self.issues.append(
                Issue(
                    path,
                    "a plain mapping or list (safe YAML: no tags but !include and !delete)",
                    f"the tag {node.tag}",
                    self.filename,
                    node.start_mark.line + 1,
                )
            )
            return None
        if isinstance(node, yaml.MappingNode):
            self.flatten_mapping(node)  # YAML merge keys (<<: *anchor)
            out: dict[Any, Any] = {}
            for knode, vnode in node.value:
                key = self.construct_object(knode, deep=True)
                if isinstance(key, bool) and str(knode.value).lower() not in ("true", "false"):
                    self.issues.append(
                        Issue(
                            (*path, str(knode.value)),
                            "a string key (YAML 1.1 reads on/off/yes/no as booleans: quote it)",
                            f"the boolean {key}",
                            self.filename,
                            knode.start_mark.line + 1,
                        )
                    )
                    continue
                if not isinstance(key, str | int | float | bool):
                    self.issues.append(
                        Issue(
                            path,
                            "a scalar key",
                            type(key).__name__,
                            self.filename,
                            knode.start_mark.line + 1,
                        )
                    )
                    continue
                kp = (*path, key)
                if key in out:
                    self.issues.append(
                        Issue(
                            kp,
                            "each key once per mapping",
                            "a duplicate key",
                            self.filename,
                            knode.start_mark.line + 1,
                        )
                    )
                self.key_marks[kp] = self._mark(knode)
                out[key] = self.build(vnode, kp)
            return out
        if isinstance(node, yaml.SequenceNode):
            items = []
            for i, item in enumerate(node.value):
                self.key_marks[(*path, i)] = self._mark(item)
                items.append(self.build(item, (*path, i)))
            return items
        if node.tag == "!include":
            return _Include(str(node.value), self._mark(node))
        if node.tag == "!delete":
            return Delete()
        return self.construct_object(node, deep=True)


def file_problem(path: Path) -> tuple[str, str] | None:
    """(expected, found) when ``path`` cannot be a YAML file to read, else None: it must be
    an existing regular file of at most :data:`MAX_FILE_BYTES` (judged from ``stat`` alone,
    so a device or a FIFO is never opened)."""
    import stat

    try:
        st = path.stat()
    except FileNotFoundError:
        return "an existing YAML file", "no such file"
    except OSError as exc:
        return "a readable YAML file", exc.strerror or type(exc).__name__
    except ValueError:  # an embedded NUL byte: no file can have that name
        return "a file name", "a name with a NUL byte"
    if stat.S_ISDIR(st.st_mode):
        return "a YAML file", "a directory"
    if not stat.S_ISREG(st.st_mode):
        what = ("a FIFO" if stat.S_ISFIFO(st.st_mode) else "a device"
                if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode) else "a special file")
        return "a regular YAML file", what
    if st.st_size > MAX_FILE_BYTES:
        return (f"a YAML file of at most {MAX_FILE_BYTES // 1024 // 1024} MiB",
                f"{st.st_size:,} bytes")
    return None


def _parse(path: Path) -> tuple[Any, dict[KeyPath, Mark]]:
    name = str(path)
    problem = file_problem(path)
    if problem is not None:
        raise ConfigError([Issue((), *problem, name)])
    try:
        with path.open("rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)  # the file may have grown since stat
        if len(raw) > MAX_FILE_BYTES:
            raise ConfigError([Issue(
                (), f"a YAML file of at most {MAX_FILE_BYTES // 1024 // 1024} MiB",
                "a larger file", name)])
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            [Issue((), "a UTF-8 text file", f"undecodable byte at offset {exc.start}", name)]
        ) from None
    except OSError as exc:
        raise ConfigError(
            [Issue((), "a readable YAML file", exc.strerror or type(exc).__name__, name)]
        ) from None
    loader = _Loader(text, name)
    try:
        node = loader.get_single_node()
        if node is not None:
            loader.check_expansion(node)
        data = {} if node is None else loader.build(node, ())
    except yaml.MarkedYAMLError as exc:
        raise ConfigError([_syntax_issue(exc, name)]) from None
    except yaml.YAMLError as exc:
        raise ConfigError([Issue((), "valid YAML", str(exc), name)]) from None
    except RecursionError:  # a construct nested in a way the depth bound did not see
        raise ConfigError([Issue((), f"mappings and lists nested at most {MAX_DEPTH} deep",
                                 "deeper nesting", name)]) from None
    finally:
        loader.dispose()
    if loader.issues:
        raise ConfigError(loader.issues)
    return data, loader.key_marks


def _syntax_issue(exc: yaml.MarkedYAMLError, name: str) -> Issue:
    """A YAML syntax error at the construct that is left open (an unclosed ``[`` or ``{``,
    a quote), where the mistake is, rather than where the parser gave up (often the end of
    the file); the place it gave up goes in the note."""
    problem, context = exc.problem_mark, exc.context_mark
    text = str(exc.problem or exc)
    opened = context is not None and exc.context and (
        "flow" in exc.context or "quoted" in exc.context)
    if opened and problem is not None and context is not None:
        what = exc.context.removeprefix("while parsing a ").removeprefix("while scanning a ")
        return Issue((), "valid YAML", f"a {what} opened here and not closed ({text})", name,
                     context.line + 1, column=context.column + 1,
                     note=f"the parser gave up at line {problem.line + 1}, column "
                     f"{problem.column + 1}")
    mark = problem or context
    return Issue((), "valid YAML", text, name, mark.line + 1 if mark else 0,
                 column=mark.column + 1 if mark else 0)


def deep_merge(
    base: Any, over: Any, path: KeyPath, marks: dict[KeyPath, Mark], over_marks: dict[KeyPath, Mark]
) -> Any:
    """Merge ``over`` onto ``base`` (mappings recursively, anything else replaces)."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for k, v in over.items():
            kp = (*path, k)
            if isinstance(v, Delete):
                out.pop(k, None)
                for p in [p for p in marks if p[: len(kp)] == kp]:
                    del marks[p]
                continue
            if k in out:
                out[k] = deep_merge(out[k], v, kp, marks, over_marks)
            else:
                out[k] = _strip_deletes(v)
                _copy_marks(kp, over_marks, marks)
            if kp in over_marks:
                marks[kp] = over_marks[kp]
        return out
    # replacement: marks of the replaced subtree go, the overriding subtree's come in
    for p in [p for p in marks if p[: len(path)] == path and len(p) > len(path)]:
        del marks[p]
    _copy_marks(path, over_marks, marks)
    return _strip_deletes(over)


def _strip_deletes(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _strip_deletes(x) for k, x in v.items() if not isinstance(x, Delete)}
    return v


def _copy_marks(prefix: KeyPath, src: dict[KeyPath, Mark], dst: dict[KeyPath, Mark]) -> None:
    n = len(prefix)
    for p, m in src.items():
        if p[:n] == prefix:
            dst[p] = m


def load_yaml(path: str | Path, _stack: tuple[Path, ...] = ()) -> tuple[Any, SourceMap]:
    """Load a file with ``extends``/``!include`` resolved; returns (data, source map).

    The returned data no longer contains ``extends``. Raises :class:`ConfigError`.
    """
    p = Path(path).resolve()
    shown = str(path)
    if p in _stack:
        chain = " -> ".join(str(s.name) for s in (*_stack, p))
        raise ConfigError([Issue(("extends",), "no cycle of extends/!include", chain, shown)])
    data, marks = _parse(Path(path))
    for m in list(marks):
        marks[m] = Mark(shown, marks[m].line, marks[m].column)
    issues: list[Issue] = []
    data = _resolve_includes(data, (), marks, p, (*_stack, p), issues)
    if issues:
        raise ConfigError(issues)

    bases: list[str] = []
    ext: Any = None
    if isinstance(data, dict) and "extends" in data:
        ext = data.pop("extends")
        if isinstance(ext, str):
            bases = [ext]
        elif isinstance(ext, list) and all(isinstance(e, str) for e in ext):
            bases = list(ext)
        else:
            m = marks.get(("extends",))
            raise ConfigError(
                [
                    Issue(
                        ("extends",),
                        "a file name or a list of file names",
                        repr(ext),
                        shown,
                        m.line if m else 0,
                    )
                ]
            )
    merged: Any = {}
    merged_marks: dict[KeyPath, Mark] = {}
    for i, b in enumerate(bases):
        bpath = (p.parent / b) if not Path(b).is_absolute() else Path(b)
        m = marks.get(("extends", i) if isinstance(ext, list) else ("extends",))
        m = m or marks.get(("extends",))
        line = m.line if m else 0
        problem = file_problem(bpath)
        if problem is not None:
            raise ConfigError([Issue(("extends",), problem[0].replace("YAML file", "file", 1)
                                     if problem[1] == "no such file" else problem[0],
                                     f"{_shown(bpath)}: {problem[1]}"
                                     if problem[1] != "no such file" else _shown(bpath),
                                     shown, line)])
        if len(_stack) + 1 >= MAX_EXTENDS_DEPTH:
            raise ConfigError([Issue(("extends",), f"extends/!include chains at most "
                                     f"{MAX_EXTENDS_DEPTH} files deep", f"{len(_stack) + 2} "
                                     "files", shown, line)])
        if bpath.resolve() in (*_stack, p):  # reported here, at the line that closes the cycle
            chain = " -> ".join(s.name for s in (*_stack, p, bpath.resolve()))
            raise ConfigError(
                [Issue(("extends",), "no cycle of extends/!include", chain, shown, line)]
            )
        bdata, bmap = load_yaml(_rel(bpath), (*_stack, p))
        if not isinstance(bdata, dict):  # it would replace the whole composition
            raise ConfigError([Issue(("extends",), "a base file holding a mapping of top-level "
                                     "keys", f"{bpath}: {_kind(bdata)}", shown, line)])
        merged = deep_merge(merged, bdata, (), merged_marks, bmap.marks)
    if bases:
        merged = deep_merge(merged, data, (), merged_marks, marks)
        marks = merged_marks
        data = merged
    return data, SourceMap(marks=marks, default_file=shown)


def _shown(p: Path) -> str:
    """A path for a message: control characters (a NUL byte) escaped, not printed raw."""
    text = str(p)
    return text if text.isprintable() else text.encode("unicode_escape").decode("ascii")


def _kind(v: Any) -> str:
    if isinstance(v, list):
        return "a list"
    if isinstance(v, str):
        return "plain text, not YAML keys"
    return f"a {type(v).__name__}"


def _rel(p: Path) -> Path:
    try:
        return p.relative_to(Path.cwd())
    except ValueError:
        return p


def _resolve_includes(
    v: Any,
    path: KeyPath,
    marks: dict[KeyPath, Mark],
    here: Path,
    stack: tuple[Path, ...],
    issues: list[Issue],
) -> Any:
    if isinstance(v, _Include):
        target = here.parent / v.target
        problem = file_problem(target)  # first: a name that cannot be resolved is refused here
        if problem is None and target.resolve() in stack:
            chain = " -> ".join(p.name for p in (*stack, target.resolve()))
            issues.append(
                Issue(path, "no cycle of extends/!include", chain, v.mark.file, v.mark.line)
            )
            return None
        if problem is not None:
            missing = problem[1] == "no such file"
            issues.append(Issue(
                path, "an existing file for !include" if missing else problem[0] + " for !include",
                _shown(target) if missing else f"{_shown(target)}: {problem[1]}", v.mark.file,
                v.mark.line))
            return None
        if len(stack) >= MAX_EXTENDS_DEPTH:
            issues.append(Issue(path, f"extends/!include chains at most {MAX_EXTENDS_DEPTH} "
                                "files deep", f"{len(stack) + 1} files", v.mark.file, v.mark.line))
            return None
        sub, smap = load_yaml(_rel(target), stack)
        for sp, m in smap.marks.items():
            marks[(*path, *sp)] = m
        return sub
    if isinstance(v, dict):
        return {
            k: _resolve_includes(x, (*path, k), marks, here, stack, issues) for k, x in v.items()
        }
    if isinstance(v, list):
        return [
            _resolve_includes(x, (*path, i), marks, here, stack, issues) for i, x in enumerate(v)
        ]
    return v
