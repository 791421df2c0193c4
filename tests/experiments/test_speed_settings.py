"""The experiment's speed settings change no result and leave nothing behind: the
attacks' garbage-collection settings (``stp.experiments.executor``) are undone
after an in-process run, also when it fails; the pool workers start with them;
the results store commits every row where another connection (a resumed run)
reads it, and folds its write-ahead log back in when closed."""

from __future__ import annotations

import gc
import sqlite3
from pathlib import Path

import pytest

from stp.experiments import executor
from stp.experiments.config import AttackConfig
from stp.experiments.runner import AttackResult
from stp.experiments.store import STORE_NAME, Store

CFG = AttackConfig(attacks=1, zones=(1,), seed=3, time_limit_s=2.0, resamples=99)


def _result(attack: int) -> AttackResult:
    return AttackResult(zone=1, attack=attack, arm="stp", seed=attack, outcome="lost",
                        reason="r", passes=0, shots=0, duration_s=1.0, first_capture="",
                        plays="", zone_play=False, cycles=1, no_agreement=0, split=0,
                        fallback=0, digest="0" * 16)


def test_an_in_process_run_restores_the_collector() -> None:
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    seen: list[tuple[tuple[int, int, int], int]] = []

    def on_result(row: dict[str, object]) -> None:
        seen.append((gc.get_threshold(), gc.get_freeze_count()))

    executor.run_tasks(CFG.to_json(), [(1, 0, "stp")], jobs=1, backend="local",
                       on_result=on_result)
    assert seen == [(executor.GC_THRESHOLD, seen[0][1])] and seen[0][1] > frozen
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen


def test_a_failing_in_process_run_restores_the_collector() -> None:
    before, frozen = gc.get_threshold(), gc.get_freeze_count()

    def on_result(row: dict[str, object]) -> None:
        raise RuntimeError("the driver failed")

    with pytest.raises(RuntimeError, match="the driver failed"):
        executor.run_tasks(CFG.to_json(), [(1, 0, "stp")], jobs=1, backend="local",
                           on_result=on_result)
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen


def test_pool_workers_start_with_the_attack_settings() -> None:
    ctx = executor._context()
    with ctx.Pool(1, initializer=executor._worker_init) as pool:
        threshold, frozen = pool.apply(_gc_state)
    assert tuple(threshold) == executor.GC_THRESHOLD
    if ctx.get_start_method() == "fork":  # the worker inherited this process's objects
        assert frozen > 0


def _gc_state() -> tuple[tuple[int, int, int], int]:
    return gc.get_threshold(), gc.get_freeze_count()


def test_each_row_is_readable_by_another_connection_at_once(tmp_path: Path) -> None:
    path = tmp_path / STORE_NAME
    with Store(path, "id", {}) as store:
        for k in range(3):
            store.add(_result(k))
            other = sqlite3.connect(path)  # what a resumed run (or `stp experiment`) sees
            try:
                assert other.execute("SELECT count(*) FROM attacks").fetchone()[0] == k + 1
            finally:
                other.close()
    assert not Path(f"{path}-wal").exists()  # closing folded the log into the store
    with Store.open_existing(path) as again:
        assert [r.attack for r in again.results()] == [0, 1, 2]


def test_a_row_is_what_asdict_gives_and_reads_back() -> None:
    import dataclasses

    r = _result(4)
    row = r.to_row()
    assert row == dataclasses.asdict(r) and list(row) == list(dataclasses.asdict(r))
    assert AttackResult.from_row(row) == r


def test_a_worker_rereads_a_changed_configuration() -> None:
    from stp.experiments import runner

    a = CFG.to_json()
    assert runner._config(a) == CFG
    assert runner._config(dict(a)) is runner._config(a)  # equal JSON: read once
    assert runner._config(CFG.replace(seed=4).to_json()).seed == 4
    assert runner._config(a) == CFG
    a["seed"] = 5  # the caller's dict changed after it was read: no stale reuse
    assert runner._config(a).seed == 5
