"""The attack experiment's speed (``make bench``; run alone:
``python bench/bench_experiment.py [--large]``).

Prints:

(a) the paper's full experiment (2 zones x 2 arms x 60 attacks) with ``--jobs 2``
    and the local backend, attacks only (no figures or replays), into a fresh
    folder: wall seconds, target < 45 s; the rate target, "at least 165 simulated
    seconds per wall second plus at most 8 s of fixed cost", i.e. an allowed wall
    time of ``8 s + simulated s / 165``, printed with whether the run met it; the
    fixed cost of the first attack in the process (imports and compilation), for
    reference; the CPU seconds of the workers, which do not depend on other load;
(b) attacks per second per core (from the workers' CPU time) and the mean
    simulated length of an attack per outcome;
(c) with ``--large`` (or ``STP_BENCH_LARGE=1``): 1,000 attacks per zone and arm
    (4,000 attacks), target < 10 minutes; otherwise an estimate from (a).

The machine is shared: the load is printed with the figures, and wall figures
under load say little about an idle machine; the CPU figures say more.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from stp.experiments.config import AttackConfig  # noqa: E402
from stp.experiments.driver import run_attacks  # noqa: E402
from stp.experiments.store import STORE_NAME, Store  # noqa: E402

WALL_TARGET_S = 45.0
SIM_RATE_TARGET = 165.0
FIXED_COST_S = 8.0
LARGE_TARGET_S = 600.0


def allowed_wall(sim_s: float) -> float:
    """The wall time the rate target allows for ``sim_s`` simulated seconds: at least
    ``SIM_RATE_TARGET`` simulated seconds per wall second plus at most
    ``FIXED_COST_S`` of fixed cost."""
    return FIXED_COST_S + sim_s / SIM_RATE_TARGET


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run(attacks: int, jobs: int) -> tuple[float, float, float, list]:
    cfg = AttackConfig(attacks=attacks)
    with tempfile.TemporaryDirectory() as tmp:
        c0 = _children_cpu()
        t0 = time.perf_counter()
        s = run_attacks(cfg, Path(tmp), jobs=jobs, progress=False, lint=False, write=False)
        wall = time.perf_counter() - t0
        cpu = _children_cpu() - c0
        with Store.open_existing(Path(tmp) / STORE_NAME) as st:
            rows = list(st.results())
    return wall, cpu, s.sim_s, rows


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--large", action="store_true", help="also run 1,000 attacks per zone and arm")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv if argv is not None else [])
    large = args.large or os.environ.get("STP_BENCH_LARGE") == "1"
    load = os.getloadavg()
    print(f"machine {platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs, load "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}); python {sys.version.split()[0]}; "
          f"--jobs {args.jobs}, local backend")
    t0 = time.perf_counter()
    _run(1, 1)
    fixed = time.perf_counter() - t0
    wall, cpu, sim, rows = _run(60, args.jobs)
    n = len(rows)
    rate = sim / wall
    ok_wall = wall < WALL_TARGET_S
    allowed = allowed_wall(sim)
    ok_rate = wall <= allowed
    print(f"(a) 2 zones x 2 arms x 60 attacks: {wall:.1f} s wall "
          f"[{'meets' if ok_wall else 'misses'} < {WALL_TARGET_S:.0f} s"
          f"{'' if ok_wall else f' by {wall - WALL_TARGET_S:.1f} s'}]; {sim:.0f} simulated s, "
          f"{rate:.0f} simulated s per wall s")
    print(f"    rate target: allowed wall {FIXED_COST_S:.0f} s + {sim:.0f} / "
          f"{SIM_RATE_TARGET:.0f} = {allowed:.1f} s [{'meets' if ok_rate else 'misses'}"
          f"{f' by {wall - allowed:.1f} s' if not ok_rate else ''}]; fixed cost of the first "
          f"attack in this process (imports, compilation) {fixed:.1f} s")
    print(f"    workers' CPU: {cpu:.1f} s, so {sim / cpu:.0f} simulated s per CPU s; on an idle "
          f"machine with {args.jobs} cores about {cpu / args.jobs + fixed:.0f} s wall")
    print(f"(b) {n / cpu:.2f} attacks per CPU second (per core); mean simulated length:")
    for o in ("goal", "attempt", "possession", "lost"):
        d = [r.duration_s for r in rows if r.outcome == o]
        if d:
            print(f"      {o:10s} {statistics.mean(d):5.1f} s  ({len(d)} attacks)")
    if large:
        wall_l, cpu_l, sim_l, rows_l = _run(1000, args.jobs)
        print(f"(c) 4,000 attacks: {wall_l:.0f} s wall [{'meets' if wall_l < LARGE_TARGET_S else 'misses'}"
              f" < {LARGE_TARGET_S:.0f} s], workers' CPU {cpu_l:.0f} s")
    else:
        est = 4000 / n * wall
        print(f"(c) 4,000 attacks: not run (use --large); estimate from (a) at this load "
              f"{est:.0f} s wall, {4000 / n * cpu / args.jobs:.0f} s on an idle machine "
              f"[target < {LARGE_TARGET_S:.0f} s]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
