"""Executors: run attack tasks and hand each result to the driver as it finishes.

- ``local``: ``--jobs 1`` runs in the driver process; more jobs use a process pool
  (at most ``2 x jobs`` tasks in flight).
- ``ray``: Ray tasks (``pip install '.[cluster]'``). Connects to ``RAY_ADDRESS``
  when that is set, otherwise starts a local Ray. The ``stp`` package is shipped to
  the workers in Ray's runtime environment (``py_modules``); each task checks that
  its worker runs the driver's package version and code digest
  (:class:`WorkerMismatch` otherwise, not retried); other failures are retried up
  to ``RAY_RETRIES`` times.

Garbage collection while attacks run (``local``): what the process holds before
the first attack (modules, the compiled arms) is moved out of the collector's
reach (``gc.freeze``), and the youngest generation is collected every
:data:`GC_THRESHOLD` allocations instead of Python's 700. An attack makes many
short-lived objects and few cycles; with Python's defaults the collector took
about 4 % of an attack's CPU, 0.4 % with these (``docs/experiments.md``,
"Speed"). Collection never changes a result: nothing in an attack depends on
when objects are freed.

A task is ``(zone, attack, arm)``; its result depends on nothing but the task and
the configuration, so any executor and any ``--jobs`` give the same results.
"""

from __future__ import annotations

import gc
import hashlib
import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.experiments.runner import preload, run_attack
from stp.gctune import lean_gc

__all__ = ["Task", "run_tasks", "default_jobs", "code_digest", "WorkerMismatch", "BACKENDS",
           "RAY_RETRIES", "GC_THRESHOLD"]

Task = tuple[int, int, str]
BACKENDS = ("local", "ray")
RAY_RETRIES = 3
GC_THRESHOLD = (10_000, 10, 10)
"""``gc.set_threshold`` while attacks run (Python's default is ``(700, 10, 10)``)."""


class WorkerMismatch(Exception):
    """A worker runs another version of the package than the driver."""


def default_jobs() -> int:
    """The CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def code_digest() -> str:
    """SHA-256 (16 hex digits) of the ``stp`` package's Python sources and data."""
    import stp

    root = Path(stp.__file__).parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.is_file() and p.suffix in (".py", ".lark", ".stp", ".js", ".html"):
            h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes())
    return h.hexdigest()[:16]


def run_tasks(cfg_json: dict[str, Any], tasks: Sequence[Task], *, jobs: int, backend: str,
              on_result: Callable[[dict[str, Any]], None]) -> None:
    """Run every task; call ``on_result`` (in this process) with each result row as
    it finishes, in completion order."""
    if backend not in BACKENDS:
        raise ConfigError(f"unknown backend {backend!r} (expected local or ray)")
    if jobs < 1:
        raise ConfigError(f"--jobs must be at least 1, got {jobs}")
    if not tasks:
        return
    if backend == "ray":
        _run_ray(cfg_json, tasks, jobs, on_result)
    elif jobs == 1 or len(tasks) == 1:
        with lean_gc(GC_THRESHOLD):
            for z, a, arm in tasks:
                on_result(run_attack(cfg_json, z, a, arm))
    else:
        _run_pool(cfg_json, tasks, jobs, on_result)


def _worker_init() -> None:
    """A pool worker's start: the attacks' garbage collection for its whole life
    (it inherits the driver's modules and compiled arms, which are never garbage)."""
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLD)


def _context() -> Any:
    methods = mp.get_all_start_methods()
    return mp.get_context("fork" if "fork" in methods else "spawn")


def _run_pool(cfg_json: dict[str, Any], tasks: Sequence[Task], jobs: int,
              on_result: Callable[[dict[str, Any]], None]) -> None:
    ctx = _context()
    if ctx.get_start_method() == "fork":
        preload(cfg_json, tasks)  # the workers inherit the imports and compiled arms
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_worker_init)
    pending: set[Future[dict[str, Any]]] = set()
    it = iter(tasks)
    try:
        for t in it:
            pending.add(pool.submit(run_attack, cfg_json, *t))
            if len(pending) >= 2 * jobs:
                break
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in sorted(finished, key=id):
                on_result(f.result())
            for t in it:
                pending.add(pool.submit(run_attack, cfg_json, *t))
                if len(pending) >= 2 * jobs:
                    break
    except BaseException:
        for f in pending:
            f.cancel()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _ray_task(cfg_json: dict[str, Any], z: int, a: int, arm: str, version: str,
              digest: str) -> dict[str, Any]:
    import stp

    if stp.__version__ != version or code_digest() != digest:
        raise WorkerMismatch(f"worker runs stp {stp.__version__} ({code_digest()}), "
                             f"the driver {version} ({digest})")
    return run_attack(cfg_json, z, a, arm)


def _run_ray(cfg_json: dict[str, Any], tasks: Sequence[Task], jobs: int,
             on_result: Callable[[dict[str, Any]], None]) -> None:
    try:
        import ray
    except ImportError:
        raise ConfigError("the ray backend needs Ray: pip install '.[cluster]'") from None
    import stp

    started = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS") or None
        kw: dict[str, Any] = {"runtime_env": {"py_modules": [str(Path(stp.__file__).parent)]},
                              "log_to_driver": False}
        if address is None:
            kw.update(num_cpus=jobs, include_dashboard=False)
            tmp = os.environ.get("STP_RAY_TMPDIR")
            if tmp:
                kw["_temp_dir"] = tmp
        ray.init(address=address, **kw)
        started = True
    try:
        retry: Any = [OSError, MemoryError]  # Ray's stubs type this as bool only
        remote = ray.remote(max_retries=RAY_RETRIES, retry_exceptions=retry)(_ray_task)
        version, digest = stp.__version__, code_digest()
        refs = {}
        it = iter(tasks)
        limit = max(2 * jobs, 4)

        def submit() -> None:
            for t in it:
                refs[remote.remote(cfg_json, *t, version, digest)] = t
                if len(refs) >= limit:
                    break

        submit()
        while refs:
            ready, _ = ray.wait(list(refs), num_returns=1)
            for ref in ready:
                del refs[ref]
                try:
                    on_result(ray.get(ref))
                except ray.exceptions.RayTaskError as exc:
                    cause = exc.as_instanceof_cause()
                    if isinstance(cause, WorkerMismatch):
                        raise ConfigError(f"refused a Ray worker: {cause}") from None
                    raise
            submit()
    finally:
        if started:
            ray.shutdown()
