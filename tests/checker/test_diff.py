"""``stp diff``: identical versions give no change; a changed precondition gives
changes whose witnesses show was/now by the reference evaluator."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from stp.checker.diff import _playbook, diff_resolved, selected
from stp.cli import main
from stp.lang.loader import compile_file

from .conftest import ROOT


def _copy(tmp: Path, name: str) -> Path:
    d = tmp / name
    (d / "paper").mkdir(parents=True)
    for f in ("section5.stp", "table2.tu", "zone2.tu"):
        shutil.copy(ROOT / "playbooks" / "paper" / f, d / "paper" / f)
    shutil.copy(ROOT / "playbooks" / "msl_default.stp", d / "msl_default.stp")
    return d / "paper" / "section5.stp"


def test_identical_versions(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    a, b = _copy(tmp_path, "a"), _copy(tmp_path, "b")
    assert main(["diff", str(a), str(b), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["changes"] == []


def test_changed_precondition(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    a, b = _copy(tmp_path, "a"), _copy(tmp_path, "b")
    z2 = b.parent / "zone2.tu"
    z2.write_text(z2.read_text().replace("ourBall && ballZone2 && 4",
                                         "ourBall && (ballZone2 || ballZone1) && 3"))
    assert main(["diff", str(a), str(b), "--format", "json"]) == 1
    changes = json.loads(capsys.readouterr().out)["changes"]
    assert changes and all({"was", "now", "region", "witness"} <= set(c) for c in changes)
    old, new = compile_file(a).resolved, compile_file(b).resolved
    found, _more = diff_resolved(old, new)
    for c in found:
        ctx = c.witness.context()
        assert selected(old, _playbook(old), ctx) == c.was
        assert selected(new, _playbook(new), ctx) == c.now
        assert c.was != c.now
    assert any(c.now == "AttackFromZone2" and c.was.startswith("default") for c in found)
