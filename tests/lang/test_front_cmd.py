"""The ``cmd`` front end (the paper's Table 1 format)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.frontends import cmd as front_cmd

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "playbooks" / "paper"
SEED = ROOT.parent / "shared" / "seeds" / "000_147dbf5bed13940f.txt"


def only_play(text: str, path: str = "plays/t.cmd") -> ir.Play:
    module, diags = front_cmd.parse(text, path)
    assert diags == [], diags
    assert module.items[0] == ir.Import("cmd")
    (play,) = module.of_type(ir.Play)
    return play


def test_table1_verbatim_has_six_roles() -> None:
    play = only_play((PAPER / "table1.cmd").read_text(encoding="utf-8"), "playbooks/paper/table1.cmd")
    assert play.name == "table1"  # no name line: the file's base name
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Name("their_side"), ir.Not(ir.Name("opp_our_side")), ir.Name("offense")))
    assert play.invariant == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Name("their_side"), ir.Not(ir.Name("defense"))))
    assert (play.min_robots, play.max_robots) == (1, 6)
    assert [r.index for r in play.roles] == list(range(6))
    assert [r.role_type for r in play.roles] == [
        "Goalkeeper", "AttackerMain", "Defender", "AttackerAssist", "AttackerAssist",
        "AttackerAssist"]
    assert [r.zone for r in play.roles] == [None, None, None, ir.Name("front_center"),
                                            ir.Name("front_left"), ir.Name("front_right")]
    assert all(r.tactics == () and r.target is None for r in play.roles)
    assert play.timeout_s is None


@pytest.mark.skipif(not SEED.exists(), reason="the paper's text is not next to the checkout")
def test_table1_file_is_the_papers_text_byte_for_byte() -> None:
    lines = SEED.read_text(encoding="utf-8").split("\n")
    pre = lines.index("PRECOND their_side && !opp_our_side && offense")
    start = max(i for i in range(pre) if lines[i] == "```")
    end = min(i for i in range(pre, len(lines)) if lines[i] == "```")
    assert (PAPER / "table1.cmd").read_text(encoding="utf-8") == "\n".join(lines[start + 1:end]) + "\n"


def test_name_lines_timeout_and_tactic_lines() -> None:
    play = only_play(
        "PLAY Corner attack, left\n"
        "PRECOND offense || their_side\n"
        "INVARIANTS !defense\n"
        "NUMROBOTS 2 3\n"
        "TIMEOUT 12.5\n"
        "ROLE 0\n"
        "  AttackerMain\n"
        "  shoot A 3 {1.5, -2}\n"
        "  wait\n"
        "ROLE 1\n"
        "  Defender\n")
    assert play.name == "Corner_attack_left"  # a native name; the line is kept as a comment
    assert play.comments == ("PLAY Corner attack, left",)
    assert play.precondition == ir.BoolOp(ir.BoolOperator.OR, (ir.Name("offense"),
                                                               ir.Name("their_side")))
    assert (play.min_robots, play.max_robots) == (2, 3)
    assert play.timeout_s == Fraction(25, 2)
    main = play.roles[0]
    assert main.role_type == "AttackerMain"
    assert main.tactics == (
        ir.TacticCall("shoot", (
            ir.Arg(None, ir.Name("A")), ir.Arg(None, ir.NumLit(Fraction(3))),
            ir.Arg(None, ir.PointLit(ir.NumLit(Fraction(3, 2)), ir.NumLit(Fraction(-2)))))),
        ir.TacticCall("wait"))
    assert play.roles[1].tactics == ()


def test_bare_name_line() -> None:
    assert only_play("Keeper\nPRECOND true\nROLE 0\n  Goalkeeper\n").name == "Keeper"


@pytest.mark.parametrize(("text", "line", "col", "code"), [
    ("PRECOND their_side &&\nROLE 0\n  Goalkeeper\n", 1, 22, "E010"),
    ("NUMROBOTS 1\nROLE 0\n  Goalkeeper\n", 1, 12, "E010"),
    ("NUMROBOTS 4 2\nROLE 0\n  Goalkeeper\n", 1, 1, "E032"),
    ("ROLE 1\n  Goalkeeper\n", 1, 6, "E032"),
    ("ROLE 0\n  AttackerAssist a b\n", 2, 3, "E032"),
    ("PRECOND x\nPRECOND y\nROLE 0\n  G\n", 2, 1, "E032"),
    ("PRECOND x\n", 1, 1, "E032"),
    ("ROLE 0\n  Goalkeeper %\n", 2, 14, "E010"),
])
def test_malformed_input_gives_a_located_diagnostic(text: str, line: int, col: int,
                                                    code: str) -> None:
    _, diags = front_cmd.parse(text, "bad.cmd")
    assert diags
    d = diags[0]
    assert (d.code, d.severity) == (code, Severity.ERROR)
    assert d.span is not None and (d.span.line, d.span.column) == (line, col)


@pytest.mark.parametrize("junk", ["\x00", "ROLE", "ROLE 0\n", "{" * 5000, "PRECOND " + "(" * 10000])
def test_garbage_never_raises(junk: str) -> None:
    _, diags = front_cmd.parse(junk, "junk.cmd")
    assert any(d.severity == Severity.ERROR for d in diags)


def test_looks_like() -> None:
    assert front_cmd.looks_like((PAPER / "table1.cmd").read_text()) > 0.9
    assert front_cmd.looks_like((PAPER / "table2.tu").read_text()) < 0.3
    assert front_cmd.looks_like("PLAY x\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\n") < 0.3


def test_windows_line_endings_and_no_final_newline() -> None:
    text = (PAPER / "table1.cmd").read_text(encoding="utf-8")
    plain = only_play(text)
    assert only_play(text.replace("\n", "\r\n")) == plain
    assert only_play(text.rstrip()) == plain


def test_leading_comments_are_kept() -> None:
    play = only_play("# a note\nPRECOND offense\nROLE 0\n  Goalkeeper\n")
    assert play.comments == ("a note",)


def test_huge_numbers_are_refused() -> None:
    _, diags = front_cmd.parse("NUMROBOTS 1 " + "9" * 5000 + "\nROLE 0\n  A\n", "huge.cmd")
    assert [d.code for d in diags] == ["E124"]
