"""Keeping and selecting a play: what a robot votes for in a decision cycle.

The agent evaluates the playbook's conditions on its own world model into a
:class:`View`; :func:`choose_vote` turns it into a vote (paper, Algorithm 1 and
Section 3.2):

1. a robot whose world model is stale abstains (``None``);
2. **keep**: a robot executing play ``P`` votes for ``P`` again while ``P``'s
   invariant holds on its world model, ``P`` has not ended (timeout, DONE, all
   roles done), and *the team still runs it*: the robot's own tally of the last
   decision cycle adopted ``P`` (so a quorum voted for it in that cycle; this is
   Algorithm 1's ``checkPlayStatePeers``);
3. **select**: otherwise the candidates are the applicable plays (precondition
   true and robot count in range) in playbook order, and
   :func:`stp.semantics.selection.choose` picks one (``docs/semantics.md``,
   "Selection and keeping"): ``priority`` the first of positive weight,
   ``weights`` a weighted draw, a pure function of the team seed, the cycle and the
   candidate set;
4. no candidate: it votes for nothing (``None``), which in the tally is the same
   as voting for the default play.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

from stp.errors import ConfigError
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.runtime._fast import checked
from stp.semantics.selection import choose, weighted_choice

__all__ = ["SelectionMode", "PlayOption", "SelectionSpec", "View", "VoteReason", "choose_vote",
           "weighted_choice", "make_view"]

SelectionMode = ir.SelectionMode
"""``priority`` or ``weights`` (the IR's enum)."""


@dataclass(frozen=True, slots=True)
class PlayOption:
    """A play of the playbook with its effective weight."""

    name: str
    weight: Fraction = Fraction(1)


@dataclass(frozen=True, slots=True)
class SelectionSpec:
    """What selection needs of a playbook: plays in order, mode, default play.
    :meth:`from_playbook` takes them from a resolved playbook; the choice itself is
    :func:`stp.semantics.selection.choose`, the one rule the checker shares."""

    plays: tuple[PlayOption, ...]
    mode: ir.SelectionMode = ir.SelectionMode.PRIORITY
    default_play: str | None = None
    playbook: r.Playbook = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        names = [p.name for p in self.plays]
        if len(set(names)) != len(names):
            raise ConfigError("a playbook lists a play twice")
        for p in self.plays:
            if p.weight < 0:
                raise ConfigError(f"play `{p.name}` has a negative weight")
        object.__setattr__(self, "playbook", r.Playbook(
            "runtime", tuple((p.name, p.weight) for p in self.plays), self.mode,
            self.default_play, None))

    @classmethod
    def from_playbook(cls, pb: r.Playbook) -> SelectionSpec:
        """The spec of a resolved playbook."""
        return cls(tuple(PlayOption(n, w) for n, w in pb.plays), pb.selection, pb.default_play)


@dataclass(frozen=True, slots=True)
class View:
    """One robot's evaluated conditions in one decision cycle."""

    applicable: frozenset[str] = frozenset()
    """Plays whose precondition holds and whose robot range admits the active robots."""
    invariant: frozenset[str] = frozenset()
    """Plays whose invariant holds."""
    ended: frozenset[str] = frozenset()
    """Plays that ended by timeout, DONE condition or all roles done."""
    stale: bool = False
    """The world model is older than the staleness limit."""


class _ViewTwin:
    __slots__ = ("applicable", "invariant", "ended", "stale")

    def __init__(self, applicable: frozenset[str], invariant: frozenset[str],
                 ended: frozenset[str], stale: bool) -> None:
        self.applicable = applicable
        self.invariant = invariant
        self.ended = ended
        self.stale = stale
        self.__class__ = View  # type: ignore[assignment]


make_view: Callable[[frozenset[str], frozenset[str], frozenset[str], bool], View] = checked(
    View, _ViewTwin, (frozenset({"A"}), frozenset({"A"}), frozenset(), False))
"""``make_view(applicable, invariant, ended, stale)``: a :class:`View`, built fast
(:mod:`stp.runtime._fast`)."""


class VoteReason(enum.Enum):
    """Why a robot voted as it did (recorded in annotations)."""

    STALE = "stale"
    """Stale world model: abstained."""
    KEEP = "keep"
    """Kept the current play."""
    SELECT = "select"
    """Selected among the applicable plays."""
    NONE_APPLICABLE = "none_applicable"
    """No play applicable: voted for nothing (the default play)."""
    RESTARTED = "restarted"
    """Started in this cycle: abstained (it cannot know its earlier vote)."""


def choose_vote(spec: SelectionSpec, view: View, current: str | None, last_adopted: str | None,
                team_seed: int, cycle: int) -> tuple[str | None, VoteReason]:
    """The robot's vote for ``cycle`` and why (see the module docstring).
    ``current`` is the play it executes (``None``: the default play);
    ``last_adopted`` the play its tally of the previous cycle adopted."""
    if view.stale:
        return None, VoteReason.STALE
    keep = (current is not None and current != spec.default_play and current == last_adopted
            and current in view.invariant and current not in view.ended)
    # a kept play is voted for again whatever applies (choose() reads no candidates)
    names = () if keep else [p.name for p in spec.plays
                             if p.name in view.applicable and p.name != spec.default_play]
    pick = choose(spec.playbook, names, current=current, keep=keep, seed=team_seed, cycle=cycle)
    if keep:
        return pick, VoteReason.KEEP
    return pick, (VoteReason.SELECT if pick is not None else VoteReason.NONE_APPLICABLE)
