"""The evaluators (run alone: ``python bench/bench_eval.py``).

Figures: every precondition and invariant of the playbook ``section5`` of
``playbooks/paper/section5.stp`` (its two plays and the default play, 6
conditions), evaluated on one world state of a zone-1 attack:

- the fast evaluator (``stp.semantics.fast``): target under 20 us for all of them;
- the reference evaluator (``stp.semantics.reference``, exact): reported, no target;
- resolution of the compiled playbook (``CompileResult.resolved``), once.

Each figure is the best of five timing runs, with the machine's load average.
"""

from __future__ import annotations

import os
import platform
import sys
import time
import timeit

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from stp.lang.loader import compile_file  # noqa: E402
from stp.semantics import Context, HoldTimers, compile_expr, evaluate, held_predicates  # noqa: E402
from stp.world import BallState, Possession, RobotState, WorldState  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
TARGET_US = 20.0


def main() -> int:
    """Print the figures; 0 even when a target is missed (the figure says so)."""
    path = os.path.join(ROOT, "playbooks", "paper", "section5.stp")
    result = compile_file(path)
    t0 = time.perf_counter()
    res = result.resolved
    resolve_ms = (time.perf_counter() - t0) * 1000
    pb = res.playbook("section5")
    names = [n for n, _ in pb.plays] + ([pb.default_play] if pb.default_play else [])
    exprs = [e for n in names for e in (res.plays[n].precondition, res.plays[n].invariant)]
    own = tuple(RobotState(i, (float(i) - 1.5, -6.0 + i), 1.57) for i in range(4))
    opp = (RobotState(0, (0.5, -4.0), -1.57), RobotState(1, (-1.0, -2.0), -1.57))
    world = WorldState(12.0, BallState((1.2, -5.1), (0.4, 0.1)), own, opp, Possession.OURS)
    holds = HoldTimers()
    holds.update(11.0, {p: True for p in held_predicates(exprs)})
    ctx = Context(world, holds=holds)
    fast = [compile_expr(e) for e in exprs]

    def run_fast() -> None:
        for f in fast:
            f(ctx)

    def run_ref() -> None:
        for e in exprs:
            evaluate(e, ctx)

    n = 20000
    fast_us = min(timeit.repeat(run_fast, number=n, repeat=5)) / n * 1e6
    m = 200
    ref_us = min(timeit.repeat(run_ref, number=m, repeat=5)) / m * 1e6
    load = os.getloadavg()[0]
    print(f"machine: {platform.node()} ({os.cpu_count()} cores), load average {load:.1f}")
    print(f"resolution of section5.stp: {resolve_ms:.1f} ms (once per compilation)")
    verdict = "met" if fast_us < TARGET_US else f"MISSED by {fast_us / TARGET_US - 1:.0%}"
    print(f"fast evaluator, {len(exprs)} pre/inv of `section5`: {fast_us:.2f} us "
          f"(target < {TARGET_US:.0f} us: {verdict})")
    print(f"reference evaluator (exact), same conditions: {ref_us:.0f} us (no target)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
