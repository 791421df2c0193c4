"""Which teammates are alive, from the team's own messages.

A robot whose software died still stands on the field: the simulator (or a real
robot's camera) still sees it, but it plays no more. Its teammates learn it from
the silence of its beacons. :class:`PeerLiveness` wraps a robot's
:class:`~stp.runtime.transport.Transport`: every authenticated beacon it passes on
(checked by its own :class:`~stp.runtime.inbox.Inbox`, so forged, replayed and
wrong-playbook frames do not count as signs of life) marks its sender heard at the
robot's current clock reading. :meth:`PeerLiveness.world` then marks a teammate
not heard from for ``timeout_s`` inactive in the robot's world model, so the
semantics' play robots (``stp.semantics.play_robots``) leave it out and its role is
reassigned at the next decision cycle. A teammate never heard from counts as
heard at the robot's start (it gets ``timeout_s`` to appear).
"""

from __future__ import annotations

from dataclasses import replace

from stp.runtime.inbox import Inbox
from stp.runtime.transport import Transport
from stp.world import WorldState

__all__ = ["PEER_TIMEOUT_S", "PeerLiveness"]

PEER_TIMEOUT_S = 0.5
"""A teammate silent this long is inactive: 10 beacons at the 20 Hz control rate and
5 decision cycles at 10 Hz, the same bound as a stale world model
(``stp.semantics.STALE_AFTER_S``; estimate: long enough that a few lost frames on a
loaded network do not drop a robot, short enough that a dead robot's role is
refilled within a second)."""


class PeerLiveness:
    """A transport wrapper that tracks when each teammate was last heard."""

    def __init__(self, inner: Transport, inbox: Inbox, timeout_s: float = PEER_TIMEOUT_S) -> None:
        self.inner = inner
        self.inbox = inbox
        self.timeout_s = timeout_s
        self.now_s: float | None = None
        """The robot's clock reading; set before each control tick."""
        self.last_heard: dict[int, float] = {}

    def send(self, data: bytes) -> None:
        """Broadcast (unchanged)."""
        self.inner.send(data)

    def receive(self) -> list[bytes]:
        """The inner transport's frames, noting the senders of authentic ones."""
        frames = self.inner.receive()
        if self.now_s is not None:
            for f in frames:
                m = self.inbox.accept(f)
                if m is not None:
                    self.last_heard[m.sender] = self.now_s
        return frames

    def close(self) -> None:
        """Close the inner transport."""
        self.inner.close()

    def silent(self, now_s: float) -> frozenset[int]:
        """Teammates not heard from within ``timeout_s`` of ``now_s``."""
        for rid in self.inbox.roster:
            if rid != self.inbox.self_id:
                self.last_heard.setdefault(rid, now_s)
        return frozenset(r for r, t in self.last_heard.items() if now_s - t > self.timeout_s)

    def world(self, world: WorldState, now_s: float) -> WorldState:
        """``world`` with the silent teammates marked inactive."""
        gone = self.silent(now_s)
        if not gone or not any(r.id in gone and r.active for r in world.own):
            return world
        own = tuple(replace(r, active=False) if r.id in gone else r for r in world.own)
        return replace(world, own=own)
