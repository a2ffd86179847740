"""The simulated team network: messages between the team layers of one team's robots.

A robot's team layer learns about its teammates only from what they send over this network
(no robot reads another robot's state): once per ``1 / rate`` seconds each team layer sends one
fixed-size message (a numpy vector; its layout is the team layer's, behaviors/team/layer.py
``MSG``), which arrives at every teammate ``latency`` seconds later or, with probability
``loss``, never. The parameters come from ``world.teams.<team>.network`` (sim/world_teams.py);
:func:`attach_team_networks` gives each team robot's backend its endpoint (capability
``team_network``: ``backend.team_network``).

Design:

- One :class:`Endpoint` per robot, created by the simulator and handed to the robot's backend
  (capability ``team_network``). An endpoint owns only its outgoing messages; a receiver reads
  the teammates' endpoints' outboxes. So resetting one robot's runtime resets only that robot's
  endpoint, and no state is shared between robots except what was sent.
- Loss is drawn from the sender's own generator, seeded by the run's seed, the team and the
  sender's place in it: which messages are lost does not depend on the order in which the
  simulator steps the robots' runtimes, and the same seed loses the same messages.
- A message is visible to a receiver at ``t`` once it was sent before ``t`` (strictly: the
  order of runtimes at one instant never matters) and ``t_sent + latency <= t``. A receiver
  sees only each teammate's newest arrived message (older ones carry nothing newer), with the
  time it was sent, so it can judge the age of what it knows.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass
class Received:
    """A teammate's newest arrived message."""

    sender: str
    t_sent_s: float
    payload: np.ndarray


class Endpoint:
    """One robot's place on its team's network (see module docstring)."""

    def __init__(self, network: TeamNetwork, name: str, index: int, start_role: str):
        self.network, self.name, self.index = network, name, index
        self.start_role = start_role  # the role it starts a match in (world.teams)
        self._outbox: deque[tuple[float, float, np.ndarray]] = deque()  # (t_sent, t_arrive, msg)
        self._next_send_s = 0.0
        self._rng = np.random.default_rng(0)
        self.sent = self.lost = 0

    @property
    def team(self) -> str:
        return self.network.team

    @property
    def attack_sign(self) -> float:
        """+1 when the team attacks the yellow goal (+x), -1 for the blue goal."""
        return self.network.attack_sign

    @property
    def half_length_m(self) -> float:
        """Half the field's length: the goal lines are at x = +-half_length_m."""
        return self.network.half_length_m

    @property
    def goal_half_width_m(self) -> float:
        return self.network.goal_half_width_m

    @property
    def teammates(self) -> tuple[str, ...]:
        return tuple(e.name for e in self.network.endpoints if e is not self)

    def reset(self, seed: int) -> None:
        """Forget what was sent; reseed the loss generator (once per run, from the agent)."""
        self._outbox.clear()
        self._next_send_s = 0.0
        self._rng = np.random.default_rng([int(seed), 4099, self.network.index, self.index])
        self.sent = self.lost = 0

    def due(self, t_s: float) -> bool:
        """True when the rate allows a message at ``t_s``."""
        return t_s + 1e-9 >= self._next_send_s

    def send(self, t_s: float, payload: np.ndarray) -> None:
        """Send a message now (the caller checked :meth:`due`); it may be lost."""
        net = self.network
        self._next_send_s = max(self._next_send_s + net.period_s, t_s + 0.5 * net.period_s)
        self.sent += 1
        if net.loss > 0.0 and self._rng.random() < net.loss:
            self.lost += 1
            return
        self._outbox.append((t_s, t_s + net.latency_s, payload.copy()))
        # a receiver needs only the newest arrived message: keep what is still in flight plus
        # one arrived one (bounded by latency * rate, a few messages)
        while len(self._outbox) > 1 and self._outbox[1][1] <= t_s:
            self._outbox.popleft()

    def newest_arrived(self, t_s: float) -> tuple[float, np.ndarray] | None:
        """(t_sent, payload) of this endpoint's newest message a receiver has at ``t_s``."""
        best = None
        for t_sent, t_arrive, msg in self._outbox:
            if t_sent < t_s and t_arrive <= t_s:
                best = (t_sent, msg)
            elif t_arrive > t_s:
                break  # sent in time order with one latency: later ones arrive later
        return best

    def receive(self, t_s: float) -> list[Received]:
        """Each teammate's newest message that has arrived by ``t_s`` (teammates that sent
        nothing that arrived yet are absent)."""
        out = []
        for e in self.network.endpoints:
            if e is self:
                continue
            got = e.newest_arrived(t_s)
            if got is not None:
                out.append(Received(e.name, got[0], got[1]))
        return out


class TeamNetwork:
    """The network of one team: its endpoints (``members``: name -> starting role), rate,
    latency and loss, and the facts every team layer knows before kick-off (the goal it
    attacks, the field's half length and the goals' half width)."""

    def __init__(self, team: str, index: int, members: dict[str, str], attacks: str,
                 rate_hz: float, latency_s: float, loss: float, half_length_m: float,
                 goal_half_width_m: float):
        if not (rate_hz > 0 and math.isfinite(rate_hz) and latency_s >= 0 and 0 <= loss < 1):
            raise ValueError(f"team network {team!r}: rate {rate_hz} Hz, latency {latency_s} s, "
                             f"loss {loss}: out of range (sim/world_teams.py)")
        self.team, self.index = team, index
        self.attack_sign = 1.0 if attacks == "yellow" else -1.0
        self.period_s, self.latency_s, self.loss = 1.0 / rate_hz, latency_s, loss
        # what the team knows of its match besides the messages: where the goals are
        self.half_length_m, self.goal_half_width_m = half_length_m, goal_half_width_m
        self.endpoints = [Endpoint(self, m, i, role) for i, (m, role) in enumerate(members.items())]

    def endpoint(self, name: str) -> Endpoint:
        for e in self.endpoints:
            if e.name == name:
                return e
        raise KeyError(f"{name!r} is not in team {self.team!r}")


class GameChannel:
    """The game controller's broadcast: the newest game state, as every robot receives it.

    The world-level game controller (behaviors/world/game_controller.py) publishes a vector
    (its layout: ``GAME`` there) at each of its ticks; a robot's team layer reads the newest
    one published before its own instant (strictly before, like the team network, so the
    order of runtimes at one instant does not matter). Without a game controller nothing is
    ever published and the robots play (``published`` stays None)."""

    def __init__(self) -> None:
        self._now: tuple[float, np.ndarray] | None = None
        self._prev: tuple[float, np.ndarray] | None = None

    def reset(self) -> None:
        self._now = self._prev = None

    def publish(self, t_s: float, state: np.ndarray) -> None:
        if self._now is not None and self._now[0] < t_s:
            self._prev = self._now
        self._now = (t_s, state.copy())

    def published(self, t_s: float) -> np.ndarray | None:
        """The newest state published before ``t_s`` (None: none yet)."""
        for got in (self._now, self._prev):
            if got is not None and got[0] < t_s:
                return got[1]
        return None


def attach_team_networks(world: Any, backends: list[Any]) -> GameChannel:
    """One network per team of ``world.teams`` (a validated WorldSection); each team robot's
    backend gets its endpoint as ``team_network`` and the game controller's channel as
    ``game_channel`` (capabilities of those names). Returns the channel (for the world agents)."""
    channel = GameChannel()
    by_name = {b.layout.instance: b for b in backends}
    for i, (tname, team) in enumerate(world.teams.items()):
        nw = team.network
        net = TeamNetwork(tname, i, {m.name: m.role for m in team.robots}, team.attacks,
                          nw.rate, nw.latency, nw.loss, world.field.length / 2,
                          world.goals.width / 2)
        for e in net.endpoints:
            b = by_name[e.name]
            b.team_network = e
            b.game_channel = channel
            b.capabilities = b.capabilities | {"team_network", "game_state"}
    return channel
