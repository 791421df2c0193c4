"""Runtime figures (run alone: ``python bench/bench_runtime.py``).

1. One agent's decision cycle without the playbook evaluator (not on main yet):
   the vote and tally (:meth:`AgreementNode.advance`) plus role assignment
   (cost matrix and Hungarian), with 5 robots / 5 roles and with 11 / 11; and,
   reported separately, message authentication: encoding one beacon and
   accepting the teammates' beacons of one tick (HMAC check, JSON validation,
   replay window). Median of many calls, microseconds.
2. Role switches per minute under noisy sensing, with and without hysteresis.
3. Zenoh round trip between two processes on loopback: median and p99.

Targets (issue 9): the decision cycle (selection, vote, assignment) under 100 us
with 5 robots and under 300 us with 11 (the attack's figure 4 has selection, with
4 robots); a control tick of the simulator and 4 agents within 500 us; a full
attack at 100x real time on one core.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from stp.runtime.agreement import QuorumMode  # noqa: E402
from stp.runtime.assignment import Assignment, RoleSpec, assign, cost_matrix  # noqa: E402
from stp.runtime.messages import encode  # noqa: E402
from stp.runtime.node import AgreementNode, NodeConfig  # noqa: E402
from stp.runtime.selection import PlayOption, SelectionSpec, View  # noqa: E402

KEY = b"bench key"
PB = "0123456789abcdef"


def _median_us(fn, reps: int) -> float:  # type: ignore[no-untyped-def]
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        fn()
        ts.append(time.perf_counter_ns() - t0)
    return statistics.median(ts) / 1000.0


def decision_cycle(n: int) -> dict[str, float]:
    """Median costs for a team of ``n``."""
    spec = SelectionSpec((PlayOption("AttackWithThree"), PlayOption("AttackZone2")), default_play="D")
    cfg = NodeConfig(tuple(range(n)), spec, KEY, PB, mode=QuorumMode.ROSTER)
    nodes = [AgreementNode(cfg, i, 1) for i in range(n)]
    view = View(frozenset({"AttackWithThree"}), frozenset({"AttackWithThree"}))
    rng = np.random.default_rng(1)
    pos = {i: (float(rng.uniform(-7, 7)), float(rng.uniform(-11, 11))) for i in range(n)}
    roles = [RoleSpec(j, (float(rng.uniform(-7, 7)), float(rng.uniform(-11, 11)))) for j in range(n)]
    robots = list(range(n))
    for nd in nodes:
        nd.advance(0, view)
    me = nodes[0]
    cyc = [1]
    frames: list[bytes] = []

    def vote_and_tally() -> None:
        me.advance(cyc[0], view)
        cyc[0] += 1

    def assignment() -> None:
        assign(robots, roles, cost_matrix(robots, pos, roles))

    def make_frames() -> None:
        frames.clear()
        for nd in nodes[1:]:
            nd.advance(cyc[0], view)
            frames.append(nd.frame(assignment=tuple(range(n))))

    def receive() -> None:
        me.receive(frames)

    out = {"vote_tally_us": _median_us(vote_and_tally, 3000),
           "assignment_us": _median_us(assignment, 3000)}
    rec = []
    for _ in range(2000):
        make_frames()
        t0 = time.perf_counter_ns()
        receive()
        rec.append(time.perf_counter_ns() - t0)
    out["accept_peers_us"] = statistics.median(rec) / 1000.0
    b = me.beacon(assignment=tuple(range(n)))
    out["encode_one_us"] = _median_us(lambda: encode(b, KEY), 3000)
    out["frame_bytes"] = float(len(encode(b, KEY)))
    return out


def role_switches(noise_m: float, switch_mm: int, layouts: int = 100, seconds: float = 60.0,
                  rate_hz: float = 10.0) -> float:
    """Mean role changes per minute for 5 robots standing still at random spots
    while their positions are observed with Gaussian noise of ``noise_m``."""
    rng = np.random.default_rng(7)
    total = 0
    for _ in range(layouts):
        true = {i: (float(rng.uniform(-7, 7)), float(rng.uniform(-11, 11))) for i in range(5)}
        roles = [RoleSpec(j, (float(rng.uniform(-7, 7)), float(rng.uniform(-11, 11)))) for j in range(5)]
        prev: Assignment | None = None
        for _ in range(int(seconds * rate_hz)):
            seen = {i: (p[0] + float(rng.normal(0, noise_m)), p[1] + float(rng.normal(0, noise_m)))
                    for i, p in true.items()}
            a = assign(list(range(5)), roles, cost_matrix(list(range(5)), seen, roles),
                       previous=prev, switch_cost=switch_mm)
            if prev is not None:
                total += sum(1 for r, rob in a.roles if prev.robot_of(r) != rob)
            prev = a
    return total / layouts / (seconds / 60.0)


def zenoh_round_trip(count: int = 2000) -> tuple[float, float] | None:
    """Median and p99 round trip (us) of one frame to an echo process and back."""
    from stp.runtime.zenoh_transport import ZenohTransport, zenoh_available

    if not zenoh_available():
        return None
    import socket

    def port() -> int:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            return int(s.getsockname()[1])

    ea, eb = f"tcp/127.0.0.1:{port()}", f"tcp/127.0.0.1:{port()}"
    child = subprocess.Popen([sys.executable, "-m", "stp.runtime._zenoh_peer", "echo", "1", eb, ea,
                              "60"], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None
        json.loads(child.stdout.readline())
        tr = ZenohTransport(0, listen=[ea], connect=[eb])
        spec = SelectionSpec((PlayOption("A"),))
        node = AgreementNode(NodeConfig((0, 1), spec, KEY, PB), 0, 1)
        node.advance(0, View())
        for _ in range(200):  # wait for the link
            tr.send(b"warm")
            if tr.receive_wait(0.05):
                break
        rtts = []
        for _ in range(count):
            f = node.frame()
            t0 = time.perf_counter_ns()
            tr.send(f)
            while f not in tr.receive_wait(1.0):
                if time.perf_counter_ns() - t0 > 2e9:
                    break
            rtts.append(time.perf_counter_ns() - t0)
        tr.close()
    finally:
        child.kill()
        child.wait()
    rtts.sort()
    return statistics.median(rtts) / 1000.0, rtts[int(0.99 * len(rtts))] / 1000.0


def attack_speed(seeds: tuple[int, ...] = (1, 2, 4, 5, 7, 8)) -> dict[str, float]:
    """Full attacks from zone 1 (4 agents over SimulatedNetwork against the 2
    scripted defenders, Section 5 playbook, the experiment's sensing): the
    real-time factor by wall and by CPU time of this process, and medians of one
    agent tick (microseconds) split into its parts: receiving and authenticating
    the teammates' frames, encoding and authenticating its own, executing its
    tactic (interpreter and the simulator's skill), and the rest, which is the
    decision cycle proper (hold timers, the playbook's conditions, vote and tally,
    role assignment, event bookkeeping, the annotation)."""
    from stp.lang.loader import compile_file
    from stp.runtime.agent import Agent, AgentConfig
    from stp.runtime.node import AgreementNode
    from stp.runtime.sim_team import AgentTeam
    from stp.sim.env import SimEnv
    from stp.sim.scenarios import Attack

    comp = compile_file("playbooks/paper/section5.stp")
    res = comp.resolved
    sim_s = wall_s = cpu_s = 0.0
    parts: dict[str, list[int]] = {"tick": [], "receive": [], "frame": [], "execute": []}
    acc = {"receive": 0, "frame": 0, "execute": 0}
    originals = (Agent.tick, Agent._execute, AgreementNode.receive, AgreementNode.frame)

    def timed(name: str, fn):  # type: ignore[no-untyped-def]
        def wrapper(*a, **kw):  # type: ignore[no-untyped-def]
            t0 = time.perf_counter_ns()
            out = fn(*a, **kw)
            acc[name] += time.perf_counter_ns() - t0
            return out
        return wrapper

    def timed_tick(self: Agent, now_s: float | None = None):  # type: ignore[no-untyped-def]
        for k in acc:
            acc[k] = 0
        t0 = time.perf_counter_ns()
        out = originals[0](self, now_s)
        parts["tick"].append(time.perf_counter_ns() - t0)
        for k, v in acc.items():
            parts[k].append(v)
        return out

    Agent.tick = timed_tick  # type: ignore[method-assign]
    Agent._execute = timed("execute", originals[1])  # type: ignore[method-assign]
    AgreementNode.receive = timed("receive", originals[2])  # type: ignore[method-assign]
    AgreementNode.frame = timed("frame", originals[3])  # type: ignore[method-assign]
    try:
        for seed in seeds:
            team = AgentTeam(res, res.playbook("section5"), AgentConfig(key=b"bench team key"),
                             program=comp.program)
            env = SimEnv(Attack(zone=1), own_policy=team)
            env.reset(seed=seed)
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(int(20.0 / env.dt_s)):
                if env.step().terminated:
                    break
            wall_s += time.perf_counter() - t0
            cpu_s += time.process_time() - c0
            sim_s += env.t_s
    finally:
        Agent.tick, Agent._execute, AgreementNode.receive, AgreementNode.frame = originals  # type: ignore[method-assign]
    rest = [t - r - f - e for t, r, f, e in zip(parts["tick"], parts["receive"], parts["frame"],
                                                 parts["execute"], strict=True)]
    med = {k: statistics.median(v) / 1000.0 for k, v in parts.items()}
    return {"rtf_wall": sim_s / wall_s, "rtf_cpu": sim_s / cpu_s, "sim_s": sim_s,
            "control_tick_us": cpu_s / (sim_s / 0.05) * 1e6,
            "agents_share": sum(parts["tick"]) / 1e9 / wall_s,
            "tick_us": med["tick"], "receive_us": med["receive"], "frame_us": med["frame"],
            "execute_us": med["execute"], "decision_us": statistics.median(rest) / 1000.0}


def main() -> int:
    """Print every figure."""
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (1, 5 min)")
    for n, target in ((5, 100.0), (11, 300.0)):
        f = decision_cycle(n)
        core = f["vote_tally_us"] + f["assignment_us"]
        print(f"decision cycle, {n} robots: vote+tally {f['vote_tally_us']:.1f} us, "
              f"assignment {f['assignment_us']:.1f} us, together {core:.1f} us "
              f"(target {target:.0f} us with selection: see the attack's decision cycle below)")
        print(f"  message auth, {n} robots: accept {n - 1} beacons {f['accept_peers_us']:.1f} us, "
              f"encode one {f['encode_one_us']:.1f} us, frame {f['frame_bytes']:.0f} bytes")
    for noise in (0.02, 0.10):
        a = role_switches(noise, 0)
        b = role_switches(noise, 100)
        print(f"role switches/min, 5 robots still, sensing noise {noise * 100:.0f} cm: "
              f"{a:.2f} without hysteresis, {b:.2f} with 100 mm switching cost")
    a = attack_speed()
    print(f"full attack, zone 1, 4 agents + 2 scripted defenders ({a['sim_s']:.0f} simulated s): "
          f"{a['rtf_cpu']:.1f}x real time per CPU second of this process, {a['rtf_wall']:.1f}x by "
          f"wall time (target 100x on one core); one control tick (simulator + 4 agents) "
          f"{a['control_tick_us']:.0f} us of CPU (budget 500 us); agents "
          f"{a['agents_share'] * 100:.0f}% of the wall time")
    print(f"  one agent tick, median {a['tick_us']:.0f} us: decision cycle (conditions, vote, "
          f"tally, assignment, events, annotation) {a['decision_us']:.0f} us (target 100 us, 4 "
          f"robots), receiving and authenticating 3 frames {a['receive_us']:.0f} us, encoding its "
          f"own {a['frame_us']:.0f} us, tactic and skill {a['execute_us']:.0f} us")
    rt = zenoh_round_trip()
    if rt is None:
        print("zenoh round trip: eclipse-zenoh not installed")
    else:
        print(f"zenoh round trip (2 processes, loopback, 2000 frames): median {rt[0]:.0f} us, "
              f"p99 {rt[1]:.0f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
