"""The witness literals of :class:`stp.checker.views.Views` (``calm_lit``, ``spots``,
``two_voters``, ``placeable``) are built once per key: a later call returns the first
literal without building its term again. That is only a saving, never a change of
z3's state, while the term the builder would make again is the very z3 term already
asserted (z3 shares equal terms); this checks that on the shipped 11-a-side playbook
and a cmd02 program, and that the solver gets no new assertion."""

from __future__ import annotations

import pytest
import z3

from stp.checker.views import ConsensusSettings, Views
from stp.lang.loader import compile_file

from .conftest import ROOT


@pytest.mark.parametrize("path", ["playbooks/msl11_match.stp", "playbooks/cmd02/main.plb"])
def test_literals_are_built_once_and_name_the_same_terms(path: str) -> None:
    cr = compile_file(ROOT / path)
    assert cr.ok
    v = Views(cr.resolved, ConsensusSettings(), 2000)
    first = (v.calm_lit(), v.spots(), v.two_voters(), v.placeable())
    n = len(v.s.assertions())
    again = (v.calm_lit(), v.spots(), v.two_voters(), v.placeable())
    assert again[0] is first[0] and again[2] is first[2] and again[3] is first[3]
    assert len(again[1]) == len(first[1]) and all(
        a is b for a, b in zip(again[1], first[1], strict=True))
    assert len(v.s.assertions()) == n
    # the term a rebuild would make is the asserted one (one z3 term: equal ids)
    asserted = {a.get_id() for a in v.s.assertions()}
    rebuilt = z3.Implies(v._lits["calm"], v.calm())
    assert rebuilt.get_id() in asserted
    assert v.lit("calm", v.calm()) is first[0]
