"""``ZenohTransport``: the team channel over Eclipse Zenoh (``eclipse-zenoh``, the
optional ``zenoh`` extra).

Each agent process opens one Zenoh session in **peer** mode with explicit
endpoints: it listens on its own (``tcp/127.0.0.1:PORT`` in the tests) and
connects to its teammates'. Multicast scouting and gossip are off unless asked
for, so an agent joins exactly the peers it is told about and never a stray
Zenoh network on the same LAN. Robot ``i`` publishes on ``PREFIX/i`` and
subscribes to ``PREFIX/*`` from remote sessions only; frames are the
authenticated bytes of :mod:`stp.runtime.messages`, so Zenoh carries nothing the
inbox has not checked.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

from stp.errors import ConfigError

__all__ = ["ZenohTransport", "zenoh_available", "check_endpoint", "check_prefix", "open_peer_session"]

_ENDPOINT = re.compile(r"(tcp|udp|quic|tls)/(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.\-]+):(\d{1,5})\Z")
_PREFIX = re.compile(r"[A-Za-z0-9_\-]+(/[A-Za-z0-9_\-]+)*\Z")
QUEUE_FRAMES = 4096
"""Frames buffered between two :meth:`ZenohTransport.receive` calls (about 2 s of
an 11-robot team at 20 Hz); beyond that the oldest are dropped by Zenoh's ring."""


CONNECT_RETRY = {"period_init_ms": 100, "period_max_ms": 1000, "period_increase_factor": 2}
"""How a session retries an endpoint that is not up yet. Zenoh's defaults (1 s, then
up to 4 s) left the agents of ``stp agents``, which start together, unconnected for
seconds; 100 ms doubling to 1 s connects them within about a tenth of a second of
the peer's start (estimate; one retry per second per missing peer is negligible)."""


def zenoh_available() -> bool:
    """Whether the ``eclipse-zenoh`` package can be imported."""
    try:
        import zenoh  # noqa: F401
    except ImportError:
        return False
    return True


def check_endpoint(ep: str) -> str:
    """``ep`` if it is a Zenoh endpoint ``proto/host:port``; else a :class:`ConfigError`."""
    m = _ENDPOINT.match(ep) if isinstance(ep, str) else None
    if m is None or not 0 < int(m.group(3)) < 65536:
        raise ConfigError(f"bad Zenoh endpoint {ep!r} (expected e.g. tcp/127.0.0.1:7447)")
    return ep


def check_prefix(prefix: str) -> str:
    """``prefix`` if it is a Zenoh key prefix of plain segments; else a :class:`ConfigError`."""
    if not isinstance(prefix, str) or not _PREFIX.match(prefix):
        raise ConfigError(f"bad Zenoh key prefix {prefix!r}")
    return prefix


def open_peer_session(listen: Sequence[str], connect: Sequence[str] = (), *,
                      multicast: bool = False) -> Any:
    """A Zenoh session in peer mode that listens on ``listen`` and connects to
    ``connect`` (endpoints checked by :func:`check_endpoint`), with multicast
    scouting and gossip off unless ``multicast``. Peers that are not up yet are
    retried by Zenoh in the background. A busy port or a missing ``zenoh`` extra
    is a :class:`ConfigError`."""
    listen = [check_endpoint(e) for e in listen]
    connect = [check_endpoint(e) for e in connect]
    try:
        import zenoh
    except ImportError:
        raise ConfigError("ZenohTransport needs the `zenoh` extra: "
                          "pip install 'stp-toolkit[zenoh]'") from None
    cfg = zenoh.Config()
    cfg.insert_json5("mode", '"peer"')
    cfg.insert_json5("listen/endpoints", json.dumps(listen))
    cfg.insert_json5("connect/endpoints", json.dumps(connect))
    cfg.insert_json5("scouting/multicast/enabled", "true" if multicast else "false")
    cfg.insert_json5("scouting/gossip/enabled", "true" if multicast else "false")
    cfg.insert_json5("connect/retry", json.dumps(CONNECT_RETRY))
    try:
        return zenoh.open(cfg)
    except Exception as exc:  # zenoh raises its own ZError for a busy port etc.
        raise ConfigError(f"could not open a Zenoh session on {listen}: {exc}") from None


class ZenohTransport:
    """One robot's :class:`~stp.runtime.transport.Transport` over a Zenoh peer session."""

    def __init__(self, robot_id: int, *, listen: Sequence[str] = (), connect: Sequence[str] = (),
                 prefix: str = "stp/team0", multicast: bool = False,
                 session: Any = None) -> None:
        """Open a session (``listen``, ``connect``, ``multicast``: see
        :func:`open_peer_session`), or use the caller's ``session``, which
        :meth:`close` then leaves open (an agent process shares one session
        between the team channel and the simulator link)."""
        if not isinstance(robot_id, int) or not 0 <= robot_id <= 255:
            raise ConfigError(f"robot id must be in [0, 255], got {robot_id!r}")
        check_prefix(prefix)
        self._own_session = session is None
        if session is None:
            session = open_peer_session(listen, connect, multicast=multicast)
        import zenoh

        self.robot_id = robot_id
        self.prefix = prefix
        self._session: Any = session
        self._pub = self._session.declare_publisher(f"{prefix}/{robot_id}")
        self._sub = self._session.declare_subscriber(
            f"{prefix}/*", zenoh.handlers.RingChannel(QUEUE_FRAMES),
            allowed_origin=zenoh.Locality.REMOTE)
        self._closed = False

    def send(self, data: bytes) -> None:
        """Publish ``data`` on this robot's key."""
        if not self._closed:
            self._pub.put(data)

    def receive(self) -> list[bytes]:
        """Every frame received since the last call."""
        out: list[bytes] = []
        if self._closed:
            return out
        while True:
            s = self._sub.try_recv()
            if s is None:
                return out
            out.append(bytes(s.payload.to_bytes()))

    def receive_wait(self, timeout_s: float) -> list[bytes]:
        """Wait up to ``timeout_s`` for at least one frame, then drain."""
        import time

        end = time.monotonic() + timeout_s
        while True:
            got = self.receive()
            if got or time.monotonic() >= end:
                return got
            time.sleep(0.0002)

    def close(self) -> None:
        """Undeclare and close the session."""
        if not self._closed:
            self._closed = True
            self._sub.undeclare()
            self._pub.undeclare()
            if self._own_session:
                self._session.close()
