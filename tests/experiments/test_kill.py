"""A run killed halfway (SIGKILL) resumes and ends with the uninterrupted run's
results (slow: two real runs in subprocesses)."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ARGS = ["experiment", "attacks", "--attacks", "4", "--zones", "1", "--seed", "9", "--set",
        "time_limit_s=6", "--set", "resamples=99", "--quiet", "--jobs", "1"]


def _stp(*args: str) -> list[str]:
    return [sys.executable, "-m", "stp.cli", *args]


def _count(db: Path) -> int:
    try:
        with sqlite3.connect(db) as c:
            return int(c.execute("SELECT count(*) FROM attacks").fetchone()[0])
    except sqlite3.Error:
        return 0


def test_killed_run_resumes_to_the_same_results(tmp_path: Path) -> None:
    ref, killed = tmp_path / "ref", tmp_path / "killed"
    subprocess.run(_stp(*ARGS, "--out", str(ref)), check=True, capture_output=True)
    p = subprocess.Popen(_stp(*ARGS, "--out", str(killed)), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    db = killed / "results.sqlite"
    deadline = time.monotonic() + 300
    while _count(db) < 3 and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    n = _count(db)
    assert 0 < n < 8, n
    subprocess.run(_stp(*ARGS, "--out", str(killed)), check=True, capture_output=True)
    for name in ("attacks.csv", "fig5.svg", "fig5.png"):
        assert (ref / name).read_bytes() == (killed / name).read_bytes(), name
