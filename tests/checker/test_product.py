"""The cross-role checks on the product of the roles' machines (``play-deadlock``,
``waits-for-end``, ``starved-role``): fixtures, text snapshots, every output format,
configuration, suppression and baseline."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from stp.checker import check_resolved
from stp.checker.report import render_text
from stp.cli import main
from stp.diagnostics import Severity
from stp.lang.loader import compile_file

from .conftest import FIXTURES, ROOT, checked

SNAPSHOTS = Path(__file__).resolve().parent / "snapshots"
CROSS = ("play-deadlock", "waits-for-end", "starved-role")


def _lint(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    rc = main(["lint", *args])
    return rc, capsys.readouterr().out


@pytest.mark.parametrize("name", ["play_deadlock", "waits_for_end", "starved_role"])
def test_snapshot(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    cr = compile_file(f"tests/checker/fixtures/{name}.stp")
    fs = [f for f in check_resolved(cr.resolved).findings if f.check in CROSS]
    assert fs
    text = render_text(fs, cr.sources)
    snap = SNAPSHOTS / f"{name}.txt"
    if os.environ.get("STP_UPDATE_SNAPSHOTS") == "1" or not snap.exists():
        snap.write_text(text, encoding="utf-8")
    assert text == snap.read_text(encoding="utf-8")


def test_play_deadlock_trace_and_fields() -> None:
    _cr, res = checked(str(FIXTURES / "play_deadlock.stp"))
    f = next(f for f in res.findings if f.check == "play-deadlock")
    assert f.severity == Severity.ERROR and f.diagnostic.code == "C302"
    assert f.data["team_sizes"] == [2] and f.data["ends_by"] == []
    assert [w["role"] for w in f.data["waiting"]] == ["keeper"]
    assert f.data["waiting"][0]["state"] == "Waiter.wait"
    # the shortest trace: both roles start, the keeper walks into `wait`
    assert [(s["role"], s["state"], s["event"]) for s in f.trace] == [
        ("keeper", "approach", None), ("runner", "warm", None),
        ("keeper", "wait", "on succeeded")]
    # the runner's timed self-loop in `jog` is no way out, and nothing else is reported
    assert not [g for g in res.findings if g.check in ("starved-role", "waits-for-end")]


def test_table2_attacker_assist_waits_for_end() -> None:
    _cr, res = checked("playbooks/paper/table2.tu")
    cross = [f for f in res.findings if f.check in CROSS]
    assert cross and all(f.check == "waits-for-end" and f.severity == Severity.NOTE
                         for f in cross)
    f = next(f for f in cross if f.data["state"] == "AttackerAssist.position")
    assert f.data["ends_by"] == ["its invariant failing"]
    # the AttackerMain passed once and waits for the play to end
    assert f.trace[-1]["role"] == "role1" and f.trace[-1]["state"] == "wait_to_end_play"


def test_waits_for_end_fixture() -> None:
    _cr, res = checked(str(FIXTURES / "waits_for_end.stp"))
    fs = sorted((f.data["role"], f.check) for f in res.findings if f.check in CROSS)
    assert fs == [("left", "waits-for-end"), ("right", "waits-for-end")]
    left = next(f for f in res.findings if f.check == "waits-for-end" and f.data["role"] == "left")
    # in its trace the pass goes to the other receiver
    assert any("pass -> right" in s["sent"] for s in left.trace)


def test_trace_in_every_format(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(FIXTURES / "play_deadlock.stp")
    _rc, out = _lint(capsys, path, "--format", "json")
    d = next(x for x in json.loads(out)["diagnostics"] if x["check"] == "play-deadlock")
    assert d["trace"][-1] == {"role": "keeper", "tactic": "Waiter", "state": "wait",
                              "event": "on succeeded", "sent": []}
    _rc, out = _lint(capsys, path, "--format", "sarif")
    res = next(r for r in json.loads(out)["runs"][0]["results"] if r["ruleId"] == "C302")
    assert "step 1: keeper to Waiter.wait (on succeeded)" in res["message"]["text"]
    _rc, out = _lint(capsys, path, "--format", "github")
    line = next(x for x in out.splitlines() if "C302" in x)
    assert line.startswith("::error ") and "step 1: keeper to Waiter.wait" in line
    rc, out = _lint(capsys, path)
    assert rc == 1 and "step 1: keeper to Waiter.wait (on succeeded)" in out


def test_config_suppression_baseline(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = str(FIXTURES / "play_deadlock.stp")
    cfg = tmp_path / "stp.toml"
    cfg.write_text('ignore = ["play-deadlock"]\n')
    rc, out = _lint(capsys, "--config", str(cfg), path, "--format", "json")
    assert "play-deadlock" not in {d["check"] for d in json.loads(out)["diagnostics"]} and rc == 0
    cfg.write_text('select = ["waits-for-end"]\n[severity]\nwaits-for-end = "error"\n')
    rc, out = _lint(capsys, "--config", str(cfg), str(FIXTURES / "waits_for_end.stp"),
                    "--format", "json")
    diags = json.loads(out)["diagnostics"]
    assert {d["check"] for d in diags} == {"waits-for-end"} and rc == 1
    assert {d["severity"] for d in diags} == {"error"}
    src = (FIXTURES / "play_deadlock.stp").read_text().replace(
        "play Stalemate", "# stp: ignore[play-deadlock] the keeper is meant to wait\nplay Stalemate")
    f = tmp_path / "sup.stp"
    f.write_text(src)
    rc, out = _lint(capsys, str(f), "--format", "json")
    assert "play-deadlock" not in {d["check"] for d in json.loads(out)["diagnostics"]} and rc == 0
    base = tmp_path / "base.json"
    _rc, out = _lint(capsys, path, "--format", "json")
    base.write_text(out)
    rc, out = _lint(capsys, path, str(FIXTURES / "waits_for_end.stp"), "--format", "json",
                    "--baseline", str(base))
    checks = {d["check"] for d in json.loads(out)["diagnostics"]}
    assert "play-deadlock" not in checks and "waits-for-end" in checks and rc == 0
