"""The ``stp`` command's conventions: ``--version``, ``python -m stp``, a
subcommand's own usage on wrong arguments, ``stp compile --check`` / ``--own``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from stp.cli import main

ROOT = Path(__file__).parents[1]
TABLE2 = ROOT / "playbooks" / "paper" / "table2.tu"


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.startswith("stp 0.")


def test_python_dash_m_stp() -> None:
    out = subprocess.run([sys.executable, "-m", "stp", "--version"], capture_output=True,
                         text=True, check=True, cwd=ROOT)
    assert out.stdout.startswith("stp ")


def test_wrong_arguments_print_the_subcommands_usage(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["compile", "a.stp", "b.stp"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: stp compile") and "unrecognized arguments: b.stp" in err
    with pytest.raises(SystemExit):
        main(["fmt", "--bogus", "x.stp"])
    assert capsys.readouterr().err.startswith("usage: stp fmt")


def test_compile_check_prints_a_summary_not_the_ir(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compile", "--check", str(TABLE2)]) == 0
    out, err = capsys.readouterr()
    assert out == f"{TABLE2}: ok, 1 play, 0 tactics, 0 playbooks (1 note)\n"
    assert "note[W102]" in err


def test_compile_check_fails_on_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.stp"
    bad.write_text('import "msl"\npred p = nosuch\n')
    assert main(["compile", "--check", str(bad)]) == 1
    out, err = capsys.readouterr()
    assert out.startswith(f"{bad}: failed, 0 plays") and "E101" in err


def test_compile_own_leaves_the_vocabulary_out(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compile", "--own", str(TABLE2)]) == 0
    own = json.loads(capsys.readouterr().out)
    assert main(["compile", str(TABLE2)]) == 0
    full = json.loads(capsys.readouterr().out)
    assert [p["name"] for p in own["plays"]] == ["AttackWithThree"]
    assert len(full["plays"]) >= len(own["plays"])
    assert not any(own["vocabulary"].values()) and any(full["vocabulary"].values())
    assert set(own) == set(full)


def test_a_legacy_name_the_native_language_reserves(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "t.tu"
    f.write_text("timeout\nPRECOND ourBall\nrole[0]\n  Goalkeeper\n  GOAL\n")
    assert main(["compile", str(f)]) == 0  # the IR is fine
    capsys.readouterr()
    assert main(["compile", str(f), "--format", "stp"]) == 1
    err = capsys.readouterr().err
    assert "cannot be written in the native dialect: `timeout` is a keyword" in err
