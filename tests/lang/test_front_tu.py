"""The ``tu`` front end (the paper's Table 2 format)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.frontends import tu as front_tu

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "playbooks" / "paper"
SEED = ROOT.parent / "shared" / "seeds" / "000_147dbf5bed13940f.txt"


def parse_ok(text: str, path: str = "t.tu") -> ir.Module:
    module, diags = front_tu.parse(text, path)
    assert diags == [], diags
    return module


def plays(module: ir.Module) -> list[ir.Play]:
    return list(module.of_type(ir.Play))


def test_table2_verbatim_is_attack_with_three_with_five_roles() -> None:
    module = parse_ok((PAPER / "table2.tu").read_text(encoding="utf-8"), "table2.tu")
    assert module.items[0] == ir.Import("tu")
    assert module.dialect == "tu"
    (play,) = plays(module)
    assert play.name == "AttackWithThree"
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Name("ourBall"), ir.Name("ballZone1"), ir.NumLit(Fraction(4))))
    assert play.invariant == ir.Name("ourBall")
    assert [r.role_type for r in play.roles] == [
        "Goalkeeper", "AttackerMain", "AttackerAssist", "AttackerAssist", "Defender"]
    assert [r.index for r in play.roles] == [0, 1, 2, 3, 4]
    assert [r.target for r in play.roles] == [
        ir.Name("GOAL"), ir.Name("BALL_POS"), ir.Name("PENALTYAREA_CORNER_LEFT"),
        ir.Name("PENALTYAREA_CORNER_RIGHT"),
        ir.PointLit(ir.NumLit(Fraction(0)), ir.Neg(ir.Name("CIRCLERADIUS")))]
    assert [r.zone for r in play.roles] == [None, None, ir.Name("ZONE_A"), ir.Name("ZONE_B"), None]
    assert (play.min_robots, play.max_robots) == (1, 5)
    # A role's span starts at its role type (line 21), below `role[4]` (line 20).
    assert play.roles[4].span is not None and (play.roles[4].span.line, play.roles[4].span.column) == (21, 3)


@pytest.mark.skipif(not SEED.exists(), reason="the paper's text is not next to the checkout")
def test_table2_file_is_the_papers_text_byte_for_byte() -> None:
    lines = SEED.read_text(encoding="utf-8").split("\n")
    name = lines.index("AttackWithThree")
    start = max(i for i in range(name) if lines[i] == "```")
    end = min(i for i in range(name, len(lines)) if lines[i] == "```")
    assert (PAPER / "table2.tu").read_text(encoding="utf-8") == "\n".join(lines[start + 1:end]) + "\n"


def test_zone2_play_uses_ball_zone_2_and_four_robots() -> None:
    (play,) = plays(parse_ok((PAPER / "zone2.tu").read_text(encoding="utf-8")))
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Name("ourBall"), ir.Name("ballZone2"), ir.NumLit(Fraction(4))))
    assert len(play.roles) == 5


def test_several_plays_optional_zone_comments_and_invariant_spelling() -> None:
    text = (
        "# two plays\n"
        "First\n"
        "PRECOND ourBall || looseBall   # a comment\n"
        "INVARIANT !theirBall\n"
        "role[0]\n"
        "\tGoalkeeper\n"
        "\tGOAL\n"
        "\n"
        "Second\n"
        "INVARIANTS ourBall\n"
        "PRECOND BALL_POS in ZONE_A && BALL_POS.y >= 2.5\n"
        "role[0]\n"
        "  AttackerMain\n"
        "  {-1.5, 2 * CIRCLERADIUS}\n"
        "  rect_zone(1, -2)"
    )
    first, second = plays(parse_ok(text))
    assert first.name == "First" and second.name == "Second"
    assert first.precondition == ir.BoolOp(ir.BoolOperator.OR, (ir.Name("ourBall"),
                                                                ir.Name("looseBall")))
    assert first.invariant == ir.Not(ir.Name("theirBall"))
    assert first.roles[0].zone is None
    assert second.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.InZone(ir.Name("BALL_POS"), ir.Name("ZONE_A")),
        ir.Compare(ir.CmpOp.GE, ir.Attr(ir.Name("BALL_POS"), "y"), ir.NumLit(Fraction(5, 2)))))
    role = second.roles[0]
    assert role.target == ir.PointLit(
        ir.NumLit(Fraction(-3, 2)),
        ir.Arith(ir.ArithOp.MUL, ir.NumLit(Fraction(2)), ir.Name("CIRCLERADIUS")))
    assert role.zone == ir.Call("rect_zone", (ir.NumLit(Fraction(1)), ir.NumLit(Fraction(-2))))


def test_play_without_name_line_takes_the_file_name() -> None:
    (play,) = plays(parse_ok("PRECOND ourBall\nrole[0]\n  Goalkeeper\n  GOAL\n", "dir/my-play.tu"))
    assert play.name == "my_play"
    assert play.invariant == ir.BoolLit(True)


def test_expressions_keep_strictness_and_exact_numbers() -> None:
    (play,) = plays(parse_ok("P\nPRECOND x < 0.1 && y >= -3 && !(a || b)\nrole[0]\n  A\n  B\n"))
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Compare(ir.CmpOp.LT, ir.Name("x"), ir.NumLit(Fraction(1, 10))),
        ir.Compare(ir.CmpOp.GE, ir.Name("y"), ir.NumLit(Fraction(-3))),
        ir.Not(ir.BoolOp(ir.BoolOperator.OR, (ir.Name("a"), ir.Name("b"))))))


@pytest.mark.parametrize(("text", "line", "col", "code"), [
    ("P\nPRECOND ourBall &&\nrole[0]\n  A\n  B\n", 2, 19, "E010"),
    ("P\nPRECOND ourBall\nrole[0]\nGoalkeeper\nGOAL\n", 3, 8, "E010"),
    ("P\nrole[1]\n  A\n  B\n", 2, 6, "E032"),
    ("P\nPRECOND a\nPRECOND b\nrole[0]\n  A\n  B\n", 3, 1, "E032"),
    ("P\nPRECOND a $ b\nrole[0]\n  A\n  B\n", 2, 11, "E011"),
    ("", 1, 1, "E032"),
    ("P\nrole[0]\n  A\n", 3, 4, "E010"),
])
def test_malformed_input_gives_a_located_diagnostic(text: str, line: int, col: int,
                                                    code: str) -> None:
    module, diags = front_tu.parse(text, "bad.tu")
    assert diags, "expected a diagnostic"
    d = diags[0]
    assert d.severity == Severity.ERROR
    assert d.code == code
    assert d.span is not None and (d.span.file, d.span.line, d.span.column) == ("bad.tu", line, col)
    assert module.items[0] == ir.Import("tu")


@pytest.mark.parametrize("junk", ["\x00\xff", "role[", "{{{{", "(" * 10000, "P\n" * 50,
                                  "role[0]\n  " + "(" * 3000 + "\n  B\n"])
def test_garbage_never_raises(junk: str) -> None:
    _, diags = front_tu.parse(junk, "junk.tu")
    assert any(d.severity == Severity.ERROR for d in diags)


def test_looks_like() -> None:
    assert front_tu.looks_like((PAPER / "table2.tu").read_text()) > 0.9
    assert front_tu.looks_like((PAPER / "table1.cmd").read_text()) == 0.0
    assert front_tu.looks_like("play P { }") == 0.0


def test_windows_line_endings_and_no_final_newline() -> None:
    text = (PAPER / "table2.tu").read_text(encoding="utf-8")
    plain = parse_ok(text)
    assert parse_ok(text.replace("\n", "\r\n")) == plain
    assert parse_ok(text.rstrip()) == plain


def test_comments_before_a_play_become_its_comments() -> None:
    text = "# first\n#second  \nA\nrole[0]\n  G\n  T\n# about B\n\nB\nrole[0]\n  G\n  T\n"
    a, b = plays(parse_ok(text))
    assert a.comments == ("first", "second")
    assert b.comments == ("about B",)


@pytest.mark.parametrize("text", ["P\nrole[" + "9" * 5000 + "]\n  A\n  B\n",
                                  "P\nPRECOND x > 0." + "1" * 5000 + "\nrole[0]\n  A\n  B\n"])
def test_huge_numbers_are_refused(text: str) -> None:
    _, diags = front_tu.parse(text, "huge.tu")
    assert [d.code for d in diags] == ["E124"]
