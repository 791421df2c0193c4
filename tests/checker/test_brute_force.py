"""Brute force (issue 8, section 9): on generated small playbooks over finite
vocabularies, every verdict of the play-logic checks and of consensus-fragility
agrees with enumerating all states with the reference evaluator.

The enumeration is written here, independently of the checker: it uses only the
semantics (``stp.semantics``: the reference evaluator, ``applicable``,
``selection.choose``).
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings

from stp.checker import check_resolved
from stp.checker.views import ConsensusSettings
from stp.lang import ir
from stp.lang.ir.resolve import Resolved
from stp.lang.loader import compile_text
from stp.semantics.context import Context
from stp.semantics.plays import applicable, play_robots
from stp.semantics.reference import evaluate
from stp.semantics.selection import choose
from stp.testing import FinitePlaybook, finite_playbooks
from stp.testing.finite_strategies import world

_BASE = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)


class _State:
    """One enumerated world state with what the semantics says about it."""

    def __init__(self, res: Resolved, w: Any, facts: dict[str, bool]) -> None:
        self.world = w
        self.facts = facts
        self.ctx = Context(w, settled=True, facts=facts)
        n = len(play_robots(res, w))
        self.ok = all(bool(evaluate(c.expr, self.ctx)) for c in res.constraints)
        self.pre = {p: bool(evaluate(play.precondition, self.ctx)) for p, play in res.plays.items()}
        self.inv = {p: bool(evaluate(play.invariant, self.ctx)) for p, play in res.plays.items()}
        self.app = {p: applicable(play, n, self.ctx, exact=True) for p, play in res.plays.items()}


def _states(fp: FinitePlaybook, res: Resolved) -> list[_State]:
    out = [_State(res, w, facts) for w, facts in fp.states()]
    return [s for s in out if s.ok]


def _compile(fp: FinitePlaybook) -> Resolved:
    cr = compile_text(fp.source, "<finite>")
    assert cr.ok, cr.render_diagnostics() + fp.source
    return cr.resolved


@settings(_BASE, max_examples=40)
@given(finite_playbooks())
def test_play_logic_verdicts_match_enumeration(fp: FinitePlaybook) -> None:
    _play_logic(fp)


_VOCAB = ("team { own 2; opponents 1 }\nenum Possession { ours, theirs, none }\n"
          "state possession: Possession\nstate n_own_active: int\npred p0\n"
          "skill stop() outcomes none\ntactic Hold { state s { do stop() } }\n")


def test_weight_zero_never_takes_a_play_under_priority() -> None:
    # P0 (weight 0) applies wherever P1 does, but is never chosen: P1 is not shadowed
    fp = FinitePlaybook(
        _VOCAB + "play P0 {\n  pre possession == ours\n  inv p0\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        "play P1 {\n  pre possession == ours && p0\n  inv p0\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        "playbook main {\n  select priority\n  play P0 weight 0\n  play P1\n}\n",
        2, ("p0",), False, ("P0", "P1"))
    found = _play_logic(fp)
    assert not [f for f in found if f.check == "shadowed-play"]
    [ov] = [f for f in found if f.check == "precondition-overlap"]
    assert "never chosen: in priority order `P1` wins there" in ov.diagnostic.message


@pytest.mark.parametrize("mode", ["priority", "weights"])
def test_a_state_covered_only_by_weight_zero_plays_is_a_gap(mode: str) -> None:
    # P0 (weight 0) is the only play with their ball: never selected, so a gap there
    fp = FinitePlaybook(
        _VOCAB + "play P0 {\n  pre possession == theirs\n  inv true\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        "play P1 {\n  pre possession != theirs\n  inv true\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        f"playbook main {{\n  select {mode}\n  play P0 weight 0\n  play P1\n}}\n",
        2, ("p0",), False, ("P0", "P1"))

    def theirs(found: Any) -> list[Any]:
        # gaps with one robot active (1..1 leaves the other counts uncovered anyway)
        return [f for f in found if f.check == "coverage-gap" and f.witness is not None
                and f.witness.world.possession.value == "theirs"
                and f.witness.world.n_own_active == 1]

    assert theirs(_play_logic(fp))
    with_weight = FinitePlaybook(fp.source.replace("play P0 weight 0", "play P0 weight 1"),
                                 2, ("p0",), False, ("P0", "P1"))
    assert not theirs(_play_logic(with_weight))


def _play_logic(fp: FinitePlaybook) -> Any:
    res = _compile(fp)
    found = check_resolved(res, shares=False).findings
    states = _states(fp, res)
    pb = res.playbooks["main"]
    order = [n for n, _w in pb.plays]

    def named(check: str) -> set[str]:
        return {f.plays[0] for f in found if f.check == check}

    unsat_pre = {p for p in order if not any(s.pre[p] for s in states)}
    unsat_inv = {p for p in order if not any(s.inv[p] for s in states)}
    assert named("unsat-precondition") == unsat_pre, fp.source
    assert named("unsat-invariant") == unsat_inv, fp.source
    ini = {p for p in order if p not in unsat_pre | unsat_inv
           and any(s.app[p] and not s.inv[p] for s in states)}
    assert named("invariant-not-implied") == ini, fp.source
    overlaps = {frozenset((a, b)) for a, b in itertools.combinations(order, 2)
                if any(s.app[a] and s.app[b] for s in states)}
    got = {frozenset((f.plays[0], o)) for f in found
           if f.check in ("precondition-overlap", "boundary-only") and "overlaps" in f.data
           for o in f.data["overlaps"]}
    assert got == overlaps, fp.source
    if pb.selection == ir.SelectionMode.PRIORITY:
        # taken by an earlier play that can be chosen: weight 0 never is (semantics)
        w = dict(pb.plays)
        shadowed = {b for j, b in enumerate(order) if j > 0
                    and any(s.app[b] for s in states)
                    and all(any(s.app[a] and w[a] > 0 for a in order[:j])
                            for s in states if s.app[b])}
        assert named("shadowed-play") == shadowed, fp.source
    # a state covered only by weight-0 plays is a gap: such a play is never selected
    # (docs/semantics.md, "Selection and keeping"), in either mode
    w0 = dict(pb.plays)
    gap = any(not any(s.app[p] and w0[p] > 0 for p in order) for s in states)
    assert any(f.check == "coverage-gap" for f in found) == gap, fp.source
    return found


def _votes(pb: Any, s: _State, names: list[str]) -> list[str | None]:
    """What a robot with view ``s`` can vote for when it selects afresh."""
    cands = [n for n in names if s.app[n]]
    if pb.selection == ir.SelectionMode.PRIORITY:
        return [choose(pb, cands, current=None, keep=False, seed=0, cycle=0)]
    live = [n for n in cands if dict(pb.plays)[n] > 0]
    return list(live) or [None]


def _fragile_pairs(res: Resolved, states: list[_State]) -> set[tuple[Any, ...]]:
    """Every disagreement of two robots whose views differ only in `staleness`, by at
    most 2 (each within one step of the truth), enumerated."""
    pb = res.playbooks["main"]
    names = [n for n, _w in pb.plays]
    live = [n for n, w in pb.plays if w > 0]
    weights = pb.selection == ir.SelectionMode.WEIGHTS
    out: set[tuple[Any, ...]] = set()
    for s1, s2 in itertools.product(states, states):
        if (s1.world.possession, s1.world.own, s1.facts) != (s2.world.possession, s2.world.own,
                                                            s2.facts):
            continue
        if abs(s1.world.ball.age_s - s2.world.ball.age_s) > 2:
            continue
        v1, v2 = _votes(pb, s1, names), _votes(pb, s2, names)
        differ = {n for n in live if s1.app[n]} != {n for n in live if s2.app[n]}
        if not weights or differ:
            for a, b in itertools.product(v1, v2):
                if a != b:
                    out.add(("selecting", frozenset((a, b))))
        for p in live:  # the team runs p; robot 1 keeps it, robot 2 does not
            if s1.inv[p] and not s2.inv[p]:
                for b in v2:
                    if b != p:
                        out.add(("running", p, b))
    return out


@settings(_BASE, max_examples=25)
@given(finite_playbooks(sensed=True, max_plays=3))
def test_consensus_fragility_matches_enumeration(fp: FinitePlaybook) -> None:
    _fragility(fp)


def _fragility(fp: FinitePlaybook) -> None:
    res = _compile(fp)
    one_step = ConsensusSettings(k=Fraction(1))  # standard error 1: within one step
    found = check_resolved(res, shares=False, consensus=one_step).findings
    got: set[tuple[Any, ...]] = set()
    for f in found:
        if f.check != "consensus-fragility" or "pair" not in f.data:
            continue
        a, b = f.data["pair"]
        if f.data["running"] is None:
            got.add(("selecting", frozenset((a, b))))
        else:
            got.add(("running", a, b))
    assert not any("capped" in f.data for f in found if f.check == "consensus-fragility")
    assert got == _fragile_pairs(res, _states(fp, res)), fp.source


def test_enumeration_sees_a_known_disagreement() -> None:
    # the enumeration itself is not vacuous: staleness 1 vs 2 splits these two plays
    fp = FinitePlaybook(
        "team { own 2; opponents 1 }\nenum Possession { ours, theirs, none }\n"
        "state possession: Possession\nstate n_own_active: int\n"
        "state staleness: int[0..3] = ball.age_s sensed 1\npred p0\n"
        "skill stop() outcomes none\ntactic Hold { state s { do stop() } }\n"
        "play P0 {\n  pre staleness >= 2\n  inv staleness >= 2\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        "play P1 {\n  pre staleness < 2\n  inv staleness < 2\n  robots 1..1\n"
        "  role 0 r0 { tactics Hold }\n}\n"
        "playbook main {\n  select priority\n  play P0\n  play P1\n}\n", 2, ("p0",), True,
        ("P0", "P1"))
    res = _compile(fp)
    pairs = _fragile_pairs(res, _states(fp, res))
    assert ("selecting", frozenset(("P0", "P1"))) in pairs
    assert ("running", "P0", "P1") in pairs
    assert world(2, "ours", 1, 3).ball.age_s == 3.0


@pytest.mark.slow
@settings(_BASE, max_examples=300)
@given(finite_playbooks(max_plays=5))
def test_play_logic_verdicts_match_enumeration_long(fp: FinitePlaybook) -> None:
    _play_logic(fp)


@pytest.mark.slow
@settings(_BASE, max_examples=150)
@given(finite_playbooks(sensed=True, max_plays=4))
def test_consensus_fragility_matches_enumeration_long(fp: FinitePlaybook) -> None:
    _fragility(fp)
