"""Detail levels: how much of a run the recording keeps.

``default`` is sized to follow a demo in a small file; ``full`` keeps everything. Both log the
same entities (so the blueprint and the tests are the same); they differ only in how often.

| what                                | default                         | full           |
|-------------------------------------|---------------------------------|----------------|
| robot layer                         | every own tick up to 25 Hz      | every own tick |
|                                     | (41.7 Hz robot: every 2nd)      |                |
| body-part layer                     | every own tick up to 30 Hz      | every own tick |
|                                     | (83.3 Hz body parts: every 3rd) |                |
| joint layer (joints, sensor agents) | every own tick up to 15 Hz      | every own tick |
|                                     | (180 Hz joints: every 12th)     |                |
| 3D world poses                      | 20 Hz                           | every instant  |
| repeated values                     | left out (lossless, below)      | kept           |
| tick cost per layer                 | mean over 0.1 s windows         | every instant  |
| text log, hierarchy graph           | every change                    | every change   |

Why these numbers: the file size is dominated by the number of values logged (floats do not
compress; Rerun stores scalars as float64 and poses as float32), so the default keeps, per layer,
the rate at which its signals are still readable. The body-part layer holds the gait: 27.8 Hz is
about 18 samples per step at 1.57 steps/s, enough to see the shape of every trajectory. Joint
traces at 15 Hz still show each step's shape (their targets are also in the body parts'
``actuators_per_child`` at the higher rate). The robot layer decides slowly (percepts, the walk
command; its behavior switches are in the text log and the graph at their exact times anyway),
so 20.8 Hz loses nothing one follows a demo by. 20 Hz 3D playback still looks continuous.
Rows equal to both neighbours are left out at the default level (``drop_repeats``; lossless, see
``buffers.py``): activations, flags and idle limbs are constant most of the time. Measured with
``jupp bench logging --duration 30`` on the quick-start demo: 3.65 MB per simulated minute
(+0.94 MB fixed), against 5.25 MB with the previous rules (robot every tick, body parts up to
50 Hz, 3D at 25 Hz, repeats kept); full detail is 33 MB per simulated minute. (Today, with more
values per robot, 4.10 MB and 36 MB per simulated minute, +1.42 MB fixed; a 4-robot match
16 MB, +5.4 MB fixed.)

What it costs (``jupp bench logging --duration 40``, CPU time, Rerun's threads included):
the default detail adds 8.1 ms of CPU per simulated second to the quick-start demo (1.14x
the CPU of no recording) and 26.7 ms to a 4-robot match (1.10x), full detail 21 and 92 ms.
Per flush every entity costs about 0.1 ms of CPU whatever its rows (the ``send_columns`` call
and the sink's encoding of one chunk), hence the long blocks (``block_s``).

Why decimate by whole ticks (every k-th own tick, k = ceil(rate / max rate)) and not by time: a
sample is then always a real tick of the agent, on the agent's exact tick grid, so a sampled value
in the file equals the framework's snapshot at that instant. Events (activation changes, falls,
kicks, errors) are never decimated: a change between two samples still appears in the text log
and the graph at its exact time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from fractions import Fraction


class Detail(StrEnum):
    DEFAULT = "default"
    FULL = "full"


@dataclass(frozen=True)
class DetailPolicy:
    """Sampling rules of one detail level (``None`` = every tick / every instant)."""

    max_rate_hz: dict[str, float | None] = field(default_factory=dict)  # by layer name
    world_rate_hz: float | None = None
    cost_window_s: float | None = None
    # Rows buffered per agent block before a flush, in simulated seconds. Every flush makes one
    # chunk per entity, and a chunk costs about 0.1 ms of CPU whatever its rows (module
    # docstring) and 1-2 kB of schema and index, so long blocks keep both the cost and the file
    # small; the viewer's store keeps chunks of up to 4096 rows whole, which bounds them from
    # above. Live viewers are flushed on a wall-clock interval instead.
    block_s: float = 20.0
    # Leave out rows equal to both neighbours (lossless for the viewer, see buffers.py).
    drop_repeats: bool = False

    def agent_stride(self, period_s: Fraction, layer: str) -> int:
        """Log every ``stride``-th own tick of an agent with this period in this layer."""
        max_hz = self.max_rate_hz.get(layer)
        if max_hz is None:
            return 1
        rate = 1 / float(period_s)
        return max(1, math.ceil(rate / max_hz - 1e-9))

    def world_period(self) -> Fraction | None:
        """Minimum simulated time between two 3D world samples (``None``: every instant)."""
        if self.world_rate_hz is None:
            return None
        return 1 / Fraction(self.world_rate_hz).limit_denominator(1000)

    def cost_window(self) -> Fraction | None:
        if self.cost_window_s is None:
            return None
        return Fraction(self.cost_window_s).limit_denominator(1000)

    def block_rows(self, period_s: Fraction, stride: int = 1) -> int:
        """Rows of a block holding ``block_s`` of logged ticks of an agent with this period."""
        logged_hz = 1 / (float(period_s) * stride)
        return max(16, math.ceil(self.block_s * logged_hz))


POLICIES: dict[Detail, DetailPolicy] = {
    Detail.DEFAULT: DetailPolicy(
        max_rate_hz={"robot": 25.0, "body part": 30.0, "joint": 15.0},
        world_rate_hz=20.0,
        cost_window_s=0.1,
        drop_repeats=True,
        # at most 30 Hz per agent: 1800 rows per chunk (full detail: 180 Hz joints, 3600)
        block_s=60.0,
    ),
    Detail.FULL: DetailPolicy(),
}


def policy(detail: Detail | str) -> DetailPolicy:
    """The policy of a detail level by name; a clear error for an unknown one."""
    try:
        return POLICIES[Detail(detail)]
    except ValueError:
        names = ", ".join(d.value for d in Detail)
        raise ValueError(f"unknown detail level {detail!r}; expected one of: {names}") from None
