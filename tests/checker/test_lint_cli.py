"""``stp lint``: formats, exit codes, determinism, baseline, suppressions, config."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stp.cli import main
from stp.lang.loader import compile_file
from tests.lang._schema import errors

from .conftest import FIXTURES, ROOT

SCHEMA = json.loads((ROOT / "docs" / "checker.schema.json").read_text())


def _lint(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    rc = main(["lint", *args])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_shipped_playbooks_lint_clean(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _lint(capsys, str(ROOT / "playbooks"), "--format", "json")
    assert rc == 0
    doc = json.loads(out)
    assert errors(doc, SCHEMA, SCHEMA) == []
    assert doc["summary"]["severities"]["error"] == 0
    assert any(f.endswith("playbooks/msl11_match.stp") for f in doc["summary"]["files"])


def test_the_11_a_side_playbook_has_nothing_above_note(capsys: pytest.CaptureFixture[str]) -> None:
    # playbooks/msl11_match.stp (eleven robots a side, docs/runtime.md "Speed"):
    # it compiles, and the checker finds no error and no warning in it
    rc, out, _ = _lint(capsys, str(ROOT / "playbooks/msl11_match.stp"), "--format", "json",
                       "--fail-level", "warning")
    doc = json.loads(out)
    assert rc == 0, [d["message"] for d in doc["diagnostics"] if d["severity"] != "note"]
    assert doc["summary"]["severities"]["error"] == doc["summary"]["severities"]["warning"] == 0
    cr = compile_file(ROOT / "playbooks/msl11_match.stp")
    assert cr.ok and cr.resolved.team.own == 11
    pb = cr.resolved.playbook("msl11_match")
    assert len(pb.plays) == 7 and pb.default_play == "Shape11"
    for name in [n for n, _ in pb.plays] + ["Shape11"]:
        play = cr.resolved.plays[name]
        assert len(play.roles) == 11 and play.roles[0].pinned_robot == 1, name


def test_table2_nothing_above_note(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _lint(capsys, str(ROOT / "playbooks/paper/table2.tu"), "--format", "json",
                       "--fail-level", "warning")
    doc = json.loads(out)
    above = [d for d in doc["diagnostics"] if d["severity"] != "note" and d["code"].startswith("C")]
    assert above == [] and rc in (0, 1)


def test_exit_1_on_errors_and_fail_level(capsys: pytest.CaptureFixture[str]) -> None:
    assert _lint(capsys, str(FIXTURES / "unsat_precondition.stp"))[0] == 1
    assert _lint(capsys, str(FIXTURES / "unreachable_done.stp"))[0] == 0
    assert _lint(capsys, str(FIXTURES / "unreachable_done.stp"), "--fail-level", "warning")[0] == 1


def test_exit_2_on_usage_and_config(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as e:
        main(["lint", "--format", "xml", "x.stp"])
    assert e.value.code == 2
    bad = tmp_path / "stp.toml"
    bad.write_text('ignore = ["no-such-check"]\n')
    rc, _out, err = _lint(capsys, "--config", str(bad), str(FIXTURES / "unsat_precondition.stp"))
    assert rc == 2 and "unknown check `no-such-check`" in err


def test_exit_3_on_solver_unknown(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    from stp.checker import solver

    real = solver.Solver.check

    def unknown(self: solver.Solver, *conds: object) -> object:
        raise solver.SolverUnknown("timeout")

    monkeypatch.setattr(solver.Solver, "check", unknown)
    rc, out, _ = _lint(capsys, str(FIXTURES / "unsat_precondition.stp"), "--format", "json")
    monkeypatch.setattr(solver.Solver, "check", real)
    assert rc == 3
    assert any(d["check"] == "solver-unknown" for d in json.loads(out)["diagnostics"])


def test_two_runs_byte_identical() -> None:
    # separate processes, as CI runs them (within one process z3's term ids, and so
    # its choices of model, depend on what the process built before)
    import subprocess
    import sys

    path = str(ROOT / "playbooks/native_demo.stp")
    for fmt in ("json", "sarif"):
        runs = [subprocess.run([sys.executable, "-m", "stp.cli", "lint", path, "--format", fmt],
                               capture_output=True, text=True, check=False, cwd=ROOT).stdout
                for _ in range(2)]
        assert runs[0] == runs[1] and runs[0]


def test_sarif_shape(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _lint(capsys, str(FIXTURES / "overlap_shadowed.stp"), "--format", "sarif")
    doc = json.loads(out)
    assert doc["version"] == "2.1.0"
    run = doc["runs"][0]
    rules = {r["id"]: r for r in run["tool"]["driver"]["rules"]}
    for res in run["results"]:
        rule = rules[res["ruleId"]]
        assert rule["shortDescription"]["text"] and rule["fullDescription"]["text"]
        assert rule["help"]["text"]
        assert run["tool"]["driver"]["rules"][res["ruleIndex"]]["id"] == res["ruleId"]
        assert res["level"] in ("error", "warning", "note")
        assert len(res["partialFingerprints"]["stpFingerprint/v1"]) == 32
        loc = res["locations"][0]["physicalLocation"]
        assert loc["region"]["startLine"] >= 1 and loc["artifactLocation"]["uri"]
    overlap = next(r for r in run["results"] if r["ruleId"] == "C103")
    assert overlap["relatedLocations"][0]["message"]["text"]


def test_github_annotations(capsys: pytest.CaptureFixture[str]) -> None:
    _rc, out, _ = _lint(capsys, str(ROOT / "playbooks"), "--format", "github")
    lines = out.splitlines()
    for level in ("error", "warning", "notice"):
        assert sum(1 for x in lines if x.startswith(f"::{level} file=")) <= 10
    assert all(x.startswith("::") for x in lines)
    assert "not shown" in lines[-1]


def test_baseline_keeps_only_new(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    old = tmp_path / "base.json"
    _rc, out, _ = _lint(capsys, str(FIXTURES / "overlap_shadowed.stp"), "--format", "json")
    old.write_text(out)
    rc, out2, _ = _lint(capsys, str(FIXTURES / "overlap_shadowed.stp"),
                        str(FIXTURES / "unsat_precondition.stp"), "--format", "json",
                        "--baseline", str(old))
    codes = {d["code"] for d in json.loads(out2)["diagnostics"]}
    assert "C103" not in codes and "C101" in codes and rc == 1


def test_inline_suppression(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    src = (FIXTURES / "unsat_precondition.stp").read_text()
    src = src.replace("play Impossible", "# stp: ignore[unsat-precondition] kept as a test\n"
                                         "# stp: ignore[starved-role] nothing to hide\nplay Impossible")
    f = tmp_path / "sup.stp"
    f.write_text(src)
    rc, out, _ = _lint(capsys, str(f), "--format", "json")
    checks = [d["check"] for d in json.loads(out)["diagnostics"]]
    assert "unsat-precondition" not in checks and rc == 0
    assert "unused-suppression" in checks


def test_config_select_and_severity(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    cfg = tmp_path / "stp.toml"
    cfg.write_text('select = ["unreachable-done"]\n[severity]\nunreachable-done = "error"\n')
    rc, out, _ = _lint(capsys, "--config", str(cfg), str(FIXTURES / "unreachable_done.stp"),
                       "--format", "json")
    diags = json.loads(out)["diagnostics"]
    assert {d["check"] for d in diags} == {"unreachable-done"} and rc == 1
    assert diags[0]["severity"] == "error"


def test_compile_errors_reported_with_their_codes(capsys: pytest.CaptureFixture[str],
                                                  tmp_path: Path) -> None:
    f = tmp_path / "bad.stp"
    f.write_text('import "tu"\npred p = bogus\n')
    rc, out, _ = _lint(capsys, str(f), "--format", "json")
    assert rc == 1 and json.loads(out)["diagnostics"][0]["code"] == "E101"


def test_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _lint(capsys, "no/such/file.stp", "--format", "json")
    assert rc == 1 and json.loads(out)["diagnostics"][0]["code"] == "E002"
