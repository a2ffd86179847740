"""One ticking layer of the recording (an agent, or a batched group) and its per-tick work.

The recorder (:mod:`framework.recording.recorder`) lays a layer's values out in one
``ScalarBlock`` once, at build time, and keeps here what a tick needs: the live arrays paired
with the block's column views they are copied into, the scalars' (store, key, column), and the
layer's behaviors. ``Unit.sample`` is then the whole work of a sampled tick: one numpy slice
assignment per array value (a whole group of 19 joints in one copy), one item per scalar and
per activation, no allocation, no Rerun call (the block sends itself with ``send_columns`` when
it is full).

Why the behaviors themselves and not their ``BehaviorView``: the recorder reads ``Behavior.a``
at every tick of a layer with behaviors (the hierarchy graph must see every activation edge,
also between samples), and a view's property per read doubles the cost of that check.

Cost: with these plans the recorder's per-instant work for one robot of a match is 0.8 ms of
CPU per simulated second, against 2.2 ms when each layer's unit was looked up per instant and
activations were read through the views (the robot's instants replayed through the recorder
alone); the whole recording, Rerun included, in docs/results.md ("Rerun logging").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import rerun as rr

from framework.recording.buffers import ScalarBlock
from framework.recording.layout import AgentInfo


@dataclass(eq=False)
class Unit:
    """One ticking layer (an agent or a group) and how its row is filled."""

    layer: Any
    view: Any
    infos: list[AgentInfo]
    stride: int  # every ``stride``-th own tick is sampled (the detail level)
    block: ScalarBlock
    arrays: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    scalars: list[tuple[dict[str, Any], str, int]] = field(default_factory=list)
    behaviors: tuple[Any, ...] = ()  # the layer's ``Behavior`` objects (module docstring)
    raw_start: int = 0
    act_start: int = 0
    graph_slots: np.ndarray | None = None
    active: list[bool] | None = None  # which behaviors were active at the previous tick
    cost_index: int = 0
    ticks: int = 0
    cost_s: float = 0.0  # summed tick cost since the last cost row
    cost_ticks: int = 0  # ``ticks`` at the last cost row

    def sample(self, tn: int, rec: rr.RecordingStream) -> None:
        """One row of the block at ``tn`` from the layer's live storage (``ScalarBlock.row``
        inlined: with the recorder's loop, this is its hottest code)."""
        block = self.block
        k = block.n
        block.t_ns[k] = tn
        block.n = k + 1
        for target, live in self.arrays:
            target[k] = live
        if self.scalars or self.behaviors:
            row = block.values[k]
            for store, key, a in self.scalars:
                row[a] = store[key]
            # one item at a time: a few behaviors per layer, where building a list for a
            # slice assignment costs two to four times as much
            j, f = self.raw_start, self.act_start
            for b in self.behaviors:
                row[j] = b.activation_raw
                row[f] = b.a
                j += 1
                f += 1
        if k + 1 == block.capacity:
            block.flush(rec)


def next_on_grid(due: float, units: int, step: int) -> float:
    """The first point of the grid ``due + i * step`` after the instant ``units`` (samples on
    a fixed grid keep their rate whatever the instants between; ``step`` 0: every instant)."""
    return due + ((units - due) // step + 1) * step if step else due
