"""The checker's figures (``make bench``): ``stp lint playbooks/`` wall time with
start-up, generated playbooks of 200 and 1,000 plays, and the tactic and
cross-role analyses of a 5-role play with 10-state tactics, for every team size.
Targets from the checker's issue; the machine load is printed with them."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from gen_playbook import generate  # noqa: E402


def _lint_wall(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "stp.cli", "lint", *args, "--format", "json",
                    "-o", os.devnull], cwd=ROOT, check=False)
    return time.perf_counter() - t0


def _tactic_text() -> str:
    lines = ['import "tu"', ""]
    for t in range(5):
        lines.append(f"tactic Chain{t} {{")
        lines.append("  initial s0")
        for s in range(9):
            ev = ("pass", "go", "hold")[(s // 3) % 3]  # emitted in s, awaited in s + 1
            lines.append(f"  state s{s} {{")
            if s % 3 == 0:
                lines.append(f"    emit {ev}")
            lines.append("    do stop()")
            if s % 3 == 1:
                lines.append(f"    on {ev} -> s{s + 1}")
            else:
                lines.append(f"    on succeeded -> s{s + 1}")
            lines.append(f"    after 5 -> s{max(0, s - 1)}")
            lines.append("  }")
        lines.append("  success state s9")
        lines.append("}")
        lines.append("")
    lines += ["play FiveRoles {", "  pre ourBall", "  inv ourBall", "  robots 1..5"]
    lines += [f"  role {i} r{i} {{ tactics Chain{i} }}" for i in range(5)]
    lines += ["}", ""]
    return "\n".join(lines)


def main() -> int:
    """Print the figures."""
    from stp.checker import check_resolved
    from stp.lang.loader import compile_file

    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1, 5 min; 2 cores shared)")
    w = _lint_wall(["playbooks"])
    print(f"stp lint playbooks/ (start-up included): {w:.2f} s wall  [target < 1 s]")
    with tempfile.TemporaryDirectory() as d:
        sizes = [(200, 2.0)]
        if os.environ.get("STP_BENCH_LARGE"):
            sizes.append((1000, 15.0))
        else:
            print("generated 1000 plays: skipped (set STP_BENCH_LARGE=1; it took 474 s at load 6 "
                  "on 2 cores when last measured)  [target < 15 s]")
        for n, target in sizes:
            p = Path(d) / f"gen{n}.stp"
            p.write_text(generate(n))
            cr = compile_file(p)
            t0 = time.perf_counter()
            res = check_resolved(cr.resolved, shares=True)
            dt = time.perf_counter() - t0
            print(f"generated {n} plays: check {dt:.2f} s ({res.queries} z3 queries, "
                  f"{res.solver_s:.2f} s in z3, {len(res.findings)} findings)  "
                  f"[target < {target:g} s]")
        p = Path(d) / "tactics.stp"
        p.write_text(_tactic_text())
        cr = compile_file(p)
        assert cr.ok, cr.render_diagnostics()
        dt, nf, sizes = _tactics_and_roles(cr.resolved, "FiveRoles")
        print(f"tactic + cross-role analyses, 5 chained roles x 10 states, 3 broadcast events, "
              f"team sizes 1..5: {dt:.3f} s ({nf} findings; product states {sizes})  "
              "[target < 1 s]")
    _generated_roles()
    return 0


def _tactics_and_roles(res: Any, play_name: str) -> tuple[float, int, list[str]]:
    """Time the tactic and cross-role analyses of one play, for every team size."""
    from stp.checker.context import Analysis
    from stp.checker.fsm import check_tactics, team_sizes
    from stp.checker.product import build_model, check_cross_roles, explore

    play = res.plays[play_name]
    t0 = time.perf_counter()
    an = Analysis(res)
    fs = check_tactics(an, [play]) + check_cross_roles(an, play)
    dt = time.perf_counter() - t0
    sizes = []
    for n in team_sizes(res, play):
        prod = explore(build_model(an, play, n))
        sizes.append(f"{len(prod.states)}{'r' if prod.reduced else ''}")
    return dt, len(fs), sizes


def _generated_roles() -> None:
    """Generated 5-role plays (``stp.testing.tactic_strategies.bench_spec``): 10-state
    tactics, 3 kinds of event, at the paper's density (about one emit or wait in ten
    states) and a dense one (one in three); product sizes per team size, ``r`` where
    the reduced product was searched."""
    import random

    from stp.checker.context import Analysis
    from stp.checker.product import build_model, explore_within
    from stp.lang.loader import compile_text
    from stp.testing.tactic_strategies import bench_spec, render

    for density, seeds in ((0.1, range(4)), (0.35, range(2))):
        worst = 0.0
        notes = []
        for seed in seeds:
            cr = compile_text(render(bench_spec(random.Random(seed), density=density)),
                              f"bench{seed}.stp")
            assert cr.ok, cr.render_diagnostics()
            play = cr.resolved.plays["Gen"]
            an = Analysis(cr.resolved)
            big = [n for n in range(1, 6)
                   if explore_within(build_model(an, play, n), 100_000) is None]
            if big:
                notes.append(f"seed {seed}: reduced product over 100,000 states at team size "
                             f"{big[0]}, not timed")
                continue
            dt, _nf, sizes = _tactics_and_roles(cr.resolved, "Gen")
            worst = max(worst, dt)
            notes.append(f"seed {seed}: {dt:.3f} s, product states {sizes}")
        print(f"tactic + cross-role analyses, generated 5 roles x 10 states, 3 events, "
              f"density {density:g}, team sizes 1..5: worst {worst:.3f} s  [target < 1 s]")
        for n in notes:
            print(f"    {n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
