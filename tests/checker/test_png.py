"""``stp lint --png DIR``: one picture per finding with a witness or region, named
from the check, the plays and the fingerprint, byte-identical from run to run (also
in another process), and the regions drawn are where the finding holds."""

from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from stp.checker.confirm import _holds, claims
from stp.checker.draw import field_of, finding_boxes, png_name
from stp.cli import main

from .conftest import FIXTURES, ROOT, checked

CASES = [str(FIXTURES / "overlap_shadowed.stp"), str(FIXTURES / "coverage_gap.stp"),
         str(FIXTURES / "invariant_not_implied.stp")]


def _size(p: Path) -> tuple[int, int]:
    data = p.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    return w, h


def test_one_png_per_finding_with_a_witness_or_region(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "png"
    main(["lint", *CASES, "--png", str(out), "--fail-level", "note"])
    err = capsys.readouterr().err
    want = set()
    for path in CASES:
        cr, res = checked(path)
        fld = field_of(cr.vocabulary)
        for f in res.findings:
            if f.witness is not None or finding_boxes(cr.resolved, f, fld):
                want.add(png_name(f))
    got = {p.name for p in out.iterdir()}
    assert got == want and want
    assert f"{len(want)} pictures in" in err
    for p in out.iterdir():
        assert _size(p) == (1200, 800)
    assert any(n.startswith("precondition-overlap-Zone1Attack+AnyAttack-") for n in got)
    assert any(n.startswith("coverage-gap-") for n in got)
    assert any(n.startswith("invariant-not-implied-") for n in got)


def test_names_do_not_depend_on_lines(tmp_path: Path) -> None:
    src = (FIXTURES / "overlap_shadowed.stp").read_text()
    moved = tmp_path / "moved.stp"
    moved.write_text("# a comment\n\n\n" + src)
    a = {png_name(f) for f in checked(str(FIXTURES / "overlap_shadowed.stp"))[1].findings}
    b = {png_name(f) for f in checked(str(moved))[1].findings}
    assert a == b


def test_byte_identical_across_runs_and_processes(tmp_path: Path) -> None:
    # two fresh processes with different hash seeds (in one process, z3's shared
    # context remembers earlier queries, and witnesses may differ after other work)
    one, two = tmp_path / "one", tmp_path / "two"
    for out, seed in ((one, "1"), (two, "12345")):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        subprocess.run([sys.executable, "-m", "stp", "lint", CASES[0], "--png", str(out)],
                       cwd=ROOT, env=env, capture_output=True, check=False, timeout=300)
    names = sorted(p.name for p in one.iterdir())
    assert names == sorted(p.name for p in two.iterdir()) and names
    for n in names:
        assert (one / n).read_bytes() == (two / n).read_bytes(), n


def test_overlap_region_is_where_both_apply() -> None:
    cr, res = checked(str(FIXTURES / "overlap_shadowed.stp"))
    f = next(f for f in res.findings if f.check == "precondition-overlap")
    boxes = finding_boxes(cr.resolved, f, field_of(cr.vocabulary))
    assert boxes
    from dataclasses import replace

    from stp.checker.regions import _with_ball

    assert f.witness is not None
    for (x0, x1, y0, y1), label in boxes:
        assert label == "both apply"
        for cx, cy in (((x0 + x1) / 2, (y0 + y1) / 2), (x0 + (x1 - x0) / 10, y1 - (y1 - y0) / 10)):
            w = replace(f.witness, world=_with_ball(f.witness.world, cx, cy))
            for stmt, want in claims(cr.resolved, f):
                assert _holds(cr.resolved, f, w, stmt, True) == want, (stmt, cx, cy)
    # ballZone1 is Zone1Attack's: the overlap lies inside it (y <= -3 m), not on the whole field
    assert max(b[0][3] for b in boxes) <= -3


def test_gap_boxes_are_the_findings() -> None:
    cr, res = checked(str(FIXTURES / "coverage_gap.stp"))
    f = next(f for f in res.findings if f.check == "coverage-gap")
    boxes = finding_boxes(cr.resolved, f, field_of(cr.vocabulary))
    assert [[float(v) for v in b] for b, _l in boxes] == [
        [*b["x"], *b["y"]] for b in f.data["region"]["boxes"]]


def test_field_comes_from_the_vocabulary() -> None:
    from stp.lang.loader import compile_text

    cr = compile_text('import "msl18"\n', "x.stp")
    fld = field_of(cr.vocabulary)
    assert (fld["length_m"], fld["width_m"]) == (18.0, 12.0)
    cr = compile_text('import "msl"\n', "x.stp")
    assert field_of(cr.vocabulary)["length_m"] == 22.0


def test_unwritable_dir_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["lint", CASES[0], "--png", str(blocker / "sub")]) == 2
    assert "cannot write pictures" in capsys.readouterr().err
