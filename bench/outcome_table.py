"""The outcome table of docs/simulator.md: 40 seeded scripted attacks per zone.

Runs ``Attack(zone)`` with the scripted team against the scripted defenders, seeds
0..N-1, and prints the count of each outcome, plus how the runs whose ball started
within 1.5 m of a touch line ended. Measured, not tuned: nothing here feeds back
into the simulator. Usage: ``python bench/outcome_table.py [N]``.
"""

from __future__ import annotations

import collections
import sys

from stp.sim import Attack, SimEnv


def table(n: int = 40) -> dict[int, tuple[collections.Counter[str], int, int]]:
    """Per zone: outcome counts, balls started near a touch line, and of those lost."""
    out = {}
    for zone in (1, 2):
        counts: collections.Counter[str] = collections.Counter()
        near = near_lost = 0
        for seed in range(n):
            env = SimEnv(Attack(zone=zone))
            _, info = env.reset(seed=seed)
            x = info["placement"].ball_pos[0]
            while True:
                r = env.step()
                if r.terminated or r.truncated:
                    break
            o = r.outcome or "timeout"
            counts[o] += 1
            if abs(x) > env.field.half_width_m - 1.5:
                near += 1
                near_lost += o == "lost"
        out[zone] = (counts, near, near_lost)
    return out


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    for zone, (c, near, near_lost) in table(n).items():
        parts = ", ".join(f"{k} {c.get(k, 0)}" for k in ("goal", "attempt", "possession", "lost",
                                                         "timeout"))
        print(f"zone {zone}: {parts}; ball within 1.5 m of a touch line: {near_lost} of {near} lost")


if __name__ == "__main__":
    main()
