"""One fixture per diagnostic code: tests/lang/fixtures/errors/<code>_*.stp.

Each fixture ends with a line ``# expect: CODE LINE:COL [in FILE] [text]``: the
compilation must report CODE at LINE:COL (in FILE, default the fixture itself),
with ``text`` in its message or notes, and no other error.
"""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

import pytest

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.loader import compile_file, compile_text
from stp.lang.typecheck.check import check_modules, lower_module

FIXTURES = Path(__file__).parent / "fixtures" / "errors"
# Fixtures with huge numbers are .txt (native by content), so that tools globbing *.stp
# (the round-trip tests) do not spend minutes expanding them.
CASES = sorted(p for p in [*FIXTURES.glob("*.stp"), *FIXTURES.glob("E*.txt")]
               if not p.name.startswith("_"))
_EXPECT = re.compile(rb"# expect: (?P<code>[EW]\d{3}) (?P<line>\d+):(?P<col>\d+)"
                     rb"(?: in (?P<file>\S+))?(?: (?P<text>.*))?")

DOCUMENTED = (Path(__file__).parents[2] / "docs" / "diagnostics.md")


def _expectation(path: Path) -> tuple[str, int, int, str, str | None]:
    m = _EXPECT.search(path.read_bytes())
    assert m, f"{path.name} has no '# expect:' line"
    file = (path.parent / m["file"].decode()).name if m["file"] else path.name
    text = m["text"].decode().strip() if m["text"] else None
    return m["code"].decode(), int(m["line"]), int(m["col"]), file, text


def test_every_code_has_a_fixture_and_a_doc_entry() -> None:
    codes = {p.name.split("_")[0] for p in CASES}
    assert len(CASES) >= 30
    docs = DOCUMENTED.read_text(encoding="utf-8")
    for code in codes:
        assert f"## {code}" in docs, f"{code} is not documented in docs/diagnostics.md"


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_fixture(path: Path) -> None:
    code, line, col, file, text = _expectation(path)
    assert path.name.startswith(code)
    result = compile_file(path, use_cache=False)
    hits = [d for d in result.diagnostics if d.code == code]
    assert hits, f"expected {code}, got {[(d.code, d.message) for d in result.diagnostics]}"
    d = hits[0]
    assert d.span is not None
    assert Path(d.span.file).name == file
    assert (d.span.line, d.span.column) == (line, col)
    if text:
        assert text in d.message or any(text in n for n in d.notes), (text, d.message, d.notes)
    others = [x for x in result.diagnostics if x.code != code and x.severity >= Severity.ERROR]
    assert not others, others
    assert result.ok == (code.startswith("W"))
    # Warnings and errors both render with a caret under the span.
    rendered = result.render_diagnostics()
    assert f"[{code}]" in rendered and f"{file}:{line}:{col}" in rendered


def test_clean_file_has_no_diagnostics() -> None:
    text = (FIXTURES / "W104_play_listed_twice.stp").read_text().replace("play P; play P", "play P")
    result = compile_text(text, str(FIXTURES / "clean.stp"), use_cache=False)
    assert result.diagnostics == []
    assert [p.name for p in result.plays] == ["P"]


def test_bare_int_lowering_rewrites_to_comparison() -> None:
    result = compile_file(FIXTURES / "W102_bare_int_read_as_count.stp", use_cache=False)
    pre = result.play("P").precondition
    assert isinstance(pre, ir.BoolOp)
    assert pre.operands[1] == ir.Compare(ir.CmpOp.GE, ir.Name("n_own_active"), ir.NumLit(Fraction(4)))
    # The root module keeps the source form, for --format stp.
    assert result.root is not None
    root_play = result.root.of_type(ir.Play)[0]
    assert isinstance(root_play.precondition, ir.BoolOp)
    assert root_play.precondition.operands[1] == ir.NumLit(Fraction(4))


def test_lowering_is_identity_without_target() -> None:
    m = ir.Module((ir.PredicateDecl("p", (), ir.BoolOp(ir.BoolOperator.AND,
                                                        (ir.BoolLit(True), ir.NumLit(Fraction(2))))),))
    assert lower_module(m, None) is m
    assert [d.code for d in check_modules([m])] == ["E115"]


def _vocab() -> list[ir.Item]:
    return [
        ir.StateVarDecl("ball_pos", ir.PointType()),
        ir.ZoneDecl("Z", ir.DiscShape(ir.PointLit(ir.NumLit(Fraction(0)), ir.NumLit(Fraction(0))),
                                      ir.NumLit(Fraction(1)))),
        ir.SkillDecl("go", (ir.Param("target", ir.PointType()),)),
        ir.DecisionDecl("pick", (), ir.RoleRefType()),
    ]


def test_built_from_ir_directly() -> None:
    tactic = ir.Tactic("T", (), "a", (
        ir.TacticState("a", bindings=(ir.Binding("r", ir.Call("pick", ())),),
                       emits=(ir.Emit("go_now", ir.Name("r")),),
                       action=ir.SkillCall("go", (ir.Arg(None, ir.Name("Z")),)),
                       transitions=(ir.Transition(ir.OnTimeout(Fraction(-1)), "b"),)),
    ))
    diags = check_modules([ir.Module((*_vocab(), tactic))])
    assert sorted(d.code for d in diags) == ["E102", "E112", "E116"]
    mismatch = next(d for d in diags if d.code == "E102")
    assert mismatch.message == "expected a point, got `Z` (a zone)"


def test_int_promotes_to_real_and_point_arithmetic() -> None:
    items = [*_vocab(),
             ir.PredicateDecl("near", (ir.Param("r", ir.RealType()),),
                              ir.Compare(ir.CmpOp.LT, ir.Call("dist", (ir.Name("ball_pos"), ir.Arith(
                                  ir.ArithOp.MUL, ir.NumLit(Fraction(2)), ir.Name("ball_pos")))),
                                  ir.Name("r"))),
             ir.PredicateDecl("q", (), ir.Call("near", (ir.NumLit(Fraction(3)),)))]
    assert check_modules([ir.Module(tuple(items))]) == []


def test_enum_members_resolve_against_the_other_side() -> None:
    items: list[ir.Item] = [ir.EnumDecl("A", ("x", "none")), ir.EnumDecl("B", ("none", "y")),
             ir.StateVarDecl("b", ir.EnumType("B")),
             ir.PredicateDecl("p", (), ir.Compare(ir.CmpOp.EQ, ir.Name("b"), ir.Name("none"))),
             ir.PredicateDecl("q", (), ir.Compare(ir.CmpOp.EQ, ir.Name("b"), ir.Name("x")))]
    diags = check_modules([ir.Module(tuple(items))])
    # The shared member is itself an error (E129); resolution still works around it.
    assert [d.code for d in diags] == ["E102", "E129"]
    assert "`B` value" in diags[0].message


def test_count_binds_its_robot() -> None:
    items: list[ir.Item] = [
             ir.ZoneDecl("Z", ir.RectShape(ir.PointLit(ir.NumLit(Fraction(0)), ir.NumLit(Fraction(0))),
                                           ir.PointLit(ir.NumLit(Fraction(1)), ir.NumLit(Fraction(1))))),
             ir.PredicateDecl("crowded", (), ir.Compare(
                 ir.CmpOp.GE, ir.Count("o", ir.Collection.OPPONENTS,
                                       ir.InZone(ir.Attr(ir.Name("o"), "pos"), ir.Name("Z"))),
                 ir.NumLit(Fraction(2)))),
             ir.PredicateDecl("bad", (), ir.InZone(ir.Attr(ir.Name("o"), "pos"), ir.Name("Z")))]
    diags = check_modules([ir.Module(tuple(items))])
    assert [(d.code, d.message) for d in diags] == [("E101", "unknown name `o`")]
