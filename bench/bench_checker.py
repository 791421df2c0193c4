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


def _env() -> dict[str, str]:
    """The environment of the timed ``stp`` processes. Python's bytecode cache is on,
    as in an installation: where the caller turned it off (``PYTHONDONTWRITEBYTECODE``),
    it goes to a folder of this benchmark's own, so that start-up is not timed
    compiling every module from source (about 0.4 s of ``stp lint``)."""
    env = dict(os.environ)
    if env.pop("PYTHONDONTWRITEBYTECODE", None) is not None or sys.flags.dont_write_bytecode:
        env.setdefault("PYTHONPYCACHEPREFIX", str(Path(tempfile.gettempdir()) / "stp-bench-pycache"))
    return env


def _run(args: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``stp`` process, start-up included; CPU is the
    child's user + system time (less noisy than wall on a shared machine)."""
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "stp.cli", *args], cwd=ROOT, check=False,
                   stdout=subprocess.DEVNULL, env=_env())
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system)
    return wall, cpu


LINT_RUNS = 5
"""Runs of ``stp lint playbooks/`` (the best and the median are printed)."""

START_UP = ("import time\nt = time.process_time()\n"
            "import stp.cli, stp.checker.cli_lint, stp.checker.run, stp.checker.report, "
            "stp.checker.config, stp.checker.locate, stp.lang.loader\n"
            "print(time.process_time() - t)\n")
"""What ``stp lint`` imports before it reads a file, timed in a fresh process."""


def _lint_playbooks() -> None:
    """``stp lint playbooks/``: best and median of :data:`LINT_RUNS` processes, then
    where the CPU time of one run goes (start-up in a fresh process, the rest in
    this one: compilation and each analysis)."""
    _run(["lint", "playbooks", "--format", "json", "-o", os.devnull])  # warm the caches
    ld = _load()
    runs = sorted((_run(["lint", "playbooks", "--format", "json", "-o", os.devnull])
                   for _ in range(LINT_RUNS)), key=lambda wc: wc[1])
    walls = sorted(w for w, _c in runs)
    best, med = runs[0][1], runs[len(runs) // 2][1]
    print(f"stp lint playbooks/ (start-up included), {LINT_RUNS} runs: CPU best {best:.2f} s, "
          f"median {med:.2f} s; wall best {walls[0]:.2f} s, median {walls[len(walls) // 2]:.2f} s; "
          f"{ld} -> {_load()}  [target < 1 s: {_verdict(best, 1.0)}]")
    proc = subprocess.run([sys.executable, "-c", START_UP], cwd=ROOT, env=_env(),
                          capture_output=True, text=True, check=True)
    start = float(proc.stdout)
    phases = _Phases()
    c0 = time.process_time()
    from stp.checker.cli_lint import lint_paths

    lint_paths([str(ROOT / "playbooks")])
    total = time.process_time() - c0
    phases.undo()
    print(f"  where the CPU time goes: imports {start:.2f} s (a fresh process); in this one, "
          f"{total:.2f} s: " + ", ".join(f"{k} {v:.2f}" for k, v in phases.seconds.items()))


class _Phases:
    """Adds up the CPU time of compilation and of each analysis of ``check_resolved``
    (and of z3's ``check`` inside them) while installed."""

    NAMES = (("stp.lang.loader", "compile_file", "compile"),
             ("stp.checker.run", "check_plays", "per-play checks"),
             ("stp.checker.run", "check_playbook", "playbook checks"),
             ("stp.checker.run", "check_tactics", "tactics"),
             ("stp.checker.run", "check_cross_roles", "cross-role product"),
             ("stp.checker.run", "check_disagreement", "consensus checks"),
             ("stp.checker.run", "play_shares", "rare-play shares"))

    def __init__(self) -> None:
        import importlib

        import z3

        self.seconds: dict[str, float] = {}
        self.saved: list[tuple[object, str, object]] = []
        for modname, attr, label in self.NAMES:
            self._wrap(importlib.import_module(modname), attr, label)
        self._wrap(z3.Solver, "check", "of all these, in z3's check")

    def _wrap(self, owner: object, attr: str, label: str) -> None:
        orig = getattr(owner, attr)
        self.seconds[label] = 0.0
        self.saved.append((owner, attr, orig))

        def timed(*args: object, **kw: object) -> object:
            c0 = time.process_time()
            try:
                return orig(*args, **kw)
            finally:
                self.seconds[label] += time.process_time() - c0

        setattr(owner, attr, timed)

    def undo(self) -> None:
        for owner, attr, orig in reversed(self.saved):
            setattr(owner, attr, orig)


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
    _lint_playbooks()
    timed = _Timed()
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
