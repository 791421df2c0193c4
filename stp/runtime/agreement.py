"""Agreement on the play (paper, Section 4.3): votes, quorum, adoption.

Every robot casts at most one vote per decision cycle: a play name, or an
abstention (``None``: it is heard but votes for nothing, e.g. with a stale world
model). It broadcasts that vote throughout the cycle. When its clock leaves cycle
``c`` it tallies the votes it received *for cycle c* (its own included) and adopts
a play ``p`` for the next cycle if ``2 * votes(p) > base``; otherwise it runs the
default play. What ``base`` is, is the quorum mode:

``heard``
    the robots it heard from in cycle ``c``, itself included (the paper's
    "more than half of the active robots", read literally). It keeps working with
    few robots alive, but under message loss two robots can adopt different plays
    in the same cycle: robots that hear only their own side of a partition each
    see a majority of what they hear.
``roster``
    the configured team size. Two sets of more than half the roster share a
    robot, and that robot cast one vote in the cycle, so two robots can never adopt
    different plays in one cycle, whatever is lost, delayed, duplicated or
    reordered. The price: with fewer than a majority of the roster alive (or
    reachable) no play is ever adopted, and the team runs the default play.

The safety argument needs each robot to vote once per cycle, which three rules
enforce: a robot's vote is fixed at the start of the cycle; the
:class:`VoteBook` keeps the first vote per sender and cycle and counts a
different second one as an equivocation; and a robot that (re)starts abstains in
the cycle it starts in (it cannot know what it voted before it crashed).
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field

from stp.errors import ConfigError
from stp.runtime._fast import checked

__all__ = ["QuorumMode", "Tally", "tally", "VoteBook", "VOTE_HORIZON_CYCLES"]

VOTE_HORIZON_CYCLES = 4
"""Votes more than this many cycles ahead of or behind the robot's own cycle are
not stored (clock skew is far smaller; it bounds the memory a sender can fill)."""


class QuorumMode(enum.Enum):
    """What "more than half" counts."""

    HEARD = "heard"
    """More than half of the robots heard from in the cycle, self included."""
    ROSTER = "roster"
    """More than half of the configured team."""

    @classmethod
    def parse(cls, text: str) -> QuorumMode:
        """``"heard"`` or ``"roster"``; anything else is a :class:`ConfigError`."""
        try:
            return cls(text)
        except ValueError:
            raise ConfigError(f"unknown quorum mode {text!r} (expected heard or roster)") from None


@dataclass(frozen=True, slots=True)
class Tally:
    """The outcome of one robot's count for one cycle."""

    cycle: int
    adopted: str | None
    """The play adopted (``None``: no majority, the default play runs)."""
    counts: tuple[tuple[str, int], ...]
    """Votes per play, most votes first, then by name."""
    heard: int
    """Robots heard from in the cycle, self included (abstainers too)."""
    base: int
    """What "more than half" is taken of."""
    voters: tuple[tuple[int, str | None], ...] = ()
    """The votes counted, by sender (for the property tests and annotations)."""

    @property
    def needed(self) -> int:
        """Votes a play needs: the smallest count above half of :attr:`base`."""
        return self.base // 2 + 1


class _TallyTwin:
    __slots__ = ("cycle", "adopted", "counts", "heard", "base", "voters")

    def __init__(self, cycle: int, adopted: str | None, counts: tuple[tuple[str, int], ...],
                 heard: int, base: int, voters: tuple[tuple[int, str | None], ...]) -> None:
        self.cycle = cycle
        self.adopted = adopted
        self.counts = counts
        self.heard = heard
        self.base = base
        self.voters = voters
        self.__class__ = Tally  # type: ignore[assignment]


_make_tally = checked(Tally, _TallyTwin, (3, "A", (("A", 2), ("B", 1)), 3, 5, ((0, "A"), (1, None))))
"""``Tally`` with every field positional, built fast (:mod:`stp.runtime._fast`)."""


def _rank(kv: tuple[str, int]) -> tuple[int, str]:
    return -kv[1], kv[0]


def tally(cycle: int, votes: Mapping[int, str | None], mode: QuorumMode, roster_size: int) -> Tally:
    """Count ``votes`` (sender -> play or ``None``) for ``cycle`` under ``mode``."""
    counter: dict[str, int] = {}
    for v in votes.values():
        if v is not None:
            counter[v] = counter.get(v, 0) + 1
    # one play voted for (the rule in a team that agrees): nothing to rank
    ranked = tuple(counter.items()) if len(counter) < 2 else tuple(sorted(counter.items(),
                                                                          key=_rank))
    heard = len(votes)
    base = heard if mode is QuorumMode.HEARD else roster_size
    adopted = None
    if ranked and 2 * ranked[0][1] > base:
        adopted = ranked[0][0]
    return _make_tally(cycle, adopted, ranked, heard, base, tuple(sorted(votes.items())))


@dataclass(slots=True)
class VoteBook:
    """The votes one robot has received, by cycle and sender: the first vote per
    sender and cycle counts; a different later one is an equivocation."""

    votes: dict[int, dict[int, str | None]] = field(default_factory=dict)
    equivocations: int = 0
    out_of_horizon: int = 0

    def record(self, now_cycle: int, sender: int, cycle: int, vote: str | None) -> bool:
        """Store ``sender``'s vote for ``cycle``; ``False`` if it was refused
        (outside the horizon, or a second different vote)."""
        if abs(cycle - now_cycle) > VOTE_HORIZON_CYCLES:
            self.out_of_horizon += 1
            return False
        book = self.votes.setdefault(cycle, {})
        if sender in book:
            if book[sender] != vote:
                self.equivocations += 1
                return False
            return True
        book[sender] = vote
        return True

    def of(self, cycle: int) -> dict[int, str | None]:
        """The votes stored for ``cycle`` (a copy)."""
        return dict(self.votes.get(cycle, {}))

    def prune(self, now_cycle: int) -> None:
        """Forget cycles older than the horizon."""
        for c in [c for c in self.votes if c < now_cycle - VOTE_HORIZON_CYCLES]:
            del self.votes[c]
