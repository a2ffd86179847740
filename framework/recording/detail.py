"""Detail levels: how much of a run the recording keeps.

``default`` is sized to follow a demo in a small file; ``full`` keeps everything. Both log the
same entities (so the blueprint and the tests are the same); they differ only in how often.

| what                                   | default                         | full                 |
|----------------------------------------|---------------------------------|----------------------|
| agent sensors, actuators, activations  | every own tick up to 50 Hz;     | every own tick       |
|                                        | faster agents every k-th tick   |                      |
| 3D world poses                         | 30 Hz                           | every instant        |
| tick cost per layer                    | on the sampled ticks            | every tick           |
| text log, hierarchy graph              | every change                    | every change         |

Why decimate by whole ticks (every k-th own tick, k = ceil(rate / 50 Hz)) and not by time: a
sample is then always a real tick of the agent, on the agent's exact tick grid, so a sampled value
in the file equals the framework's snapshot at that instant. The body-part layer (83.3 Hz) is
sampled every 2nd tick and the 180 Hz joints every 4th in ``default``; the robot layer is kept
whole. Events (activation changes, falls, kicks, errors) are never decimated: a change that
happens between two samples still appears in the text log and the graph at its exact time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from fractions import Fraction


class Detail(StrEnum):
    DEFAULT = "default"
    FULL = "full"


@dataclass(frozen=True)
class DetailPolicy:
    """Sampling rules of one detail level (``None`` = every tick / every instant)."""

    max_agent_rate_hz: float | None
    world_rate_hz: float | None
    # Rows buffered per agent block before a flush, in simulated seconds of that agent (chosen:
    # 2 s gives chunks of a few hundred rows, and a live viewer lags by at most that).
    block_s: float = 2.0

    def agent_stride(self, period_s: Fraction) -> int:
        """Log every ``stride``-th own tick of an agent with this period."""
        if self.max_agent_rate_hz is None:
            return 1
        rate = 1 / float(period_s)
        return max(1, math.ceil(rate / self.max_agent_rate_hz - 1e-9))

    def world_period(self) -> Fraction | None:
        """Minimum simulated time between two 3D world samples (``None``: every instant)."""
        if self.world_rate_hz is None:
            return None
        return Fraction(1) / Fraction(self.world_rate_hz).limit_denominator(1000)

    def block_rows(self, period_s: Fraction) -> int:
        """Rows of a block holding ``block_s`` of logged ticks of an agent with this period."""
        logged_hz = 1 / (float(period_s) * self.agent_stride(period_s))
        return max(16, math.ceil(self.block_s * logged_hz))


POLICIES: dict[Detail, DetailPolicy] = {
    Detail.DEFAULT: DetailPolicy(max_agent_rate_hz=50.0, world_rate_hz=30.0),
    Detail.FULL: DetailPolicy(max_agent_rate_hz=None, world_rate_hz=None),
}


def policy(detail: Detail | str) -> DetailPolicy:
    """The policy of a detail level by name; a clear error for an unknown one."""
    try:
        return POLICIES[Detail(detail)]
    except ValueError:
        names = ", ".join(d.value for d in Detail)
        raise ValueError(f"unknown detail level {detail!r}; expected one of: {names}") from None
