"""`make bench` loads every benchmark through ``bench/run.py``: each must load
there (a module loaded by path is in ``sys.modules`` while it runs, or a frozen
dataclass in it fails to build) and have the ``main`` the runner calls."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"


def _runner():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("bench_run_under_test", BENCH / "run.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("name", _runner().BENCHES)
def test_each_benchmark_loads_through_the_runner(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(BENCH))
    monkeypatch.syspath_prepend(str(BENCH.parent))
    try:
        mod = _runner()._load(name)
        assert callable(mod.main)
    finally:  # the benchmarks' own modules only (numpy and the like load once)
        for key in [k for k in sys.modules if k.startswith(("bench_", "gen_playbook"))]:
            del sys.modules[key]
