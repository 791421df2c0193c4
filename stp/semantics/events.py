"""Latched events and role-valued decisions (``docs/semantics.md``, "Events").

An ``emit`` sets a flag per (event, addressed role). The team keeps re-sending the
flags every decision cycle until the addressed role consumes the event or the play
ends; a duplicate sets a flag already set, so it is harmless. An event without an
argument is addressed to every filled role. The flags belong to the play, not to
a robot: a robot that takes over a role finds the role's pending events.

>>> latch = EventLatch()
>>> latch.emit("pass", 2, filled=(0, 1, 2, 3))
True
>>> latch.emit("pass", None, filled=(0, 1, 2, 3))   # the receiver decision said none
False
>>> latch.pending(2), latch.pending(3)
(('pass',), ())
>>> latch.consume("pass", 2)
True
>>> latch.emit("go", filled=(0, 1, 2), broadcast=True)   # no argument: every filled role
True
>>> sorted(latch.flags)
[('go', 0), ('go', 1), ('go', 2)]
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["EventLatch", "role_decision"]


class EventLatch:
    """The latched event flags of one running play: a set of (event, role index)."""

    __slots__ = ("flags",)

    def __init__(self, flags: Iterable[tuple[str, int]] = ()) -> None:
        self.flags: set[tuple[str, int]] = set(flags)

    def emit(self, event: str, to: int | None = None, *, filled: Iterable[int],
             broadcast: bool = False) -> bool:
        """Latch ``event`` for role ``to``; with ``broadcast`` (an ``emit`` without an
        argument) for every filled role, the sender's included. An event addressed to
        none or to a role that is not filled is dropped (returns ``False``)."""
        filled = tuple(filled)
        if broadcast:
            targets = list(filled)
        elif to is None:
            return False
        elif to in filled:
            targets = [to]
        else:
            return False
        self.flags.update((event, i) for i in targets)
        return bool(targets)

    def pending(self, role: int) -> tuple[str, ...]:
        """The events waiting for ``role``, sorted."""
        return tuple(sorted(e for e, i in self.flags if i == role))

    def consume(self, event: str, role: int) -> bool:
        """``role`` takes ``event`` (a transition ``on event`` fired); ``False`` if it
        was not pending."""
        if (event, role) in self.flags:
            self.flags.discard((event, role))
            return True
        return False

    def merge(self, other: Iterable[tuple[str, int]]) -> None:
        """Union with flags heard from teammates (re-sent every cycle)."""
        self.flags.update(other)

    def clear(self) -> None:
        """The play ended: every flag is dropped."""
        self.flags.clear()


def role_decision(robot_id: int | None, holders: dict[int, int], caller_role: int) -> int | None:
    """A role-valued decision's result as a role: the robot id the robot interface
    returned, mapped to the filled role it holds (``holders``: role index -> robot id).
    Its own role, a robot that holds no role, or no robot, gives ``None`` (an ``emit``
    to it is dropped; a skill given ``None`` fails).

    >>> role_decision(7, {0: 3, 1: 7}, caller_role=0), role_decision(3, {0: 3, 1: 7}, caller_role=0)
    (1, None)
    """
    if robot_id is None:
        return None
    for role, rid in holders.items():
        if rid == robot_id:
            return None if role == caller_role else role
    return None
