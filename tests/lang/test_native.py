"""The native front end: every construct to its IR, and syntax errors as diagnostics."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.frontends.native import MAX_EXPR_DEPTH, parse, parse_expr, parse_number


def one(text: str) -> ir.Item:
    m, diags = parse(text, "t.stp")
    assert diags == []
    assert len(m.items) == 1
    return m.items[0]


def expr(text: str) -> ir.Expr:
    e, diags = parse_expr(text)
    assert diags == [], diags
    assert e is not None
    return e


def error(text: str) -> tuple[str, str, int, int]:
    m, diags = parse(text, "t.stp")
    assert m.items == ()
    assert len(diags) == 1
    d = diags[0]
    assert d.severity is Severity.ERROR
    assert d.span is not None and d.span.file == "t.stp"
    return d.code, d.message, d.span.line, d.span.column


# ---------------------------------------------------------------- vocabulary


def test_import_const_enum_gamestates() -> None:
    m, diags = parse('import "msl"\nconst R = 2\nenum P { ours, theirs, none }\n'
                     "gamestates { stopped, running }\n", "t.stp")
    assert diags == []
    assert m.items == (
        ir.Import("msl"), ir.ConstDecl("R", ir.NumLit(F(2))),
        ir.EnumDecl("P", ("ours", "theirs", "none")), ir.GameStatesDecl(("stopped", "running")),
    )
    assert m.dialect == "stp" and m.path == "t.stp"


def test_state_variables_types_and_bindings() -> None:
    m, _ = parse("state a: point = ball.pos\nstate b: int[0..5]\nstate c: real[-1.5..]\n"
                 'state d: Possession\nstate e: bool = "odd name"\nstate f: int\n', "t.stp")
    assert m.items == (
        ir.StateVarDecl("a", ir.PointType(), "ball.pos"),
        ir.StateVarDecl("b", ir.IntType(0, 5)),
        ir.StateVarDecl("c", ir.RealType(F(-3, 2), None)),
        ir.StateVarDecl("d", ir.EnumType("Possession")),
        ir.StateVarDecl("e", ir.BoolType(), "odd name"),
        ir.StateVarDecl("f", ir.IntType()),
    )


def test_points_and_zones_of_every_shape() -> None:
    m, _ = parse("point G = {0, L / 2}\nzone A = rect({-7, 3}, {-1, 9})\n"
                 "zone W = polygon({0, 0}, {2, 0}, {1, 2})\nzone T = rotrect({0, 0}, 4, 1, 0.5)\n"
                 "zone C = disc({0, 0}, R)\n", "t.stp")
    p0 = ir.PointLit(ir.NumLit(F(0)), ir.NumLit(F(0)))
    assert m.items[0] == ir.PointDecl("G", ir.PointLit(
        ir.NumLit(F(0)), ir.Arith(ir.ArithOp.DIV, ir.Name("L"), ir.NumLit(F(2)))))
    assert isinstance(m.items[1], ir.ZoneDecl) and isinstance(m.items[1].shape, ir.RectShape)
    assert m.items[2] == ir.ZoneDecl("W", ir.PolygonShape((
        p0, ir.PointLit(ir.NumLit(F(2)), ir.NumLit(F(0))), ir.PointLit(ir.NumLit(F(1)), ir.NumLit(F(2))))))
    assert m.items[3] == ir.ZoneDecl("T", ir.RotatedRectShape(p0, ir.NumLit(F(4)), ir.NumLit(F(1)),
                                                             ir.NumLit(F(1, 2))))
    assert m.items[4] == ir.ZoneDecl("C", ir.DiscShape(p0, ir.Name("R")))


@pytest.mark.parametrize(("text", "message"), [
    ("zone Z = square({0, 0})", "unknown zone shape `square`"),
    ("zone Z = rect({0, 0})", "`rect` takes 2 arguments, found 1"),
    ("zone Z = polygon({0, 0}, {1, 1})", "`polygon` takes at least 3 arguments, found 2"),
    ("zone Z = disc({0, 0}, 1, 2)", "`disc` takes 2 arguments, found 3"),
])
def test_bad_shapes(text: str, message: str) -> None:
    code, msg, line, col = error(text)
    assert (code, msg) == ("E014", message)
    assert line == 1


def test_predicates_with_params_hold_and_no_body() -> None:
    m, _ = parse("pred ourBall = possession == ours hold 0.2\n"
                 "pred gt(x: real, k: symbol = 'A') = BALL_POS.y > x\npred free\n", "t.stp")
    a, b, c = m.items
    assert a == ir.PredicateDecl("ourBall", (), ir.Compare(
        ir.CmpOp.EQ, ir.Name("possession"), ir.Name("ours")), F(1, 5))
    assert isinstance(b, ir.PredicateDecl)
    assert b.params == (ir.Param("x", ir.RealType()), ir.Param("k", None, ir.Symbol("A")))
    assert b.body == ir.Compare(ir.CmpOp.GT, ir.Attr(ir.Name("BALL_POS"), "y"), ir.Name("x"))
    assert c == ir.PredicateDecl("free", (), None)


def test_constraint_skill_decision_setting_roletype() -> None:
    m, diags = parse("constraint on_field: BALL_POS in FIELD\nskill go_to_target(target: point)\n"
                     "skill stop\ndecision choose() -> role\nsetting bare_int_in_condition = n\n"
                     "roletype AM { tactics AM, X(1, z: Z); target BALL_POS; zone THEIR_HALF }\n",
                     "t.stp")
    assert diags == []
    assert m.items[:5] == (
        ir.ConstraintDecl("on_field", ir.InZone(ir.Name("BALL_POS"), ir.Name("FIELD"))),
        ir.SkillDecl("go_to_target", (ir.Param("target", ir.PointType()),)),
        ir.SkillDecl("stop", ()),
        ir.DecisionDecl("choose", (), ir.RoleRefType()),
        ir.SettingDecl("bare_int_in_condition", ir.Name("n")),
    )
    assert m.items[5] == ir.RoleTypeDecl(
        "AM", (ir.TacticCall("AM"), ir.TacticCall("X", (ir.Arg(None, ir.NumLit(F(1))),
                                                        ir.Arg("z", ir.Name("Z"))))),
        ir.Name("BALL_POS"), ir.Name("THEIR_HALF"))


# ---------------------------------------------------------------- tactics

TACTIC = """
tactic AttackerMain(zone: zone = THEIR_HALF) {
  initial intercept
  state intercept { do intercept_ball(); on succeeded -> give; after 10 -> lost }
  state give {
    let r = choose_pass_receiver()
    emit pass(r)
    emit ready
    do pass_to(receiver: r)
    on succeeded -> wait
    on failed -> intercept
  }
  state wait { on pass to me -> done; on event succeeded -> done; on other -> lost
               when BALL_POS in zone -> done }
  success state done
  failure state lost { do stop() }
}
"""


def test_tactic_every_clause() -> None:
    t = one(TACTIC)
    assert isinstance(t, ir.Tactic)
    assert t.name == "AttackerMain" and t.initial == "intercept"
    assert t.params == (ir.Param("zone", ir.ZoneType(), ir.Name("THEIR_HALF")),)
    intercept, give, wait, done, lost = t.states
    assert intercept.action == ir.SkillCall("intercept_ball", ())
    assert intercept.transitions == (
        ir.Transition(ir.OnSkill(ir.SkillOutcome.SUCCEEDED), "give"),
        ir.Transition(ir.OnTimeout(F(10)), "lost"))
    assert give.bindings == (ir.Binding("r", ir.Call("choose_pass_receiver", ())),)
    assert give.emits == (ir.Emit("pass", ir.Name("r")), ir.Emit("ready"))
    assert give.action == ir.SkillCall("pass_to", (ir.Arg("receiver", ir.Name("r")),))
    assert [tr.trigger for tr in wait.transitions] == [
        ir.OnEvent("pass", True), ir.OnEvent("succeeded"), ir.OnEvent("other"),
        ir.WhenCond(ir.InZone(ir.Name("BALL_POS"), ir.Name("zone")))]
    assert done == ir.TacticState("done", terminal=ir.TerminalKind.SUCCESS)
    assert lost.terminal is ir.TerminalKind.FAILURE and lost.action == ir.SkillCall("stop", ())


def test_tactic_without_initial_starts_in_first_state() -> None:
    t = one("tactic G { state keep { do keep_goal() } }")
    assert isinstance(t, ir.Tactic) and t.initial == "keep" and t.params == ()


@pytest.mark.parametrize(("text", "message"), [
    ("tactic T { state s { do a(); do b() } }", "state `s` has two actions; a state runs one skill"),
    ("tactic T { initial a; initial b; state a }", "`initial` given twice"),
    ("tactic T { }", "tactic `T` has no states"),
    ("tactic T { state s { on succeeded to me -> s } }",
     "`on succeeded` is the skill's outcome and takes no `to me`"),
])
def test_tactic_errors(text: str, message: str) -> None:
    assert error(text)[:2] == ("E014", message)


# ---------------------------------------------------------------- plays

PLAY = """
play AttackWithThree {
  pre ourBall && ballZone1 && n_own_active >= 4
  inv ourBall
  robots 3..5
  timeout 30
  weight 1.5
  done succeeded when goal_ours
  done aborted when !ourBall
  orole 0 = closest_to_ball
  fixedroles (0 1 2) (1 0 2) ()
  role 0 keeper: Goalkeeper { target GOAL; pin 1 }
  role 1 main: AttackerMain
  role 2 left: AttackerAssist { target PENALTYAREA_CORNER_LEFT; zone ZONE_A }
  role 3 r3 { tactics block, mark(opp0), position_for_pass('A', 'BBd', 100) }
}
"""


def test_play_every_clause() -> None:
    p = one(PLAY)
    assert isinstance(p, ir.Play)
    assert p.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Name("ourBall"), ir.Name("ballZone1"),
        ir.Compare(ir.CmpOp.GE, ir.Name("n_own_active"), ir.NumLit(F(4)))))
    assert (p.min_robots, p.max_robots, p.timeout_s, p.weight) == (3, 5, F(30), F(3, 2))
    assert p.done == (ir.DoneCond(ir.Outcome.SUCCEEDED, ir.Name("goal_ours")),
                      ir.DoneCond(ir.Outcome.ABORTED, ir.Not(ir.Name("ourBall"))))
    assert p.opponent_roles == (ir.OpponentRole(0, "closest_to_ball"),)
    assert p.fixed_roles == ((0, 1, 2), (1, 0, 2), ())
    assert p.roles[0] == ir.Role(0, "keeper", "Goalkeeper", (), ir.Name("GOAL"), None, 1)
    assert p.roles[1] == ir.Role(1, "main", "AttackerMain")
    assert p.roles[2].zone == ir.Name("ZONE_A")
    assert p.roles[3].tactics == (
        ir.TacticCall("block"), ir.TacticCall("mark", (ir.Arg(None, ir.Name("opp0")),)),
        ir.TacticCall("position_for_pass", (ir.Arg(None, ir.Symbol("A")),
                                            ir.Arg(None, ir.Symbol("BBd")),
                                            ir.Arg(None, ir.NumLit(F(100))))))


def test_play_defaults() -> None:
    p = one("play P { role 0 a: X; role 1 b: Y }")
    assert isinstance(p, ir.Play)
    assert p.precondition == ir.BoolLit(True) and p.invariant == ir.BoolLit(True)
    assert (p.min_robots, p.max_robots, p.timeout_s, p.weight) == (1, 2, None, F(1))
    p0 = one("play P { timeout 0; robots 4 }")
    assert isinstance(p0, ir.Play)
    assert p0.timeout_s == F(0) and (p0.min_robots, p0.max_robots) == (4, 4)


@pytest.mark.parametrize(("text", "message"), [
    ("play P { done won when x }", "unknown outcome `won`"),
    ("play P { robots 1.5..3 }", "a robot count must be a whole number, found `3/2`"),
    ("play P { role 0.5 x: Y }", "a role index must be a whole number, found `1/2`"),
    ("play P { pre a; pre b }", "`pre` given twice"),
    ("play P { role 0 x { pin 1; pin 2 } }", "`pin` given twice"),
])
def test_play_errors(text: str, message: str) -> None:
    assert error(text)[:2] == ("E014", message)


def test_playbook() -> None:
    b = one("playbook main { select weights; default D; coverage ourBall; play A weight 2; play B }")
    assert b == ir.Playbook("main", (ir.PlayRef("A", F(2)), ir.PlayRef("B")),
                            ir.SelectionMode.WEIGHTS, "D", ir.Name("ourBall"))
    assert error("playbook p { select random }")[:2] == ("E014", "unknown selection mode `random`")
    pb = one("playbook p { play A }")
    assert isinstance(pb, ir.Playbook) and pb.selection is ir.SelectionMode.PRIORITY


# ---------------------------------------------------------------- expressions


def test_numbers_are_exact() -> None:
    assert parse_number("0.1") == F(1, 10)
    assert parse_number("1e-3") == F(1, 1000)
    assert parse_number("0.(3)") == F(1, 3)
    assert parse_number("0.1(6)") == F(1, 6)
    assert parse_number("2.(142857)") == F(15, 7)
    assert expr("0.1") == ir.NumLit(F(1, 10))


def test_minus_number_is_a_literal_but_minus_paren_is_negation() -> None:
    assert expr("-2") == ir.NumLit(F(-2))
    assert expr("-(2)") == ir.Neg(ir.NumLit(F(2)))
    assert expr("-x") == ir.Neg(ir.Name("x"))
    assert expr("a - -1") == ir.Arith(ir.ArithOp.SUB, ir.Name("a"), ir.NumLit(F(-1)))


def test_precedence_and_associativity() -> None:
    a, b, c = ir.Name("a"), ir.Name("b"), ir.Name("c")
    assert expr("a - b - c") == ir.Arith(ir.ArithOp.SUB, ir.Arith(ir.ArithOp.SUB, a, b), c)
    assert expr("a + b * c") == ir.Arith(ir.ArithOp.ADD, a, ir.Arith(ir.ArithOp.MUL, b, c))
    assert expr("a || b && c") == ir.BoolOp(ir.BoolOperator.OR, (a, ir.BoolOp(ir.BoolOperator.AND, (b, c))))
    assert expr("!a < b") == ir.Not(ir.Compare(ir.CmpOp.LT, a, b))
    assert expr("(a && b) && c") == ir.BoolOp(ir.BoolOperator.AND, (ir.BoolOp(ir.BoolOperator.AND, (a, b)), c))
    assert expr("a && b && c") == ir.BoolOp(ir.BoolOperator.AND, (a, b, c))
    assert expr("p.pos.x") == ir.Attr(ir.Attr(ir.Name("p"), "pos"), "x")


def test_atoms() -> None:
    assert expr("true") == ir.BoolLit(True)
    assert expr("false") == ir.BoolLit(False)
    assert expr(r"'it\'s'") == ir.Symbol("it's")
    assert expr("f()") == ir.Call("f", ())
    assert expr("dist(a, {1, 2})") == ir.Call("dist", (ir.Name("a"), ir.PointLit(ir.NumLit(F(1)), ir.NumLit(F(2)))))
    assert expr("count(o in own: o.active)") == ir.Count("o", ir.Collection.OWN, ir.Attr(ir.Name("o"), "active"))
    assert expr("count(o in opponents: true)").collection is ir.Collection.OPPONENTS  # type: ignore[union-attr]
    code, msg, _, _ = error("const X = count(o in robotz: true)")
    assert (code, msg) == ("E014", "cannot count over `robotz`")
    code, msg, _, _ = error("const X = count(o in robots: true)")
    assert (code, msg) == ("E014", "`robots` is a keyword and cannot be a name")


def test_soft_keywords_are_names_where_no_clause_starts() -> None:
    m, diags = parse("tactic done(zone: zone, target: point) {\n initial hold\n"
                     " state hold { do position_in_zone(zone, target); on to -> done }\n"
                     " state done }\n"
                     "play zone { role 0 hold: target { target zone } }\n", "t.stp")
    assert diags == []
    t, p = m.items
    assert isinstance(t, ir.Tactic) and t.name == "done" and t.states[0].name == "hold"
    assert isinstance(p, ir.Play) and p.roles[0] == ir.Role(0, "hold", "target", target=ir.Name("zone"))


@pytest.mark.parametrize("text, word", [
    ("tactic state { state s }", "state"),
    ("tactic t { state play }", "play"),
    ("pred p = on && x", "on"),
    ("play P { role 0 pin: Goalkeeper }", "pin"),
    ("skill kick(event: real)", "event"),
    ("const role = 1", "role"),
])
def test_reserved_keywords_are_not_names(text: str, word: str) -> None:
    code, msg, line, col = error(text)
    assert code in ("E010", "E014") and f"`{word}`" in msg and "keyword" in msg, msg


def test_role_stays_a_type_name_and_attributes_are_free() -> None:
    m, diags = parse("skill pass_to(receiver: role)\npred p = ball.in > 0\n", "t.stp")
    assert diags == [] and len(m.items) == 2


def test_spans_point_at_the_source() -> None:
    m, _ = parse("\n\nplay P {\n  pre a && b\n}\n", "f.stp")
    p = m.items[0]
    assert p.span is not None and (p.span.line, p.span.column, p.span.end_line) == (3, 1, 5)
    assert isinstance(p, ir.Play)
    pre = p.precondition
    assert pre.span is not None and (pre.span.line, pre.span.column) == (4, 7)


# ---------------------------------------------------------------- comments


def test_comments_belong_to_the_next_item() -> None:
    text = ("# the header\n\n# about R\nconst R = 2  # metres\n"
            "play P {\n  # inside\n  pre x\n}\n# the end\n")
    m, _ = parse(text, "t.stp")
    r, p = m.items
    assert r.comments == ("the header", "about R", "metres")
    assert p.comments == ("inside",)


def test_hash_in_strings_is_not_a_comment() -> None:
    m, _ = parse("import \"a#b\"\npred p = f('#')\n", "t.stp")
    assert m.items[0] == ir.Import("a#b")
    assert m.items[1].comments == ()


# ---------------------------------------------------------------- syntax errors


def test_errors_say_what_was_expected_in_words() -> None:
    assert error("const X = )") == ("E010", "expected an expression, found `)`", 1, 11)
    code, msg, line, col = error("play P {\n  pre ourBall &&\n}\n")
    assert (code, line, col) == ("E010", 3, 1)
    assert msg == "expected an expression, found `}`"
    assert error("play P { role x }")[:2] == ("E010", "expected a number, found `x`")
    assert error("zone Z = rect(1, 2")[:2] == ("E012", "unexpected end of file, expected `)` or `,`")
    assert error("PRECOND x")[1].startswith("expected a declaration")


def test_unexpected_characters() -> None:
    assert error("play P { pre @ }")[0] == "E011"
    code, msg, _, _ = error("const X = \x00")
    assert code == "E011" and msg == "a NUL byte at 1:11: playbooks are text files"


def test_deep_nesting_is_a_clean_diagnostic() -> None:
    code, msg, _, _ = error("const X = " + "(" * 10_000 + "1" + ")" * 10_000)
    assert code == "E013" and "nested" in msg
    ok = "const X = " + "(" * (MAX_EXPR_DEPTH - 2) + "1" + ")" * (MAX_EXPR_DEPTH - 2)
    assert parse(ok, "t.stp")[1] == []
    assert error("const X = " + "!" * 5000 + "a")[0] == "E013"


def test_huge_numbers_are_refused_quickly() -> None:
    assert error("const X = 1e99999999")[0] == "E124"
    assert error("const X = " + "9" * 5000)[0] == "E124"
    assert error("play P { timeout 1e999999 }")[0] == "E124"
    assert expr("1e400") == ir.NumLit(F(10) ** 400)
    # native.parse itself (without the driver's guard) refuses them cleanly
    for literal in ("1e99999999", "9" * 5000, "1." + "9" * 5000, "0.(" + "3" * 5000 + ")",
                    "1e-99999999", "1e" + "0" * 5000 + "401"):
        module, diags = parse("const X = " + literal, "t.stp")
        assert [d.code for d in diags] == ["E124"], literal[:20]
        assert diags[0].span is not None and diags[0].span.column == 11
    # an exponent with thousands of leading zeros is a small exponent
    for literal, value in (("1e" + "0" * 5000 + "5", F(10 ** 5)),
                           ("1.5e-" + "0" * 4400 + "1", F(3, 20)),
                           ("1e+0000000000000000000000000000001", F(10))):
        module, diags = parse("const X = " + literal, "t.stp")
        item = module.items[0]
        assert diags == [] and isinstance(item, ir.ConstDecl) and item.value == ir.NumLit(value)


def test_empty_file_is_an_empty_module() -> None:
    assert parse("", "t.stp") == (ir.Module(()), [])
    assert parse("# only a comment\n", "t.stp")[0].items == ()


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.text(max_size=200))
def test_random_text_never_raises(text: str) -> None:
    m, diags = parse(text, "fuzz.stp")
    assert isinstance(m, ir.Module)
    assert all(d.span is not None for d in diags)


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.data())
def test_mutated_playbooks_never_raise(data: st.DataObject) -> None:
    text = PLAY + TACTIC
    i = data.draw(st.integers(0, len(text) - 1))
    j = data.draw(st.integers(i, min(len(text), i + 5)))
    insert = data.draw(st.text(alphabet="(){}[];:,.-!&|'\"#0123456789 \nab", max_size=4))
    mutated = text[:i] + insert + text[j:]
    m, diags = parse(mutated, "fuzz.stp")
    assert isinstance(m, ir.Module)
    assert all(d.severity is Severity.ERROR and d.span is not None for d in diags)


def test_every_example_in_the_language_reference_parses() -> None:
    import re
    from pathlib import Path

    doc = Path(__file__).resolve().parents[2] / "docs" / "language.md"
    blocks = re.findall(r"```stp[^\n]*\n(.*?)```", doc.read_text(encoding="utf-8"), re.S)
    assert len(blocks) >= 10
    for block in blocks:
        m, diags = parse(block, "language.md")
        assert diags == [], (block, diags)
        assert m.items


@pytest.mark.parametrize(("text", "start"), [
    ("play P { foo }", "expected a play clause (`pre`, `inv`, `robots`, `role`...) or `}`"),
    ("tactic T { state s { foo } }", "expected a state clause (`do`, `on`, `after`, `when`"),
    ("playbook B { foo }", "expected a playbook clause"),
    ("play P { role 0 x: Y { target a b } }", "expected a role clause"),
])
def test_errors_name_the_clause_expected(text: str, start: str) -> None:
    code, msg, _, _ = error(text)
    assert code == "E010" and msg.startswith(start) and msg.endswith("found `foo`" if "foo" in text
                                                                      else "found `b`")
