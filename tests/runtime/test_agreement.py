"""Quorum rules, the vote book, the selection rule, the decision clock, and the
bounded exhaustive check (every vote vector x every delivery pattern, n <= 4)."""

from __future__ import annotations

from fractions import Fraction

import pytest

from stp.errors import ConfigError
from stp.runtime.agreement import VOTE_HORIZON_CYCLES, QuorumMode, VoteBook, tally
from stp.runtime.clock import ClockSource, DecisionClock
from stp.runtime.exhaustive import check_agreement
from stp.runtime.harness import ConsensusHarness
from stp.runtime.selection import (
    PlayOption,
    SelectionMode,
    SelectionSpec,
    View,
    VoteReason,
    choose_vote,
    weighted_choice,
)


def test_roster_quorum_needs_more_than_half_the_team() -> None:
    votes = {0: "A", 1: "A"}
    assert tally(3, votes, QuorumMode.ROSTER, 5).adopted is None  # 2 of 5
    assert tally(3, {**votes, 2: "A"}, QuorumMode.ROSTER, 5).adopted == "A"
    assert tally(3, {0: "A", 1: "A"}, QuorumMode.ROSTER, 4).adopted is None  # exactly half
    t = tally(3, {0: "A", 1: "A", 2: None}, QuorumMode.HEARD, 5)
    assert (t.adopted, t.heard, t.base, t.needed) == ("A", 3, 3, 2)
    assert tally(3, {0: "A", 1: "B"}, QuorumMode.HEARD, 5).adopted is None
    assert tally(3, {}, QuorumMode.HEARD, 5).adopted is None
    assert tally(3, {0: "B", 1: "A", 2: "A"}, QuorumMode.ROSTER, 3).counts == (("A", 2), ("B", 1))


def test_vote_book_keeps_the_first_vote_per_sender_and_cycle() -> None:
    b = VoteBook()
    assert b.record(10, 1, 10, "A")
    assert b.record(10, 1, 10, "A")  # duplicate
    assert not b.record(10, 1, 10, "B")  # equivocation
    assert b.equivocations == 1 and b.of(10) == {1: "A"}
    assert not b.record(10, 2, 10 + VOTE_HORIZON_CYCLES + 1, "A")
    assert b.record(10, 2, 11, "C")  # a skewed robot already in the next cycle
    b.prune(10 + VOTE_HORIZON_CYCLES + 1)
    assert b.of(10) == {} and b.of(11) == {2: "C"}


def test_quorum_mode_parse() -> None:
    assert QuorumMode.parse("roster") is QuorumMode.ROSTER
    with pytest.raises(ConfigError, match="heard or roster"):
        QuorumMode.parse("majority")


SPEC = SelectionSpec((PlayOption("A"), PlayOption("B")), default_play="D")


def test_keep_select_stale_and_none() -> None:
    v = View(frozenset({"B"}), frozenset({"A"}))
    assert choose_vote(SPEC, v, "A", "A", 0, 5) == ("A", VoteReason.KEEP)
    # the team no longer runs A (last tally adopted nothing): reselect
    assert choose_vote(SPEC, v, "A", None, 0, 5) == ("B", VoteReason.SELECT)
    # A's invariant broke: reselect
    assert choose_vote(SPEC, View(frozenset({"A", "B"})), "A", "A", 0, 5) == ("A", VoteReason.SELECT)
    # A ended (timeout/DONE): reselect
    ended = View(frozenset({"B"}), frozenset({"A"}), frozenset({"A"}))
    assert choose_vote(SPEC, ended, "A", "A", 0, 5) == ("B", VoteReason.SELECT)
    assert choose_vote(SPEC, View(stale=True), "A", "A", 0, 5) == (None, VoteReason.STALE)
    assert choose_vote(SPEC, View(), None, None, 0, 5) == (None, VoteReason.NONE_APPLICABLE)
    # the default play is never a candidate
    assert choose_vote(SPEC, View(frozenset({"D"})), None, None, 0, 5)[0] is None


def test_weighted_choice_is_the_semantics_rule() -> None:
    opts = [PlayOption("A", Fraction(1)), PlayOption("B", Fraction(3)), PlayOption("Z", Fraction(0))]
    pairs = [(o.name, o.weight) for o in opts]
    picks = [weighted_choice(pairs, 11, c) for c in range(4000)]
    assert picks == [weighted_choice(pairs[::-1], 11, c) for c in range(4000)]  # order-free
    assert "Z" not in picks
    share_b = picks.count("B") / len(picks)
    assert 0.72 < share_b < 0.78  # 3/4, within about 5 standard errors
    w = SelectionSpec(tuple(opts), SelectionMode.WEIGHTS)
    votes = [choose_vote(w, View(frozenset({"A", "B", "Z"})), None, None, 11, c)[0]
             for c in range(50)]
    assert votes == picks[:50]  # the runtime votes what the semantics chooses
    # a robot that keeps votes its play whatever the draw
    keep = View(frozenset({"A", "B"}), frozenset({"A"}))
    assert {choose_vote(w, keep, "A", "A", 11, c)[0] for c in range(50)} == {"A"}
    # priority skips weight-0 plays
    pri = SelectionSpec((PlayOption("Z", Fraction(0)), PlayOption("B")))
    assert choose_vote(pri, View(frozenset({"Z", "B"})), None, None, 0, 0)[0] == "B"


def test_selection_spec_validation() -> None:
    with pytest.raises(ConfigError, match="twice"):
        SelectionSpec((PlayOption("A"), PlayOption("A")))
    with pytest.raises(ConfigError, match="negative"):
        SelectionSpec((PlayOption("A", Fraction(-1)),))


def test_decision_clock() -> None:
    c = DecisionClock(10.0, ClockSource.SIM)
    assert [c.cycle(t) for t in (0.0, 0.05, 0.0999, 0.1, 0.3, 1.25)] == [0, 0, 0, 1, 3, 12]
    assert c.start_s(3) == pytest.approx(0.3) and c.period_s == pytest.approx(0.1)
    with pytest.raises(ConfigError, match="decision rate"):
        DecisionClock(0.0)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_exhaustive_roster_is_safe(n: int) -> None:
    r = check_agreement(n, QuorumMode.ROSTER)
    assert r.vote_vectors == (n + 1) ** n and r.patterns == 2 ** (n * (n - 1))
    assert r.cases == r.vote_vectors * r.patterns
    assert r.violations == 0 and r.first is None


def test_exhaustive_check_finds_the_heard_split() -> None:
    # the same enumeration is not vacuous: under `heard` it finds splits
    r = check_agreement(4, QuorumMode.HEARD)
    assert r.cases == 2_560_000 and r.violations > 0 and r.first is not None
    assert len({p for p in r.first.adopted if p is not None}) == 2
    assert "adopts" in r.first.describe()
    assert check_agreement(2, QuorumMode.HEARD).violations == 2  # P0/P1 with no link up


def test_partition_splits_heard_but_not_roster() -> None:
    spec = SelectionSpec((PlayOption("A"), PlayOption("B")))
    out = {}
    for mode in QuorumMode:
        h = ConsensusHarness(4, mode, spec)
        h.partition([[0, 1], [2, 3]])
        for r in (0, 1):
            h.set_view(r, View(frozenset({"A"}), frozenset({"A"})))
        for r in (2, 3):
            h.set_view(r, View(frozenset({"B"}), frozenset({"B"})))
        h.run_cycles(4)
        out[mode] = (h.splits(), h.unsupported())
    assert out[QuorumMode.HEARD][0] and not out[QuorumMode.ROSTER][0]
    assert not out[QuorumMode.ROSTER][1]


def test_harness_agrees_and_survives_a_crash_with_roster() -> None:
    spec = SelectionSpec((PlayOption("A"),))
    h = ConsensusHarness(5, QuorumMode.ROSTER, spec, seed=3)
    for r in range(5):
        h.set_view(r, View(frozenset({"A"}), frozenset({"A"})))
    h.run_cycles(3)
    h.crash(4)
    h.crash(3)
    h.run_cycles(3)
    last = h.by_cycle()[max(h.by_cycle())]
    assert set(last.values()) == {"A"} and set(last) == {0, 1, 2}  # 3 of 5 still a quorum
    h.crash(2)
    h.run_cycles(3)
    last = h.by_cycle()[max(h.by_cycle())]
    assert set(last.values()) == {None}  # 2 of 5: the default play
    h.restart(2)
    h.run_cycles(3)
    assert h.by_cycle()[max(h.by_cycle())] == {0: "A", 1: "A", 2: "A"}
    assert h.nodes[2] is not None and h.nodes[2].epoch == 2


def test_a_primed_node_keeps_its_play_in_its_first_cycle() -> None:
    """A set-up that says the team runs `A` (``running``): a primed robot votes to
    keep `A` in the cycle it starts in (an unprimed one abstains), so a team of
    primed robots adopts `A` at the first tally and keeps it where `A`'s invariant
    holds; a robot whose invariant fails selects afresh."""
    from stp.runtime.node import AgreementNode, NodeConfig

    cfg = NodeConfig((1, 2, 3), SPEC, b"team-key", "0123456789abcdef")
    nodes = {i: AgreementNode(cfg, i, 1) for i in (1, 2, 3)}
    plain = AgreementNode(cfg, 1, 1)
    plain.advance(0, View())
    assert (plain.vote, plain.reason) == (None, VoteReason.RESTARTED)
    for n in nodes.values():
        n.prime("A")
        n.advance(0, View())
        assert (n.vote, n.reason) == ("A", VoteReason.KEEP)
    frames = [n.frame() for n in nodes.values()]
    for n in nodes.values():
        n.receive(frames)
    keeps = View(frozenset({"B"}), frozenset({"A"}))
    fails = View(frozenset({"B"}))
    for i, n in nodes.items():
        t = n.advance(1, keeps if i != 3 else fails)
        assert t is not None and t.adopted == "A"
    assert [(n.vote, n.reason) for n in nodes.values()] == [
        ("A", VoteReason.KEEP), ("A", VoteReason.KEEP), ("B", VoteReason.SELECT)]
