"""``stp agents`` over Zenoh: one simulator process and five agent processes on
loopback, the paper's Section 5 playbook, 10 simulated seconds of the zone-1 attack.

Prints the decision-cycle agreement statistics (cycles agreed, split, a play beside
the default play, fallbacks), the messages dropped by kind, and the lock-step rate:
control ticks per wall second after the processes started, and the real-time factor
of that part (the simulator waits for every live agent's command each tick, so the
rate is set by the slowest agent and by the machine's load). The Zenoh round trip
between two agent processes is ``bench_runtime``'s figure.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def main() -> int:
    """Print the figures."""
    from stp.runtime.cli_agents import summarise
    from stp.runtime.launcher import run_agents, run_in_process
    from stp.runtime.zenoh_transport import zenoh_available

    root = Path(__file__).resolve().parent.parent
    pb = str(root / "playbooks" / "paper" / "section5.stp")
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1, 5 min)")
    if not zenoh_available():
        print("stp agents: eclipse-zenoh not installed")
        return 0
    for label, run in (("zenoh, 6 processes", lambda: run_agents(pb, robots=5, duration_s=10.0)),
                       ("in process, SimulatedNetwork",
                        lambda: run_in_process(pb, robots=5, duration_s=10.0))):
        r = run()
        s = summarise(r)
        a = s["agreement"]
        sim = r.sim
        steady = max(1e-9, sim["wall_s"] - sim.get("start_s", 0.0))
        print(f"stp agents ({label}), 5 robots, attack zone 1, seed 0, 10 s: "
              f"{a['cycles']} cycles, agreed {a['agreed']}, split {a['split']}, "
              f"play beside default {a['mixed']}, fallbacks {a['fallback']}, "
              f"no play voted {a['no_play']}; dropped team {s['dropped']['team'] or 'none'}, "
              f"link {s['dropped']['link'] or 'none'}")
        print(f"  {sim['ticks']} control ticks in {steady:.2f} s wall after start-up "
              f"({sim['ticks'] / steady:.0f} ticks/s, {sim['t_s'] / steady:.1f}x real time; "
              f"start-up {sim.get('start_s', 0.0):.1f} s; deadlines missed "
              f"{sum(s['missed_deadlines'].values())})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
