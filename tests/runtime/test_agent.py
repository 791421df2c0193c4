"""The agent (Algorithm 1) on the paper's Section 5 playbook: four agents over a
SimulatedNetwork agree on AttackWithThree, assign its roles identically, record
the outcome when the invariant breaks, abstain on a stale world model."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
import pytest

from stp.errors import ConfigError
from stp.lang.loader import compile_file
from stp.robot import SkillStatus, Value
from stp.runtime.agent import Agent, AgentConfig, decision_params
from stp.runtime.network import SimulatedNetwork
from stp.world import BallState, Possession, RobotState, WorldState

COMP = compile_file("playbooks/paper/section5.stp")
RES = COMP.resolved
PB = RES.playbook("section5")


class WorldRobot:
    """A robot whose world model is set by the test (the Robot interface)."""

    def __init__(self, rid: int, world: WorldState) -> None:
        self._id = rid
        self.w = world

    @property
    def robot_id(self) -> int:
        return self._id

    def world(self) -> WorldState:
        return self.w

    def run_skill(self, skill: str, args: Mapping[str, Value]) -> SkillStatus:
        return SkillStatus.RUNNING

    def decide(self, decision: str, args: Mapping[str, Value]) -> Value:
        return 0


def _world(t: float, ball: tuple[float, float] = (0.0, -5.0),
           possession: Possession = Possession.OURS) -> WorldState:
    own = (RobotState(0, (0.0, -10.5), 1.57), RobotState(1, (0.5, -5.5), 1.57),
           RobotState(2, (-4.0, 1.0), 1.57), RobotState(3, (4.0, 1.0), 1.57))
    return WorldState(t, BallState(ball), own, (), possession)


def _team(seed: int = 0) -> tuple[list[Agent], list[WorldRobot], SimulatedNetwork]:
    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(seed))
    cfg = AgentConfig(key=b"section5 team key")
    robots = [WorldRobot(i, _world(0.0)) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]
    return agents, robots, net


def _run(agents, robots, net, t0: float, t1: float, **world):  # type: ignore[no-untyped-def]
    out = []
    t = t0
    while t < t1 - 1e-9:
        net.set_time(t)
        for a, rb in zip(agents, robots, strict=True):
            rb.w = _world(t, **world)
            out.append(a.tick(t))
        t = round(t + 0.05, 6)
    return out


def test_agents_agree_on_the_play_and_the_roles() -> None:
    agents, robots, net = _team()
    anns = _run(agents, robots, net, 0.0, 0.6)
    last = anns[-4:]
    assert {a.play for a in last} == {"AttackWithThree"}
    assert {a.vote for a in last} == {"AttackWithThree"} and last[0].reason == "keep"
    assert len({a.assignment for a in last}) == 1  # everyone runs the same assignment
    roles = {a.role for a in last}
    assert roles == {0, 1, 2, 3}  # four robots, the first four roles, one each
    by_robot = dict(enumerate(a.role for a in last))
    assert by_robot[0] == 0 and by_robot[1] == 1  # keeper nearest the goal, AM nearest the ball
    assert ("applicable:AttackWithThree", True) in last[0].predicates


def test_broken_invariant_is_recorded_and_the_team_falls_back() -> None:
    agents, robots, net = _team()
    _run(agents, robots, net, 0.0, 0.6)
    anns = _run(agents, robots, net, 0.6, 1.2, possession=Possession.THEIRS)
    assert {a.play for a in anns[-4:]} == {"MSLDefault"}  # the default play
    for a in agents:
        assert [(h.play, h.outcome) for h in a.history] == [("AttackWithThree", "aborted")]


def test_stale_world_model_abstains() -> None:
    agents, robots, net = _team()
    _run(agents, robots, net, 0.0, 0.6)
    robots[3].w = replace(_world(0.0))  # robot 3's world model stops at t = 0
    net.set_time(2.0)
    ann = agents[3].tick(2.0)
    assert ann.stale and ann.vote is None and ann.reason == "stale"


def test_bad_config() -> None:
    with pytest.raises(ConfigError, match="team key"):
        AgentConfig(key=b"short")
    net = SimulatedNetwork((0,), np.random.default_rng(0))
    with pytest.raises(ConfigError, match="roster"):
        Agent(RES, PB, WorldRobot(7, _world(0.0)), net.endpoint(0), AgentConfig(key=b"12345678"),
              roster=(0,))


class ScriptedRobot(WorldRobot):
    """Skills finish as a script says; the pass receiver is robot 2."""

    def __init__(self, rid: int, world: WorldState) -> None:
        super().__init__(rid, world)
        self.calls: list[tuple[str, dict[str, Value]]] = []

    def run_skill(self, skill: str, args: Mapping[str, Value]) -> SkillStatus:
        self.calls.append((skill, dict(args)))
        if skill in ("intercept_ball", "pass_to"):
            return SkillStatus.SUCCEEDED
        return SkillStatus.RUNNING

    def decide(self, decision: str, args: Mapping[str, Value]) -> Value:
        if decision == "choose_pass_receiver":
            return 2
        if decision == "find_optimal_position":
            return (1.0, 5.0)
        return 0


def test_algorithm_2_the_pass_reaches_the_waiting_assist_over_the_network() -> None:
    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    cfg = AgentConfig(key=b"section5 team key")
    robots = [ScriptedRobot(i, _world(0.0)) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]
    seen: dict[int, list[tuple[str | None, str | None]]] = {i: [] for i in range(4)}
    t = 0.0
    for _ in range(30):
        net.set_time(t)
        for a, rb in zip(agents, robots, strict=True):
            rb.w = _world(t)
            ann = a.tick(t)
            seen[rb.robot_id].append((ann.tactic, ann.state))
        t = round(t + 0.05, 6)
    am, assist = seen[1], seen[2]
    assert ("AttackerMain", "give_pass") in am and ("AttackerMain", "wait_to_end_play") in am
    # the AttackerMain passed to robot 2 (the interface's robot id for the receiver role)
    assert ("pass_to", {"receiver": 2}) in robots[1].calls
    # robot 2 was positioning in ZONE_A (the lowered polygon reaches the skill), then
    # the pass event, sent over the network, moved it to receive
    names = [c for c, _ in robots[2].calls]
    first = names.index("position_in_zone")
    assert robots[2].calls[first][1]["zone"].vertices[0] == (-6.5, 4.5)
    assert first < names.index("receive_pass", first)
    assert ("AttackerAssist", "receive") in assist
    # the receiver consumed the event and told the team: the emitter stops re-sending
    assert not agents[1].events.own and agents[2].events.consumed
    # robot 3 (the other assist) was not addressed and keeps positioning
    assert ("AttackerAssist", "receive") not in seen[3]
    assert seen[0][-1] == ("Goalkeeper", "keep")


@pytest.mark.parametrize("mode", ["lowest-id", "averaged-cost"])
def test_agents_with_different_views_run_one_assignment(mode: str) -> None:
    """Robots 1 and 3 see robots 2 and 3 swapped, so their own optimum differs from
    robots 0 and 2's; the agreement mode still gives every robot one assignment."""
    from stp.runtime.assignment import AgreementMode

    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    cfg = AgentConfig(key=b"section5 team key", agreement=AgreementMode(mode), switch_cost=0)
    robots = [WorldRobot(i, _world(0.0)) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]

    def seen_by(i: int, t: float) -> WorldState:
        w = _world(t)
        if i in (0, 2):
            return w
        # robots 1 and 3 mistake robots 2 and 3 for each other's positions
        swap = {2: (4.0, 1.0), 3: (-4.0, 1.0)}
        return replace(w, own=tuple(replace(r, pos=swap.get(r.id, r.pos)) for r in w.own))

    t = 0.0
    last = []
    for _ in range(20):
        net.set_time(t)
        last = []
        for a, rb in zip(agents, robots, strict=True):
            rb.w = seen_by(rb.robot_id, t)
            last.append(a.tick(t))
        t = round(t + 0.05, 6)
    assert {a.play for a in last} == {"AttackWithThree"}
    assert len({a.assignment for a in last}) == 1 and {a.role for a in last} == {0, 1, 2, 3}
