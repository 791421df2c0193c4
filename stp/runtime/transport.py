"""The transport interface the agents use: broadcast bytes to the team, drain
what arrived. :class:`~stp.runtime.network.SimulatedNetwork` endpoints and
:class:`~stp.runtime.zenoh_transport.ZenohTransport` implement it."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

__all__ = ["Transport"]


@runtime_checkable
class Transport(Protocol):
    """One robot's connection to its team's channel."""

    def send(self, data: bytes) -> None:
        """Broadcast ``data`` to every teammate (best effort: it may be lost)."""
        ...

    def receive(self) -> list[bytes]:
        """Every frame that arrived since the last call, in arrival order."""
        ...

    def close(self) -> None:
        """Release the connection."""
        ...
