"""The shipped playbooks are found from any folder and after a non-editable
install (issue 11, point 18), and `stp demo`'s listing counts a file's own items."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from stp.cli import main
from stp.shipped import PLAYBOOK_EXTENSIONS, shipped_playbook_files, shipped_playbooks_dir

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def elsewhere(tmp_path: Path) -> Iterator[Path]:
    old = Path.cwd()
    os.chdir(tmp_path)
    yield tmp_path
    os.chdir(old)


def _source_files() -> list[Path]:
    return sorted(p.relative_to(ROOT / "playbooks") for p in (ROOT / "playbooks").rglob("*")
                  if p.is_file() and p.suffix in PLAYBOOK_EXTENSIONS)


def test_the_source_checkout_uses_the_repository_folder() -> None:
    assert shipped_playbooks_dir() == ROOT / "playbooks"
    assert [p.relative_to(ROOT / "playbooks") for p in shipped_playbook_files()] == _source_files()


def test_demo_finds_the_shipped_playbooks_from_another_folder(
        elsewhere: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["demo", "--no-sim"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "no playbooks found" not in err
    assert f"compiled {len(_source_files())}/{len(_source_files())} files" in out


def test_listing_counts_a_files_own_tactics(elsewhere: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo", "--no-sim"]) == 0
    lines = {ln.split(" [")[0]: ln for ln in capsys.readouterr().out.splitlines() if " [" in ln}
    # tactics.stp defines the native tactics; a one-play .ply defines none of its own
    assert "0 play(s), 6 tactic(s) of its own" in lines["playbooks/tactics.stp"]
    assert "1 play(s), 0 tactic(s) of its own" in lines["playbooks/cmd02/naive_offense.ply"]


def test_a_folder_on_the_command_line_is_the_users(elsewhere: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    (elsewhere / "mine").mkdir()
    (elsewhere / "mine" / "t.stp").write_text(
        "state ourBall: bool\n"
        "tactic Wait {\n  state waiting { after 1 -> done }\n  success state done\n}\n"
        "play JustWait {\n  pre ourBall\n  role 0 main { tactics Wait; target {0, 0} }\n}\n")
    assert main(["demo", "--no-sim", "--playbooks", "mine"]) == 0
    out = capsys.readouterr().out
    assert "mine/t.stp [stp] ok: 1 play(s), 1 tactic(s) of its own" in out
    assert "compiled 1/1 files" in out
    assert main(["demo", "--no-sim", "--playbooks", "nowhere"]) == 1
    assert "nowhere: no such folder" in capsys.readouterr().err


@pytest.mark.slow
def test_a_built_wheel_carries_the_playbooks(tmp_path: Path) -> None:
    # a non-editable install: build the wheel (pip fetches the build backend from
    # the package registry), install it alone into a folder, run from elsewhere
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q",
                           "-w", str(tmp_path / "dist")], capture_output=True, text=True,
                          timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    wheel = next((tmp_path / "dist").glob("*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for rel in _source_files():
        assert f"stp/playbooks/{rel.as_posix()}" in names
    site = tmp_path / "site"
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                           str(site), str(wheel)], capture_output=True, text=True, timeout=600,
                          check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    run = tmp_path / "run"
    run.mkdir()
    script = ("import stp, stp.shipped, sys\n"
              "from stp.cli import main\n"
              "print('DIR', stp.shipped.shipped_playbooks_dir())\n"
              "sys.exit(main(['demo', '--no-sim']))\n")
    env = {**os.environ, "PYTHONPATH": str(site)}
    proc = subprocess.run([sys.executable, "-c", script], cwd=run, capture_output=True,
                          text=True, env=env, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert f"DIR {site / 'stp' / 'playbooks'}" in proc.stdout
    n = len(_source_files())
    assert f"compiled {n}/{n} files" in proc.stdout
