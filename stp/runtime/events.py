"""``TeamEvents``: latched tactic events shared over the transport
(``docs/semantics.md``, "Events").

An ``emit`` latches ``(event, role)`` flags under ids unique to the emitting
robot and its epoch. The emitter re-sends its pending flags in every beacon (so in
every decision cycle, and more) until the addressed role reports them consumed;
a robot that consumes an event (its transition ``on event`` fired) lists its key
in its beacons' ``consumed`` field, and every robot then drops it. A duplicate
sets a flag already set. Flags are cleared when the play ends. A flag whose
emitter crashes before the receiver heard it is lost with it (the receiver's
tactic then waits, as under a lost pass).
"""

from __future__ import annotations

from collections.abc import Iterable

from stp.runtime.messages import Beacon, LatchedEvent

__all__ = ["TeamEvents"]

Key = tuple[int, int, int]
"""(sender, epoch, event id)."""


class TeamEvents:
    """The latched events of one running play, as one robot knows them."""

    __slots__ = ("me", "epoch", "_next", "pending_flags", "consumed", "own", "_fields")

    def __init__(self, me: int, epoch: int) -> None:
        self.me = me
        self.epoch = epoch
        self._next = 0
        self.pending_flags: dict[Key, tuple[str, int]] = {}
        self.consumed: set[Key] = set()
        self.own: dict[int, tuple[str, int]] = {}
        """This robot's pending emissions by id (what it re-sends)."""
        self._fields: tuple[int, dict[str, object]] | None = None
        """The last :meth:`beacon_fields` and its cycle, until ``own`` or ``consumed``
        changes (every change goes through this class's methods)."""

    def emit(self, event: str, to: int | None = None, *, filled: Iterable[int],
             broadcast: bool = False) -> bool:
        """Latch ``event`` for role ``to`` (every filled role with ``broadcast``);
        an event to none or to an unfilled role is dropped."""
        filled = tuple(filled)
        targets = list(filled) if broadcast else ([to] if to is not None and to in filled else [])
        if targets:
            self._fields = None
        for role in targets:
            self._next += 1
            key = (self.me, self.epoch, self._next)
            self.pending_flags[key] = (event, role)
            self.own[self._next] = (event, role)
        return bool(targets)

    def pending(self, role: int) -> tuple[str, ...]:
        """The events waiting for ``role``, sorted."""
        return tuple(sorted({e for e, rl in self.pending_flags.values() if rl == role}))

    def consume(self, event: str, role: int) -> bool:
        """``role`` takes ``event``: every matching flag is consumed."""
        keys = [k for k, (e, rl) in self.pending_flags.items() if e == event and rl == role]
        if keys:
            self._fields = None
        for k in keys:
            del self.pending_flags[k]
            self.consumed.add(k)
            if k[0] == self.me and k[1] == self.epoch:
                self.own.pop(k[2], None)
        return bool(keys)

    def merge(self, b: Beacon) -> None:
        """Take in a teammate's re-sent flags and consumptions."""
        for k in b.consumed:
            if k not in self.consumed:
                self.consumed.add(k)
                self._fields = None
            self.pending_flags.pop(k, None)
            if k[0] == self.me and k[1] == self.epoch and self.own.pop(k[2], None) is not None:
                self._fields = None
        for ev in b.events:
            key = (b.sender, b.epoch, ev.event_id)
            if key not in self.consumed and ev.role is not None:
                self.pending_flags[key] = (ev.name, ev.role)

    def beacon_fields(self, cycle: int) -> dict[str, object]:
        """The ``events`` and ``consumed`` fields of this robot's beacon (bounded
        by the message schema's limits: the newest ones)."""
        hit = self._fields
        if hit is not None and hit[0] == cycle:
            return dict(hit[1])
        events = tuple(LatchedEvent(i, e, rl, cycle) for i, (e, rl) in sorted(self.own.items()))[-32:]
        # a kept value of an earlier cycle has the same consumptions (every change of
        # them drops it): the same tuple, which the beacon encoder recognises
        consumed = (hit[1]["consumed"] if hit is not None
                    else tuple(sorted(self.consumed))[-32:])
        out: dict[str, object] = {"events": events, "consumed": consumed}
        self._fields = (cycle, out)
        return dict(out)

    def clear(self) -> None:
        """The play ended: every flag is dropped."""
        self.pending_flags.clear()
        self.own.clear()
        self.consumed.clear()
        self._fields = None
