"""``AgreementNode``: one robot's side of play agreement, transport-agnostic.

Per control tick the agent hands it the frames that arrived and its current
:class:`~stp.runtime.selection.View`; the node

1. accepts the authenticated frames (:class:`~stp.runtime.inbox.Inbox`) and
   records their votes by the *sender's* cycle number (:class:`VoteBook`);
2. when the robot's clock has left its cycle ``c``, tallies the votes for ``c``
   (:func:`~stp.runtime.agreement.tally`): the adopted play is what the robot
   executes from now on ("the decision of cycle ``c``"), then casts its vote for
   the new cycle (:func:`~stp.runtime.selection.choose_vote`), fixed for the
   whole cycle;
3. returns the beacon to broadcast (the vote is re-sent every tick of the cycle,
   so one lost frame does not lose the vote).

The node never sees the simulator or the playbook text; the agent of
:mod:`stp.runtime` wraps it with the evaluator, role assignment and tactics.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from stp.runtime.agreement import QuorumMode, Tally, VoteBook, tally
from stp.runtime.inbox import Inbox
from stp.runtime.messages import Beacon, encode, make_beacon
from stp.runtime.selection import SelectionSpec, View, VoteReason, choose_vote

__all__ = ["NodeConfig", "AgreementNode"]

_EXTRA = frozenset({"assignment", "cost_robots", "costs", "events", "consumed", "progress"})
"""The beacon fields :meth:`AgreementNode.beacon` takes from its caller (with
:class:`~stp.runtime.messages.Beacon`'s defaults)."""


@dataclass(frozen=True, slots=True)
class NodeConfig:
    """What every robot of a team shares."""

    roster: tuple[int, ...]
    spec: SelectionSpec
    key: bytes
    playbook: str
    """The playbook's hash (:func:`stp.runtime.messages.playbook_hash`)."""
    team: int = 0
    mode: QuorumMode = QuorumMode.ROSTER
    team_seed: int = 0


@dataclass(slots=True)
class AgreementNode:
    """One robot's agreement state (create a new node, with a higher ``epoch``,
    when the robot restarts)."""

    config: NodeConfig
    robot_id: int
    epoch: int
    cycle: int | None = None
    """The cycle the robot is in (``None`` before its first tick)."""
    started_cycle: int | None = None
    current: str | None = None
    """The play being executed (``None``: the default play)."""
    last: Tally | None = None
    """The tally of the last cycle that ended."""
    vote: str | None = None
    reason: VoteReason = VoteReason.RESTARTED
    seq: int = 0
    book: VoteBook = field(default_factory=VoteBook)
    inbox: Inbox = field(init=False)
    peers: dict[int, Beacon] = field(default_factory=dict)
    """The latest beacon accepted from each teammate."""

    primed: str | None = None
    """Set by :meth:`prime`: the play the robot votes for in its first cycle."""

    def __post_init__(self) -> None:
        c = self.config
        self.inbox = Inbox(c.key, c.team, c.playbook, frozenset(c.roster), self.robot_id)

    def prime(self, play: str) -> None:
        """Start as a robot of a team that has been running ``play``: in its first
        cycle the robot votes to keep it instead of abstaining (a robot that has just
        started cannot know its earlier vote; a set-up that says the team runs
        ``play`` says what it was). Call before the first :meth:`advance`."""
        self.current = play
        self.primed = play

    def receive(self, frames: Iterable[bytes]) -> list[Beacon]:
        """Accept ``frames``; store their votes. Returns the accepted beacons."""
        accepted = self.inbox.accept_all(frames)
        now = self.cycle if self.cycle is not None else 0
        for m in accepted:
            self.book.record(now, m.sender, m.cycle, m.vote)
            prev = self.peers.get(m.sender)
            if prev is None or (m.epoch, m.seq) > (prev.epoch, prev.seq):
                self.peers[m.sender] = m
        return accepted

    def advance(self, cycle: int, view: View) -> Tally | None:
        """Move the robot's clock to ``cycle``. If that leaves its cycle, tally the
        cycle it leaves (returned), adopt its play and vote for ``cycle``."""
        ended: Tally | None = None
        if self.cycle is None:
            self.cycle = self.started_cycle = cycle
            if self.primed is not None:
                self.vote, self.reason = self.primed, VoteReason.KEEP
            else:
                self.vote, self.reason = None, VoteReason.RESTARTED
            self.book.record(cycle, self.robot_id, cycle, self.vote)
            return None
        if cycle <= self.cycle:
            return None
        c = self.config
        ended = tally(self.cycle, self.book.votes.get(self.cycle, {}), c.mode, len(c.roster))
        self.last = ended
        self.current = ended.adopted
        self.cycle = cycle
        self.book.prune(cycle)
        self.vote, self.reason = choose_vote(c.spec, view, self.current, ended.adopted,
                                             c.team_seed, cycle)
        self.book.record(cycle, self.robot_id, cycle, self.vote)
        return ended

    def beacon(self, **extra: object) -> Beacon:
        """This tick's beacon (a fresh sequence number); ``extra`` sets the other
        fields (assignment, costs, events, progress)."""
        c = self.config
        self.seq += 1
        cycle = self.cycle if self.cycle is not None else 0
        if not extra.keys() <= _EXTRA:  # not a field: Beacon says so
            return Beacon(c.team, self.robot_id, self.epoch, self.seq, cycle, c.playbook,
                          self.vote, self.current, **extra)  # type: ignore[arg-type]
        get = extra.get
        return make_beacon(c.team, self.robot_id, self.epoch, self.seq, cycle, c.playbook,
                           self.vote, self.current, get("assignment", ()),  # type: ignore[arg-type]
                           get("cost_robots", ()), get("costs", ()),  # type: ignore[arg-type]
                           get("events", ()), get("consumed", ()),  # type: ignore[arg-type]
                           get("progress"))  # type: ignore[arg-type]

    def frame(self, **extra: object) -> bytes:
        """This tick's beacon, encoded and authenticated."""
        return encode(self.beacon(**extra), self.config.key)
