"""The receiving side of the message schema: one :class:`Inbox` per agent.

It turns raw frames into accepted :class:`~stp.runtime.messages.Beacon` values
and counts everything it drops, by :class:`~stp.runtime.messages.DropKind`:

1. frame and HMAC tag (:func:`stp.runtime.messages.decode`): malformed, forged;
2. team and roster: wrong team, unknown sender;
3. playbook hash: a beacon sent under another playbook is dropped, so two
   versions of a playbook never mix in one team;
4. replay: per sender, the newest epoch wins (a restarted robot starts a higher
   epoch, so its new messages are not taken for replays, while anything from its
   old epoch is); inside an epoch a 64-message sliding window (as IPsec's
   anti-replay window) accepts reordered messages once each.

The agent never sees a dropped message; nothing in a frame can raise out of
:meth:`Inbox.accept`.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

from stp.runtime.messages import Beacon, DropKind, MessageError, decode

__all__ = ["REPLAY_WINDOW", "Inbox", "ReplayWindow"]

REPLAY_WINDOW = 64
"""Sequence numbers accepted behind the newest one seen (RFC 4303's default size)."""


@dataclass(slots=True)
class ReplayWindow:
    """Anti-replay state for one sender: its newest epoch, the highest sequence
    number seen in it and a bitmap of the :data:`REPLAY_WINDOW` numbers below."""

    epoch: int = -1
    top: int = -1
    bits: int = 0

    def check_and_set(self, epoch: int, seq: int) -> bool:
        """``True`` (and remember it) if ``(epoch, seq)`` is new; ``False`` for a replay."""
        if epoch < self.epoch:
            return False
        if epoch > self.epoch:
            self.epoch, self.top, self.bits = epoch, seq, 1
            return True
        if seq > self.top:
            shift = seq - self.top
            self.bits = ((self.bits << shift) | 1) & ((1 << REPLAY_WINDOW) - 1)
            self.top = seq
            return True
        back = self.top - seq
        if back >= REPLAY_WINDOW or (self.bits >> back) & 1:
            return False
        self.bits |= 1 << back
        return True


@dataclass(slots=True)
class Inbox:
    """Accepts the beacons of one team, roster and playbook, for robot ``self_id``."""

    key: bytes
    team: int
    playbook: str
    roster: frozenset[int]
    self_id: int
    drops: Counter[DropKind] = field(default_factory=Counter)
    accepted: int = 0
    last_error: str = ""
    _windows: dict[int, ReplayWindow] = field(default_factory=dict)

    def accept(self, data: bytes) -> Beacon | None:
        """The beacon in ``data``, or ``None`` (counted in :attr:`drops`). The
        robot's own messages, echoed back by a transport, are ignored silently."""
        try:
            msg = decode(data, self.key)
        except MessageError as exc:
            self._drop(exc.kind, exc.detail)
            return None
        if msg.team != self.team:
            self._drop(DropKind.WRONG_TEAM, f"team {msg.team}, expected {self.team}")
            return None
        if msg.sender not in self.roster:
            self._drop(DropKind.UNKNOWN_SENDER, f"sender {msg.sender} is not in the roster")
            return None
        if msg.sender == self.self_id:
            return None
        if msg.playbook != self.playbook:
            self._drop(DropKind.WRONG_PLAYBOOK,
                       f"playbook {msg.playbook} from robot {msg.sender}, expected {self.playbook}")
            return None
        win = self._windows.get(msg.sender)
        if win is None:
            win = self._windows[msg.sender] = ReplayWindow()
        if not win.check_and_set(msg.epoch, msg.seq):
            self._drop(DropKind.REPLAYED, f"robot {msg.sender} epoch {msg.epoch} seq {msg.seq}")
            return None
        self.accepted += 1
        return msg

    def accept_all(self, frames: Iterable[bytes]) -> list[Beacon]:
        """The accepted beacons among ``frames``, in arrival order."""
        out = []
        for f in frames:
            m = self.accept(f)
            if m is not None:
                out.append(m)
        return out

    def forget(self, sender: int) -> None:
        """Drop the replay state of ``sender`` (never needed for safety: a newer
        epoch resets it anyway)."""
        self._windows.pop(sender, None)

    def _drop(self, kind: DropKind, detail: str) -> None:
        self.drops[kind] += 1
        self.last_error = detail
