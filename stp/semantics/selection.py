"""Play selection per robot and per decision cycle (paper, Algorithm 1;
``docs/semantics.md``, "Selection and keeping").

:func:`choose` is what one robot votes for: its current play while the play may be
kept, else a choice among the applicable plays by the playbook's mode. A weighted
choice is pseudo-random but a pure function of the shared team seed, the decision
cycle and the candidate set, so robots with the same view vote alike.

>>> from fractions import Fraction as F
>>> from stp.lang import ir
>>> from stp.lang.ir.resolved import Playbook
>>> pb = Playbook("b", (("A", F(1)), ("B", F(3)), ("Z", F(0))), ir.SelectionMode.WEIGHTS, None, None)
>>> choose(pb, ["A", "B", "Z"], current=None, keep=False, seed=7, cycle=12) in ("A", "B")
True
>>> choose(pb, ["Z"], current=None, keep=False, seed=7, cycle=12) is None   # weight 0: never
True
>>> choose(pb, ["A", "B"], current="B", keep=True, seed=7, cycle=12)   # kept, and voted for
'B'
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from fractions import Fraction

from stp.lang import ir
from stp.lang.ir.resolved import Playbook

__all__ = ["choose", "weighted_choice", "NO_DEFAULT_FALLBACK"]

NO_DEFAULT_FALLBACK = "stop"
"""What play robots do when no play is agreed and the playbook (and its vocabulary)
has no default play: each runs the skill of this name (stand still) until a play is
adopted."""


def weighted_choice(candidates: Sequence[tuple[str, Fraction]], seed: int, cycle: int) -> str | None:
    """A choice among ``candidates`` (name, weight) with probability proportional to
    the weight; weight 0 is never chosen. Deterministic in ``seed``, ``cycle`` and the
    candidate set (its order does not matter)."""
    live = sorted((name, w) for name, w in candidates if w > 0)
    if not live:
        return None
    key = f"{seed}|{cycle}|" + ";".join(f"{n}={w}" for n, w in live)
    digest = hashlib.blake2b(key.encode("utf-8"), digest_size=8).digest()
    total = sum(w for _, w in live)
    point = Fraction(int.from_bytes(digest, "big"), 2 ** 64) * total
    acc = Fraction(0)
    for name, w in live:
        acc += w
        if point < acc:
            return name
    return live[-1][0]


def choose(playbook: Playbook, applicable: Sequence[str], *, current: str | None, keep: bool,
           seed: int, cycle: int) -> str | None:
    """The play one robot votes for in this cycle.

    - ``keep``: the robot may keep ``current`` (its invariant holds and the team still
      runs it, as the runtime defines); it then votes for it again;
    - otherwise: the first of ``applicable`` (in playbook order) under ``priority``,
      a :func:`weighted_choice` under ``weights``; ``None`` when nothing applies
      (the robot votes for no play)."""
    if keep and current is not None:
        return current
    weights = _weights(playbook)
    names = [n for n in applicable if n in weights]
    if playbook.selection == ir.SelectionMode.PRIORITY:
        return next((n for n in names if weights[n] > 0), None)
    return weighted_choice([(n, weights[n]) for n in names], seed, cycle)


_WEIGHTS: dict[int, tuple[Playbook, dict[str, Fraction]]] = {}


def _weights(playbook: Playbook) -> dict[str, Fraction]:
    """``dict(playbook.plays)``, once per playbook object (the caller only reads it)."""
    hit = _WEIGHTS.get(id(playbook))
    if hit is not None and hit[0] is playbook:
        return hit[1]
    if len(_WEIGHTS) >= 256:
        _WEIGHTS.clear()
    w = dict(playbook.plays)
    _WEIGHTS[id(playbook)] = (playbook, w)
    return w
