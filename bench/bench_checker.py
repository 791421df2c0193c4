"""The checker's figures (``make bench``): ``stp lint playbooks/`` with start-up,
generated playbooks of 200 and 1,000 plays, ``stp diff`` of two versions of the
200-play playbook, and the tactic and cross-role analyses of a 5-role play with
10-state tactics, for every team size. Targets from the checker's issue; each
figure is printed with wall and CPU time and the machine load when it was taken
(the machine is shared: CPU time is the steadier figure, and the verdict uses it)."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from gen_playbook import generate  # noqa: E402


def _run(args: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``stp`` process, start-up included; CPU is the
    child's user + system time (less noisy than wall on a shared machine)."""
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "stp.cli", *args], cwd=ROOT, check=False,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system)
    return wall, cpu


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load {one:.1f}/{five:.1f}"


def _verdict(cpu: float, target: float) -> str:
    if cpu <= target:
        return f"met by {target - cpu:.2f} s on CPU"
    return f"missed by {cpu - target:.2f} s on CPU ({cpu / target:.1f}x)"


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


class _Timed:
    """Wraps ``stp.checker.run.check_disagreement`` (the consensus checks) to add up
    its wall time and solver queries inside a whole check."""

    def __init__(self) -> None:
        import stp.checker.run as run

        self.run = run
        self.orig = run.check_disagreement
        self.seconds = 0.0
        self.queries = 0
        self.findings = 0
        run.check_disagreement = self  # type: ignore[assignment]

    def __call__(self, *args: object, **kw: object) -> object:
        t0 = time.perf_counter()
        out, q = self.orig(*args, **kw)  # type: ignore[arg-type]
        self.seconds += time.perf_counter() - t0
        self.queries += q
        self.findings += len(out)
        return out, q

    def reset(self) -> None:
        self.seconds, self.queries, self.findings = 0.0, 0, 0

    def words(self) -> str:
        return (f"consensus-fragility + chattering {self.seconds:.2f} s ({self.queries} z3 "
                f"queries, {self.findings} findings)")


def main() -> int:
    """Print the figures."""
    from stp.checker import check_resolved
    from stp.lang.loader import compile_file

    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1, 5 min; 2 cores shared)")
    ld = _load()
    w, c = _run(["lint", "playbooks", "--format", "json", "-o", os.devnull])
    print(f"stp lint playbooks/ (start-up included): {w:.2f} s wall, {c:.2f} s CPU, {ld}  "
          f"[target < 1 s: {_verdict(c, 1.0)}]")
    timed = _Timed()
    from stp.checker.cli_lint import lint_paths

    t0 = time.perf_counter()
    lint_paths([str(ROOT / "playbooks")])
    print(f"  of which, in-process ({time.perf_counter() - t0:.2f} s without start-up): "
          f"{timed.words()}")
    with tempfile.TemporaryDirectory() as d:
        sizes = [(200, 2.0)]
        if os.environ.get("STP_BENCH_LARGE"):
            sizes.append((1000, 15.0))
        else:
            print("generated 1000 plays: skipped (set STP_BENCH_LARGE=1)  [target < 15 s]")
        for n, target in sizes:
            p = Path(d) / f"gen{n}.stp"
            p.write_text(generate(n))
            cr = compile_file(p)
            ld = _load()
            timed.reset()
            t0 = time.perf_counter()
            c0 = time.process_time()
            res = check_resolved(cr.resolved, shares=True)
            dt = time.perf_counter() - t0
            dc = time.process_time() - c0
            print(f"generated {n} plays: check {dt:.2f} s wall, {dc:.2f} s CPU, {ld} "
                  f"({res.queries} z3 queries, {res.solver_s:.2f} s in z3, "
                  f"{len(res.findings)} findings)  [target < {target:g} s: {_verdict(dc, target)}]")
            print(f"  of which {timed.words()}")
            w, c = _run(["lint", str(p), "--format", "json", "-o", os.devnull])
            print(f"  stp lint of it, start-up and report included: {w:.2f} s wall, "
                  f"{c:.2f} s CPU, {_load()}")
        old, new = Path(d) / "old200.stp", Path(d) / "new200.stp"
        old.write_text(generate(200))
        new.write_text(generate(200, variant=7))
        ld = _load()
        w, c = _run(["diff", str(old), str(new), "--format", "json"])
        print(f"stp diff of two versions of the 200-play playbook (every 7th zone moved): "
              f"{w:.2f} s wall, {c:.2f} s CPU, {ld}  [target < 5 s: {_verdict(c, 5.0)}]")
    _cross_roles()
    return 0


BUDGET = 50_000
"""Reduced product states per team size beyond which a play is reported, not timed."""


def _case(text: str, play_name: str) -> str:
    """Time the tactic and cross-role analyses of one play for every team size, or say
    at which team size the reduced product exceeds :data:`BUDGET` states."""
    from stp.checker.context import Analysis
    from stp.checker.fsm import check_tactics, team_sizes
    from stp.checker.product import build_model, check_cross_roles, explore_within
    from stp.lang.loader import compile_text

    cr = compile_text(text, "bench.stp")
    assert cr.ok, cr.render_diagnostics()
    res = cr.resolved
    play = res.plays[play_name]
    an = Analysis(res)
    sizes = []
    for n in team_sizes(res, play):
        prod = explore_within(build_model(an, play, n), BUDGET)
        if prod is None:
            return (f"reduced product over {BUDGET:,} states at team size {n} (sizes so far "
                    f"{sizes}): not timed, target missed")
        sizes.append(len(prod.states))
    t0 = time.perf_counter()
    an = Analysis(res)
    fs = check_tactics(an, [play]) + check_cross_roles(an, play)
    dt = time.perf_counter() - t0
    return f"{dt:.3f} s ({len(fs)} findings; reduced product states per team size {sizes})"


def _cross_roles() -> None:
    """5-role plays with 10-state tactics and 3 kinds of event, every team size: the
    chain of broadcast events (:func:`_tactic_text`) and plays generated by
    ``stp.testing.tactic_strategies.bench_spec`` at the paper's density of emits and
    waits (about one in ten states) and a dense one (one in three)."""
    import random

    from stp.testing.tactic_strategies import bench_spec, render

    print("tactic + cross-role analyses, 5 roles x 10 states, 3 events, team sizes 1..5  "
          "[target < 1 s each]")
    print(f"    chain of broadcast events: {_case(_tactic_text(), 'FiveRoles')}")
    for density, seeds in ((0.1, range(4)), (0.35, range(2))):
        for seed in seeds:
            text = render(bench_spec(random.Random(seed), density=density))
            print(f"    generated, density {density:g}, seed {seed}: {_case(text, 'Gen')}")


if __name__ == "__main__":
    sys.exit(main())
