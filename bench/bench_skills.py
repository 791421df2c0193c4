"""Per-call cost of every skill controller and decision function (run alone:
``python bench/bench_skills.py``).

The world models are taken from the attack scenario (zone 1, seed 8) after 1 s
and 3 s of play, so they hold a realistic number of robots. Each figure is the
best of five timing runs, in microseconds per call, plus the cost of one control
tick of the scripted team (4 robots) and of the scripted defenders (2 robots) on
world models already built (the sensing's own cost is not included).

Budget: at 200x real time and 20 Hz control, one control period (5 physics steps
and every robot's tick) has 250 us in all.
"""

from __future__ import annotations

import os
import sys
import timeit

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from stp.geometry import rect  # noqa: E402
from stp.robot import Value  # noqa: E402
from stp.sim.env import SimEnv  # noqa: E402
from stp.sim.opponents import DefendersPolicy  # noqa: E402
from stp.sim.robot_impl import SimRobot, skill_config_for  # noqa: E402
from stp.sim.scenarios import Attack  # noqa: E402
from stp.sim.scripted import ScriptedPolicy  # noqa: E402
from stp.sim.teams import Team  # noqa: E402

ZONE = rect(-6.0, 2.0, -1.0, 8.0)
CALLS: dict[str, dict[str, Value]] = {
    "go_to_target": {"target": (3.0, 4.0)},
    "intercept_ball": {},
    "dribble_to": {"target": (0.0, 0.0)},
    "pass_to": {"receiver": 3},
    "pass_to_point": {"target": (2.0, 2.0)},
    "shoot_at_target": {"target": (0.0, 11.0)},
    "receive_pass": {},
    "block": {},
    "keep_goal": {},
    "mark": {"opponent": 0.0},
    "position_in_zone": {"zone": ZONE, "target": (-3.0, 5.0)},
    "stop": {},
}


def _best(fn: object, number: int) -> float:
    times = timeit.repeat(fn, number=number, repeat=5)  # type: ignore[arg-type]
    return min(times) / number * 1e6


def main() -> int:
    """Print the figures."""
    env = SimEnv(Attack(zone=1))
    env.reset(seed=8)
    cfg = skill_config_for(env)
    rows: list[tuple[str, float, float]] = []
    worlds = []
    for t_s in (1.0, 3.0):
        while env.t_s < t_s:
            env.step()
        worlds.append((env.observe(2), env))
    for name, args in CALLS.items():
        us = []
        for w, _ in worlds:
            r = SimRobot(2, cfg)
            r.observe(w)
            # (position_in_zone: the tick between searches; the search itself is
            # find_optimal_position below, run every 0.5 s.)
            us.append(_best(lambda r=r, n=name, a=args: r.run_skill(n, a), 2000))
        rows.append((name, us[0], us[1]))
    for name, args in (("choose_pass_receiver", {}), ("find_optimal_position", {"zone": ZONE})):
        us = []
        for w, _ in worlds:
            r = SimRobot(2, cfg, decision_refresh_s=0.0)
            r.observe(w)
            us.append(_best(lambda r=r, n=name, a=args: r.decide(n, a), 2000))
        rows.append((name + " (uncached)", us[0], us[1]))
    print(f"{'call':34s} {'t=1s':>9s} {'t=3s':>9s}   (us per call, best of 5)")
    for name, a, b in rows:
        print(f"{name:34s} {a:9.1f} {b:9.1f}")
    own, opp = ScriptedPolicy(), DefendersPolicy()
    own.reset(env, Team.OURS, None)
    opp.reset(env, Team.THEIRS, None)
    t_own = _best(lambda: own.act(env, Team.OURS), 1000)
    t_opp = _best(lambda: opp.act(env, Team.THEIRS), 1000)
    print(f"scripted team tick (4 robots): {t_own:.1f} us; defenders tick (2 robots): {t_opp:.1f} us"
          " (world models already built)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
