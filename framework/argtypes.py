"""argparse types shared by every ``jupp`` subcommand and benchmark, so that a bad number on the
command line is one clean usage error (``expected ..., found ...``) everywhere, never a
ZeroDivisionError or a run that never ends."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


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
