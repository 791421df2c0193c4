"""The ``cmd02`` front end (the CMDragons'02 ``.ply`` / ``.plb`` formats)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.frontends import cmd02 as front_cmd02

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "playbooks" / "cmd02"
FIXTURES = ROOT / "tests" / "fixtures" / "cmd02"

MM = ir.Name("MM")
BALL = ir.Name("BALL_POS")
F = Fraction


def mm(v: int | str) -> ir.Expr:
    """What a 2002 length of ``v`` millimetres becomes."""
    value = F(v)
    return ir.NumLit(F(0)) if value == 0 else ir.Arith(ir.ArithOp.MUL, ir.NumLit(value), MM)


def pt(x: int | str, y: int | str) -> ir.PointLit:
    """What the 2002 point (x, y) mm becomes: IR (-y, x) in metres (times MM)."""
    return ir.PointLit(mm(-F(y)), mm(x))


def play_of(text: str, path: str = "t.ply") -> ir.Play:
    module, diags = front_cmd02.parse(text, path)
    assert [d for d in diags if d.severity == Severity.ERROR] == [], diags
    assert module.items[0] == ir.Import("cmd02")
    (play,) = module.of_type(ir.Play)
    return play


def tactics_of(body: str) -> tuple[ir.TacticCall, ...]:
    text = f"PLAY T\nAPPLICABLE offense\nROLE 1\n{body}\n\tnone\n"
    return play_of(text).roles[0].tactics


def args_of(line: str) -> list[ir.Expr]:
    (call,) = tactics_of("\t" + line)
    return [a.value for a in call.args]


# ---------------------------------------------------------------------------
# Header lines


def test_play_line_applicable_done_timeout_fixedroles_orole() -> None:
    play = play_of(
        "PLAY Two Attackers, Corner Pass   \n"
        "APPLICABLE offense {ball_x_gt 500} !their_side\n"
        "APPLICABLE {!n_opponents_our_side 2}\n"
        "DONE succeeded {ball_x_gt 1300}\n"
        "DONE failed their_ball\n"
        "DONE completed {!ball_absy_lt 100}\n"
        "DONE aborted !offense\n"
        "TIMEOUT 15\n"
        "FIXEDROLES 1 0 2\n"
        "OROLE 0 closest_to_ball\n"
        "OROLE 1 goalie\n"
        "ROLE 1\n\tshoot A\n\tnone\nROLE 2\n\tstop\n\tnone\nROLE 3\n\tstop\n\tnone\n")
    assert play.name == "Two_Attackers_Corner_Pass"
    assert play.comments == ("PLAY Two Attackers, Corner Pass",)
    assert play.precondition == ir.BoolOp(ir.BoolOperator.OR, (
        ir.BoolOp(ir.BoolOperator.AND, (
            ir.Name("offense"), ir.Call("ball_x_gt", (mm(500),)), ir.Not(ir.Name("their_side")))),
        ir.Not(ir.Call("n_opponents_our_side", (ir.NumLit(F(2)),)))))
    assert [d.outcome for d in play.done] == [ir.Outcome.SUCCEEDED, ir.Outcome.FAILED,
                                              ir.Outcome.COMPLETED, ir.Outcome.ABORTED]
    assert play.done[2].condition == ir.Not(ir.Call("ball_absy_lt", (mm(100),)))
    assert play.done[3].condition == ir.Not(ir.Name("offense"))
    assert play.timeout_s == 15
    assert play.fixed_roles == ((1, 0, 2),)
    assert play.opponent_roles == (ir.OpponentRole(0, "closest_to_ball"),
                                   ir.OpponentRole(1, "goalie"))
    assert play.invariant == ir.BoolLit(True)
    assert (play.min_robots, play.max_robots) == (1, 3)
    assert [(r.index, r.name) for r in play.roles] == [(0, "role1"), (1, "role2"), (2, "role3")]


def test_negation_outside_braces() -> None:
    play = play_of("PLAY P\nAPPLICABLE !{ball_x_gt 500} !{!our_side}\nROLE 1\n\tstop\n\tnone\n")
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, (
        ir.Not(ir.Call("ball_x_gt", (mm(500),))), ir.Name("our_side")))


def test_single_applicable_line_and_default_timeout_and_timeout_zero() -> None:
    play = play_of("PLAY P\nAPPLICABLE our_kickoff\nROLE 1\n\tposition_for_kick\n\tnone\n")
    assert play.precondition == ir.Name("our_kickoff")
    assert play.timeout_s == 25
    zero = play_of("PLAY P\nAPPLICABLE our_kickoff\nTIMEOUT 0\nROLE 1\n\tstop\n\tnone\n")
    assert zero.timeout_s == 0


def test_all_predicates_are_kept_by_name() -> None:
    names = ["offense", "defense", "their_ball", "our_ball", "loose_ball", "their_side",
             "our_side", "midfield", "our_kickoff", "their_kickoff", "our_freekick",
             "their_freekick", "our_penalty", "their_penalty", "in_our_corner", "in_their_corner"]
    play = play_of(f"PLAY P\nAPPLICABLE {' '.join(names)}\nROLE 1\n\tstop\n\tnone\n")
    assert play.precondition == ir.BoolOp(ir.BoolOperator.AND, tuple(ir.Name(n) for n in names))
    play = play_of("PLAY P\nAPPLICABLE {ball_x_gt -700} {ball_x_lt 0.5} {ball_absy_gt 300} "
                   "{ball_absy_lt 900} { n_opponents_our_side 3 }\nROLE 1\n\tstop\n\tnone\n")
    assert isinstance(play.precondition, ir.BoolOp)
    assert play.precondition.operands == (
        ir.Call("ball_x_gt", (mm(-700),)), ir.Call("ball_x_lt", (mm("0.5"),)),
        ir.Call("ball_absy_gt", (mm(300),)), ir.Call("ball_absy_lt", (mm(900),)),
        ir.Call("n_opponents_our_side", (ir.NumLit(F(3)),)))


def test_role_blocks_end_with_none_trailing_spaces_allowed() -> None:
    play = play_of("PLAY P\nAPPLICABLE offense\nROLE 1\n\tposition_for_kick\n\tshoot N\n"
                   "\tnone   \n\nROLE 2\n\tstop\n\tnone\t\n")
    assert [t.tactic for t in play.roles[0].tactics] == ["position_for_kick", "shoot"]
    assert [t.tactic for t in play.roles[1].tactics] == ["stop"]


# ---------------------------------------------------------------------------
# Parameters and the conversion


def test_conversion_numbers_absolute_point() -> None:
    # 2002 (x along, y across) mm -> IR (-y, x) * MM: a quarter turn, not a mirror.
    (center, dmin, dmax) = args_of("defend_point {-1400 250} 0 700")
    assert center == ir.PointLit(ir.Arith(ir.ArithOp.MUL, ir.NumLit(F(-250)), MM),
                                 ir.Arith(ir.ArithOp.MUL, ir.NumLit(F(-1400)), MM))
    assert dmin == ir.NumLit(F(0))
    assert dmax == ir.Arith(ir.ArithOp.MUL, ir.NumLit(F(700)), MM)


def test_quarter_turn_keeps_handedness() -> None:
    # forward (+x 2002) goes to +y, left (+y 2002) goes to -x: det [[0,-1],[1,0]] = +1
    assert args_of("defend_lane {1000 0} {0 1000}") == [pt(1000, 0), pt(0, 1000)]
    assert pt(1000, 0) == ir.PointLit(ir.NumLit(F(0)), mm(1000))
    assert pt(0, 1000) == ir.PointLit(mm(-1000), ir.NumLit(F(0)))


@pytest.mark.parametrize(("flags", "expected"), [
    ("A", pt(100, 200)),
    ("B", ir.Call("side_ball", (pt(100, 200),))),
    ("S", ir.Call("side_strong", (pt(100, 200),))),
    ("O", ir.Call("side_ball_or_strong", (pt(100, 200),))),
    ("AB", ir.Arith(ir.ArithOp.ADD, BALL, pt(100, 200))),
    ("BB", ir.Arith(ir.ArithOp.ADD, BALL, ir.Call("side_ball", (pt(100, 200),)))),
    ("BBd", ir.Call("dynamic", (ir.Arith(ir.ArithOp.ADD, BALL,
                                         ir.Call("side_ball", (pt(100, 200),))),))),
    ("Sd", ir.Call("dynamic", (ir.Call("side_strong", (pt(100, 200),)),))),
    ("d", ir.Call("dynamic", (pt(100, 200),))),
    ("BS", ir.Arith(ir.ArithOp.ADD, BALL, ir.Call("side_strong", (pt(100, 200),)))),
    ("OBd", ir.Call("dynamic", (ir.Arith(ir.ArithOp.ADD, BALL,
                                         ir.Call("side_ball_or_strong", (pt(100, 200),))),))),
])
def test_coordinate_flags(flags: str, expected: ir.Expr) -> None:
    assert args_of(f"active_def {{{flags} 100 200}}") == [expected]
    assert args_of(f"active_def {flags} 100 200") == [expected]  # braces are optional


def test_coordinate_forms_commas_and_glued_flags() -> None:
    assert args_of("active_def {100, 200}") == [pt(100, 200)]
    assert args_of("active_def 100 200") == [pt(100, 200)]
    assert args_of("active_def {B-100 0}") == [ir.Call("side_ball", (pt(-100, 0),))]
    assert args_of("active_def Bd100 0") == args_of("active_def {Bd 100 0}")
    assert args_of("active_def") == []


def test_regions() -> None:
    (rect,) = args_of("position_for_pass { R { B 1000 0 } { B 700 0 } 300 }")
    assert rect == ir.Call("seg_region", (ir.Call("side_ball", (pt(1000, 0),)),
                                          ir.Call("side_ball", (pt(700, 0),)), mm(300)))
    assert args_of("position_for_pass {R 1000 0 700 0 300}") == [
        ir.Call("seg_region", (pt(1000, 0), pt(700, 0), mm(300)))]
    (circle,) = args_of("position_for_loose_ball {C {Sd 0 300} 400}")
    assert circle == ir.Call("circle_region", (
        ir.Call("dynamic", (ir.Call("side_strong", (pt(0, 300),)),)), mm(400)))
    assert args_of("spin_to_region {RB 0 0 B 500 0 100}") == [
        ir.Call("seg_region", (ir.Call("side_ball", (pt(0, 0),)),
                               ir.Call("side_ball", (pt(500, 0),)), mm(100)))]


def test_numbers_words_and_directions() -> None:
    assert args_of("block 100 -300 -1") == [mm(100), mm(-300), ir.NumLit(F(-1))]
    assert args_of("mark 2 from_ball") == [ir.NumLit(F(2)), ir.Symbol("from_ball")]
    assert args_of("mark 0") == [ir.NumLit(F(0))]
    assert args_of("shoot D 2") == [ir.Symbol("D"), ir.NumLit(F(2))]
    assert args_of("shoot") == []
    off = ir.Name("CMD02_ANGLE_OFFSET")
    assert args_of("position_for_start {-200 600} 0") == [pt(-200, 600), off]
    assert args_of("position_for_start -800 0 1.5") == [
        pt(-800, 0), ir.Arith(ir.ArithOp.ADD, ir.NumLit(F(3, 2)), off)]
    assert args_of("position_for_start {0 0} Bd 0.5")[1] == ir.Call("dynamic_angle", (
        ir.Call("side_ball_angle", (ir.Arith(ir.ArithOp.ADD, ir.NumLit(F(1, 2)), off),)),))


def test_every_tactic_of_the_issue_is_known() -> None:
    body = "\n".join("\t" + t for t in [
        "active_def", "block 0 100 0", "mark 0", "defend_line 0 0 100 0 0 100",
        "defend_lane 0 0 100 0", "defend_point 0 0 0 100", "shoot A",
        "dribble_to_shoot {C 0 0 100}", "spin_to_region {C 0 0 100}",
        "position_for_pass {C 0 0 100}", "position_for_start 0 0", "position_for_kick",
        "position_for_penalty", "position_for_loose_ball {C 0 0 100}", "stop"])
    assert len(tactics_of(body)) == 15


def test_unknown_tactic_keeps_its_parameters_unconverted() -> None:
    assert args_of("dance 3 fast {B 10 20}") == [
        ir.NumLit(F(3)), ir.Symbol("fast"), ir.Call("side_ball", (pt(10, 20),))]


# ---------------------------------------------------------------------------
# Diagnostics


@pytest.mark.parametrize(("text", "line", "col", "code"), [
    ("APPLICABLE offense\nROLE 1\n\tstop\n\tnone\n", 1, 1, "E032"),
    ("PLAY P\nAPPLICABLE offense\nDONE won offense\nROLE 1\n\tstop\n\tnone\n", 3, 6, "E032"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tdefend_point {Q 1 2} 0 700\n\tnone\n", 4, 16, "E033"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tblock 100\n\tnone\n", 4, 2, "E033"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tstop 3\n\tnone\n", 4, 7, "E033"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tmark 1.5\n\tnone\n", 4, 7, "E033"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tposition_for_pass {X 1 2 3}\n\tnone\n", 4, 21, "E033"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\n\tshoot A\n", 6, 2, "E032"),
    ("PLAY P\nAPPLICABLE offense\nROLE 2\n\tstop\n\tnone\n", 3, 6, "E032"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\nROLE 3\n\tstop\n\tnone\n", 6, 6, "E032"),
    ("PLAY P\nAPPLICABLE offense {ball_x_gt\nROLE 1\n\tstop\n\tnone\n", 2, 30, "E010"),
    ("PLAY P\nAPPLICABLE offense\nFIXEDROLES 0 0\nROLE 1\n\tstop\n\tnone\n", 3, 1, "E032"),
    ("PLAY\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\n", 1, 1, "E032"),
    ("PLAY P\nAPPLICABLE offense\n", 1, 1, "E032"),
])
def test_malformed_plays_give_located_diagnostics(text: str, line: int, col: int,
                                                  code: str) -> None:
    _, diags = front_cmd02.parse(text, "bad.ply")
    errors = [d for d in diags if d.severity == Severity.ERROR]
    assert errors, diags
    d = errors[0]
    assert d.code == code, d
    assert d.span is not None and (d.span.file, d.span.line, d.span.column) == ("bad.ply", line, col)


def test_warnings_for_no_applicable_and_no_none() -> None:
    module, diags = front_cmd02.parse("PLAY P\nROLE 1\n\tstop\n", "w.ply")
    assert [(d.code, d.severity) for d in diags] == [("W031", Severity.WARNING),
                                                     ("W030", Severity.WARNING)]
    (play,) = module.of_type(ir.Play)
    assert play.precondition == ir.BoolLit(False)  # never applicable, as in the release


@pytest.mark.parametrize("junk", ["\x00\x01", "{", "PLAY x\nROLE 1\n\t" + "{" * 5000,
                                  "PLAY x\nAPPLICABLE " + "{" * 100, "ROLE ROLE ROLE"])
def test_garbage_never_raises(junk: str) -> None:
    _, diags = front_cmd02.parse(junk, "junk.ply")
    assert any(d.severity == Severity.ERROR for d in diags)


# ---------------------------------------------------------------------------
# Playbooks


def reader(folder: Path):  # type: ignore[no-untyped-def]
    def read(name: str) -> str | None:
        p = folder / f"{name}.ply"
        return p.read_text(encoding="utf-8") if p.is_file() else None
    return read


def test_shipped_playbook_holds_every_play_with_its_weight() -> None:
    path = SHIPPED / "main.plb"
    module, diags = front_cmd02.parse_playbook(path.read_text(), str(path), reader(SHIPPED))
    assert diags == []
    plays = module.of_type(ir.Play)
    (book,) = module.of_type(ir.Playbook)
    assert module.items[0] == ir.Import("cmd02")
    assert len(plays) == len(list(SHIPPED.glob("*.ply"))) >= 10
    assert book.name == "main" and book.selection == ir.SelectionMode.WEIGHTS
    assert [r.play for r in book.plays] == [p.name for p in plays]
    weights = {r.play: r.weight for r in book.plays}
    assert weights["Two_Attackers_Corner_Pass"] == 2
    assert weights["Defend_The_Goal"] == F(3, 2)


def test_every_shipped_play_parses_cleanly() -> None:
    for path in sorted(SHIPPED.glob("*.ply")):
        _, diags = front_cmd02.parse(path.read_text(), str(path))
        assert diags == [], (path.name, diags)


def test_missing_play_is_named_with_a_suggestion() -> None:
    path = FIXTURES / "missing_play.plb"
    module, diags = front_cmd02.parse_playbook(path.read_text(), str(path), reader(FIXTURES))
    (d,) = diags
    assert d.code == "E030" and d.severity == Severity.ERROR
    assert "simpel_shot" in d.message
    assert d.notes == ("help: did you mean `simple_shot`?",)
    assert d.span is not None and (d.span.line, d.span.column) == (3, 3)
    (book,) = module.of_type(ir.Playbook)
    assert [r.play for r in book.plays] == ["Simple_Shot", "Hold_The_Line"]


def test_playbook_with_explicit_names_and_bad_lines() -> None:
    text = "# c\n\n1\tgood\nx\tgood2\nlonely\n-1\tgood3\n2\tgood\n"
    plays = {"good": "PLAY Good\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\n"}
    module, diags = front_cmd02.parse_playbook(text, "b/book.plb", plays.get, names=["good"])
    assert [(d.code, d.span.line if d.span else 0) for d in diags] == [
        ("E031", 4), ("E031", 5), ("E031", 6), ("E031", 7)]
    (book,) = module.of_type(ir.Playbook)
    assert book.plays == (ir.PlayRef("Good", F(1)),)


def test_playbook_reports_errors_inside_a_play_file() -> None:
    plays = {"p": "PLAY P\nAPPLICABLE offense\nDONE won x\nROLE 1\n\tstop\n\tnone\n"}
    _, diags = front_cmd02.parse_playbook("1\tp\n", "dir/book.plb", plays.get, names=["p"])
    assert [(d.code, str(d.span)) for d in diags] == [("E032", "dir/p.ply:3:6")]


def test_looks_like() -> None:
    text = (SHIPPED / "naive_offense.ply").read_text()
    assert front_cmd02.looks_like(text) > 0.9
    assert front_cmd02.looks_like((ROOT / "playbooks" / "paper" / "table1.cmd").read_text()) < 0.3
    assert front_cmd02.looks_like_playbook((SHIPPED / "main.plb").read_text()) > 0.8
    assert front_cmd02.looks_like_playbook(text) < 0.3


def test_windows_line_endings_and_no_final_newline() -> None:
    text = (SHIPPED / "two_attackers_corner_pass.ply").read_text(encoding="utf-8")
    plain = play_of(text)
    assert play_of(text.replace("\n", "\r\n")) == plain
    assert play_of(text.rstrip()) == plain


def test_empty_term_lists_hold_and_release_tactics() -> None:
    play = play_of("PLAY P\nAPPLICABLE\nDONE completed\nROLE 1\n\tposition {B 100 0} 1\n"
                   "\tdribble_to_position 0 0\n\tvelocity 100 0 1.5\n\tnone\n")
    assert play.precondition == ir.BoolLit(True)
    assert play.done == (ir.DoneCond(ir.Outcome.COMPLETED, ir.BoolLit(True)),)
    assert [t.tactic for t in play.roles[0].tactics] == ["position", "dribble_to_position",
                                                          "velocity"]


def test_leading_comments_and_the_play_line_become_comments() -> None:
    play = play_of((SHIPPED / "naive_offense.ply").read_text())
    assert play.comments == ("Our ball in their half: shoot, with two screens and a defender.",
                             "PLAY Naive Offense")


@pytest.mark.parametrize("text", [
    "PLAY P\nAPPLICABLE offense\nTIMEOUT 1e999999999\nROLE 1\n\tstop\n\tnone\n",
    "PLAY P\nAPPLICABLE {ball_x_gt " + "9" * 5000 + "}\nROLE 1\n\tstop\n\tnone\n",
    "PLAY P\nAPPLICABLE offense\nROLE 1\n\tblock 1e-99999999 1 0\n\tnone\n",
])
def test_huge_numbers_are_refused_quickly(text: str) -> None:
    _, diags = front_cmd02.parse(text, "huge.ply")
    assert [d.code for d in diags if d.severity == Severity.ERROR] == ["E124"]


@pytest.mark.parametrize("numbers, stored", [
    ("1 3 4 2", (0, 2, 3, 1)),   # the release's play-format readme
    ("1 2 3 4", (0, 1, 2, 3)),
    ("3 4 1 2", (2, 3, 0, 1)),
    ("0 2 3 1", (0, 2, 3, 1)),   # counted from 0: accepted too
])
def test_fixedroles_numbered_like_role_lines(numbers: str, stored: tuple[int, ...]) -> None:
    roles = "".join(f"ROLE {i}\n\tstop\n\tnone\n" for i in range(1, 5))
    play = play_of(f"PLAY P\nAPPLICABLE offense\nFIXEDROLES {numbers}\n{roles}")
    assert play.fixed_roles == (stored,)


def test_fixedroles_error_names_both_numberings() -> None:
    roles = "".join(f"ROLE {i}\n\tstop\n\tnone\n" for i in range(1, 4))
    _, diags = front_cmd02.parse(f"PLAY P\nAPPLICABLE offense\nFIXEDROLES 1 2 4\n{roles}", "t.ply")
    (d,) = [d for d in diags if d.code == "E032"]
    assert "1..3 (or 0..2)" in d.message and "from 1, as the release does" in d.notes[0]


def test_missing_play_suggestion_prefers_a_case_only_difference(tmp_path: Path) -> None:
    play = "PLAY {}\nAPPLICABLE offense\nROLE 1\n\tstop\n\tnone\n"
    for name in ("K_position", "P_position"):
        (tmp_path / f"{name}.ply").write_text(play.format(name))
    book = tmp_path / "book.plb"
    book.write_text("1\tk_position\n")
    _, diags = front_cmd02.parse_playbook(book.read_text(), str(book), reader(tmp_path))
    (d,) = diags
    assert d.code == "E030" and d.notes == ("help: did you mean `K_position`?",)
