"""`stp compile` on the paper's tables and every legacy file: roles, JSON shape,
determinism, and legacy -> `--format stp` -> compile giving the same IR."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.loader import compile_file
from tests.lang.test_robustness import run_cli

ROOT = Path(__file__).parents[2]
PAPER = ROOT / "playbooks" / "paper"
LEGACY = sorted(
    p for base in (ROOT / "playbooks", ROOT / "tests" / "fixtures") if base.exists()
    for p in base.rglob("*") if p.suffix in (".tu", ".cmd", ".ply", ".plb") and p.is_file()
    and "missing" not in p.stem
)

TABLES = [
    ("table1.cmd", "cmd", "table1", 6, ["Goalkeeper", "AttackerMain", "Defender", "AttackerAssist",
                                         "AttackerAssist", "AttackerAssist"]),
    ("table2.tu", "tu", "AttackWithThree", 5, ["Goalkeeper", "AttackerMain", "AttackerAssist",
                                               "AttackerAssist", "Defender"]),
]


def _need(path: Path) -> None:
    if not path.exists():
        pytest.skip(f"{path.name} not shipped yet")


@pytest.mark.parametrize(("file", "dialect", "play", "n_roles", "types"), TABLES)
@pytest.mark.parametrize("flag", [False, True])
def test_paper_tables(file: str, dialect: str, play: str, n_roles: int, types: list[str],
                      flag: bool) -> None:
    path = PAPER / file
    _need(path)
    extra = ["--dialect", dialect] if flag else []
    code, out, err = run_cli(path, *extra)
    assert code == 0, err
    data = json.loads(out)
    assert data["ir_version"] == 3
    assert data["source"]["dialect"] == dialect
    plays = {p["name"]: p for p in data["plays"]}
    assert play in plays
    p = plays[play]
    assert len(p["roles"]) == n_roles
    assert [r["index"] for r in p["roles"]] == list(range(n_roles))
    assert [r["role_type"] or r["tactics"][0]["tactic"] for r in p["roles"]] == types
    for key in ("precondition", "invariant", "min_robots", "max_robots", "timeout", "weight", "done"):
        assert key in p
    assert p["max_robots"] <= n_roles


def test_table2_reads_the_bare_int_as_a_robot_count() -> None:
    _need(PAPER / "table2.tu")
    r = compile_file(PAPER / "table2.tu")
    assert r.ok
    assert any(d.code == "W102" for d in r.diagnostics)
    # a note, not a warning: the verbatim table compiles with no warning
    assert not [d for d in r.diagnostics if d.severity >= Severity.WARNING]
    pre = r.play("AttackWithThree").precondition
    assert isinstance(pre, ir.BoolOp)
    assert not any(isinstance(o, ir.NumLit) for o in pre.operands)
    assert any(isinstance(o, ir.Compare) and o.op == ir.CmpOp.GE for o in pre.operands)


@pytest.mark.parametrize("file", [t[0] for t in TABLES])
def test_output_is_deterministic(file: str) -> None:
    _need(PAPER / file)
    first = run_cli(PAPER / file)
    second = run_cli(PAPER / file, "--no-cache")
    assert first[0] == 0 and first[1] == second[1]


def test_subprocess_compile_table2() -> None:
    _need(PAPER / "table2.tu")
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "compile", str(PAPER / "table2.tu")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["plays"][0]["name"] == "AttackWithThree"


@pytest.mark.parametrize("path", LEGACY, ids=lambda p: str(p.relative_to(ROOT)))
def test_legacy_to_native_gives_the_same_ir(path: Path, tmp_path: Path) -> None:
    legacy = compile_file(path)
    assert legacy.ok, legacy.render_diagnostics()
    code, native_text, err = run_cli(path, "--format", "stp")
    assert code == 0, err
    native_path = tmp_path / (path.stem + ".stp")
    native_path.write_text(native_text, encoding="utf-8")
    native = compile_file(native_path)
    assert native.ok, native.render_diagnostics()
    assert native.root == legacy.root  # as parsed, before lowering
    assert native.modules[-1] == legacy.modules[-1]
    assert native.plays == legacy.plays
    assert native.playbooks == legacy.playbooks


def test_output_file_option(tmp_path: Path) -> None:
    _need(PAPER / "table1.cmd")
    out = tmp_path / "t1.json"
    code, stdout, err = run_cli(PAPER / "table1.cmd", "-o", str(out))
    assert code == 0 and stdout == ""
    assert json.loads(out.read_text())["plays"][0]["name"] == "table1"


def test_public_api_resolves() -> None:
    import stp.lang as lang

    for name in lang.__all__:
        assert getattr(lang, name) is not None, name
    with pytest.raises(AttributeError):
        _ = lang.no_such_name  # type: ignore[attr-defined]


def test_compiling_imports_nothing_heavy() -> None:
    _need(PAPER / "table2.tu")
    code = (
        "import sys, io, contextlib\n"
        "from stp.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    rc = main(['compile', {str(PAPER / 'table2.tu')!r}])\n"
        "heavy = sorted(m for m in ('numpy', 'z3', 'scipy', 'matplotlib', 'pymunk', 'networkx')"
        " if m in sys.modules)\n"
        "print(rc, heavy)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.strip() == "0 []", proc.stdout + proc.stderr


def test_standard_input() -> None:
    _need(PAPER / "table2.tu")
    text = (PAPER / "table2.tu").read_bytes()
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "compile", "-", "--dialect", "tu"],
                          input=text, capture_output=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["plays"][0]["name"] == "AttackWithThree"
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "compile", "-"], input=b"\xff\xfe",
                          capture_output=True, timeout=60)
    assert proc.returncode == 1 and b"E001" in proc.stderr and b"Traceback" not in proc.stderr


def test_program_resolves_role_defaults() -> None:
    _need(PAPER / "table2.tu")
    r = compile_file(PAPER / "table2.tu")
    play = r.play("AttackWithThree")
    keeper, main = play.roles[0], play.roles[1]
    assert r.program.tactics_of(keeper), "Goalkeeper's role type names its tactics"
    assert all(c.tactic in r.program.tactics for c in r.program.tactics_of(main))
    assert r.program.target_of(main) == ir.Name("BALL_POS")
    assert r.program.zone_of(play.roles[2]) == ir.Name("ZONE_A")
    cmd02 = compile_file(ROOT / "playbooks" / "cmd02" / "main.plb")
    assert cmd02.ok
    book = cmd02.playbooks[0]
    weighted = cmd02.program.plays_of(book)
    assert [p.name for p, _ in weighted] == [p.name for p in cmd02.plays]
    assert all(w == ref.weight for (_, w), ref in zip(weighted, book.plays, strict=True))


def test_own_plays_leave_imported_ones_out() -> None:
    demo = ROOT / "playbooks" / "native_demo.stp"
    _need(demo)
    r = compile_file(demo)
    assert r.ok
    own = {p.name for p in r.own_plays}
    assert own and own <= {p.name for p in r.plays}
    assert all(p.span is None or p.span.file == str(demo) for p in r.own_plays)
    assert compile_file(ROOT / "nowhere.stp").own_plays == ()
