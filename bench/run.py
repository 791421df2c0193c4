"""Run every benchmark and print its figures (``make bench``).

Each benchmark is a script in this folder with a ``main() -> int`` that prints
its own figures and targets; this runner calls them in order and reports which
could not run. Speed is measured here, never in unit tests.
"""

from __future__ import annotations

import importlib.util
import sys
import time
import traceback
from pathlib import Path

BENCHES = ("bench_compile", "bench_eval", "bench_sim", "bench_skills", "bench_recording",
           "bench_runtime", "bench_agents", "bench_checker", "bench_experiment")


def _load(name: str):  # type: ignore[no-untyped-def]
    path = Path(__file__).with_name(f"{name}.py")
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(path)
    mod = importlib.util.module_from_spec(spec)
    # registered before it runs, as an import would: dataclasses look their module up
    # in sys.modules
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def main() -> int:
    """Run all benchmarks; exit code 1 if one of them crashed."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from stp.sim._machine import machine_description

    print(f"measured on {machine_description()}\n", flush=True)
    failed = []
    for name in BENCHES:
        print(f"== {name} ==", flush=True)
        t0 = time.perf_counter()
        try:
            rc = _load(name).main()
        except Exception:  # a benchmark crashing must not hide the others
            traceback.print_exc()
            rc = 1
        print(f"-- {name}: {time.perf_counter() - t0:.1f} s\n", flush=True)
        if rc:
            failed.append(name)
    if failed:
        print("benchmarks that failed to run:", ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
