"""Dialect detection: by extension, else by content."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from stp.lang.frontends.dialects import detect, is_playbook_file, sniff
from stp.lang.loader import compile_file

ROOT = Path(__file__).parents[2]


@pytest.mark.parametrize(("name", "dialect"), [("a.stp", "stp"), ("a.TU", "tu"), ("a.cmd", "cmd"),
                                               ("a.ply", "cmd02"), ("a.plb", "cmd02")])
def test_by_extension(name: str, dialect: str) -> None:
    assert detect(name, "play X { }") == dialect


@pytest.mark.parametrize(("source", "dialect"), [
    ("playbooks/paper/table1.cmd", "cmd"),
    ("playbooks/paper/table2.tu", "tu"),
    ("playbooks/cmd02/naive_offense.ply", "cmd02"),
    ("playbooks/msl_default.stp", "stp"),
])
def test_by_content(source: str, dialect: str, tmp_path: Path) -> None:
    path = ROOT / source
    if not path.exists():
        pytest.skip(f"{source} not shipped yet")
    text = path.read_text(encoding="utf-8")
    assert detect("notes.txt", text) == dialect, sniff(text)
    # and the whole compilation follows the detected dialect
    copy = tmp_path / "copy.txt"
    copy.write_text(text, encoding="utf-8")
    if dialect == "stp":
        for sibling in path.parent.glob("*.stp"):
            shutil.copy(sibling, tmp_path / sibling.name)
    result = compile_file(copy)
    assert result.dialect == dialect and result.ok, result.render_diagnostics()


def test_playbook_by_content(tmp_path: Path) -> None:
    folder = ROOT / "playbooks" / "cmd02"
    if not (folder / "main.plb").exists():
        pytest.skip("cmd02 playbook not shipped yet")
    text = (folder / "main.plb").read_text(encoding="utf-8")
    assert is_playbook_file("main.txt", text)
    assert not is_playbook_file("x.ply", text)
    assert not is_playbook_file("x.txt", (folder / "naive_offense.ply").read_text(encoding="utf-8"))


def test_unknown_content_falls_back_to_native() -> None:
    assert detect("x.txt", "") == "stp"
    assert detect("x.txt", "\x00\x01 garbage") == "stp"
