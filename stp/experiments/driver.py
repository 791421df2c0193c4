"""The experiment driver: lint, plan, run (resumable), analyse, write.

:func:`run_attacks` is what ``stp experiment attacks`` does; :func:`merge` what
``stp experiment merge`` does. The driver process is the only writer of the
results store.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.experiments.config import ARMS, AttackConfig
from stp.experiments.executor import Task, run_tasks
from stp.experiments.runner import AttackResult, compiled_arm
from stp.experiments.store import STORE_NAME, Store

__all__ = ["Shard", "parse_shard", "plan", "run_attacks", "merge", "write_outputs",
           "lint_arms", "environment", "LintFailed", "RunSummary"]


class LintFailed(ConfigError):
    """A playbook has lint errors (and ``--allow-unverified`` was not given)."""


@dataclass(frozen=True, slots=True)
class Shard:
    """Share ``index`` (1-based) of ``count``: the attack numbers n with
    ``n % count == index - 1`` (both arms of an attack stay together)."""

    index: int = 1
    count: int = 1


def parse_shard(text: str) -> Shard:
    """``K/N`` with 1 <= K <= N."""
    k, sep, n = text.partition("/")
    try:
        ki, ni = int(k), int(n)
    except ValueError:
        ki = ni = 0
    if not sep or not 1 <= ki <= ni:
        raise ConfigError(f"--shard must be K/N with 1 <= K <= N, got {text!r}")
    return Shard(ki, ni)


@dataclass(frozen=True, slots=True)
class RunSummary:
    """What a run did."""

    out: Path
    ran: int
    already: int
    wall_s: float
    sim_s: float
    complete: bool
    doc: dict[str, Any] | None


def plan(cfg: AttackConfig, shard: Shard = Shard(), arms: Sequence[str] = ARMS) -> list[Task]:
    """Every task of the configuration (and shard), in a fixed order: attack number,
    zone, arm, so that a growing or interrupted run fills attacks in order."""
    return [(z, n, arm) for n in range(cfg.attacks) for z in cfg.zones for arm in arms
            if n % shard.count == shard.index - 1]


def lint_arms(cfg: AttackConfig) -> list[str]:
    """Lint both arms' playbook files; returns the error messages (empty: clean)."""
    from stp.checker.cli_lint import lint_paths
    from stp.diagnostics import Severity

    paths = sorted({cfg.stp.file(), cfg.default.file()})
    for p in paths:
        if not Path(p).is_file():
            raise ConfigError(f"{p}: no such playbook file")
    errors = []
    for p in paths:
        findings, _, _, _ = lint_paths([p])
        for f in findings:
            if f.severity >= Severity.ERROR:
                d = f.diagnostic
                errors.append(f"{p}: {d.code} {d.message}")
    return errors


def _git(args: list[str]) -> str | None:
    try:
        out = subprocess.run(["git", *args], capture_output=True, text=True, timeout=10,
                             cwd=Path(__file__).resolve().parent)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def environment() -> dict[str, Any]:
    """Versions, git state, platform and CPU of this run (``results.json``'s
    ``config.environment``)."""
    import stp

    versions: dict[str, str | None] = {"stp-toolkit": stp.__version__,
                                       "python": platform.python_version()}
    for dist in ("numpy", "scipy", "pymunk", "matplotlib", "lark", "z3-solver", "networkx",
                 "tqdm", "ray"):
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = None
    commit = _git(["rev-parse", "HEAD"])
    status = _git(["status", "--porcelain", "--untracked-files=no"])
    return {"versions": versions, "git_commit": commit,
            "git_dirty": None if status is None else bool(status),
            "platform": platform.platform(), "cpu": _cpu(), "cpus": os.cpu_count()}


def _digests(cfg: AttackConfig) -> dict[str, str]:
    out = {}
    for arm in ARMS:
        spec = getattr(cfg, arm)
        out[arm] = compiled_arm(spec.file(), spec.playbook)[2]
    return out


def run_attacks(cfg: AttackConfig, out: Path, *, jobs: int, backend: str = "local",
                shard: Shard = Shard(), allow_unverified: bool = False,
                progress: bool = True, lint: bool = True, write: bool = True,
                arms: Sequence[str] = ARMS) -> RunSummary:
    """Run (or resume, or extend) the experiment in ``out``; write the outputs when
    every attack of the configuration is stored (not for a shard of several)."""
    if lint:
        errors = lint_arms(cfg)
        if errors and not allow_unverified:
            raise LintFailed("the playbooks have lint errors (use --allow-unverified to run "
                             "anyway):\n  " + "\n  ".join(errors))
    digests = _digests(cfg)
    identity = cfg.identity(digests)
    out.mkdir(parents=True, exist_ok=True)
    cfg_json = cfg.to_json()
    t0 = time.perf_counter()
    ran = 0
    sim_s = 0.0
    with Store(out / STORE_NAME, identity, cfg_json) as store:
        done = store.done()
        planned = plan(cfg, shard, arms)
        tasks = [t for t in planned if t not in done]
        already = len(planned) - len(tasks)
        bar = _bar(len(tasks), progress)

        def on_result(row: dict[str, Any]) -> None:
            nonlocal ran, sim_s
            r = AttackResult.from_row(row)
            store.add(r)
            ran += 1
            sim_s += r.duration_s
            if bar is not None:
                bar.update(1)

        try:
            run_tasks(cfg_json, tasks, jobs=jobs, backend=backend, on_result=on_result)
        finally:
            if bar is not None:
                bar.close()
        results = list(store.results())
    wall = time.perf_counter() - t0
    complete = shard.count == 1 and tuple(arms) == ARMS
    doc = None
    if complete and write:
        doc = write_outputs(cfg, out, results, digests)
    return RunSummary(out, ran, already, wall, sim_s, complete, doc)


def _bar(total: int, progress: bool) -> Any:
    if not progress or total == 0:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(total=total, unit="attack", file=sys.stderr, disable=None, smoothing=0.1,
                dynamic_ncols=True, desc="attacks")


def write_outputs(cfg: AttackConfig, out: Path, results: Sequence[AttackResult],
                  digests: dict[str, str]) -> dict[str, Any]:
    """``results.json``, ``attacks.csv``, ``fig5``, ``fig4``, replays, ``report.md``
    and ``report.html`` from the stored results of attacks ``0 .. cfg.attacks - 1``."""
    from stp.experiments.analysis import analyse
    from stp.experiments.outputs import write_attacks_csv, write_fig5, write_results_json
    from stp.experiments.report import write_report

    keep = [r for r in results if r.attack < cfg.attacks and r.zone in cfg.zones]
    analysis = analyse(cfg, keep)
    doc = {"config": {**cfg.to_json(), "identity": cfg.identity(digests),
                      "playbook_digests": digests, "environment": environment()},
           **analysis}
    write_results_json(out / "results.json", doc)
    write_attacks_csv(out / "attacks.csv", keep)
    write_fig5(out, analysis["zones"])
    from stp.experiments.replays import write_fig4, write_sample_replays

    fig4 = write_fig4(cfg, out)
    replays = write_sample_replays(cfg, out, keep)
    write_report(cfg, out, doc, keep, fig4=fig4, replays=replays)
    return doc


def merge(dirs: Sequence[Path], out: Path) -> RunSummary:
    """Join shard folders into ``out`` (its store gets every row; then the outputs)."""
    if not dirs:
        raise ConfigError("merge needs at least one results folder")
    stores = [Store.open_existing(Path(d) / STORE_NAME) for d in dirs]
    try:
        ids = {s.identity for s in stores}
        if len(ids) != 1:
            raise ConfigError("the folders hold results of different configurations: "
                              + ", ".join(f"{d} ({s.identity[:12]})"
                                          for d, s in zip(dirs, stores, strict=True)))
        cfg = AttackConfig.from_json(stores[0].config_json)
        rows = [r for s in stores for r in s.results()]
        configs = [AttackConfig.from_json(s.config_json) for s in stores]
    finally:
        for s in stores:
            s.close()
    cfg = cfg.replace(attacks=max(c.attacks for c in configs))
    digests = _digests(cfg)
    if cfg.identity(digests) != next(iter(ids)):
        raise ConfigError("the playbooks changed since these results were made; "
                          "merge refuses to mix them")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with Store(out / STORE_NAME, next(iter(ids)), cfg.to_json()) as store:
        store.add_many(rows)
        results = list(store.results())
    doc = write_outputs(cfg, out, results, digests)
    return RunSummary(out, 0, len(results), time.perf_counter() - t0, 0.0, True, doc)
