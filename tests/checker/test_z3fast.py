"""``stp.checker.z3fast.And``/``Or`` make the very z3 terms ``z3.And``/``z3.Or`` make
(the same term ids: z3 shares equal terms) in every calling form, and leave anything
but z3 Boolean terms to z3 (``docs/checker.md``, "Speed")."""

from __future__ import annotations

import pytest
import z3

from stp.checker.z3fast import And, Or


def _forms() -> list[tuple[object, ...]]:
    a, b, c = z3.Bools("zf_a zf_b zf_c")
    x = z3.Real("zf_x")
    n = z3.Int("zf_n")
    return [(a,), (a, b), (a, b, c), ([a, x > 1],), ((b, n == 2, x <= z3.RealVal("1/3")),),
            ([z3.Not(a), z3.Implies(b, c), z3.If(a, b, c)],),
            (z3.ForAll([x], x * x >= 0), a)]


@pytest.mark.parametrize("fast,slow", [(And, z3.And), (Or, z3.Or)])
def test_same_terms(fast: object, slow: object) -> None:
    for args in _forms():
        t1 = fast(*args)  # type: ignore[operator]
        t2 = slow(*args)  # type: ignore[operator]
        assert isinstance(t1, z3.BoolRef)
        assert t1.get_id() == t2.get_id()
        assert t1.sexpr() == t2.sexpr()


@pytest.mark.parametrize("fast,slow", [(And, z3.And), (Or, z3.Or)])
def test_other_arguments_go_to_z3(fast: object, slow: object) -> None:
    a = z3.Bool("zf_a")
    for args in [(a, True), (False, a), ([a, True],)]:
        assert fast(*args).get_id() == slow(*args).get_id()  # type: ignore[operator]
    gen = (t for t in [a, z3.Bool("zf_b")])
    assert fast(gen).sexpr() == "(" + ("and" if fast is And else "or") + " zf_a zf_b)"  # type: ignore[operator]
