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
   true and robot count in range) in playbook order; ``priority`` takes the first,
   ``weights`` draws one with :func:`weighted_choice`;
4. no candidate: it votes for nothing (``None``), which in the tally is the same
   as voting for the default play.
"""

from __future__ import annotations

import enum
import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from stp.errors import ConfigError

__all__ = ["SelectionMode", "PlayOption", "SelectionSpec", "View", "VoteReason", "choose_vote",
           "weighted_choice"]


class SelectionMode(enum.Enum):
    """How a playbook picks among applicable plays (mirrors :class:`stp.lang.ir.SelectionMode`)."""

    PRIORITY = "priority"
    """The first applicable play in playbook order."""
    WEIGHTS = "weights"
    """A weighted choice, deterministic in the team seed, cycle and candidate set."""


@dataclass(frozen=True, slots=True)
class PlayOption:
    """A play of the playbook with its effective weight."""

    name: str
    weight: Fraction = Fraction(1)


@dataclass(frozen=True, slots=True)
class SelectionSpec:
    """What selection needs of a playbook: plays in order, mode, default play."""

    plays: tuple[PlayOption, ...]
    mode: SelectionMode = SelectionMode.PRIORITY
    default_play: str | None = None

    def __post_init__(self) -> None:
        names = [p.name for p in self.plays]
        if len(set(names)) != len(names):
            raise ConfigError("a playbook lists a play twice")
        for p in self.plays:
            if p.weight < 0:
                raise ConfigError(f"play `{p.name}` has a negative weight")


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


def weighted_choice(options: Sequence[PlayOption], team_seed: int, cycle: int) -> str | None:
    """A weighted draw among ``options`` that depends only on the team seed, the
    cycle and the candidate set (names and weights in order), so robots with the
    same view draw the same play. ``None`` if every weight is zero.

    >>> opts = [PlayOption("a", Fraction(1)), PlayOption("b", Fraction(3))]
    >>> weighted_choice(opts, 7, 12) == weighted_choice(list(opts), 7, 12)
    True
    """
    total = sum((o.weight for o in options), Fraction(0))
    if total <= 0:
        return None
    key = f"{team_seed}|{cycle}|" + ",".join(f"{o.name}:{o.weight}" for o in options)
    u = int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "big")
    point = Fraction(u, 1 << 64) * total  # exact: the same on every machine
    acc = Fraction(0)
    for o in options:
        acc += o.weight
        if o.weight > 0 and point < acc:
            return o.name
    return [o for o in options if o.weight > 0][-1].name


def choose_vote(spec: SelectionSpec, view: View, current: str | None, last_adopted: str | None,
                team_seed: int, cycle: int) -> tuple[str | None, VoteReason]:
    """The robot's vote for ``cycle`` and why (see the module docstring).
    ``current`` is the play it executes (``None``: the default play);
    ``last_adopted`` the play its tally of the previous cycle adopted."""
    if view.stale:
        return None, VoteReason.STALE
    if (current is not None and current != spec.default_play and current == last_adopted
            and current in view.invariant and current not in view.ended):
        return current, VoteReason.KEEP
    candidates = [p for p in spec.plays if p.name in view.applicable and p.name != spec.default_play]
    if not candidates:
        return None, VoteReason.NONE_APPLICABLE
    if spec.mode is SelectionMode.PRIORITY:
        return candidates[0].name, VoteReason.SELECT
    pick = weighted_choice(candidates, team_seed, cycle)
    return pick, (VoteReason.SELECT if pick is not None else VoteReason.NONE_APPLICABLE)
