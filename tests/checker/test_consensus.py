"""consensus-fragility and chattering: fixtures' structured fields, witness pairs
that both evaluators confirm (and that a forged pair fails), settings, the JSON
and SARIF forms of a pair, and the text snapshots."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest

from stp.checker import check_resolved
from stp.checker.config import ConfigError, load_config
from stp.checker.confirm import confirm
from stp.checker.consensus import MAX_PAIRS
from stp.checker.report import render_json, render_sarif
from stp.checker.views import ConsensusSettings
from stp.diagnostics import Severity
from stp.lang.loader import compile_file
from tests.lang._schema import errors

from .conftest import FIXTURES, ROOT, checked

SNAPSHOTS = Path(__file__).resolve().parent / "snapshots"
SCHEMA = json.loads((ROOT / "docs" / "checker.schema.json").read_text())
NEW = ("consensus-fragility", "chattering")


def _of(path: str, check: str) -> list:
    return [f for f in checked(path)[1].findings if f.check == check]


def test_fragility_pairs_and_shares() -> None:
    fs = {tuple(f.data["pair"]): f for f in _of(str(FIXTURES / "consensus_fragility.stp"),
                                                "consensus-fragility")}
    # the halfway line: a thin strip, a note
    strip = fs[("Press", "Attack")]
    assert strip.severity == Severity.NOTE
    assert 0 < strip.data["share"] < 0.05 and strip.data["share_method"].startswith("bounded")
    # an opponent near the halfway line, wherever our ball is in our half: a warning
    wide = fs[("Build", "Press")]
    assert wide.severity == Severity.WARNING and wide.data["share"] > 0.1
    assert wide.data["when"] == "selecting" and wide.plays == ("Build", "Press")
    # the strip is at least as wide as the views may differ: 2 x 2 x 0.03 + 0.1 m
    assert strip.pair is not None
    w1, w2 = strip.pair
    assert abs(w1.world.ball.pos[1] - w2.world.ball.pos[1]) <= 0.22 + 1e-9
    assert w1.world.possession == w2.world.possession


def test_fragility_share_is_an_upper_bound_of_the_strip() -> None:
    # y = 0 splits Press and Attack: the true ball within 0.16 m (k e + travel) of the
    # line on one side and 0.06 m on the other, across 14 m: 14 x 0.22 = 3.08 m^2
    f = next(f for f in _of(str(FIXTURES / "consensus_fragility.stp"), "consensus-fragility")
             if f.data["pair"] == ["Press", "Attack"])
    assert f.data["share"] >= Fraction(308, 100) / 308 - 1e-9


def test_chattering_margin() -> None:
    [f] = _of(str(FIXTURES / "chattering.stp"), "chattering")
    assert f.plays == ("Zone1Press",)
    assert f.data["needed_se"] == 4.0 and f.data["separation_se"] < 0.05
    assert f.data["margin"]["ball_pos"] == pytest.approx(0.12, abs=0.002)
    assert "hysteresis margin" in f.diagnostic.message


def test_keep_rule_pairs() -> None:
    fs = _of(str(FIXTURES / "chattering.stp"), "consensus-fragility")
    running = [f for f in fs if f.data["running"] == "Zone1Kept"]
    assert running and running[0].data["when"] == "running Zone1Kept"


def test_forged_pair_fails_confirmation() -> None:
    cr, res = checked(str(FIXTURES / "consensus_fragility.stp"))
    f = next(f for f in res.findings if f.check == "consensus-fragility"
             and f.data["pair"] == ["Press", "Attack"])
    assert confirm(cr.resolved, f, nudge_m=0.02) == []
    assert f.pair is not None
    w1, w2 = f.pair
    same = replace(f, pair=(w1, w1))  # both robots see the same: they agree
    assert confirm(cr.resolved, same)
    far = replace(w2, world=replace(w2.world, ball=replace(w2.world.ball, pos=(0.0, 5.0))))
    assert any("not one moment" in p for p in confirm(cr.resolved, replace(f, pair=(w1, far))))
    other = replace(w2, world=replace(w2.world, possession=type(w2.world.possession)("theirs")))
    assert any("shared" in p for p in confirm(cr.resolved, replace(f, pair=(w1, other))))


def test_weighted_playbook_pairs_confirm() -> None:
    cr, res = checked("playbooks/native_demo.stp")
    fs = [f for f in res.findings if f.check == "consensus-fragility" and "pair" in f.data]
    assert fs and all(f.data["selection"] == "weights" for f in fs)
    for f in fs:
        assert confirm(cr.resolved, f) == [], f.diagnostic.message


def test_settings_change_the_findings() -> None:
    cr = compile_file(FIXTURES / "chattering.stp")
    # with a tenth of the noise and no skew, the 0.5 m keep margin still holds, and
    # Zone1Press still chatters (its margin is zero)
    quiet = ConsensusSettings(k=Fraction(1, 5), clock_skew_s=Fraction(0))
    res = check_resolved(cr.resolved, consensus=quiet)
    chat = [f for f in res.findings if f.check == "chattering"]
    assert [f.plays for f in chat] == [("Zone1Press",)]
    assert chat[0].data["margin"]["ball_pos"] == pytest.approx(0.012, abs=0.001)
    frag = [f for f in res.findings if f.check == "consensus-fragility"]
    assert all(f.data["settings"]["k"] == 0.2 for f in frag)
    assert max(f.data["share"] for f in frag) < 0.01


def test_config_table(tmp_path: Path) -> None:
    p = tmp_path / "stp.toml"
    p.write_text("[consensus]\nk = 3\nclock-skew-s = 0.02\nwarn-share = 0.2\n")
    c = load_config(str(p))
    assert c.consensus.k == 3 and c.consensus.clock_skew_s == Fraction(1, 50)
    assert c.consensus.ball_travel_m == Fraction(1, 5) and c.consensus.warn_share == Fraction(1, 5)
    for bad, what in (("k = 0", "k must be positive"), ("k = -1", "non-negative"),
                      ("warn-share = 2", "between 0 and 1"), ("speed = 1", "unknown key"),
                      ('k = "2"', "non-negative number")):
        p.write_text(f"[consensus]\n{bad}\n")
        with pytest.raises(ConfigError, match=what) as exc:
            load_config(str(p))
        assert str(p) in str(exc.value)


def test_lint_config_reaches_the_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                        ) -> None:
    from stp.cli import main

    cfg = tmp_path / "stp.toml"
    cfg.write_text("[consensus]\nwarn-share = 0.6\n")
    rc = main(["lint", str(FIXTURES / "consensus_fragility.stp"), "--format", "json",
               "--config", str(cfg), "--fail-level", "warning"])
    doc = json.loads(capsys.readouterr().out)
    frag = [d for d in doc["diagnostics"] if d["check"] == "consensus-fragility"]
    assert frag and all(d["severity"] == "note" for d in frag) and rc == 0


def test_pair_in_json_and_sarif() -> None:
    cr, res = checked(str(FIXTURES / "chattering.stp"))
    doc = json.loads(render_json(res.findings, {"files": [], "shares": {}, "solver_queries": 0}))
    assert errors(doc, SCHEMA, SCHEMA) == []
    pairs = [d for d in doc["diagnostics"] if d["witness_pair"] is not None]
    assert {d["check"] for d in pairs} == set(NEW)
    assert all(len(d["witness_pair"]) == 2 for d in pairs)
    assert all(d["witness_pair"] is None for d in doc["diagnostics"] if d["check"] not in NEW)
    sarif = json.loads(render_sarif(res.findings))
    results = [r for r in sarif["runs"][0]["results"] if r["ruleId"] in ("C401", "C402")]
    assert results and all(len(r["properties"]["witnessPair"]) == 2 for r in results)


def test_pair_cap_is_reported() -> None:
    assert MAX_PAIRS >= 16


@pytest.mark.parametrize("name", ["consensus_fragility", "chattering"])
def test_text_snapshot(name: str, tmp_path: Path) -> None:
    # in a process of its own, as `stp lint` runs (z3's choice of model depends on the
    # terms a process has built before; docs/checker.md, "Determinism")
    cfg = tmp_path / "stp.toml"
    cfg.write_text('select = ["consensus-fragility", "chattering"]\n')
    out = subprocess.run([sys.executable, "-m", "stp.cli", "lint",
                          f"tests/checker/fixtures/{name}.stp", "--config", str(cfg)],
                         cwd=ROOT, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    snap = SNAPSHOTS / f"{name}.txt"
    if os.environ.get("STP_UPDATE_SNAPSHOTS"):
        snap.parent.mkdir(exist_ok=True)
        snap.write_text(out.stdout)
    assert out.stdout == snap.read_text()


def test_boundary_only_pairs_are_marked() -> None:
    # one standard error of a hundredth and no skew: the two views differ by 1.2 mm,
    # less than twice the 5 cm margin, so no pair lies clear of the boundary
    cr = compile_file(FIXTURES / "consensus_fragility.stp")
    tiny = ConsensusSettings(k=Fraction(1, 100), clock_skew_s=Fraction(0))
    res = check_resolved(cr.resolved, consensus=tiny)
    fs = [f for f in res.findings if f.check == "consensus-fragility" and "pair" in f.data]
    assert fs
    for f in fs:
        assert f.data["boundary_only"] and f.pair is not None and f.pair[0].boundary_only
        assert "(on a boundary)" in f.diagnostic.notes[0]
        assert confirm(cr.resolved, f, nudge_m=0.02) == [], f.diagnostic.message
