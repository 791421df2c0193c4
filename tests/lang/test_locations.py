"""Where and how diagnostics are reported (issue 11, point 9): diagnostics in
source order, lone-CR files, NUL bytes, the E124 limit, clause spans."""

from __future__ import annotations

from pathlib import Path

from stp.cli import main
from stp.lang.frontends.native import MAX_NUMBER_DIGITS
from stp.lang.loader import compile_file, compile_text

ROOT = Path(__file__).parents[2]


def test_two_findings_on_one_line_come_in_column_order() -> None:
    r = compile_text('import "msl"\nplay P { inv ball_pos; pre ball_pos; role 0 g: Goalkeeper }\n',
                     "o.stp")
    found = [(d.code, d.span.line, d.span.column) for d in r.diagnostics if d.span]
    assert found == [("E102", 2, 14), ("E102", 2, 28)]


def test_lone_cr_line_endings_give_the_right_line(tmp_path: Path) -> None:
    f = tmp_path / "mac.stp"
    f.write_bytes(b'import "msl"\r# a comment\rpred p = nosuch\r')
    r = compile_file(str(f))
    (d,) = r.diagnostics
    assert (d.code, d.span.line, d.span.column) == ("E101", 3, 10)
    assert "3 | pred p = nosuch" in r.render_diagnostics()


def test_nul_byte_is_named(tmp_path: Path) -> None:
    f = tmp_path / "nul.stp"
    f.write_bytes(b'import "msl"\nconst A = 1\npred p\x00 = true\n')
    (d,) = compile_file(str(f)).diagnostics
    assert d.message.startswith("a NUL byte at 3:7")
    assert (d.span.line, d.span.column) == (3, 7) and not d.notes


def test_e124_message_names_the_limit_and_the_docs_agree() -> None:
    r = compile_text("const A = " + "9" * (MAX_NUMBER_DIGITS + 5) + "\n", "big.stp")
    (d,) = r.diagnostics
    assert d.code == "E124" and f"at most {MAX_NUMBER_DIGITS} digits" in d.message
    for doc in ("docs/language.md", "docs/diagnostics.md"):
        text = (ROOT / doc).read_text(encoding="utf-8")
        assert f"{MAX_NUMBER_DIGITS} digits" in text, doc
        for other in ("300 digits", "306 digits"):
            assert other not in text, (doc, other)


def test_after_minus_one_is_about_the_wait() -> None:
    r = compile_text('import "msl"\ntactic T { state s { do stop(); after -1 -> s } }\n', "a.stp")
    (d,) = [d for d in r.diagnostics if d.code == "E116"]
    assert d.message == "the wait of `after` (in seconds) must not be negative, got -1"
    assert (d.span.line, d.span.column) == (2, 33)


def test_e116_and_e109_point_at_the_clause(capsys: object) -> None:
    r = compile_text('import "msl"\nplay P {\n  robots 2..1\n  timeout -3\n'
                     '  role 0 g: Goalkeeper\n  role 1 h: Goalkeeper\n}\n', "c.stp")
    spans = {d.code: (d.span.line, d.span.column, d.span.end_column) for d in r.diagnostics}
    assert spans == {"E109": (3, 3, 14), "E116": (4, 3, 13)}


def test_e110_in_cmd_points_at_numrobots() -> None:
    r = compile_text("NUMROBOTS 1 3\nROLE 0\n  Goalkeeper\n", "n.cmd", "cmd")
    (d,) = [d for d in r.diagnostics if d.code == "E110"]
    assert (d.span.line, d.span.column) == (1, 1)
    assert main is not None
