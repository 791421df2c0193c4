"""rustc-style rendering: unit cases, and snapshot files for a few fixtures
(regenerate with ``STP_UPDATE_SNAPSHOTS=1 pytest tests/lang/test_render.py``)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang.loader import compile_file
from stp.lang.render import render, render_all, summary_line

HERE = Path(__file__).parent
SNAPSHOTS = HERE / "snapshots"
SNAPSHOT_FIXTURES = ["E101_unknown_name", "E102_point_for_zone", "E107_duplicate_role",
                     "E112_unknown_transition_target", "W102_bare_int_read_as_count",
                     "E001_not_utf8"]


def test_header_location_caret_and_notes() -> None:
    d = Diagnostic("E101", Severity.ERROR, Span("a.stp", 2, 5, 2, 11), "unknown name `ourbal`",
                   notes=("help: did you mean `ourBall`?", "plain note"))
    text = render(d, {"a.stp": "play P {\n  pre ourbal\n}\n"})
    assert text.splitlines() == [
        "error[E101]: unknown name `ourbal`",
        " --> a.stp:2:5",
        "  |",
        "2 |   pre ourbal",
        "  |     ^^^^^^",
        "  = help: did you mean `ourBall`?",
        "  = note: plain note",
    ]


def test_tabs_are_expanded_consistently() -> None:
    d = Diagnostic("E030", Severity.ERROR, Span("x.plb", 1, 4, 1, 9), "no play")
    lines = render(d, {"x.plb": "2\t\tshoot\n"}).splitlines()
    assert lines[3] == "1 | 2        shoot"
    assert lines[4].index("^") == lines[3].index("shoot")


def test_without_source_or_span() -> None:
    d = Diagnostic("W101", Severity.WARNING, Span("gone.stp", 9, 1, 9, 2), "w",
                   related=(Related(Span("b.stp", 1, 1, 1, 2), "first declared here"),))
    assert render(d).splitlines() == ["warning[W101]: w", " --> gone.stp:9:1",
                                      "  = note: first declared here at b.stp:1:1"]
    assert render(Diagnostic("E002", Severity.ERROR, None, "x")) == "error[E002]: x"


def test_multiline_span_and_long_line() -> None:
    d = Diagnostic("E110", Severity.ERROR, Span("p.stp", 1, 1, 5, 2), "m")
    assert render(d, {"p.stp": "play P {\n}\n"}).splitlines()[4] == "  | ^^^^^^^^"
    long = "x" * 1000 + "BAD" + "y" * 1000
    d = Diagnostic("E011", Severity.ERROR, Span("l.stp", 1, 1001, 1, 1004), "m")
    lines = render(d, {"l.stp": long}).splitlines()
    assert len(lines[3]) < 300
    assert lines[3][lines[4].index("^"):][:3] == "BAD"


def test_summary() -> None:
    e = Diagnostic("E1", Severity.ERROR, None, "x")
    w = Diagnostic("W1", Severity.WARNING, None, "y")
    assert summary_line([e, e, w]) == "2 errors, 1 warning"
    assert render_all([]) == ""
    assert render_all([w]).endswith("\n\n1 warning\n")


@pytest.mark.parametrize("name", SNAPSHOT_FIXTURES)
def test_snapshot(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(HERE)
    result = compile_file(f"fixtures/errors/{name}.stp", use_cache=False)
    text = result.render_diagnostics()
    snap = SNAPSHOTS / f"{name}.txt"
    if os.environ.get("STP_UPDATE_SNAPSHOTS") == "1" or not snap.exists():
        snap.write_text(text, encoding="utf-8")
    assert text == snap.read_text(encoding="utf-8")
