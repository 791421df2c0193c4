"""The printer's canonical text: layout, parentheses, numbers, comments, invalid IR."""

from __future__ import annotations

from fractions import Fraction as F

import pytest

from stp.lang import ir
from stp.lang.frontends.native import parse
from stp.lang.ir.printer import PrintError, format_number, print_expr, print_item, print_module

a, b, c = ir.Name("a"), ir.Name("b"), ir.Name("c")


@pytest.mark.parametrize(("value", "text"), [
    (F(2), "2"), (F(-2), "-2"), (F(1, 2), "0.5"), (F(-1, 40), "-0.025"), (F(1, 3), "0.(3)"),
    (F(1, 6), "0.1(6)"), (F(22, 7), "3.(142857)"), (F(0), "0"), (F(10**20), "100000000000000000000"),
])
def test_numbers(value: F, text: str) -> None:
    assert format_number(value) == text
    assert print_expr(ir.NumLit(value)) == text


@pytest.mark.parametrize(("e", "text"), [
    (ir.Arith(ir.ArithOp.SUB, a, ir.Arith(ir.ArithOp.SUB, b, c)), "a - (b - c)"),
    (ir.Arith(ir.ArithOp.SUB, ir.Arith(ir.ArithOp.SUB, a, b), c), "a - b - c"),
    (ir.Arith(ir.ArithOp.MUL, ir.Arith(ir.ArithOp.ADD, a, b), c), "(a + b) * c"),
    (ir.BoolOp(ir.BoolOperator.AND, (ir.BoolOp(ir.BoolOperator.OR, (a, b)), c)), "(a || b) && c"),
    (ir.BoolOp(ir.BoolOperator.AND, (ir.BoolOp(ir.BoolOperator.AND, (a, b)), c)), "(a && b) && c"),
    (ir.Not(ir.Compare(ir.CmpOp.LT, a, b)), "!(a < b)"),
    (ir.Not(ir.Not(a)), "!!a"),
    (ir.Compare(ir.CmpOp.EQ, ir.Compare(ir.CmpOp.LT, a, b), c), "(a < b) == c"),
    (ir.InZone(ir.Attr(ir.Name("o"), "pos"), ir.Name("Z")), "o.pos in Z"),
    (ir.Neg(ir.NumLit(F(2))), "-(2)"),
    (ir.Neg(ir.NumLit(F(-2))), "-(-2)"),
    (ir.Arith(ir.ArithOp.ADD, a, ir.NumLit(F(-1))), "a + -1"),
    (ir.Attr(ir.NumLit(F(1)), "x"), "(1).x"),
    (ir.Attr(ir.Arith(ir.ArithOp.ADD, a, b), "y"), "(a + b).y"),
    (ir.Symbol("it's"), r"'it\'s'"),
    (ir.Count("o", ir.Collection.OPPONENTS, ir.BoolLit(True)), "count(o in opponents: true)"),
    (ir.Call("f", (ir.PointLit(ir.NumLit(F(0)), ir.Neg(c)),)), "f({0, -c})"),
])
def test_expressions(e: ir.Expr, text: str) -> None:
    assert print_expr(e) == text
    parsed, diags = parse(f"const X = {text}", "t.stp")
    assert diags == [] and parsed.items[0] == ir.ConstDecl("X", e)


def test_play_layout() -> None:
    play = ir.Play("P", ir.Name("ourBall"), ir.BoolLit(True), 1, 2, (
        ir.Role(0, "keeper", "Goalkeeper", target=ir.Name("GOAL"), pinned_robot=1),
        ir.Role(1, "main", "AttackerMain"),
    ), timeout_s=F(0), weight=F(3, 2), done=(ir.DoneCond(ir.Outcome.FAILED, ir.Name("theirBall")),),
        comments=("why",))
    assert print_item(play) == (
        "# why\n"
        "play P {\n"
        "  pre ourBall\n"
        "  inv true\n"
        "  robots 1..2\n"
        "  timeout 0\n"
        "  weight 1.5\n"
        "  done failed when theirBall\n"
        "  role 0 keeper: Goalkeeper { target GOAL; pin 1 }\n"
        "  role 1 main: AttackerMain\n"
        "}")


def test_tactic_layout_and_event_long_form() -> None:
    t = ir.Tactic("T", (), "s", (
        ir.TacticState("s", action=ir.SkillCall("keep_goal", ())),
        ir.TacticState("w", transitions=(
            ir.Transition(ir.OnEvent("succeeded", True), "s"),
            ir.Transition(ir.OnSkill(ir.SkillOutcome.FAILED), "s"))),
        ir.TacticState("d", terminal=ir.TerminalKind.SUCCESS),
    ))
    assert print_item(t) == (
        "tactic T {\n"
        "  initial s\n"
        "  state s { do keep_goal() }\n"
        "  state w {\n"
        "    on event succeeded to me -> s\n"
        "    on failed -> s\n"
        "  }\n"
        "  success state d\n"
        "}")


def test_module_groups_single_line_items() -> None:
    m = ir.Module((ir.ConstDecl("A", ir.NumLit(F(1))), ir.ConstDecl("B", ir.NumLit(F(2))),
                   ir.PointDecl("P", ir.PointLit(a, b)), ir.Import("x", comments=("note",))))
    assert print_module(m) == 'const A = 1\nconst B = 2\n\npoint P = {a, b}\n\n# note\nimport "x"\n'
    assert print_module(ir.Module(())) == ""
    assert print_module(ir.Module(()), trailing_comments=("end",)) == "# end\n"


def test_strings_and_bindings_are_quoted_when_needed() -> None:
    item = ir.StateVarDecl("s", ir.BoolType(), "not dotted\n")
    assert print_item(item) == 'state s: bool = "not dotted\\n"'
    assert print_item(ir.Import('a"b')) == 'import "a\\"b"'


@pytest.mark.parametrize("bad", [
    ir.ConstDecl("not a name", ir.NumLit(F(1))),
    ir.ConstDecl("X", ir.Name("true")),
    ir.ConstDecl("X", ir.BoolOp(ir.BoolOperator.AND, (a,))),
    ir.ZoneDecl("Z", ir.PolygonShape((a, b))),
    ir.StateVarDecl("s", ir.EnumType("int")),
    ir.ConstDecl("X", ir.NumLit(F(1)), comments=("two\nlines",)),
])
def test_invalid_ir_is_refused(bad: ir.Item) -> None:
    with pytest.raises(PrintError):
        print_item(bad)


def test_long_conditions_and_name_lists_wrap() -> None:
    ops = tuple(ir.Compare(ir.CmpOp.EQ, ir.Name("game"), ir.Name(f"state_number_{k}")) for k in range(6))
    pred = ir.PredicateDecl("setpiece", (), ir.BoolOp(ir.BoolOperator.OR, ops), F(1, 5))
    text = print_item(pred)
    lines = text.split("\n")
    assert lines[0] == "pred setpiece = game == state_number_0"
    assert lines[1] == "    || game == state_number_1"
    assert lines[-1].endswith(" hold 0.2")
    members = tuple(f"member_{k}" for k in range(20))
    enum_text = print_item(ir.EnumDecl("E", members))
    assert enum_text.startswith("enum E {\n  member_0, member_1,") and enum_text.endswith("\n}")
    assert all(len(line) <= 100 for line in enum_text.split("\n"))
    m = ir.Module((pred, ir.EnumDecl("E", members)))
    assert parse(print_module(m), "t.stp") == (m, [])
