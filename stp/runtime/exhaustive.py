"""A bounded exhaustive check of play agreement (not sampling).

**Model of one decision cycle** for a team of ``n`` robots (``n <= 4``):

- each robot casts one vote: abstain, or one of ``n`` plays ``P0..P{n-1}`` (more
  plays add no case: ``n`` votes name at most ``n`` distinct plays, and the rule
  treats play names alike, so any vote vector over more plays is a relabelling of
  one enumerated here);
- each of the ``n (n - 1)`` directed links either delivers the sender's vote before
  the receiver tallies the cycle or does not. Loss, a delay past the tally,
  a partition, a crashed sender and clock skew all look like "not delivered" to the
  tally; duplication is absorbed by the vote book (the same vote twice counts
  once) and reordering cannot change a count;
- each robot tallies its own vote plus the delivered ones with the runtime's own
  :class:`~stp.runtime.agreement.VoteBook` and :func:`~stp.runtime.agreement.tally`.

Every vote vector (``(n + 1) ** n``: 625 for four robots) is checked against
every delivery pattern (``2 ** (n (n - 1))``: 4,096 for four robots), with no
symmetry reduction: 2,560,000 cases for four robots. Each robot's tally depends
only on its incoming links, so it is computed once per (vote vector, robot,
incoming-link subset) and looked up for every pattern; every pattern is still
checked.

**Why one cycle suffices.** The property "no two robots adopt different
non-default plays for cycle ``c``" depends only on the votes cast for ``c`` and on
which of them reached whom before each tally of ``c``. Everything before (the
keep rule, earlier adoptions, world models, restarts) only decides *which* votes
are cast, and every combination is enumerated. So the one-cycle check is the
inductive step for every cycle, provided each robot casts one vote per cycle,
which the node enforces (:mod:`stp.runtime.agreement`). A robot that restarts
mid-cycle may be seen by some robots with its old vote and by others abstaining
(the vote book keeps whichever arrived first); an abstention supports no play,
so to a ``roster`` tally it is the same as a lost vote, a case enumerated here.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from stp.runtime.agreement import QuorumMode, VoteBook, tally

__all__ = ["Counterexample", "ExhaustiveResult", "check_agreement"]


@dataclass(frozen=True, slots=True)
class Counterexample:
    """A vote vector and delivery pattern under which two robots split."""

    votes: tuple[str | None, ...]
    delivered: tuple[tuple[int, int], ...]
    """The directed links ``(sender, receiver)`` that delivered."""
    adopted: tuple[str | None, ...]

    def describe(self) -> str:
        """A one-paragraph account for people."""
        v = ", ".join(f"robot {i} votes {p or 'nothing'}" for i, p in enumerate(self.votes))
        links = ", ".join(f"{a}->{b}" for a, b in self.delivered) or "none"
        a = ", ".join(f"robot {i} adopts {p or 'the default'}" for i, p in enumerate(self.adopted))
        return f"{v}; delivered links: {links}; {a}"


@dataclass(frozen=True, slots=True)
class ExhaustiveResult:
    """What :func:`check_agreement` found."""

    n: int
    mode: QuorumMode
    vote_vectors: int
    patterns: int
    cases: int
    violations: int
    first: Counterexample | None


def check_agreement(n: int, mode: QuorumMode) -> ExhaustiveResult:
    """Check every vote vector against every delivery pattern for ``n`` robots."""
    if not 1 <= n <= 4:
        raise ValueError("the exhaustive check covers teams of 1 to 4 robots")
    plays: tuple[str | None, ...] = (None,) + tuple(f"P{k}" for k in range(n))
    links = [(a, b) for a in range(n) for b in range(n) if a != b]
    n_links = len(links)
    # for robot b: its incoming links' bit positions in the pattern, sender order
    incoming = [[(k, a) for k, (a, bb) in enumerate(links) if bb == b] for b in range(n)]
    patterns = 1 << n_links
    # pattern -> per robot, the index of its incoming subset
    sub_index = [[sum(((p >> k) & 1) << j for j, (k, _) in enumerate(incoming[b]))
                  for b in range(n)] for p in range(patterns)]
    cases = violations = vectors = 0
    first: Counterexample | None = None
    for votes in itertools.product(plays, repeat=n):
        vectors += 1
        # adopted[b][s]: robot b's adoption when it received from the senders in subset s
        adopted: list[list[str | None]] = []
        for b in range(n):
            row = []
            for s in range(1 << (n - 1)):
                book = VoteBook()
                book.record(0, b, 0, votes[b])
                for j, (_, a) in enumerate(incoming[b]):
                    if (s >> j) & 1:
                        book.record(0, a, 0, votes[a])
                        book.record(0, a, 0, votes[a])  # a duplicate counts once
                row.append(tally(0, book.of(0), mode, n).adopted)
            adopted.append(row)
        for p in range(patterns):
            cases += 1
            idx = sub_index[p]
            seen: str | None = None
            split = False
            for b in range(n):
                got = adopted[b][idx[b]]
                if got is not None:
                    if seen is None:
                        seen = got
                    elif got != seen:
                        split = True
                        break
            if split:
                violations += 1
                if first is None:
                    first = Counterexample(
                        votes, tuple(links[k] for k in range(n_links) if (p >> k) & 1),
                        tuple(adopted[b][idx[b]] for b in range(n)))
    return ExhaustiveResult(n, mode, vectors, patterns, cases, violations, first)
