"""Hypothesis strategies of small playbooks over *finite* vocabularies, for
brute-force tests of the checker (``tests/checker/test_brute_force.py``): every
world state of such a vocabulary can be enumerated, so each verdict of the
checker can be compared with an explicit search::

    from hypothesis import given
    from stp.testing import finite_playbooks

    @given(finite_playbooks())
    def test_verdicts(fp):
        result = compile_text(fp.source, "<finite>")
        for state in fp.states(): ...

A finite vocabulary has no geometry: team possession (an enum), the number of
active own robots (a small bounded int, the team has 2 or 3 robots), one to three
free predicates (bools, supplied as facts) and, with ``sensed=True``, one sensed
bounded int, ``staleness`` in ``0..3``, bound to ``ball.age_s`` so that a world
state carries it (sensed with standard error 1: with ``k = 1`` each robot's value
is within one step of the truth). Plays have type-correct conditions over these
names, robot ranges within their roles, and the playbook a selection mode (weights
of 0 in either mode) and sometimes a domain constraint.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from hypothesis import strategies as st

from stp.world import BallState, Possession, RobotState, WorldState

__all__ = ["FinitePlaybook", "finite_playbooks", "finite_conditions"]

_POSS = ("ours", "theirs", "none")


@dataclass(frozen=True, slots=True)
class FinitePlaybook:
    """A generated playbook and the finite vocabulary it is written over."""

    source: str
    own: int
    preds: tuple[str, ...]
    sensed: bool
    play_names: tuple[str, ...]

    def states(self) -> Iterator[tuple[WorldState, dict[str, bool]]]:
        """Every world state of the vocabulary (before the domain constraints): the
        world and the free predicates' values. At least one own robot is active (the
        robot that believes it)."""
        levels = range(4) if self.sensed else (0,)
        for poss, n, lvl, vals in itertools.product(
                _POSS, range(1, self.own + 1), levels,
                itertools.product((False, True), repeat=len(self.preds))):
            yield world(self.own, poss, n, lvl), dict(zip(self.preds, vals, strict=True))


def world(own: int, possession: str, n_active: int, staleness: int = 0) -> WorldState:
    """A world state of a finite vocabulary: the first ``n_active`` robots active."""
    robots = tuple(RobotState(i, (float(i), -5.0), 0.0, active=i < n_active)
                   for i in range(own))
    opp = (RobotState(0, (0.0, 5.0), 0.0),)
    return WorldState(0.0, BallState((0.0, 0.0), age_s=float(staleness)), robots, opp,
                      Possession(possession))


_stale = st.tuples(st.sampled_from((">=", "<=", "==", "<", ">")), st.integers(0, 3)).map(
    lambda t: f"staleness {t[0]} {t[1]}")


def _atom(preds: tuple[str, ...], own: int, sensed: bool) -> st.SearchStrategy[str]:
    opts = [
        st.sampled_from(_POSS).map(lambda v: f"possession == {v}"),
        st.sampled_from(_POSS).map(lambda v: f"possession != {v}"),
        st.sampled_from(preds),
        st.tuples(st.sampled_from((">=", "<=", "==", "!=", "<", ">")),
                  st.integers(0, own + 1)).map(lambda t: f"n_own_active {t[0]} {t[1]}"),
    ]
    if sensed:
        opts.append(_stale)
    return st.one_of(opts)


def finite_conditions(preds: tuple[str, ...], own: int, sensed: bool = False,
                      depth: int = 2) -> st.SearchStrategy[str]:
    """Type-correct conditions over a finite vocabulary, as source text."""
    leaf = _atom(preds, own, sensed)
    if depth <= 0:
        return leaf
    sub = finite_conditions(preds, own, sensed, depth - 1)
    return st.one_of(
        leaf, leaf,
        sub.map(lambda c: f"!({c})"),
        st.tuples(sub, st.sampled_from(("&&", "||")), sub).map(
            lambda t: f"({t[0]}) {t[1]} ({t[2]})"),
    )


@st.composite
def finite_playbooks(draw: Any, sensed: bool = False, max_plays: int = 4) -> FinitePlaybook:
    """A small playbook (1 to ``max_plays`` plays) over a finite vocabulary."""
    own = draw(st.integers(2, 3))
    preds = tuple(f"p{i}" for i in range(draw(st.integers(1, 3))))
    cond = finite_conditions(preds, own, sensed)
    lines = [f"team {{ own {own}; opponents 1 }}",
             "enum Possession { ours, theirs, none }",
             "state possession: Possession",
             "state n_own_active: int"]
    if sensed:
        lines.append("state staleness: int[0..3] = ball.age_s sensed 1")
    lines += [f"pred {p}" for p in preds]
    lines += ["skill stop() outcomes none", "tactic Hold { state s { do stop() } }"]
    if draw(st.booleans()) and len(preds) > 1:
        lines.append(f"constraint c0: !({preds[0]} && {preds[1]})")
    n = draw(st.integers(1, max_plays))
    names = tuple(f"P{i}" for i in range(n))
    weights_mode = draw(st.booleans())
    entries = []
    for name in names:
        lo = draw(st.integers(1, own))
        hi = draw(st.integers(lo, own))
        roles = "\n".join(f"  role {j} r{j} {{ tactics Hold }}" for j in range(hi))
        pre, inv = draw(cond), draw(cond)
        if sensed and draw(st.booleans()):
            pre = f"({pre}) && {draw(_stale)}"
        if sensed and draw(st.booleans()):
            inv = f"({inv}) || {draw(_stale)}"
        lines.append(f"play {name} {{\n  pre {pre}\n  inv {inv}\n"
                     f"  robots {lo}..{hi}\n{roles}\n}}")
        # weight 0 (never chosen, under priority too) in either mode
        w = draw(st.sampled_from((0, 1, 2) if weights_mode else (1, 1, 0)))
        entries.append(f"  play {name} weight {w}" if weights_mode or w != 1
                       else f"  play {name}")
    body = "\n".join(entries)
    mode = "weights" if weights_mode else "priority"
    lines.append(f"playbook main {{\n  select {mode}\n{body}\n}}")
    return FinitePlaybook("\n".join(lines) + "\n", own, preds, sensed, names)
