"""argparse types and the parser shared by every ``jupp`` subcommand and benchmark.

Types: a bad number on the command line is one clean usage error (``expected ..., found ...``)
everywhere, never a ZeroDivisionError or a run that never ends.

:func:`command_parser`: every subcommand's help looks the same: the module docstring's first
paragraph as the description, every option with its default, and the docstrings' reST markup
(double backticks, ``:mod:`` roles) shown as plain text, since a terminal does not render it.
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable

_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``")


def plain(text: str) -> str:
    """reST inline markup as terminal text: ``x`` -> x, :mod:`a.b` -> a.b, \\ escapes off."""
    return _LITERAL.sub(r"\1", _ROLE.sub(r"\1", text)).replace("\\", "")


class CommandHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Defaults shown on every option; reST markup in descriptions and help texts removed."""

    def _format_text(self, text: str) -> str:
        return super()._format_text(plain(text))

    def _expand_help(self, action: argparse.Action) -> str:
        return plain(super()._expand_help(action))

    def _get_help_string(self, action: argparse.Action) -> str:
        # a flag's "(default: False)" says nothing; a None default reads "(default: None)",
        # so it is left to the help text to say what happens without the option
        if action.default in (None, False) or action.nargs == 0 or "default" in (action.help or ""):
            return action.help or ""
        return super()._get_help_string(action) or ""


def command_parser(prog: str, doc: str | None, **kwargs: object) -> argparse.ArgumentParser:
    """The parser of ``jupp <prog>``: description = the first paragraph of ``doc``."""
    description = (doc or "").strip().split("\n\n")[0]
    return argparse.ArgumentParser(prog=prog, description=description,
                                   formatter_class=CommandHelpFormatter, **kwargs)  # type: ignore[arg-type]


def seconds(text: str) -> float:
    """A finite duration > 0 s (0 would divide figures by zero, inf would never end)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, e.g. 10, found {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds > 0, found {text}")
    return value


def seconds_or_zero(text: str) -> float:
    """A finite duration >= 0 s (a wait: 0 is no wait; negative or inf is a usage error)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, e.g. 10, found {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(
            f"expected a finite number of seconds >= 0, found {text}")
    return value


def int_at_least(minimum: int) -> Callable[[str], int]:
    """An integer >= ``minimum`` (seeds: 0, since numpy seeds take no sign; counts: 1)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer >= {minimum}, found {text!r}"
            ) from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, found {value}")
        return value

    parse.__name__ = f"int_at_least_{minimum}"
    return parse


seed = int_at_least(0)
count = int_at_least(1)
