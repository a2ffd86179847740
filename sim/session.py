"""A simulated world with its control hierarchies: one Runtime per robot, stepped in lockstep.

``Session(path, seed)`` loads the composition, builds the world (:func:`sim.loader.load_sim`) and
gives every robot instance the agent hierarchy of its robot file (the composition's own
``agents:`` for instances without ``file:``). Robots whose file has no agents hold their stand
pose (the servos keep the targets set at reset).

World level. The composition's ``world_agents:`` (a referee, a game controller) are built into
one more runtime, ``world_runtime``, on a :class:`sim.world_backend.WorldBackend` (no joints;
capabilities ``world`` and ``push`` naming the robot). They belong to the composition that is
run, not to a robot file: a robot ``file:`` with ``world_agents:`` is a ConfigError. The world
runtime gets the session's seed, so a seeded referee draws the same ball and pushes as it did
inside a robot's tree, and it is reset last (after every robot runtime has reset the physics),
so its ``setup()`` at t = 0 (placing the ball) is not undone.

Several runtimes share one physics clock. ``run(duration)`` always fires the earliest pending
instant of all runtimes (the world runtime first on a tie) next, so every robot's
``advance_to(t)`` reaches the world exactly at its own instants (the world's ``advance_to`` is
idempotent) and no robot sees sensor values from a later time than its instant. The order on a
tie does not move the physics: it steps only inside ``advance_to``, so a push the referee applies
at ``t`` acts from the same physics step whichever runtime fires first. Resetting one runtime
resets the shared world; use :meth:`Session.reset`, which resets all of them in order.

Stopping early. ``stop_requested`` (set from a signal handler by ``jupp run`` on SIGINT and
SIGTERM) is checked once per instant of the lockstep loop, not per agent tick, so an early stop
costs nothing per tick and never leaves an instant half done.

The per-run statistics that ``jupp sim`` prints (:class:`RobotStats`) come from ground truth,
sampled every ``sample_s`` of simulated time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from framework.composition import Composition, load_composition
from framework.errors import ConfigError
from framework.runtime import Runtime
from sim.backend import MujocoBackend
from sim.loader import Sim, load_sim
from sim.world_backend import WorldBackend


@dataclass
class RobotStats:
    """Ground-truth summary of one robot over a run."""

    name: str
    max_tilt_deg: float = 0.0
    min_height_m: float = math.inf
    fallen_at_s: float | None = None
    start_xy: np.ndarray = field(default_factory=lambda: np.zeros(2))
    end_xy: np.ndarray = field(default_factory=lambda: np.zeros(2))
    end_yaw_rad: float = 0.0
    upright_at_end: bool = True  # tilt < 60 deg and the pelvis above half its start height
    foot_force_sum_n: np.ndarray = field(default_factory=lambda: np.zeros(2))  # over samples
    samples: int = 0
    warnings: int = 0

    @property
    def mean_foot_force_n(self) -> np.ndarray:
        """Mean normal force on the [left, right] foot over the samples (N)."""
        return self.foot_force_sum_n / max(self.samples, 1)


def tilt_rad(quat_wxyz: np.ndarray) -> float:
    """Angle between the body's z axis and the vertical (rad), from a (w, x, y, z) quaternion."""
    x, y = quat_wxyz[1], quat_wxyz[2]
    cos_t = 1.0 - 2.0 * (x * x + y * y)
    return math.acos(max(-1.0, min(1.0, cos_t)))


class Session:
    """Robots, world and runtimes of one composition (see module docstring)."""

    def __init__(self, path: str | Path, seed: int | None = None, agents: bool = True,
                 on_error: str | None = None, composition: Composition | None = None):
        self.sim: Sim = load_sim(path, seed=seed, composition=composition)
        comp = self.sim.composition
        self.seed = comp.run.seed if seed is None else seed
        self.runtimes: list[Runtime] = []
        self.controlled: list[MujocoBackend] = []
        self.world_runtime: Runtime | None = None
        if agents:
            cache: dict[Path, Composition] = {}
            for inst, backend in zip(self.sim.built.world.robots or [None], self.sim.backends,
                                     strict=False):
                c = comp
                if inst is not None and inst.file is not None:
                    p = (Path(comp.path).parent / inst.file).resolve()
                    c = cache.setdefault(p, load_composition(p))
                    if c.world_agents:
                        raise ConfigError([c.source.issue(
                            ("world_agents",), "no world agents in a robot file (they belong "
                            "to the composition that is run, beside world.robots)",
                            ", ".join(c.world_agents))])
                if not c.agents:
                    continue
                self.runtimes.append(Runtime(c, backend, seed=self.seed, on_error=on_error))
                self.controlled.append(backend)
            if comp.world_agents:  # after the robots: their resets reset the physics
                self.world_runtime = Runtime(
                    comp, WorldBackend(self.sim.world, self.sim.backends, self.sim.game),
                    seed=self.seed,
                    on_error=on_error, roots="world_agents")
        #: set (by a signal handler, say) to end ``run`` at the next instant, state intact
        self.stop_requested = False
        fs = self.sim.world.faults
        if fs is not None:  # injected faults log their onsets in their robot's event log
            for rt, b in zip(self.runtimes, self.controlled, strict=True):
                fs.events[b.index] = rt.events
        self.stats = [RobotStats(b.layout.instance) for b in self.sim.backends]
        self._init_stats()

    @property
    def world(self):
        return self.sim.world

    @property
    def all_runtimes(self) -> list[Runtime]:
        """Every runtime the session steps: the world runtime (if any) first, then the robots'."""
        wr = self.world_runtime
        return self.runtimes if wr is None else [wr, *self.runtimes]

    def reset(self, seed: int) -> None:
        """Reset the world and every runtime (bit-identical rerun for the same seed)."""
        self.seed = seed
        self.stop_requested = False
        self.sim.world.reset(seed)
        for rt in self.runtimes:
            rt.reset(seed)
        if not self.runtimes:
            for b in self.sim.backends:
                b.read()
        if self.world_runtime is not None:  # last: its setup places the ball in the reset world
            self.world_runtime.reset(seed)
        self.stats = [RobotStats(b.layout.instance) for b in self.sim.backends]
        self._init_stats()

    def _init_stats(self) -> None:
        for st, b in zip(self.stats, self.sim.backends, strict=True):
            b.read()
            st.start_xy[:] = b.frame.truth["base_pos"][:2]
        self._h0 = [float(b.frame.truth["base_pos"][2]) for b in self.sim.backends]

    def run(self, duration_s: float, sample_s: float = 0.012) -> bool:
        """Advance everything by ``duration_s`` of simulated time, sampling statistics.

        Returns False when ``stop_requested`` ended it early: checked between instants (never
        inside one), so the world stays at the last complete instant and its state is valid.
        """
        world = self.sim.world
        end = world.time_s + duration_s
        next_sample = world.time_s + sample_s
        rts = self.all_runtimes
        while True:
            if self.stop_requested:
                self._finish()
                return False
            if rts:
                best, t_best = None, math.inf
                for rt in rts:
                    t = rt.scheduler.peek() / rt.scheduler.units_per_s
                    if t < t_best:
                        best, t_best = rt, t
                if t_best >= end - 1e-12:
                    break
                while next_sample <= t_best:
                    world.advance_to(next_sample)
                    self._sample(next_sample)
                    next_sample += sample_s
                best.step()  # type: ignore[union-attr]
            else:
                if next_sample > end + 1e-12:
                    break
                world.advance_to(next_sample)
                self._sample(next_sample)
                next_sample += sample_s
        world.advance_to(end)
        self._finish()
        return True

    def _sample(self, t: float) -> None:
        for i, (b, st) in enumerate(zip(self.sim.backends, self.stats, strict=True)):
            tr = b.frame.truth
            tilt = math.degrees(tilt_rad(tr["base_quat"]))
            h = float(tr.peek("base_pos")[2])  # refreshed with base_quat
            st.max_tilt_deg = max(st.max_tilt_deg, tilt)
            st.min_height_m = min(st.min_height_m, h)
            if st.fallen_at_s is None and (tilt > 60.0 or h < 0.5 * self._h0[i]):
                st.fallen_at_s = t
            st.foot_force_sum_n += tr["foot_force"]
            st.samples += 1

    def _finish(self) -> None:
        for b, st in zip(self.sim.backends, self.stats, strict=True):
            tr = b.frame.truth
            st.end_xy[:] = tr["base_pos"][:2]
            st.end_yaw_rad = float(tr["base_rpy"][2])
            i = self.stats.index(st)
            st.upright_at_end = bool(
                math.degrees(tilt_rad(tr["base_quat"])) <= 60.0
                and float(tr["base_pos"][2]) >= 0.5 * self._h0[i]
            )
        for rt, b in zip(self.runtimes, self.controlled, strict=True):
            st = self.stats[self.sim.backends.index(b)]
            st.warnings = len(rt.events.of(level="warning"))
