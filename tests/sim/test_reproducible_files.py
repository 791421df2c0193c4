"""Issue 7, section 5: the files of one run (recording, PNG, HTML replay) are byte
for byte the same whatever their names and whenever they are written."""

from __future__ import annotations

import gzip
import os
import time
from pathlib import Path

import pytest

from stp.cli import main


def _run(folder: Path, stem: str) -> dict[str, bytes]:
    folder.mkdir()
    old = Path.cwd()
    os.chdir(folder)
    try:
        code = main(["sim", "--seed", "3", "--zone", "2", "--duration", "4", "--quiet",
                     "--record", f"{stem}.rec", "--png", f"{stem}.png", "--html", f"{stem}.html"])
    finally:
        os.chdir(old)
    assert code == 0
    return {ext: (folder / f"{stem}.{ext}").read_bytes() for ext in ("rec", "png", "html")}


def test_one_seed_twice_gives_the_same_bytes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    first = _run(tmp_path / "a", "first")
    # a day later by the clock gzip and matplotlib read, under other names, elsewhere
    later = time.time() + 86_400.0
    monkeypatch.setattr(time, "time", lambda: later)
    second = _run(tmp_path / "b", "second_try")
    for ext in ("rec", "png", "html"):
        assert first[ext] == second[ext], f"the .{ext} files differ"
    rec = first["rec"]
    # gzip header (RFC 1952): magic, method, flags (no FNAME bit), mtime 0
    assert rec[:3] == b"\x1f\x8b\x08" and rec[3] & 0x08 == 0 and rec[4:8] == bytes(4)
    assert b"first" not in rec[:64]
    assert gzip.decompress(rec).startswith(b'{"type":"header"')
    assert b"matplotlib" not in first["png"].lower()  # no version stamp in the metadata
