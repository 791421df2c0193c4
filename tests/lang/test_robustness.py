"""Bad input never produces a traceback: `stp compile` exits 0 or 1 with diagnostics.

Random bytes and mutated shipped playbooks go through the CLI entry point
in-process (``stp.cli.main``); a few cases also run as real subprocesses.
"""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.cli import main
from stp.lang.loader import PRELUDES, compile_file, compile_text

ROOT = Path(__file__).parents[2]
EXTENSIONS = (".stp", ".tu", ".cmd", ".ply", ".plb", ".txt")
SHIPPED = sorted(
    p for base in (ROOT / "playbooks", ROOT / "tests" / "fixtures", ROOT / "stp" / "lang" / "prelude")
    if base.exists()
    for p in base.rglob("*") if p.suffix in EXTENSIONS[:-1] and p.is_file()
)


# Prelude parts (msl_base, msl_tactics) are only meaningful through the prelude that imports them.
COMPILABLE = [p for p in SHIPPED if p.parent.name != "prelude" or p.stem in PRELUDES]


def run_cli(path: Path, *extra: str) -> tuple[int, str, str]:
    """``stp compile path`` in-process; returns (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(["compile", str(path), *extra])
        except SystemExit as exc:  # argparse usage errors only
            code = int(exc.code or 0)
    return code, out.getvalue(), err.getvalue()


def assert_clean(code: int, stderr: str) -> None:
    assert code in (0, 1), (code, stderr[-2000:])
    assert "Traceback" not in stderr
    assert "E009" not in stderr, stderr[-2000:]  # internal compiler error
    if code == 1:
        assert "error[" in stderr


@pytest.fixture(scope="module")
def workdir() -> object:
    with tempfile.TemporaryDirectory() as d:
        yield Path(d)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(max_size=400), ext=st.sampled_from(EXTENSIONS))
def test_random_bytes(workdir: Path, data: bytes, ext: str) -> None:
    path = workdir / f"random{ext}"
    path.write_bytes(data)
    code, _, err = run_cli(path)
    assert_clean(code, err)


_ALPHABET = st.sampled_from(list("{}()[],;:.!&|<>=-+*/#'\"\t\n 0123456789AaBdSO_") + [
    "&&", "||", "->", "role", "play", "PRECOND", "ROLE", "none", "state", "..", "\\", "\x00", "é",
    "1e9999", "1e99999999", "9" * 5000, "0.(3)"])


@st.composite
def mutations(draw: st.DrawFn) -> tuple[Path, str]:
    path = draw(st.sampled_from(SHIPPED))
    text = path.read_text(encoding="utf-8")
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "replace", "truncate", "duplicate"]))
        piece = draw(_ALPHABET)
        if op == "insert":
            text = text[:i] + piece + text[i:]
        elif op == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 20)):]
        elif op == "replace":
            text = text[:i] + piece + text[i + 1:]
        elif op == "truncate":
            text = text[:i]
        else:
            text = text[:i] + text[i: i + 40] + text[i:]
    return path, text


@pytest.fixture(scope="module")
def copies(workdir: Path) -> dict[Path, Path]:
    """A private copy of every folder holding a shipped file, so that relative imports and
    .plb play look-ups resolve while nothing is ever written next to the real files."""
    out: dict[Path, Path] = {}
    for i, folder in enumerate(sorted({p.parent for p in SHIPPED})):
        dest = workdir / f"copy{i}"
        shutil.copytree(folder, dest, ignore=shutil.ignore_patterns("__pycache__"))
        out[folder] = dest
    return out


@pytest.mark.skipif(not SHIPPED, reason="no shipped playbooks yet")
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=mutations())
def test_mutated_shipped_playbooks(copies: dict[Path, Path], case: tuple[Path, str]) -> None:
    original, text = case
    path = copies[original.parent] / f"mutated{original.suffix}"
    path.write_text(text, encoding="utf-8")
    code, _, err = run_cli(path)
    assert_clean(code, err)


@pytest.mark.parametrize("path", COMPILABLE, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_files_compile(path: Path) -> None:
    code, out, err = run_cli(path)
    if "missing" in path.stem:  # a fixture for the missing-play error
        assert code == 1 and "E030" in err
        return
    assert code == 0, err
    assert out.startswith("{")


def test_non_utf8(workdir: Path) -> None:
    path = workdir / "latin1.tu"
    path.write_bytes(b"AttackWithThree\n\nPRECOND ourBall && caf\xe9\n")
    code, out, err = run_cli(path)
    assert code == 1 and out == ""
    assert "error[E001]" in err and "latin1.tu:3:23" in err


def test_bom_is_accepted(workdir: Path) -> None:
    path = workdir / "bom.stp"
    path.write_bytes(b"\xef\xbb\xbfconst A = 1\n")
    code, _, err = run_cli(path)
    assert code == 0, err


@pytest.mark.parametrize("ext", EXTENSIONS)
def test_empty_file(workdir: Path, ext: str) -> None:
    path = workdir / f"empty{ext}"
    path.write_bytes(b"")
    code, _, err = run_cli(path)
    assert_clean(code, err)


def test_missing_file_and_directory(workdir: Path) -> None:
    code, _, err = run_cli(workdir / "nope.stp")
    assert code == 1 and "error[E002]" in err and "no such file" in err
    code, _, err = run_cli(workdir)
    assert code == 1 and "is a directory" in err


def test_usage_errors_exit_2(workdir: Path) -> None:
    assert run_cli(workdir / "x.stp", "--dialect", "klingon")[0] == 2
    assert run_cli(workdir / "x.stp", "--format", "yaml")[0] == 2


def test_ten_megabytes(workdir: Path) -> None:
    path = workdir / "big.stp"
    line = "# " + "x" * 70 + "\n"
    path.write_text(line * (10 * 1024 * 1024 // len(line) + 1) + "const A = 1\n", encoding="utf-8")
    assert path.stat().st_size > 10 * 1024 * 1024
    code, out, err = run_cli(path)
    assert code == 0, err[-2000:]
    garbage = workdir / "big.tu"
    garbage.write_bytes(b"role[0]\n" + b"\x01\x02 junk {{{{ ]]]\n" * 600_000)
    code, out, err = run_cli(garbage)
    assert_clean(code, err)


@pytest.mark.parametrize("text", [
    "const A = " + "(" * 10_000 + "1" + ")" * 10_000 + "\n",
    "pred p = " + "(" * 10_000 + "\n",
    "pred p = " + "!" * 10_000 + "true\n",
    "const P = " + "{" * 10_000 + "\n",
])
def test_deep_nesting(workdir: Path, text: str) -> None:
    path = workdir / "deep.stp"
    path.write_text(text, encoding="utf-8")
    code, _, err = run_cli(path)
    assert_clean(code, err)


def test_subprocess_runs(workdir: Path) -> None:
    bad = workdir / "bad.stp"
    bad.write_bytes(b"play P { pre ( }\n\xff")
    env = dict(os.environ)
    for path in (bad, workdir / "missing.cmd"):
        proc = subprocess.run([sys.executable, "-m", "stp.cli", "compile", str(path)],
                              capture_output=True, text=True, env=env, timeout=60)
        assert proc.returncode == 1, proc.stderr
        assert "Traceback" not in proc.stderr and "error[" in proc.stderr


def test_corrupt_cache_is_ignored(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STP_CACHE_DIR", str(tmp_path / "cache"))
    text = 'import "msl"\n'
    first = compile_text(text, str(tmp_path / "a.stp"))
    files = sorted((tmp_path / "cache").glob("prelude-*.json"))
    if not first.ok:
        pytest.skip("msl prelude not shipped yet")
    assert files, "the prelude was not cached"
    for f in files:
        f.write_text('{"module": {"items": [{"$": "Nope"}]}, "diagnostics": []}')
    again = compile_text(text, str(tmp_path / "a.stp"))
    assert again.ok and again.program.vocabulary.keys() == first.program.vocabulary.keys()
    # an unwritable cache location is ignored too
    monkeypatch.setenv("STP_CACHE_DIR", "/proc/definitely/not/writable")
    assert compile_text(text, str(tmp_path / "a.stp")).ok


def test_cache_round_trip_gives_equal_ir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STP_CACHE_DIR", str(tmp_path))
    text = 'import "msl"\n'
    cold = compile_text(text, str(tmp_path / "a.stp"), use_cache=False)
    if not cold.ok:
        pytest.skip("msl prelude not shipped yet")
    compile_text(text, str(tmp_path / "a.stp"))
    warm = compile_text(text, str(tmp_path / "a.stp"))
    assert warm.modules == cold.modules
    assert [m.items[0].span for m in warm.modules] == [m.items[0].span for m in cold.modules]
    assert compile_file(tmp_path / "nothing.stp").diagnostics[0].code == "E002"
