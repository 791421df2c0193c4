"""Recording, replay and snapshot costs (printed by ``make bench``).

Figures: the attack scenario's real-time factor without and with a recording
(every 2nd step), the recording's overhead, file size, load time, and the time
to write the HTML replay and a PNG snapshot. No targets: these are reported so
that a slow recorder is noticed (the simulator's own targets are in bench_sim).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path


def _best(f, n: int = 3) -> float:  # type: ignore[no-untyped-def]
    best = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> int:
    """Print the figures; returns 0."""
    from stp.sim.env import SimEnv
    from stp.sim.recording import load_recording
    from stp.sim.render import render_recording_png
    from stp.sim.replay_html import write_replay_html
    from stp.sim.runner import run_simulation
    from stp.sim.scenarios import Attack

    duration = 30.0
    with tempfile.TemporaryDirectory(prefix="stp-bench-") as d:
        rec = Path(d) / "x.rec"
        bare = _best(lambda: run_simulation(SimEnv(Attack()), seed=1, duration_s=duration))
        recorded = _best(lambda: run_simulation(SimEnv(Attack()), seed=1, duration_s=duration,
                                                record_path=rec, sample_every=2))
        size = rec.stat().st_size
        t_load = _best(lambda: load_recording(rec))
        recording = load_recording(rec)
        html = Path(d) / "x.html"
        t_html = _best(lambda: write_replay_html(recording, html))
        png = Path(d) / "x.png"
        t_png = _best(lambda: render_recording_png(recording, png, time_s=10.0), n=2)
        n = len(recording.frames)
        print(f"attack {duration:.0f} s, no recording:        {duration / bare:7.0f}x real time")
        print(f"attack {duration:.0f} s, recording every 2nd: {duration / recorded:7.0f}x real time "
              f"(overhead {100 * (recorded / bare - 1):.0f} %)")
        print(f"recording: {n} frames, {size / 1024:.0f} KiB ({size / n:.0f} B/frame), "
              f"load {t_load * 1e3:.0f} ms ({n / t_load:.0f} frames/s)")
        print(f"HTML replay: {html.stat().st_size / 1024:.0f} KiB, written in {t_html * 1e3:.0f} ms")
        print(f"PNG snapshot: {png.stat().st_size / 1024:.0f} KiB, drawn in {t_png * 1e3:.0f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
