"""The experiment driver: deterministic for any --jobs, resumable, extendable,
refuses another configuration, shards merge into the unsharded result."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stp.errors import ConfigError
from stp.experiments import driver
from stp.experiments.config import AttackConfig
from stp.experiments.store import STORE_NAME, Store, StoreMismatch

CFG = AttackConfig(attacks=3, zones=(1, 2), seed=11, time_limit_s=6.0, resamples=99)


def _run(out: Path, cfg: AttackConfig = CFG, **kw: object) -> driver.RunSummary:
    return driver.run_attacks(cfg, out, jobs=kw.pop("jobs", 1), progress=False,  # type: ignore[arg-type]
                              lint=False, write=kw.pop("write", False), **kw)  # type: ignore[arg-type]


def _rows(out: Path) -> list[tuple]:
    with Store.open_existing(out / STORE_NAME) as s:
        return [tuple(r.to_row().values()) for r in s.results()]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> list[tuple]:
    out = tmp_path_factory.mktemp("ref")
    _run(out, jobs=1)
    return _rows(out)


def test_jobs_2_equals_jobs_1(tmp_path: Path, reference: list[tuple]) -> None:
    _run(tmp_path, jobs=2)
    assert _rows(tmp_path) == reference
    assert len(reference) == 3 * 2 * 2


def test_interrupted_run_resumes_to_the_same_results(tmp_path: Path, reference: list[tuple],
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    real_add = Store.add
    calls = {"n": 0}

    def flaky(self: Store, r: object) -> None:
        if calls["n"] == 5:
            raise KeyboardInterrupt
        calls["n"] += 1
        real_add(self, r)  # type: ignore[arg-type]

    monkeypatch.setattr(Store, "add", flaky)
    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path)
    monkeypatch.setattr(Store, "add", real_add)
    assert len(_rows(tmp_path)) == 5
    s = _run(tmp_path)
    assert s.already == 5 and s.ran == 7
    assert _rows(tmp_path) == reference


def test_extending_equals_running_the_larger_number(tmp_path: Path, reference: list[tuple]) -> None:
    _run(tmp_path, CFG.replace(attacks=2))
    s = _run(tmp_path)
    assert s.already == 8 and s.ran == 4
    assert _rows(tmp_path) == reference


def test_a_different_configuration_is_refused(tmp_path: Path) -> None:
    _run(tmp_path, CFG.replace(attacks=1, zones=(1,)))
    with pytest.raises(StoreMismatch, match="different configuration"):
        _run(tmp_path, CFG.replace(attacks=1, zones=(1,), seed=12))


def test_shards_merge_into_the_unsharded_result(tmp_path: Path, reference: list[tuple]) -> None:
    a, b, m = tmp_path / "a", tmp_path / "b", tmp_path / "m"
    _run(a, shard=driver.parse_shard("1/2"))
    _run(b, shard=driver.parse_shard("2/2"))
    assert len(_rows(a)) == 8 and len(_rows(b)) == 4
    driver.merge([a, b], m)
    assert _rows(m) == reference
    doc = json.loads((m / "results.json").read_text())
    assert set(doc["zones"]) == {"1", "2"}
    for key in ("goals_and_attempts_p", "lost_p", "table_p"):
        assert 0 <= doc["zones"]["1"]["tests"][key] <= 1


def test_bad_shard_text() -> None:
    for bad in ("0/2", "3/2", "x", "1/"):
        with pytest.raises(ConfigError):
            driver.parse_shard(bad)


def test_a_worker_of_another_version_is_refused() -> None:
    from stp.experiments.executor import WorkerMismatch, _ray_task, code_digest

    with pytest.raises(WorkerMismatch, match="worker runs stp"):
        _ray_task(CFG.to_json(), 1, 0, "stp", "0.0.0-other", code_digest())
    with pytest.raises(WorkerMismatch):
        _ray_task(CFG.to_json(), 1, 0, "stp", __import__("stp").__version__, "0" * 16)


def test_unknown_backend_and_bad_jobs() -> None:
    from stp.experiments.executor import run_tasks

    with pytest.raises(ConfigError, match="unknown backend"):
        run_tasks(CFG.to_json(), [(1, 0, "stp")], jobs=1, backend="spark", on_result=print)
    with pytest.raises(ConfigError, match="at least 1"):
        run_tasks(CFG.to_json(), [(1, 0, "stp")], jobs=0, backend="local", on_result=print)


def test_seeds_are_keyed_by_seed_zone_and_attack() -> None:
    from stp.experiments.config import attack_seed

    s = {attack_seed(0, z, n) for z in (1, 2) for n in range(100)}
    assert len(s) == 200
    assert attack_seed(0, 1, 5) == attack_seed(0, 1, 5) != attack_seed(1, 1, 5)


def test_the_identity_does_not_depend_on_the_current_folder(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from stp.experiments.runner import _CACHE, compiled_arm

    here = compiled_arm(CFG.stp.file(), "section5")[2]
    monkeypatch.chdir(tmp_path)
    _CACHE.clear()
    assert CFG.stp.file() != "playbooks/paper/section5.stp"
    assert compiled_arm(CFG.stp.file(), "section5")[2] == here
