"""``SimulatedNetwork``: the team's wireless network, in process and seeded.

Every frame a robot sends is copied to each teammate. Per copy, in this order:

- it is dropped if sender and receiver are in different partitions, if either is
  crashed, or if the directed link is blocked;
- it is lost with probability ``loss``;
- it is delivered after a delay drawn uniformly from ``delay_s`` (so copies with
  different delays arrive out of order), plus ``reorder_extra_s`` with
  probability ``reorder`` (a copy held back behind later ones);
- with probability ``duplicate`` a second copy follows, with its own delay.

A copy in flight to a robot that crashes is lost. Time is the caller's: it calls
:meth:`SimulatedNetwork.set_time` (simulation time) and each endpoint's
:meth:`~SimEndpoint.receive` returns what has arrived by then.

All draws come from one ``numpy.random.Generator``. In a simulation run it is the
network stream of the run's seed: :func:`network_rng` spawns it exactly as
:class:`stp.sim.env.SimEnv` spawns its streams (placement, sensing, our policy,
opponents, network: the fifth child of ``SeedSequence(seed)``), so the network's
faults are independent of everything else and reproducible from the one seed.
"""

from __future__ import annotations

import heapq
import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from stp.errors import ConfigError

__all__ = ["NetworkFaults", "SimulatedNetwork", "SimEndpoint", "network_rng", "NETWORK_STREAM"]

NETWORK_STREAM = 4
"""Index of the network stream among the five children ``SimEnv.reset`` spawns."""


def network_rng(seed: int) -> np.random.Generator:
    """The network's generator for run ``seed``: child 4 of ``SeedSequence(seed).spawn(5)``."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(5)[NETWORK_STREAM])


def _prob(name: str, v: float) -> None:
    if isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v <= 1.0:
        raise ConfigError(f"network {name} must be a probability in [0, 1], got {v!r}")


@dataclass(frozen=True, slots=True)
class NetworkFaults:
    """The random faults of every link. Defaults: a perfect network."""

    loss: float = 0.0
    duplicate: float = 0.0
    delay_s: tuple[float, float] = (0.0, 0.0)
    reorder: float = 0.0
    reorder_extra_s: float = 0.05

    def __post_init__(self) -> None:
        _prob("loss", self.loss)
        _prob("duplicate", self.duplicate)
        _prob("reorder", self.reorder)
        lo, hi = self.delay_s
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo <= hi <= 60.0):
            raise ConfigError(f"network delay range must satisfy 0 <= lo <= hi <= 60 s, got {self.delay_s!r}")
        if not (math.isfinite(self.reorder_extra_s) and 0.0 <= self.reorder_extra_s <= 60.0):
            raise ConfigError(f"reorder_extra_s must be in [0, 60] s, got {self.reorder_extra_s!r}")


@dataclass(slots=True)
class SimulatedNetwork:
    """An in-process broadcast network between the robots in ``robot_ids``."""

    robot_ids: tuple[int, ...]
    rng: np.random.Generator
    faults: NetworkFaults = field(default_factory=NetworkFaults)
    now_s: float = 0.0
    counts: Counter[str] = field(default_factory=Counter)
    """``sent`` (frames), ``copies``, ``lost``, ``partitioned``, ``duplicated``,
    ``reordered``, ``delivered``, ``dropped_crashed``."""
    _queue: list[tuple[float, int, int, bytes]] = field(default_factory=list)
    _order: int = 0
    _inbox: dict[int, list[bytes]] = field(default_factory=dict)
    _group: dict[int, int] = field(default_factory=dict)
    _crashed: set[int] = field(default_factory=set)
    _blocked: set[tuple[int, int]] = field(default_factory=set)

    def __post_init__(self) -> None:
        self.robot_ids = tuple(self.robot_ids)
        if len(set(self.robot_ids)) != len(self.robot_ids):
            raise ConfigError("network robot ids must be unique")
        self._inbox = {i: [] for i in self.robot_ids}

    # ------------------------------------------------------------------ faults
    def set_faults(self, faults: NetworkFaults) -> None:
        """Replace the random fault rates (takes effect for frames sent from now)."""
        self.faults = faults

    def partition(self, groups: Iterable[Iterable[int]]) -> None:
        """Split the team: frames cross no group boundary. Robots in no group form
        one more group together."""
        self._group = {}
        for g, members in enumerate(groups):
            for r in members:
                self._check_id(r)
                self._group[r] = g

    def block(self, links: Iterable[tuple[int, int]]) -> None:
        """Block the directed links ``(sender, receiver)`` (on top of partitions)."""
        for a, b in links:
            self._check_id(a)
            self._check_id(b)
            self._blocked.add((a, b))

    def heal(self) -> None:
        """Remove partitions, blocked links and random faults."""
        self._group = {}
        self._blocked = set()
        self.faults = NetworkFaults()

    def crash(self, robot_id: int) -> None:
        """The robot goes silent: it sends nothing, and what is in flight to it or
        waiting in its inbox is lost."""
        self._check_id(robot_id)
        self._crashed.add(robot_id)
        n = len(self._inbox[robot_id])
        self.counts["dropped_crashed"] += n
        self._inbox[robot_id] = []

    def restart(self, robot_id: int) -> None:
        """The robot is back on the network (its agent restarts with a new epoch)."""
        self._check_id(robot_id)
        self._crashed.discard(robot_id)

    def is_up(self, robot_id: int) -> bool:
        """Whether the robot is not crashed."""
        return robot_id not in self._crashed

    # ------------------------------------------------------------------ traffic
    def set_time(self, t_s: float) -> None:
        """Advance the network's clock (never backwards) and deliver what is due."""
        if t_s > self.now_s:
            self.now_s = t_s
        q = self._queue
        while q and q[0][0] <= self.now_s:
            _, _, dst, data = heapq.heappop(q)
            if dst in self._crashed:
                self.counts["dropped_crashed"] += 1
                continue
            self._inbox[dst].append(data)
            self.counts["delivered"] += 1

    def endpoint(self, robot_id: int) -> SimEndpoint:
        """The transport of robot ``robot_id``."""
        self._check_id(robot_id)
        return SimEndpoint(self, robot_id)

    def send(self, src: int, data: bytes) -> None:
        """Broadcast ``data`` from ``src`` (what :meth:`SimEndpoint.send` does)."""
        self.counts["sent"] += 1
        if src in self._crashed:
            self.counts["dropped_crashed"] += 1
            return
        f = self.faults
        if (not f.loss and not f.duplicate and not f.reorder and f.delay_s[1] <= 0.0
                and not self._queue):
            self._send_now(src, data)
            return
        rng = self.rng
        for dst in self.robot_ids:
            if dst == src:
                continue
            self.counts["copies"] += 1
            if (self._group.get(src, -1) != self._group.get(dst, -1)
                    or (src, dst) in self._blocked or dst in self._crashed):
                self.counts["partitioned"] += 1
                continue
            if f.loss and rng.random() < f.loss:
                self.counts["lost"] += 1
                continue
            self._enqueue(dst, data)
            if f.duplicate and rng.random() < f.duplicate:
                self.counts["duplicated"] += 1
                self._enqueue(dst, data)
        self.set_time(self.now_s)

    def _send_now(self, src: int, data: bytes) -> None:
        """:meth:`send` without random faults and with nothing in flight: every copy
        has delay 0, so it is delivered at once, in the order :meth:`send` would
        queue and :meth:`set_time` deliver it (the same inboxes and counts, without
        the heap)."""
        counts = self.counts
        group = self._group
        g = group.get(src, -1) if group else -1
        blocked, crashed, inbox = self._blocked, self._crashed, self._inbox
        copies = cut = sent = 0
        for dst in self.robot_ids:
            if dst == src:
                continue
            copies += 1
            if ((group and group.get(dst, -1) != g) or (blocked and (src, dst) in blocked)
                    or dst in crashed):
                cut += 1
                continue
            inbox[dst].append(data)
            sent += 1
        self._order += sent
        if copies:
            counts["copies"] += copies
        if cut:
            counts["partitioned"] += cut
        if sent:
            counts["delivered"] += sent

    def take(self, robot_id: int) -> list[bytes]:
        """Drain robot ``robot_id``'s inbox (what :meth:`SimEndpoint.receive` does)."""
        if robot_id in self._crashed:
            return []
        out = self._inbox[robot_id]
        self._inbox[robot_id] = []
        return out

    def _enqueue(self, dst: int, data: bytes) -> None:
        f = self.faults
        lo, hi = f.delay_s
        delay = lo if hi <= lo else lo + (hi - lo) * float(self.rng.random())
        if f.reorder and self.rng.random() < f.reorder:
            delay += f.reorder_extra_s
            self.counts["reordered"] += 1
        self._order += 1
        heapq.heappush(self._queue, (self.now_s + delay, self._order, dst, data))

    def _check_id(self, r: int) -> None:
        if r not in self._inbox:
            raise ConfigError(f"robot {r} is not on this network (robots {list(self.robot_ids)})")


@dataclass(slots=True)
class SimEndpoint:
    """One robot's :class:`~stp.runtime.transport.Transport` on a :class:`SimulatedNetwork`."""

    network: SimulatedNetwork
    robot_id: int

    def send(self, data: bytes) -> None:
        """Broadcast to the team."""
        self.network.send(self.robot_id, data)

    def receive(self) -> list[bytes]:
        """What arrived by the network's current time."""
        return self.network.take(self.robot_id)

    def close(self) -> None:
        """Nothing to release in process."""
