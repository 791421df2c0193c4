"""The simulator's out-of-process interface (:mod:`stp.sim.remote`) carried over Zenoh.

Key expressions under a run's prefix ``P`` (``stp/agents/<run id>``):

- ``P/obs/<id>``: the simulator publishes robot ``id``'s observations (and the end
  of the run) there; only robot ``id``'s process subscribes;
- ``P/cmd/<id>``: robot ``id``'s process publishes its commands; the simulator
  subscribes to ``P/cmd/*``;
- ``P/team/<id>``: the team's beacons (:class:`~stp.runtime.zenoh_transport.ZenohTransport`),
  which the simulator does not read.

Frames are the authenticated bytes of :mod:`stp.sim.remote`; Zenoh carries nothing
the receiver has not checked. Received frames are queued by a Zenoh callback
(:data:`LINK_QUEUE_FRAMES` at most, the oldest kept and the newest counted in
``overflow`` when full), so that waiting for a command blocks instead of polling.
"""

from __future__ import annotations

import queue
from collections.abc import Iterable
from typing import Any

from stp.errors import ConfigError
from stp.runtime.zenoh_transport import check_prefix

__all__ = ["LINK_QUEUE_FRAMES", "ZenohSimLink", "ZenohRobotLink"]

LINK_QUEUE_FRAMES = 4096
"""Frames queued between two reads (an 11-robot team answering 300 ticks)."""


class _Inbound:
    """A Zenoh subscriber feeding a bounded queue."""

    def __init__(self, session: Any, key: str) -> None:
        import zenoh

        self.q: queue.Queue[bytes] = queue.Queue(LINK_QUEUE_FRAMES)
        self.overflow = 0

        def on_sample(sample: Any) -> None:
            try:
                self.q.put_nowait(bytes(sample.payload.to_bytes()))
            except queue.Full:
                self.overflow += 1

        self.sub = session.declare_subscriber(key, on_sample, allowed_origin=zenoh.Locality.REMOTE)

    def wait(self, timeout_s: float) -> list[bytes]:
        out: list[bytes] = []
        try:
            if timeout_s > 0:
                out.append(self.q.get(timeout=timeout_s))
            else:
                out.append(self.q.get_nowait())
        except queue.Empty:
            return out
        while True:
            try:
                out.append(self.q.get_nowait())
            except queue.Empty:
                return out

    def close(self) -> None:
        self.sub.undeclare()


def _check_id(robot_id: object) -> int:
    if not isinstance(robot_id, int) or isinstance(robot_id, bool) or not 0 <= robot_id <= 255:
        raise ConfigError(f"robot id must be in [0, 255], got {robot_id!r}")
    return robot_id


class ZenohSimLink:
    """The simulator's side (:class:`stp.sim.remote.SimLink`) on a Zenoh session."""

    def __init__(self, session: Any, prefix: str, robot_ids: Iterable[int]) -> None:
        check_prefix(prefix)
        self._pubs = {_check_id(i): session.declare_publisher(f"{prefix}/obs/{i}")
                      for i in robot_ids}
        self._in = _Inbound(session, f"{prefix}/cmd/*")

    @property
    def overflow(self) -> int:
        """Frames dropped because the queue was full."""
        return self._in.overflow

    def send_to(self, robot_id: int, data: bytes) -> None:
        """Publish ``data`` for robot ``robot_id``."""
        pub = self._pubs.get(robot_id)
        if pub is None:
            raise ConfigError(f"robot {robot_id} has no link here")
        pub.put(data)

    def receive_wait(self, timeout_s: float) -> list[bytes]:
        """Wait up to ``timeout_s`` for a command frame, then drain."""
        return self._in.wait(timeout_s)

    def close(self) -> None:
        """Undeclare the publishers and the subscriber (the session stays open)."""
        self._in.close()
        for p in self._pubs.values():
            p.undeclare()


class ZenohRobotLink:
    """One robot process's side: its observations in, its commands out."""

    def __init__(self, session: Any, prefix: str, robot_id: int) -> None:
        check_prefix(prefix)
        self.robot_id = _check_id(robot_id)
        self._pub = session.declare_publisher(f"{prefix}/cmd/{robot_id}")
        self._in = _Inbound(session, f"{prefix}/obs/{robot_id}")

    @property
    def overflow(self) -> int:
        """Frames dropped because the queue was full."""
        return self._in.overflow

    def send(self, data: bytes) -> None:
        """Publish a command frame."""
        self._pub.put(data)

    def receive_wait(self, timeout_s: float) -> list[bytes]:
        """Wait up to ``timeout_s`` for an observation frame, then drain."""
        return self._in.wait(timeout_s)

    def close(self) -> None:
        """Undeclare (the session stays open)."""
        self._in.close()
        self._pub.undeclare()

