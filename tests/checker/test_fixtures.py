"""One fixture playbook per check, with the codes it must produce (and nothing
above note that it should not)."""

from __future__ import annotations

import pytest

from stp.diagnostics import Severity

from .conftest import FIXTURES, checked

EXPECTED = {
    "unsat_precondition.stp": {"C101"},
    "unsat_invariant.stp": {"C102"},
    "overlap_shadowed.stp": {"C103", "C104"},
    "coverage_gap.stp": {"C105"},
    "invariant_not_implied.stp": {"C106"},
    "unreachable_done.stp": {"C107"},
    "role_count.stp": {"C108"},
    "role_count_max.stp": {"C108"},
    "rare_play.stp": {"C109"},
    "boundary_only.stp": {"C111"},
    "tactics_dead.stp": {"C201", "C202", "C203", "C204"},
    "starved_role.stp": {"C301"},
    "play_deadlock.stp": {"C302"},
    "waits_for_end.stp": {"C303"},
    "ball_not_seen.stp": {"C106"},
    "prelude_dead.stp": {"C201", "C105"},
    "consensus_fragility.stp": {"C401"},
    "chattering.stp": {"C401", "C402"},
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_fixture_codes(name: str) -> None:
    _cr, res = checked(str(FIXTURES / name))
    codes = {f.diagnostic.code for f in res.findings}
    assert EXPECTED[name] <= codes, codes
    # nothing above note beyond what the fixture is about
    loud = {f.diagnostic.code for f in res.findings if f.severity > Severity.NOTE}
    assert loud <= EXPECTED[name], loud


def test_every_fixture_is_listed() -> None:
    assert {p.name for p in FIXTURES.glob("*.stp")} == set(EXPECTED)


def test_unsat_core_says_why() -> None:
    _cr, res = checked(str(FIXTURES / "unsat_precondition.stp"))
    f = next(f for f in res.findings if f.check == "unsat-precondition")
    assert "`ourBall` and `theirBall` exclude each other: both read `possession`" in f.diagnostic.message
    assert f.data["core"] == ["ourBall", "theirBall"]


def test_priority_overlap_says_who_wins() -> None:
    _cr, res = checked(str(FIXTURES / "overlap_shadowed.stp"))
    f = next(f for f in res.findings if f.check == "precondition-overlap")
    assert f.plays == ("Zone1Attack", "AnyAttack")
    assert "`AnyAttack` wins there" in f.diagnostic.message
    s = next(f for f in res.findings if f.check == "shadowed-play")
    assert s.data["takers"] == ["AnyAttack"]


def test_coverage_gap_is_an_error_against_coverage() -> None:
    _cr, res = checked(str(FIXTURES / "coverage_gap.stp"))
    gaps = [f for f in res.findings if f.check == "coverage-gap"]
    assert gaps and all(f.severity == Severity.ERROR for f in gaps)
    region = gaps[0].data["region"]
    assert region["boxes"] and all("exact" in b for b in region["boxes"])


def test_invariant_not_implied_names_the_conjunct() -> None:
    _cr, res = checked(str(FIXTURES / "invariant_not_implied.stp"))
    f = next(f for f in res.findings if f.check == "invariant-not-implied")
    assert f.data["failing"] == ["ballZone1"] and f.data["always"] is False


def test_starved_role_trace_and_sizes() -> None:
    _cr, res = checked(str(FIXTURES / "starved_role.stp"))
    f = next(f for f in res.findings if f.check == "starved-role")
    assert f.data["team_sizes"] == [2] and f.data["role"] == "assist"
    assert f.trace[-1]["state"] == "position"


def test_hold_states_are_never_findings() -> None:
    # Goalkeeper.keep and AttackerMain.wait_to_end_play are hold states
    _cr, res = checked("playbooks/paper/table2.tu")
    assert not [f for f in res.findings if f.check in ("no-exit", "stuck-state")]
