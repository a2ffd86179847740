"""The world-level agents (``world_agents:``) in the Rerun recording, apart from every robot.

The framework recorder (``framework/recording``) describes one runtime, a robot's hierarchy under
``agents/<root>/...``, with its layer tabs and hierarchy graph. The world agents (a referee, a
game controller) run in a runtime of their own (:mod:`sim.session`) and are not part of any
robot, so they get their own subtree in the world's part of the recording, beside the 3D
bodies (``world/bodies``, ``world/static``, see :mod:`sim.rerun_world`):

- ``world/agents/<root>/<child>/...``      one entity subtree per world agent, nested as declared
  - ``.../sensors``                        its sensors, one series per scalar component
  - ``.../actuators``                      its actuators
  - ``.../activation``                     its behaviors' activations after inhibition

(a separate ``agents`` level, so that an agent named like a world part cannot clash with
``world/bodies``). Series names follow the framework recorder's rule (``ball_start[0]``). Their
events (``referee: push ... N``) go to the same text log as the robot's, through the recorder's
``on_event``.

Cost: world agents tick rarely (a referee at 25 Hz); each own tick fills one row of a
preallocated :class:`framework.recording.buffers.ScalarBlock` per agent, sent with
``send_columns`` when full and at ``flush``. Batched (group) kinds are robot-level (joints), so
every world layer is a single agent.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr

from framework.agent import AgentGroup
from framework.recording.buffers import ScalarBlock
from framework.recording.layout import unit_infos
from framework.recording.paths import part

WORLD_AGENTS = "world/agents"
_ROWS = 256  # rows per block between sends (chosen: about 10 s of a 25 Hz referee)


def world_agent_path(chain: tuple[str, ...]) -> str:
    """``world/agents/referee`` for the chain of names root-first."""
    return "/".join([WORLD_AGENTS, *(part(n) for n in chain)])


class WorldAgentsLog:
    """Observer of the world runtime that logs its agents' layers (see module docstring)."""

    def __init__(self, runtime: Any, rec: rr.RecordingStream) -> None:
        self.runtime, self.rec = runtime, rec
        self._ups = int(runtime.scheduler.units_per_s)
        self._units: dict[int, tuple[ScalarBlock, list, list, tuple]] = {}
        for ly in runtime.layers:
            if isinstance(ly.agent, AgentGroup):
                raise TypeError(f"world agent {ly.agent.name!r} is a batched group; world-level "
                                "kinds are single agents")
            (info,) = unit_infos(ly)
            base = world_agent_path(info.chain)
            block = ScalarBlock(_ROWS)
            fills: list[tuple[dict, str, int, int]] = []  # (store, key, start, width)
            for store, vinfos, suffix in ((ly.agent.sensors, info.sensors, "sensors"),
                                          (ly.agent.actuators, info.actuators, "actuators")):
                names = [c for v in vinfos for c in v.components]
                if not names:
                    continue
                s = block.add(f"{base}/{suffix}", names)
                off = s.start
                for v in vinfos:
                    fills.append((store, v.name, off, v.width))
                    off += v.width
            behaviors = tuple(ly.view.behaviors)
            act_start = -1
            if behaviors:
                act_start = block.add(f"{base}/activation", [b.name for b in behaviors]).start
            if block.width:
                block.finalize()
                self._units[id(ly.view)] = (block, fills, [act_start], behaviors)

    def entity_paths(self) -> list[str]:
        return [s.path for block, *_ in self._units.values() for s in block.series]

    def entity_widths(self) -> list[tuple[str, int]]:
        """(path, number of series) of every entity."""
        return [(s.path, s.width) for block, *_ in self._units.values() for s in block.series]

    def attach(self) -> WorldAgentsLog:
        """Log the series names and start observing the world runtime."""
        for block, *_ in self._units.values():
            block.log_static(self.rec)
        self.runtime.add_observer(self.on_instant)
        return self

    def detach(self) -> None:
        self.runtime.remove_observer(self.on_instant)
        self.flush()

    def on_instant(self, inst: Any) -> None:
        tn = (inst.tick * 2_000_000_000 + self._ups) // (2 * self._ups)  # as the recorder's
        for view in inst.layers:
            u = self._units.get(id(view))
            if u is None:
                continue
            block, fills, (act_start,), behaviors = u
            row = block.row(tn)
            for store, key, a, w in fills:
                v = store[key]
                if isinstance(v, np.ndarray):
                    row[a:a + w] = v.reshape(-1)
                else:
                    row[a] = v
            for j, bv in enumerate(behaviors):
                row[act_start + j] = bv.activation
            if block.full:
                block.flush(self.rec)

    def flush(self) -> None:
        for block, *_ in self._units.values():
            block.flush(self.rec)
