"""Locations: a finding inside a shipped vocabulary points at the user's line that
brings it in, in every format, with the vocabulary's place as a related location;
a predicate reached by name carries the span of its use, so conjunct-level findings
point into the play."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stp.checker.findings import make
from stp.checker.locate import in_prelude, to_user_lines, user_span
from stp.cli import main
from stp.diagnostics import Span
from stp.lang.loader import compile_file

from .conftest import FIXTURES, ROOT

FIX = str(FIXTURES / "prelude_dead.stp")


def _lint(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    main(["lint", *args, "--fail-level", "note"])
    return capsys.readouterr().out


def _dead(doc: dict) -> dict:  # type: ignore[type-arg]
    return next(d for d in doc["diagnostics"] if d["check"] == "dead-transition")


def test_json_points_at_the_tactic_call(capsys: pytest.CaptureFixture[str]) -> None:
    d = _dead(json.loads(_lint(capsys, FIX, "--format", "json")))
    assert d["file"].endswith("prelude_dead.stp") and (d["line"], d["column"]) == (9, 27)
    first = d["related"][0]
    assert first["file"] == "stp-prelude:cmd02.stp"
    text = (ROOT / "stp/lang/prelude/cmd02.stp").read_text().splitlines()[first["line"] - 1]
    assert "when game == running -> done" in text
    assert "shipped vocabulary" in first["message"]


def test_sarif_github_and_text(capsys: pytest.CaptureFixture[str]) -> None:
    sarif = json.loads(_lint(capsys, FIX, "--format", "sarif"))
    res = next(r for r in sarif["runs"][0]["results"] if r["ruleId"] == "C201")
    loc = res["locations"][0]["physicalLocation"]
    assert loc["artifactLocation"]["uri"].endswith("prelude_dead.stp")
    assert loc["region"]["startLine"] == 9
    rel = res["relatedLocations"][0]["physicalLocation"]
    assert rel["artifactLocation"]["uri"] == "stp-prelude:cmd02.stp"
    gh = _lint(capsys, FIX, "--format", "github")
    line = next(ln for ln in gh.splitlines() if "C201" in ln)
    assert "prelude_dead.stp,line=9,col=27" in line and "stp-prelude" not in line
    text = _lint(capsys, FIX)
    block = text[text.index("warning[C201]"):]
    assert "prelude_dead.stp:9:27" in block.splitlines()[1]
    assert "in the shipped vocabulary `cmd02.stp` at stp-prelude:cmd02.stp:274" in block


def test_no_lint_finding_lies_in_a_vocabulary(capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(_lint(capsys, str(ROOT / "playbooks"), FIX, "--format", "json"))
    assert all(not (d["file"] or "").startswith("stp-prelude:") for d in doc["diagnostics"])


def _prelude_span(name: str, needle: str) -> Span:
    lines = (ROOT / "stp/lang/prelude" / name).read_text().splitlines()
    n = next(i for i, ln in enumerate(lines, 1) if needle in ln)
    return Span(f"stp-prelude:{name}", n, 1, n, 2)


def test_import_line_through_other_vocabularies(tmp_path: Path) -> None:
    # native_demo imports "tu", which brings in msl_base (through msl)
    cr = compile_file(ROOT / "playbooks/native_demo.stp")
    sp = _prelude_span("msl_base.stp", "skill mark")
    f = make("solver-unknown", sp, "x")
    where = user_span(sp, f, cr.modules, cr.resolved)
    assert where is not None and where.file.endswith("native_demo.stp") and where.line == 11
    moved = to_user_lines([f], cr.modules, cr.resolved)[0]
    assert moved.diagnostic.span == where
    assert moved.diagnostic.related[0].span == sp
    assert moved.fingerprint == f.fingerprint  # fingerprints never depend on places


def test_legacy_dialect_points_at_the_play() -> None:
    # a .tu file has no import line: its vocabulary comes with the dialect
    cr = compile_file(ROOT / "playbooks/paper/table2.tu")
    sp = _prelude_span("msl_tactics.stp", "tactic AttackerAssist")
    f = make("solver-unknown", sp, "x", plays=("AttackWithThree",))
    where = user_span(sp, f, cr.modules, cr.resolved)
    # the role whose role type runs the tactic, else the play
    assert where is not None and where.file.endswith("table2.tu") and not in_prelude(where)
    f2 = make("solver-unknown", sp, "x")
    where2 = user_span(sp, f2, cr.modules, cr.resolved)
    assert where2 is not None and (where2.file, where2.line) == (cr.modules[-1].path, 1)


def test_conjuncts_reached_by_name_point_into_the_play(capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(_lint(capsys, str(FIXTURES / "unsat_precondition.stp"), "--format", "json"))
    d = next(d for d in doc["diagnostics"] if d["check"] == "unsat-precondition")
    src = (FIXTURES / "unsat_precondition.stp").read_text().splitlines()
    got = {src[r["line"] - 1][r["column"] - 1:].split()[0] for r in d["related"]}
    assert got == {"ourBall", "theirBall"}
    doc = json.loads(_lint(capsys, str(FIXTURES / "invariant_not_implied.stp"), "--format",
                           "json"))
    d = next(d for d in doc["diagnostics"] if d["check"] == "invariant-not-implied")
    src = (FIXTURES / "invariant_not_implied.stp").read_text().splitlines()
    rel = [r for r in d["related"] if "failing invariant conjunct" in r["message"]]
    assert rel and all(src[r["line"] - 1][r["column"] - 1:].startswith("ballZone1") for r in rel)


def test_pred_use_span_and_declaration_span() -> None:
    from stp.lang.loader import compile_text

    cr = compile_text('import "tu"\nplay P {\n  pre ourBall\n  inv ourBall\n  robots 1..1\n'
                      '  role 0 k: Goalkeeper\n}\n', "p.stp")
    assert cr.ok, cr.render_diagnostics()
    p = cr.resolved.plays["P"]
    assert (p.precondition.span.file, p.precondition.span.line) == ("p.stp", 3)
    assert (p.invariant.span.line, p.invariant.span.column) == (4, 7)
    decl = cr.resolved.predicates["ourBall"]
    assert in_prelude(decl.span)
    assert decl == p.precondition and hash(decl) == hash(p.precondition)
