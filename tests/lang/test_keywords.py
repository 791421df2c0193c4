"""Keywords end at a word boundary in every dialect, long forms get a suggestion
at the word, reserved keywords are not names, and a dangling operator before the
next clause is reported at the operator (issue 11, points 1 and 2)."""

from __future__ import annotations

import pytest

from stp.diagnostics import Diagnostic
from stp.lang.loader import compile_text

_PLAY = 'import "msl"\nplay P {{\n  {clause}\n  role 0 a: Goalkeeper\n}}\n'


def _errors(text: str, dialect: str) -> list[Diagnostic]:
    result = compile_text(text, f"t.{dialect}", dialect)
    return [d for d in result.diagnostics if d.severity.name == "ERROR"]


@pytest.mark.parametrize("clause, word, guess", [
    ("prewe_have_ball", "prewe_have_ball", "pre we_have_ball"),
    ("timeout30", "timeout30", "timeout 30"),
    ("weight2", "weight2", "weight 2"),
    ("invariant we_have_ball", "invariant", "inv"),
    ("invariant", "invariant", "inv"),
    ("precondition we_have_ball", "precondition", "pre"),
])
def test_native_play_clause_keywords(clause: str, word: str, guess: str) -> None:
    (d,) = _errors(_PLAY.format(clause=clause), "stp")
    assert d.code == "E010" and f"found `{word}`" in d.message
    assert (d.span.line, d.span.column) == (3, 3)
    assert any(f"did you mean `{guess}`?" in n for n in d.notes), d.notes


@pytest.mark.parametrize("text, word, guess, col", [
    ("predicate p = true\n", "predicate", "pred", 1),
    ("constraints c: true\n", "constraints", "constraint", 1),
    ("tactic t { states s }\n", "states", "state", 12),
    ("tactic t { initially s state s }\n", "initially", "initial", 12),
])
def test_native_long_forms_at_the_word(text: str, word: str, guess: str, col: int) -> None:
    (d,) = _errors(text, "stp")
    assert f"`{word}`" in d.message and (d.span.line, d.span.column) == (1, col)
    assert any(f"did you mean `{guess}`?" in n for n in d.notes), d.notes


def test_dangling_operator_is_reported_at_the_operator() -> None:
    (d,) = _errors(_PLAY.format(clause="inv ball_pos.x > 1 &&"), "stp")
    assert d.message == "`&&` has no right operand: `role` is a keyword and starts the next clause"
    assert (d.span.line, d.span.column, d.span.end_column) == (3, 22, 24)


def test_keyword_after_clause_keyword() -> None:
    (d,) = _errors(_PLAY.format(clause="pre"), "stp")
    assert d.message == "expected an expression after `pre`, found the keyword `role`"


def test_cmd_keyword_run_into_its_argument() -> None:
    (d,) = _errors("PRECONDoffense && true\nNUMROBOTS 1 1\nROLE 0\n  Goalkeeper\n", "cmd")
    assert (d.span.line, d.span.column) == (1, 1)
    assert any("did you mean `PRECOND offense`?" in n for n in d.notes)
    (d,) = _errors("PRECOND offense\nNUMROBOTS1 1\nROLE 0\n  Goalkeeper\n", "cmd")
    assert any("did you mean `NUMROBOTS 1`?" in n for n in d.notes), d


def test_tu_keywords() -> None:
    (d,) = _errors("A\nPRECONDITION ourBall\nrole[0]\n  Goalkeeper\n  GOAL\n", "tu")
    assert (d.span.line, d.span.column) == (2, 1)
    assert any("did you mean `PRECOND`?" in n for n in d.notes)
    (d,) = _errors("A\nPRECONDourBall\nrole[0]\n  Goalkeeper\n  GOAL\n", "tu")
    assert any("did you mean `PRECOND ourBall`?" in n for n in d.notes), d


def test_cmd02_keywords() -> None:
    (d,) = _errors("PLAY x\nAPPLICABLEoffense\nROLE 1\n  none\n", "cmd02")
    assert (d.span.line, d.span.column) == (2, 1)
    assert any("did you mean `APPLICABLE offense`?" in n for n in d.notes)
    (d,) = _errors("PLAY x\nAPPLICABLE offense\nTIMEOUT15\nROLE 1\n  none\n", "cmd02")
    assert (d.span.line, d.span.column) == (3, 1), d


def test_whole_keywords_still_work_in_every_dialect() -> None:
    assert not _errors(_PLAY.format(clause="pre we_have_ball\n  timeout 30\n  weight 2"), "stp")
    assert not _errors("PRECOND offense\nNUMROBOTS 1 1\nROLE 0\n  Goalkeeper\n", "cmd")
    assert not _errors("A\nPRECOND ourBall\nrole[0]\n  Goalkeeper\n  GOAL\n", "tu")


def test_every_native_keyword_is_reserved_or_soft() -> None:
    """A keyword added to the grammar must be classified (docs/language.md lists both)."""
    from stp.lang.frontends._syntax import get_parser, keyword_words
    from stp.lang.keywords import RESERVED_WORDS, SOFT_KEYWORDS

    p = get_parser("stp")
    words = {w for t in p.terminals for w in keyword_words(p, t.name)}
    assert words - RESERVED_WORDS - SOFT_KEYWORDS == set()
    assert not RESERVED_WORDS & SOFT_KEYWORDS
