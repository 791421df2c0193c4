"""Agent play status and robustness: timeout and DONE outcomes, the cmd02 goalie
kept outside plays, bad frames injected into a running team, and a role taken over
from a crashed robot continuing from the role's state."""

from __future__ import annotations

import numpy as np

from stp.lang.loader import compile_file, compile_text
from stp.runtime.agent import Agent, AgentConfig, decision_params
from stp.runtime.messages import Beacon, DropKind, encode
from stp.runtime.network import SimulatedNetwork
from stp.world import BallState, Possession, RobotState, WorldState

from .test_agent import COMP, PB, RES, ScriptedRobot, WorldRobot, _world

KEY = b"status team key"

NATIVE = '''
import "msl"

play Timed {
  pre ball_pos.y < 0
  robots 1..2
  timeout 0.5
  role 0 a { tactics Goalkeeper }
  role 1 b { tactics Goalkeeper }
}

play Done {
  pre ball_pos.y >= 0
  robots 1..2
  done succeeded when ball_pos.x > 3
  role 0 a { tactics Goalkeeper }
  role 1 b { tactics Goalkeeper }
}

playbook pb {
  play Timed
  play Done
}
'''


def _two(world_fn):  # type: ignore[no-untyped-def]
    comp = compile_text(NATIVE, "<status>")
    res = comp.resolved
    net = SimulatedNetwork((0, 1), np.random.default_rng(0))
    robots = [WorldRobot(i, world_fn(0.0)) for i in (0, 1)]
    agents = [Agent(res, res.playbook("pb"), rb, net.endpoint(rb.robot_id), AgentConfig(key=KEY),
                    roster=(0, 1)) for rb in robots]
    return agents, robots, net


def _w(t: float, ball: tuple[float, float]) -> WorldState:
    own = (RobotState(0, (0.0, -3.0), 0.0), RobotState(1, (1.0, -3.0), 0.0))
    return WorldState(t, BallState(ball), own, (), Possession.OURS)


def _drive(agents, robots, net, t0, t1, ball):  # type: ignore[no-untyped-def]
    t = t0
    anns = []
    while t < t1 - 1e-9:
        net.set_time(t)
        for a, rb in zip(agents, robots, strict=True):
            rb.w = _w(t, ball)
            anns.append(a.tick(t))
        t = round(t + 0.05, 6)
    return anns


def test_timeout_completes_and_done_condition_succeeds() -> None:
    agents, robots, net = _two(lambda t: _w(t, (0.0, -2.0)))
    _drive(agents, robots, net, 0.0, 1.0, (0.0, -2.0))
    assert agents[0].history[0].play == "Timed" and agents[0].history[0].outcome == "completed"
    dur = agents[0].history[0].end_s - agents[0].history[0].start_s
    assert 0.5 <= dur < 0.56
    agents, robots, net = _two(lambda t: _w(t, (0.0, 2.0)))
    _drive(agents, robots, net, 0.0, 0.5, (0.0, 2.0))
    _drive(agents, robots, net, 0.5, 0.8, (4.0, 2.0))
    assert [(h.play, h.outcome) for h in agents[1].history][:1] == [("Done", "succeeded")]


def test_cmd02_goalie_runs_its_vocabulary_tactic() -> None:
    comp = compile_file("playbooks/cmd02/main.plb")
    res = comp.resolved
    net = SimulatedNetwork(tuple(range(5)), np.random.default_rng(0))
    world = WorldState(0.0, BallState((0.0, 0.0)),
                       tuple(RobotState(i, (0.0, -8.0 + i), 0.0) for i in range(5)), (),
                       Possession.NONE)
    robots = [ScriptedRobot(i, world) for i in range(5)]
    agents = [Agent(res, res.playbook(), rb, net.endpoint(rb.robot_id), AgentConfig(key=KEY),
                    decision_params=decision_params(comp.program)) for rb in robots]
    ann = None
    for k in range(6):
        net.set_time(k * 0.05)
        for a, rb in zip(agents, robots, strict=True):
            rb.w = WorldState(k * 0.05, world.ball, world.own, (), Possession.NONE)
            out = a.tick(k * 0.05)
            if rb.robot_id == 0:
                ann = out
    assert ann is not None and ann.tactic == "goalie" and ann.role is None


def test_forged_replayed_and_foreign_frames_do_not_confuse_a_team() -> None:
    net = SimulatedNetwork((0, 1, 2, 3, 9), np.random.default_rng(0))
    cfg = AgentConfig(key=b"section5 team key")
    robots = [WorldRobot(i, _world(0.0)) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]
    attacker = net.endpoint(9)
    forged = encode(Beacon(0, 1, 99, 1, 0, agents[0].node.config.playbook, vote="AttackFromZone2"),
                    b"not our key")
    other_pb = encode(Beacon(0, 2, 99, 1, 0, "ffffffffffffffff", vote="AttackFromZone2"), cfg.key)
    captured: list[bytes] = []
    t = 0.0
    for k in range(14):
        net.set_time(t)
        for a, rb in zip(agents, robots, strict=True):
            rb.w = _world(t)
            ann = a.tick(t)
        captured += net.take(9)
        for junk in (forged, other_pb, b"\x00garbage", *(captured[:3] if k > 5 else [])):
            attacker.send(junk)
        t = round(t + 0.05, 6)
    assert ann.play == "AttackWithThree"
    drops = agents[0].node.inbox.drops
    assert drops[DropKind.FORGED] >= 10 and drops[DropKind.WRONG_PLAYBOOK] >= 10
    assert drops[DropKind.MALFORMED] >= 10 and drops[DropKind.REPLAYED] >= 1


def test_a_role_taken_over_continues_from_its_state() -> None:
    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    cfg = AgentConfig(key=b"section5 team key")
    robots = [ScriptedRobot(i, _world(0.0)) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]

    def world(t: float, alive: tuple[int, ...]) -> WorldState:
        w = _world(t)
        return WorldState(t, w.ball, tuple(r for r in w.own if r.id in alive), (), w.possession)

    alive = (0, 1, 2, 3)
    t = 0.0
    last = {}
    for k in range(40):
        if k == 20:  # robot 1 (the AttackerMain, now waiting to end the play) dies
            alive = (0, 2, 3)
            net.crash(1)
        net.set_time(t)
        for a, rb in zip(agents, robots, strict=True):
            if rb.robot_id in alive:
                rb.w = world(t, alive)
                last[rb.robot_id] = a.tick(t)
        t = round(t + 0.05, 6)
    holders = {a.role: (rid, a.tactic, a.state) for rid, a in last.items()}
    assert set(holders) == {0, 1, 2}  # three robots: the first three roles
    rid, tactic, state = holders[1]
    assert rid in (2, 3) and tactic == "AttackerMain"
    assert state == "wait_to_end_play"  # continued, not restarted at intercept_ball
    assert {a.play for a in last.values()} == {"AttackWithThree"}
