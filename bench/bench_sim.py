"""Simulator speed (``make bench``; run alone: ``python bench/bench_sim.py``).

Prints, on one core, headless:

(a) the attack scenario (4 attackers with the scripted skills, 2 scripted
    defenders, the ball; noisy, delayed sensing; control every 5th 10 ms step):
    real-time factor, target >= 200x;
(b) in the same run, bare pymunk stepping the same bodies and joints (field
    walls, posts, nets, ball with its rolling-resistance joint, 6 robots each tied
    to a kinematic control body by a pivot and a gear joint, as
    :class:`stp.sim.physics.Physics` builds them) at the same 10 ms physics step,
    with a trivial Python velocity command per robot each step: steps per second,
    and how many times slower the full simulator is, target <= 2.5x;
(c) the 11 v 11 scene: real-time factor (reported, no target).

Times are the process's CPU seconds (one core; other load on a shared machine
does not count). Each figure is the best of ``--repeat`` runs, with the median
next to it.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable

import pymunk

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from stp.robot import Command  # noqa: E402
from stp.sim.env import SimConfig, SimEnv  # noqa: E402
from stp.sim.field import FieldGeometry, MSL_22x14  # noqa: E402
from stp.sim.physics import PhysicsConfig  # noqa: E402
from stp.sim.scenarios import Attack, Placement, eleven_v_eleven  # noqa: E402

_clock = time.process_time
"""CPU time of this (single-threaded) process: "one core", and not distorted by
other load on a shared machine."""

RTF_TARGET = 200.0
RATIO_TARGET = 2.5


def run_env(scenario: Attack | object, seeds: range, sim_seconds: float,
            config: SimConfig | None = None) -> tuple[float, int]:
    """Wall seconds spent in ``step`` and the steps taken, over ``seeds`` runs of
    ``sim_seconds`` each (runs continue past their outcome, as ``--duration`` does)."""
    wall = 0.0
    steps = 0
    for seed in seeds:
        env = SimEnv(scenario, config)  # type: ignore[arg-type]
        env.reset(seed=seed)
        n = int(round(sim_seconds / env.dt_s))
        step = env.step
        t0 = _clock()
        for _ in range(n):
            step()
        wall += _clock() - t0
        steps += n
    return wall, steps


def bare_space(g: FieldGeometry, placement: Placement, cfg: PhysicsConfig,
               ) -> tuple[pymunk.Space, list[pymunk.Body]]:
    """The same bodies and joints as :class:`stp.sim.physics.Physics` builds (the
    ball's rolling-resistance pivot; per robot a kinematic control body with a pivot
    and a gear joint), with no callbacks, no handler and no sub-steps: plain pymunk.
    Returns the space and the robots' control bodies (the command goes to them)."""
    space = pymunk.Space()
    space.iterations = cfg.iterations
    space.collision_slop = cfg.collision_slop_m
    st = space.static_body
    wx, wy = g.wall_half_extents
    corners = [(-wx, -wy), (wx, -wy), (wx, wy), (-wx, wy)]
    shapes: list[pymunk.Shape] = [pymunk.Segment(st, corners[k], corners[(k + 1) % 4],
                                                 cfg.wall_radius_m) for k in range(4)]
    gw, hl = g.goal_width_m / 2 + g.post_radius_m, g.half_length_m
    for side in (1, -1):
        shapes += [pymunk.Circle(st, g.post_radius_m, c) for c in g.post_centres(side)]
        yb = side * (hl + g.goal_depth_m)
        shapes += [pymunk.Segment(st, a, b, 0.02) for a, b in (
            ((-gw, side * hl), (-gw, yb)), ((-gw, yb), (gw, yb)), ((gw, yb), (gw, side * hl)))]
    for s in shapes:
        s.elasticity = 0.5
    space.add(*shapes)
    ball = pymunk.Body(cfg.ball.mass_kg, math.inf)
    ball.position = placement.ball_pos
    bs = pymunk.Circle(ball, cfg.ball.radius_m)
    bs.elasticity = 1.0
    space.add(ball, bs)
    roll = pymunk.PivotJoint(st, ball, (0.0, 0.0), (0.0, 0.0))
    roll.max_bias, roll.max_force = 0.0, cfg.ball.mass_kg * cfg.ball.rolling_decel_mps2
    space.add(roll)
    bodies = []
    for r in placement.robots:
        b = pymunk.Body(35.0, pymunk.moment_for_box(35.0, (0.52, 0.52)))
        b.position, b.angle = r.pos, r.heading
        s = pymunk.Poly.create_box(b, (0.52, 0.52))
        s.elasticity = 0.3
        ctrl = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        ctrl.position = r.pos
        pivot = pymunk.PivotJoint(ctrl, b, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias, pivot.max_force = 0.0, 35.0 * 3.0
        gear = pymunk.GearJoint(ctrl, b, 0.0, 1.0)
        gear.max_bias, gear.max_force = 0.0, b.moment * 2.0
        space.add(b, s, ctrl, pivot, gear)
        bodies.append(ctrl)
    return space, bodies


def run_bare(placement: Placement, steps: int, dt: float) -> float:
    """Wall seconds for ``steps`` bare steps with a trivial velocity command per robot
    (a fixed velocity whose direction flips every 2 s)."""
    space, bodies = bare_space(MSL_22x14, placement, PhysicsConfig())
    cmds = [(math.cos(k * 1.3), math.sin(k * 1.3)) for k in range(len(bodies))]
    flip = int(round(2.0 / dt))
    t0 = _clock()
    for n in range(steps):
        sgn = 1.0 if (n // flip) % 2 == 0 else -1.0
        for b, (vx, vy) in zip(bodies, cmds, strict=True):
            b.velocity = (sgn * vx, sgn * vy)
            b.angular_velocity = 0.0
        space.step(dt)
    return _clock() - t0


def run_core(placement: Placement, steps: int) -> float:
    """Wall seconds for ``steps`` simulator steps with no skills and no policies: the
    same trivial command per robot each step as the bare loop, through
    ``SimEnv.step`` (sensing, ball handler, referee and possession all running)."""
    env = SimEnv(Attack(zone=1), own_policy=None, opp_policy=None)
    env.reset(seed=0, options={"placement": placement})
    flip = int(round(2.0 / env.dt_s))
    ours = [rid for t, rid in env.robots if t.value == "ours"]
    theirs = [rid for t, rid in env.robots if t.value == "theirs"]
    cmds = []
    for sgn in (1.0, -1.0):
        c = [Command(vel=(sgn * math.cos(k * 1.3), sgn * math.sin(k * 1.3)), omega=0.0)
             for k in range(len(env.robots))]
        cmds.append(({rid: c[k] for k, rid in enumerate(ours)},
                     {rid: c[len(ours) + k] for k, rid in enumerate(theirs)}))
    step = env.step
    t0 = _clock()
    for n in range(steps):
        a, b = cmds[(n // flip) % 2]
        step(a, b)
    return _clock() - t0


def _best(fn: Callable[[], float], repeat: int) -> tuple[float, float]:
    vals = [fn() for _ in range(repeat)]
    return max(vals), statistics.median(vals)


def _verdict(ok: bool, by: str = "") -> str:
    return "target met" if ok else f"target MISSED{' by ' + by if by else ''}"


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--runs", type=int, default=8, help="attack runs (seeds) per repetition")
    ap.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per run")
    args = ap.parse_args(argv if argv is not None else [])
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    print(f"machine {platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs, load "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}); python {sys.version.split()[0]}, "
          f"pymunk {pymunk.version}; single-threaded, timed in process CPU seconds")
    dt = PhysicsConfig().dt_s

    def attack() -> float:
        wall, steps = run_env(Attack(zone=1), range(args.runs), args.seconds)
        return steps * dt / wall

    rtf, rtf_med = _best(attack, args.repeat)
    sps = rtf / dt
    print(f"(a) attack, 4 scripted attackers + 2 defenders: {rtf:7.0f}x real time "
          f"(median {rtf_med:.0f}x; {sps:,.0f} steps/s at dt = {dt * 1000:.0f} ms, "
          f"control every 5th step)  "
          f"[{_verdict(rtf >= RTF_TARGET, f'{100 * (1 - rtf / RTF_TARGET):.0f}%')}: "
          f">= {RTF_TARGET:.0f}x]")

    placement = Attack(zone=1).place(__import__("numpy").random.default_rng(0))
    n_bare = 20000

    def bare() -> float:
        return n_bare / run_bare(placement, n_bare, dt)

    bare_sps, bare_med = _best(bare, args.repeat)
    ratio = bare_sps / sps
    print(f"(b) bare pymunk, same bodies, same step, trivial command: {bare_sps:,.0f} steps/s "
          f"(median {bare_med:,.0f}); the simulator is {ratio:.2f}x slower  "
          f"[{_verdict(ratio <= RATIO_TARGET, f'a factor {ratio / RATIO_TARGET:.1f}')}: "
          f"<= {RATIO_TARGET}x]")

    def core() -> float:
        return n_bare / run_core(placement, n_bare)

    core_sps, core_med = _best(core, args.repeat)
    print(f"    for reference: the simulator core alone (no skills; the same trivial command "
          f"each step through SimEnv.step): {core_sps:,.0f} steps/s (median {core_med:,.0f}), "
          f"{bare_sps / core_sps:.2f}x slower than bare")

    def attack10() -> float:
        wall, steps = run_env(Attack(zone=1), range(args.runs), args.seconds,
                              SimConfig(control_every=10))
        return steps * dt / wall

    rtf10, rtf10_med = _best(attack10, args.repeat)
    print(f"    for reference: the attack with control every 10th step (10 Hz): {rtf10:.0f}x "
          f"real time (median {rtf10_med:.0f}x), {bare_sps / (rtf10 / dt):.2f}x slower than bare")

    def eleven() -> float:
        wall, steps = run_env(eleven_v_eleven(), range(1), 10.0)
        return steps * dt / wall

    rtf11, rtf11_med = _best(eleven, args.repeat)
    print(f"(c) 11 v 11 scene, scripted teams: {rtf11:7.0f}x real time (median {rtf11_med:.0f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
