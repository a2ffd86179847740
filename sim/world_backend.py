"""``WorldBackend``: the backend of the world-level agents (``world_agents:``), beside the robots.

A referee that places the ball and pushes robots, or a game controller that starts and stops
a match, acts on the world, not through one robot. Such agents run in a runtime of their own
(:class:`sim.session.Session` builds it with ``roots="world_agents"``) on this backend, which is
a complete :class:`framework.backend.Backend` without joints (``joint_names = ()``): the world's
agents cannot command a robot's servos, and a robot's hierarchy no longer carries the referee.

Capabilities (what world-level kinds list in ``requires_capabilities``):

- ``world``: ``self.world``, the shared :class:`sim.physics.MujocoWorld` (``set_ball``);
- ``push``: :meth:`push` names the robot it pushes (default: the first robot of the world);
- ``game_controller``: ``self.game``, the broadcast to the team robots
  (:class:`sim.team_network.GameChannel`), :meth:`ball_xyz` and :meth:`robot_xy`, what a referee
  sees (ground truth: referees watch the field, they do not ask the robots).

Reset order. The physics world is reset by the robots' backends (each ``MujocoBackend.reset``
resets all of it) or by the session; :meth:`reset` does *not* reset it again, because the
session resets this runtime last, after every robot's runtime, so that what the world agents
set up at t = 0 (the ball position) is not undone by a later robot reset. Time advances through
the same idempotent ``MujocoWorld.advance_to`` as the robots', so stepping this runtime in
lockstep with theirs changes nothing about when physics steps.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from framework.backend import Backend, SensorFrame
from sim.backend import MujocoBackend
from sim.physics import MujocoWorld
from sim.team_network import GameChannel


class WorldBackend(Backend):
    """The world, as the world-level agents see it (see module docstring)."""

    capabilities: ClassVar[frozenset[str]] = frozenset({"world", "push", "game_controller"})

    def __init__(self, world: MujocoWorld, robots: list[MujocoBackend],
                 game: GameChannel | None = None):
        self.world = world
        self.robots = robots
        self.game = game if game is not None else GameChannel()
        self.joint_names = ()
        self.frame = SensorFrame(0)

    @property
    def robot_names(self) -> tuple[str, ...]:
        """Instance names of the robots in the world, in ``world.robots`` order."""
        return tuple(b.layout.instance for b in self.robots)

    def robot(self, name: str | None = None) -> MujocoBackend:
        """The backend of robot ``name`` (None: the first robot); KeyError naming the robots."""
        if name is None:
            return self.robots[0]
        for b in self.robots:
            if b.layout.instance == name:
                return b
        raise KeyError(f"no robot {name!r} in the world; robots: {list(self.robot_names)}")

    # -- Backend interface -------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """The world was reset by the robots (or the session) for this seed: only the clock."""
        self.frame.t_s = self.world.time_s

    def advance_to(self, t_s: float) -> None:
        self.world.advance_to(t_s)

    def read(self) -> SensorFrame:
        self.frame.t_s = self.world.time_s
        return self.frame

    def write_joint_targets(self, q_rad: np.ndarray) -> None:
        if len(q_rad):
            raise ValueError("the world backend has no joints")

    def set_relaxed(self, mask: np.ndarray) -> None:
        if np.any(mask):
            raise ValueError("the world backend has no joints")

    # -- capability "game_controller" --------------------------------------------------------
    def ball_xyz(self) -> np.ndarray:
        """The ball's position (m, world frame; a view, copy what you keep)."""
        a = self.world.built.ball_qpos_adr
        return self.world.data.qpos[a:a + 3]

    def robot_xy(self, i: int) -> np.ndarray:
        """Robot ``i``'s (``robot_names`` order) pelvis position on the field (m)."""
        return self.robots[i].frame.truth["base_pos"][:2]

    # -- capability "push" -------------------------------------------------------------------
    def push(self, force_n: np.ndarray, duration_s: float, robot: str | None = None,
             segment: str | None = None) -> None:
        """Push robot ``robot`` (None: the first) with a world-frame force (N) at a segment
        (default its root body) for ``duration_s``."""
        self.robot(robot).push(force_n, duration_s, segment)
