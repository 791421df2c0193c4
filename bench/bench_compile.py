"""Compile speed (issue 2, section 8).

1. Wall time of ``stp compile playbooks/paper/table2.tu`` as a subprocess,
   interpreter start-up included: the first run with an empty cache (cold), then
   the median of 10 runs with a warm cache. Target: < 0.3 s.
2. In-process compile time of a generated native playbook with 1,000 plays
   (5 roles each) and a playbook naming them all. Target: < 2 s.

Run: ``python bench/bench_compile.py`` (``make bench`` runs it via bench/run.py).
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TABLE2 = ROOT / "playbooks" / "paper" / "table2.tu"
STARTUP_TARGET_S = 0.3
BIG_TARGET_S = 2.0
RUNS = 10

VOCAB = """\
enum Possession { ours, theirs, nobody }
state possession: Possession
state n_own_active: int[0..5]
state ball_pos: point
const CIRCLERADIUS = 2
point GOAL = {0, 11}
point BALL_POS = ball_pos
zone ZONE_A = rect({-7, 3}, {-1, 9})
zone ZONE_B = rect({1, 3}, {7, 9})
pred ourBall = possession == ours hold 0.2
pred ball_y_gt(y: real) = BALL_POS.y > y
skill go_to_target(target: point)
skill position_in_zone(zone: zone, target: point)
tactic GoTo(target: point) {
  initial go
  state go { do go_to_target(target); on succeeded -> done; after 10 -> failed }
  success state done
  failure state failed
}
tactic Hold(zone: zone) {
  initial hold
  state hold { do position_in_zone(zone, GOAL); when !ourBall -> done }
  success state done
}
"""


def _command() -> list[str]:
    script = Path(sys.executable).with_name("stp")
    if script.exists():
        return [str(script)]
    return [sys.executable, "-m", "stp.cli"]


_CPU: list[float] = []


def _run_once(cmd: list[str], env: dict[str, str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    elapsed = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    _CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    return elapsed


def bench_table2() -> bool:
    """Subprocess wall times for Table 2; True if the warm median meets the target."""
    if not TABLE2.exists():
        print(f"table2: {TABLE2} does not exist; skipped")
        return True
    cmd = [*_command(), "compile", str(TABLE2)]
    cache = tempfile.mkdtemp(prefix="stp-bench-cache-")
    try:
        env = dict(os.environ, STP_CACHE_DIR=cache)
        cold = _run_once(cmd, env)
        warm = [_run_once(cmd, env) for _ in range(RUNS)]
    finally:
        shutil.rmtree(cache, ignore_errors=True)
    med = statistics.median(warm)
    cpu = statistics.median(_CPU[-RUNS:])
    ok = med < STARTUP_TARGET_S
    print(f"stp compile table2.tu (subprocess, start-up included): cold {cold * 1000:.0f} ms "
          f"({_CPU[-RUNS - 1] * 1000:.0f} ms CPU), "
          f"warm median of {RUNS} {med * 1000:.0f} ms (min {min(warm) * 1000:.0f}, "
          f"max {max(warm) * 1000:.0f}); CPU time median {cpu * 1000:.0f} ms; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    verdict = "met" if ok else f"MISSED by {(med - STARTUP_TARGET_S) * 1000:.0f} ms"
    print(f"target warm < {STARTUP_TARGET_S * 1000:.0f} ms: {verdict}")
    return ok


def generate_playbook(n_plays: int = 1000) -> str:
    """A native file with ``n_plays`` plays of 5 roles and a playbook naming them all."""
    out = [VOCAB]
    for i in range(n_plays):
        y = (i % 20) - 10
        out.append(f"""play P{i} {{
  pre ourBall && ball_y_gt({y}) && n_own_active >= {1 + i % 5}
  inv ourBall
  robots 1..5
  timeout {10 + i % 30}
  weight {1 + i % 7}.5
  done succeeded when BALL_POS.y > 10
  role 0 keeper {{ tactics GoTo(GOAL); target GOAL; pin 1 }}
  role 1 main {{ tactics GoTo(BALL_POS); target BALL_POS }}
  role 2 left {{ tactics Hold(ZONE_A); target {{-3, {y}}}; zone ZONE_A }}
  role 3 right {{ tactics Hold(ZONE_B); target {{3, {y}}}; zone ZONE_B }}
  role 4 back {{ tactics GoTo({{0, -CIRCLERADIUS}}) }}
}}
""")
    refs = "\n".join(f"  play P{i} weight {1 + i % 3}" for i in range(n_plays))
    out.append(f"playbook all {{\n  select weights\n  default P0\n{refs}\n}}\n")
    return "".join(out)


def bench_big() -> bool:
    """In-process compile time of the generated 1,000-play playbook."""
    sys.path.insert(0, str(ROOT))
    from stp.lang.ir.jsonform import dumps
    from stp.lang.loader import compile_file, parse_source

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "generated.stp"
        text = generate_playbook(1000)
        path.write_text(text, encoding="utf-8")
        times, json_times, cpu_times = [], [], []
        for _ in range(3):
            t0 = time.perf_counter()
            c0 = time.process_time()
            result = compile_file(path)
            cpu_times.append(time.process_time() - c0)
            t1 = time.perf_counter()
            dumps(result)
            t2 = time.perf_counter()
            if not result.ok:
                print(result.render_diagnostics()[:2000])
                raise RuntimeError("the generated playbook did not compile")
            times.append(t1 - t0)
            json_times.append(t2 - t1)
        parse_cpu = []
        for _ in range(3):
            c0 = time.process_time()
            parse_source(text, str(path))
            parse_cpu.append(time.process_time() - c0)
    med = statistics.median(times)
    print(f"1,000-play native playbook ({len(text) / 1024:.0f} KiB, {len(result.plays)} plays): "
          f"compile median {med * 1000:.0f} ms wall, {statistics.median(cpu_times) * 1000:.0f} ms CPU; "
          f"(of which parsing {statistics.median(parse_cpu) * 1000:.0f} ms CPU); "
          f"JSON output {statistics.median(json_times) * 1000:.0f} ms")
    ok = med < BIG_TARGET_S
    verdict = "met" if ok else f"MISSED by {(med - BIG_TARGET_S) * 1000:.0f} ms"
    print(f"target compile < {BIG_TARGET_S:.0f} s: {verdict}")
    return ok


def main() -> int:
    """Print the figures; 0 unless a benchmark could not run (a missed target is printed, not an error)."""
    rc = 0
    for bench in (bench_table2, bench_big):
        try:
            bench()
        except RuntimeError as exc:
            print(f"{bench.__name__} could not run: {exc}")
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
