"""The rule above all: every witness a finding reports shows the finding, by the
reference evaluator and the fast evaluator, and (away from boundaries) still does
with the ball moved 2 cm each way."""

from __future__ import annotations

from fractions import Fraction

import pytest

from stp.checker.confirm import claims, confirm

from .conftest import FIXTURES, SHIPPED, checked

ALL = [*SHIPPED, *(str(p) for p in sorted(FIXTURES.glob("*.stp")))]
WITH_WITNESS = {"precondition-overlap", "boundary-only", "coverage-gap", "invariant-not-implied",
                "shadowed-play", "starved-role", "transient-gap", "consensus-fragility",
                "chattering"}


@pytest.mark.parametrize("path", ALL)
def test_witnesses_show_their_findings(path: str) -> None:
    cr, res = checked(path)
    for f in res.findings:
        if f.check not in WITH_WITNESS or "capped" in f.data:
            continue
        assert f.witness is not None, f.diagnostic.message
        if f.check in ("consensus-fragility", "chattering"):
            assert f.pair is not None and f.pair[0] == f.witness
        assert claims(cr.resolved, f), f.check
        assert confirm(cr.resolved, f, nudge_m=0.02) == [], f.diagnostic.message


def test_every_witness_check_is_exercised() -> None:
    seen = {f.check for p in ALL for f in checked(p)[1].findings if f.witness is not None}
    assert seen >= WITH_WITNESS, WITH_WITNESS - seen


def test_boundary_only_witness_is_on_the_boundary() -> None:
    cr, res = checked(str(FIXTURES / "boundary_only.stp"))
    f = next(f for f in res.findings if f.check == "boundary-only")
    assert f.witness is not None and f.witness.boundary_only
    assert f.witness.world.ball.pos[1] == 0.0
    assert confirm(cr.resolved, f) == []


def test_witness_margin_is_at_least_the_default() -> None:
    from fractions import Fraction

    from stp.semantics.reference import evaluate_with_margin

    cr, res = checked(str(FIXTURES / "overlap_shadowed.stp"))
    f = next(f for f in res.findings if f.check == "precondition-overlap")
    assert f.witness is not None
    ctx = f.witness.context()
    zone1 = cr.resolved.predicates["ballZone1"]
    value, margin = evaluate_with_margin(zone1, ctx)
    # the margin of a polygon test is a cross product: edge length (14 m or 5 m) x distance
    assert value is True and margin >= Fraction(5) * Fraction(5, 100)


def test_model_values_read_through_the_c_interface_equal_z3s_python_reading() -> None:
    """:func:`stp.checker.witness._val` reads a model through z3's C interface; it gives
    what the Python interface gives, for every kind of value a model holds, and
    ``None`` for what the model leaves free or what is not a variable."""
    import z3

    from stp.checker.witness import _slow_val, _val

    x, y, n, b, c, free = (z3.Real("x"), z3.Real("y"), z3.Int("n"), z3.Bool("b"),
                           z3.Bool("c"), z3.Real("free"))
    s = z3.Solver()
    s.add(x == -z3.Q(7, 3), y * y == 2, y > 0, n == -12345678901234567890, b, z3.Not(c))
    assert s.check() == z3.sat
    m = s.model()
    for v in (x, y, n, b, c):
        assert _val(m, v) == _slow_val(m.get_interp(v.decl())), v
    assert _val(m, x) == Fraction(-7, 3) and _val(m, n) == -12345678901234567890
    assert _val(m, b) is True and _val(m, c) is False
    assert abs(_val(m, y) ** 2 - 2) < Fraction(1, 10 ** 15)  # sqrt 2, an algebraic number
    assert _val(m, free) is None
    assert _val(m, x + 1) is None and _val(m, z3.RealVal(3)) is None
    assert _val(m, (x, free)) == (Fraction(-7, 3), Fraction(0))
    assert _val(m, (free, free)) is None
