"""``jupp merged FILE``: the composition after ``extends:`` and ``!include``, with provenance.

A demo states only what it changes over the robot file and the soccer layer; what it runs with
is the deep merge of all three. This prints that merged result as YAML (a file ``jupp run``
accepts as it is), every key followed by ``# file:line`` of the file that set its value last,
from the loader's own source map (framework/yamlio.py), so "where does this 0.14 come from?" is
answered by reading one line.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import yaml

from framework import argtypes
from framework.errors import ConfigError, KeyPath, SourceMap

#: the provenance comments start in this column (or two after a longer line)
COMMENT_COLUMN = 56


def _where(smap: SourceMap, path: KeyPath) -> str:
    m = smap.marks.get(tuple(path))
    if m is None:
        return ""
    file = m.file
    try:
        rel = os.path.relpath(file)
        file = rel if not rel.startswith("..") else file
    except ValueError:
        pass
    return f"{file}:{m.line}"


def _scalar(v: Any) -> str:
    text = yaml.safe_dump(v, default_flow_style=True, width=10_000, allow_unicode=True)
    text = text.strip()
    return text[: -len("...")].strip() if text.endswith("...") else text


def _flat(v: Any) -> bool:
    """Shown on one line: scalars and lists without mappings; a mapping has a line per key,
    since its keys may come from different files."""
    if isinstance(v, dict):
        return not v
    if isinstance(v, list):
        return all(not isinstance(x, dict) and (not isinstance(x, list) or _flat(x)) for x in v)
    return True


def _line(out: list[str], text: str, where: str) -> None:
    if where:
        text = f"{text:<{COMMENT_COLUMN - 1}} # {where}" if len(text) < COMMENT_COLUMN - 1 \
            else f"{text}  # {where}"
    out.append(text)


def render(data: Any, smap: SourceMap, path: KeyPath = (), indent: int = 0) -> list[str]:
    """``data`` as YAML lines, each key with the ``file:line`` its value came from."""
    out: list[str] = []
    pad = "  " * indent
    if isinstance(data, dict):
        for k, v in data.items():
            key = _scalar(k)
            where = _where(smap, (*path, k))
            if _flat(v):
                _line(out, f"{pad}{key}: {_scalar(v)}", where)
            else:
                _line(out, f"{pad}{key}:", where)
                out += render(v, smap, (*path, k), indent + 1)
    elif isinstance(data, list):
        for i, v in enumerate(data):
            where = _where(smap, (*path, i))
            if _flat(v):
                _line(out, f"{pad}- {_scalar(v)}", where)
            else:
                _line(out, f"{pad}-", where)
                out += render(v, smap, (*path, i), indent + 1)
    else:
        _line(out, f"{pad}{_scalar(data)}", _where(smap, path))
    return out


def main(argv: list[str]) -> int:
    ap = argtypes.command_parser("jupp merged", __doc__)
    ap.add_argument("file", help="composition or robot YAML file")
    ap.add_argument("--no-source", action="store_true",
                    help="plain merged YAML, without the file:line comments")
    args = ap.parse_args(argv)
    from framework.yamlio import load_yaml

    try:
        data, smap = load_yaml(args.file)
    except ConfigError as exc:
        for issue in exc.issues:
            print(issue, file=sys.stderr)
        return 1
    if args.no_source:
        sys.stdout.write(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
        return 0
    print(f"# {args.file} after extends: and !include; each key: the file:line of its value")
    print("\n".join(render(data, smap)))
    return 0
