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


DOC = (ROOT / "docs" / "checker.md").read_text()


def _doc_example(tmp: Path) -> tuple[Path, Path, str]:
    import re

    sec = DOC[DOC.index("## `stp diff OLD NEW`"):DOC.index("## Speed")]
    old = re.search(r"```stp diff-old\n(.*?)```", sec, re.S)
    change = re.search(r"with `(pre [^`]*)` in the new version", sec)
    out = re.search(r"```text\n\$ stp diff old.stp new.stp --png map.png\n(.*?)```", sec, re.S)
    assert old and change and out
    text = old.group(1)
    a, b = tmp / "old.stp", tmp / "new.stp"
    a.write_text(text)
    b.write_text(text.replace("pre ourBall && ballZone1", change.group(1)))
    assert a.read_text() != b.read_text()
    return a, b, out.group(1)


@pytest.mark.parametrize("hash_seed", ["0", "4242"])
def test_doc_example_output(tmp_path: Path, hash_seed: str) -> None:
    # a fresh process, as a user runs it (z3's shared context carries state between
    # queries of one process), under two hash seeds (the output may not depend on them)
    import os
    import subprocess
    import sys

    a, b, want = _doc_example(tmp_path)
    p = subprocess.run([sys.executable, "-m", "stp", "diff", "old.stp", "new.stp", "--png",
                        "map.png"], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, PYTHONHASHSEED=hash_seed))
    assert p.returncode == 1, p.stderr
    assert p.stdout == want
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "drew 1 change in map.png" in p.stderr


def test_json_matches_schema_and_witnesses_confirmed(capsys: pytest.CaptureFixture[str],
                                                     tmp_path: Path) -> None:
    from stp.checker.diff import confirm_change
    from tests.lang._schema import errors

    schema = json.loads((ROOT / "docs" / "checker.schema.json").read_text())
    a, b, _want = _doc_example(tmp_path)
    assert main(["diff", str(a), str(b), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert errors(doc, schema["$defs"]["diff"], schema) == []
    assert len(doc["changes"]) == 1
    c = doc["changes"][0]
    assert c["region"]["kept"]["possession"] == "ours"
    assert c["witness"]["boundary_only"] is False
    assert main(["diff", str(a), str(a), "--format", "json"]) == 0
    same = json.loads(capsys.readouterr().out)
    assert same == {"changes": [], "more": False}
    assert errors(same, schema["$defs"]["diff"], schema) == []
    old, new = compile_file(a).resolved, compile_file(b).resolved
    found, _more = diff_resolved(old, new)
    for ch in found:
        assert confirm_change(old, new, ch) == []
        # every box's cells show the change with the kept values, by the reference evaluator
        from dataclasses import replace

        from stp.checker.regions import _with_ball

        for x0, x1, y0, y1 in ch.boxes:
            for cx, cy in (((x0 + x1) / 2, (y0 + y1) / 2), (x0 + (x1 - x0) / 20, y0 + (y1 - y0) / 20)):
                w = replace(ch.witness, world=_with_ball(ch.witness.world, cx, cy))
                assert selected(old, _playbook(old), w.context()) == ch.was
                assert selected(new, _playbook(new), w.context()) == ch.now


def test_witnesses_of_the_section5_change_are_confirmed_at_the_margin(tmp_path: Path) -> None:
    from stp.checker.confirm import nudged
    from stp.checker.diff import Change, confirm_change

    a, b = _copy(tmp_path, "a"), _copy(tmp_path, "b")
    z2 = b.parent / "zone2.tu"
    z2.write_text(z2.read_text().replace("ourBall && ballZone2 && 4",
                                         "ourBall && (ballZone2 || ballZone1) && 3"))
    old, new = compile_file(a).resolved, compile_file(b).resolved
    found, _more = diff_resolved(old, new)
    assert found
    for c in found:
        assert confirm_change(old, new, c) == []
        if not c.witness.boundary_only:
            for dx, dy in ((0.02, 0), (-0.02, 0), (0, 0.02), (0, -0.02)):
                moved = Change(c.was, c.now, c.boxes, nudged(c.witness, dx, dy))
                assert confirm_change(old, new, moved) == [], (dx, dy)


def test_png_into_a_folder_and_bad_target(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    a, b, _want = _doc_example(tmp_path)
    assert main(["diff", str(a), str(b), "--png", str(tmp_path / "pics")]) == 1
    assert (tmp_path / "pics" / "diff.png").is_file()
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    assert main(["diff", str(a), str(b), "--png", str(blocker / "x")]) == 2
    assert "cannot write the picture" in capsys.readouterr().err
    assert main(["diff", str(a), str(b), "--timeout-ms", "0"]) == 2
