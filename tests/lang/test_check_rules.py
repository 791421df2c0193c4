"""The arithmetic, geometry, role, state and enum-name passes, case by case."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.lang.loader import compile_text

FIXTURES = Path(__file__).parent / "fixtures" / "errors"

VOCAB = """enum Possession { ours, theirs, none }
state ball_pos: point
const R = 2
const HALF = R / 2
point BALL_POS = ball_pos
point C = {R, HALF}
"""


def _codes(body: str) -> list[str]:
    result = compile_text(VOCAB + body, "/tmp/rules.stp", use_cache=False)
    return [d.code for d in result.diagnostics]


@pytest.mark.parametrize("body", [
    "pred p(r: real) = 2 * r > HALF * r",
    "pred p(r: real) = r / (R * 2) > 1",
    "pred p = BALL_POS.x * C.y > 0",
    "pred p = (R - HALF) * BALL_POS.x + -R * BALL_POS.y > abs(R - 5) * BALL_POS.x",
    "point P = BALL_POS * HALF + C / 2",
    "zone Z = disc(BALL_POS, BALL_POS.x)",
])
def test_linear_arithmetic_is_accepted(body: str) -> None:
    assert _codes(body) == []


@pytest.mark.parametrize("body", [
    "pred p(r: real) = r * r > 1",
    "pred p(r: real) = 1 / r > 1",
    "pred p = BALL_POS.x * BALL_POS.y > 1",
    "point P = BALL_POS * BALL_POS.x",
    "pred p(R: real) = R * R > 1",  # a parameter shadows the constant
    "pred p = count(o in opponents: o.pos.x > 0) * count(o in own: true) > 1",
])
def test_nonlinear_arithmetic_is_refused(body: str) -> None:
    assert _codes(body) == ["E125"]


@pytest.mark.parametrize("body", ["const Z = 1 / 0", "const Z = R / (HALF * 2 - R)",
                                  "pred p = BALL_POS.x / (R - 2) > 0"])
def test_division_by_zero(body: str) -> None:
    assert _codes(body) == ["E126"]


@pytest.mark.parametrize("zone", [
    "polygon({0, 0}, {1, 1}, {2, 2})",
    "polygon({0, 0}, {0, 0}, {0, 0}, {0, 0})",
    "polygon({0, 0}, {2, 2}, {2, 0}, {0, 2})",             # crossing edges
    "polygon({0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2})",     # a dent
    "polygon({0, 10}, {6, -8}, {-10, 3}, {10, 3}, {-6, -8})",  # a star
    "disc(C, 0)", "disc(C, HALF - 1)", "disc(C, -R)",
    "disc(BALL_POS, 0)",                                    # the radius alone is known
    "rotrect(C, 0, 1, 0)", "rotrect(C, 1, -1, 0)",
    "rect({0, 0}, {0, 3})", "rect(C, {R, 5})", "rect(C, {7, HALF})",
])
def test_bad_constant_zones(zone: str) -> None:
    assert _codes(f"zone Z = {zone}") == ["E127"]


@pytest.mark.parametrize("zone", [
    "polygon({0, 0}, {2, 0}, {2, 2}, {0, 2})",
    "polygon({0, 2}, {2, 2}, {2, 0}, {0, 0})",             # clockwise
    "polygon({0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2})",     # a vertex on an edge
    "polygon(C, {R + 1, HALF}, {R, 3})",
    "disc(C, HALF)", "rotrect(C, 1, 2, 1)", "rect({0, 0}, C)",
    "disc(BALL_POS, 1)",                                    # world-relative: not known yet
    "polygon(BALL_POS, BALL_POS, BALL_POS)",
    "rect(BALL_POS, BALL_POS)",
])
def test_good_or_unknown_zones(zone: str) -> None:
    assert _codes(f"zone Z = {zone}") == []


def test_polygon_message_names_the_vertex() -> None:
    result = compile_text(VOCAB + "zone Z = polygon({0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2})",
                          "/tmp/rules.stp", use_cache=False)
    [d] = result.diagnostics
    assert d.message.startswith("polygon `Z` is not convex")
    assert d.span is not None and d.span.line == 7


def test_enum_member_names() -> None:
    assert _codes("enum Other { a, none }") == ["E129"]
    assert _codes("pred none = true") == ["E106"]
    assert _codes("enum Other { a, HALF }") == ["E106"]
    assert _codes("gamestates { stopped, ours }") == ["E129"]
    assert _codes("enum Other { a, b }") == []


def test_roles_and_states() -> None:
    play = """skill stop()
tactic T {
  initial a
  state a { do stop(); after 1 -> done }
  success state done
}
play P {
  robots %s
  role 0 a { tactics T(); pin %d }
  role 1 b { tactics T(); pin %d }
}
"""
    assert _codes(play % ("1..2", 0, 1)) == []
    assert _codes(play % ("1..2", 3, 3)) == ["E128"]
    assert _codes(play % ("0..2", 0, 1)) == ["W105"]
    failing = play.replace("success state done", "failure state done { on succeeded -> a }")
    assert _codes(failing % ("1..2", 0, 1)) == ["W107"]


@pytest.mark.parametrize("name", ["stp.lang.typecheck._consteval", "stp.lang.typecheck.arith",
                                  "stp.lang.typecheck.geometry", "stp.lang.typecheck.names",
                                  "stp.lang.typecheck.roles", "stp.lang.typecheck.states"])
def test_doctests(name: str) -> None:
    import doctest
    import importlib
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0


@pytest.mark.parametrize("word, outcome", [
    ("sucess", "succeeded"), ("suceeded", "succeeded"), ("success", "succeeded"),
    ("faild", "failed"), ("fail", "failed"), ("failure", "failed"),
])
def test_misspelt_skill_outcome_is_an_error(word: str, outcome: str) -> None:
    text = ('import "_vocab.stp"\ntactic T {\n  initial w\n'
            f'  state w {{ do stop(); on {word} -> w }}\n}}\n')
    result = compile_text(text, str(FIXTURES / "t.stp"), "stp")
    (d,) = [d for d in result.diagnostics if d.code in ("E133", "W101")]
    assert d.code == "E133" and f"did you mean `{outcome}`?" in d.notes[0]


def test_event_near_an_emitted_one_stays_a_warning() -> None:
    text = ('import "_vocab.stp"\ntactic T {\n  initial w\n'
            '  state w { do stop(); on failx -> w }\n  state v { emit failx2 }\n}\n')
    result = compile_text(text, str(FIXTURES / "t.stp"), "stp")
    assert [d.code for d in result.diagnostics] == ["W101"]
