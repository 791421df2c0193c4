"""The Ray backend against a local Ray instance gives the local pool's results
(slow: starting Ray takes tens of seconds). Cleans up what Ray leaves behind."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

from stp.experiments import driver
from stp.experiments.config import AttackConfig
from stp.experiments.store import STORE_NAME, Store

pytestmark = pytest.mark.slow


def _rows(out: Path) -> list[tuple]:
    with Store.open_existing(out / STORE_NAME) as s:
        return [tuple(r.to_row().values()) for r in s.results()]


def test_ray_backend_equals_local(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("ray")
    home = Path.home()
    before = {p.name for p in home.iterdir()} if home.exists() else set()
    ray_tmp = tempfile.mkdtemp(prefix="stpray", dir="/tmp")  # short: Ray's socket paths
    monkeypatch.setenv("STP_RAY_TMPDIR", ray_tmp)
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    cfg = AttackConfig(attacks=2, zones=(1,), seed=4, time_limit_s=5.0, resamples=99)
    try:
        driver.run_attacks(cfg, tmp_path / "local", jobs=1, progress=False, lint=False,
                           write=False)
        driver.run_attacks(cfg, tmp_path / "ray", jobs=2, backend="ray", progress=False,
                           lint=False, write=False)
        assert _rows(tmp_path / "ray") == _rows(tmp_path / "local")
    finally:
        shutil.rmtree(ray_tmp, ignore_errors=True)
        for p in home.iterdir():
            if p.name not in before and "ray" in p.name.lower():
                shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink()
        stale = Path("/tmp/ray")
        if stale.is_symlink() and not stale.exists():
            stale.unlink()
    assert not os.path.exists(ray_tmp)
