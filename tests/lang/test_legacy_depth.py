"""Legacy front ends refuse expressions nested deeper than the native parser
accepts (E013, at the nested spot), so that ``--format stp`` always compiles."""

from __future__ import annotations

import pytest

from stp.lang import ir
from stp.lang.frontends import _legacy, native
from stp.lang.ir.printer import print_module
from stp.lang.loader import compile_text


def test_same_limit_as_the_native_parser() -> None:
    assert _legacy.MAX_EXPR_DEPTH == native.MAX_EXPR_DEPTH


def _tu(cond: str) -> str:
    return f"P\nPRECOND {cond}\nrole[0]\n  Goalkeeper\n  GOAL\n".replace("offense", "ourBall")


def _cmd(cond: str) -> str:
    return f"PRECOND {cond}\nNUMROBOTS 1 1\nROLE 0\n  Goalkeeper\n"


def _nots(n: int) -> str:
    return "!" * n + "offense"


def _alternating(n: int) -> str:
    # !(a && !(a && ...)): the printer keeps the parentheses, one more level each time
    return "!(offense && " * n + "offense" + ")" * n


def _right_sums(n: int) -> str:
    return "1 + (" * n + "1" + ")" * n + " > 0"


def _left_sums(n: int) -> str:
    return "(" * n + "1" + " + 1)" * n + " > 0"


SHAPES = [_nots, _alternating, _right_sums, _left_sums]


@pytest.mark.parametrize("dialect", ["tu", "cmd"])
@pytest.mark.parametrize("shape", SHAPES, ids=lambda f: f.__name__)
@pytest.mark.parametrize("n", [10, 66, 67, 99, 100, 101, 150, 199, 200, 300])
def test_either_refused_or_native_form_compiles(dialect: str, shape: object, n: int) -> None:
    assert callable(shape)
    cond = shape(n)
    text = _tu(cond) if dialect == "tu" else _cmd(cond)
    result = compile_text(text, f"p.{dialect}", dialect, use_cache=False)
    if not result.ok:
        codes = [d.code for d in result.diagnostics if d.severity.name == "ERROR"]
        assert codes == ["E013"], result.diagnostics
        d = result.diagnostics[0]
        assert d.span is not None and d.span.line == (2 if dialect == "tu" else 1)
        assert d.span.column > 8  # inside the condition, not at the start of the file
        return
    assert result.root is not None
    stp_text = print_module(result.root)
    again = compile_text(stp_text, "p.stp", "stp", use_cache=False)
    assert again.ok, again.render_diagnostics()
    assert again.plays == result.plays


@pytest.mark.parametrize("dialect", ["tu", "cmd"])
def test_very_deep_nesting_is_reported_where_it_is(dialect: str) -> None:
    cond = _nots(10_000)
    text = _tu(cond) if dialect == "tu" else _cmd(cond)
    result = compile_text(text, f"p.{dialect}", dialect, use_cache=False)
    [d] = result.diagnostics
    assert d.code == "E013" and d.span is not None
    prefix = 8  # "PRECOND "
    assert (d.span.line, d.span.column) == ((2 if dialect == "tu" else 1),
                                            prefix + _legacy.MAX_EXPR_DEPTH + 1)


def test_printed_depth_counts_the_printers_parentheses() -> None:
    a = ir.Name("a")
    e: ir.Expr = a
    for _ in range(80):
        e = ir.Not(ir.BoolOp(ir.BoolOperator.AND, (a, e)))
    # 80 x (not, paren, and) + the leaf = 241 native levels, 161 IR levels
    deep = _legacy.printed_depth_problem(e)
    assert deep is not None
    assert _legacy.printed_depth_problem(e, limit=241) is None
    assert _legacy.printed_depth_problem(e, limit=240) is not None


@pytest.mark.parametrize(("shape", "ok", "refused"), [(_nots, 199, 200), (_alternating, 66, 67)],
                         ids=["nots", "alternating"])
def test_the_limit_is_the_native_one_exactly(shape: object, ok: int, refused: int) -> None:
    assert callable(shape)
    assert compile_text(_tu(shape(ok)), "p.tu", "tu", use_cache=False).ok
    assert compile_text(print_module(ir.Module((ir.Import("tu"), *compile_text(
        _tu(shape(ok)), "p.tu", "tu", use_cache=False).own_plays))), "p.stp", "stp",
        use_cache=False).ok
    bad = compile_text(_tu(shape(refused)), "p.tu", "tu", use_cache=False)
    assert [d.code for d in bad.diagnostics] == ["E013"]
