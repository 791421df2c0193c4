"""parse(print(ir)) == ir: for generated IR modules, and for every shipped and
fixture playbook in every dialect (legacy files are printed natively and parsed
back). Also: the shipped native files are in the canonical layout (`stp fmt --check`)."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from stp.diagnostics import Diagnostic, has_errors
from stp.lang import ir
from stp.lang.cli_fmt import format_text
from stp.lang.frontends import native
from stp.lang.ir.printer import print_module
from stp.testing import modules

ROOT = Path(__file__).resolve().parents[2]
SEARCHED = ("playbooks", "tests/fixtures", "tests/lang/fixtures", "stp/lang/prelude")
FRONT_ENDS = {".stp": "stp.lang.frontends.native", ".tu": "stp.lang.frontends.tu", ".cmd": "stp.lang.frontends.cmd",
              ".ply": "stp.lang.frontends.cmd02", ".plb": "stp.lang.frontends.cmd02"}


def _files() -> list[Path]:
    out: list[Path] = []
    for folder in SEARCHED:
        base = ROOT / folder
        if base.is_dir():
            out.extend(p for p in sorted(base.rglob("*")) if p.suffix in FRONT_ENDS and p.is_file())
    return out


FILES = _files()


def _parse_legacy(path: Path, text: str) -> tuple[ir.Module, list[Diagnostic]]:
    front = importlib.import_module(FRONT_ENDS[path.suffix])
    if path.suffix == ".plb":
        def read(name: str) -> str | None:
            ply = path.parent / f"{name}.ply"
            return ply.read_text(encoding="utf-8") if ply.is_file() else None
        return front.parse_playbook(text, str(path), read)
    return front.parse(text, str(path))


def check_roundtrip(m: ir.Module) -> str:
    text = print_module(m)
    again, diags = native.parse(text, "printed.stp")
    assert diags == [], (text, diags)
    assert again == m, text
    assert [i.comments for i in again.items] == [i.comments for i in m.items]
    assert print_module(again) == text  # the printer is a fixed point
    return text


@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
@given(modules())
def test_generated_modules_round_trip(m: ir.Module) -> None:
    check_roundtrip(m)


def test_the_shipped_files_are_found() -> None:
    names = {str(p.relative_to(ROOT)) for p in FILES}
    for must in ("playbooks/paper/table2.tu", "playbooks/paper/table1.cmd", "playbooks/native_demo.stp",
                 "playbooks/tactics.stp", "playbooks/msl_default.stp", "stp/lang/prelude/msl.stp",
                 "stp/lang/prelude/msl18.stp"):
        assert must in names


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_playbook_round_trips(path: Path) -> None:
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        pytest.skip("not UTF-8 (an error fixture)")
    m, diags = _parse_legacy(path, text)
    if has_errors(diags):
        if "fixtures" in path.parts:
            pytest.skip("an error fixture")
        pytest.fail(f"shipped file does not parse: {diags}")
    assert m.items or not text.strip() or path.suffix == ".stp"
    check_roundtrip(m)


# Every shipped native file: the preludes and the playbooks (not the fixtures).
SHIPPED_NATIVE_FILES = sorted({*ROOT.glob("stp/lang/prelude/*.stp"), *ROOT.glob("playbooks/**/*.stp")})


def test_the_shipped_native_files_are_found() -> None:
    names = {str(p.relative_to(ROOT)) for p in SHIPPED_NATIVE_FILES}
    for must in ("stp/lang/prelude/tu.stp", "stp/lang/prelude/cmd.stp", "stp/lang/prelude/cmd02.stp",
                 "stp/lang/prelude/msl.stp", "playbooks/native_demo.stp", "playbooks/paper/section5.stp"):
        assert must in names


@pytest.mark.parametrize("path", SHIPPED_NATIVE_FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_native_files_are_canonical(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    out, diags = format_text(text, str(path))
    assert diags == []
    assert out == text, f"run `stp fmt {path.relative_to(ROOT)}`"
