"""What a robot runs and which role it holds when the team changes play
(``docs/semantics.md``, "Selection and keeping"; ``docs/runtime.md``, "Role
assignment"): a play that ends is left for the default play at once (paper,
Algorithm 1, lines 9-17), and the switching cost (hysteresis) carries over to the
roles of the kind each robot held, so a new play does not swap two robots between
like roles for a marginal gain."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from stp.lang.loader import compile_file
from stp.robot import SkillStatus, Value
from stp.runtime.agent import Agent, AgentConfig, decision_params
from stp.runtime.network import SimulatedNetwork
from stp.world import BallState, Possession, RobotState, WorldState

COMP = compile_file("playbooks/paper/section5.stp")
RES = COMP.resolved
PB = RES.playbook("section5")

# robot 1 in goal (MSLDefault pins its keeper to robot 1); robot 2 is next to the
# ball, robot 0 a little further behind it: in AttackWithThree the two give the
# same total distance to within a centimetre whichever of them takes the ball
POSITIONS = {0: (0.2, -6.0), 1: (0.0, -10.5), 2: (0.0, -5.3), 3: (4.0, 1.0)}


class Recorder:
    """A robot whose world model the test sets; it records the skills it is told
    to run (all keep running)."""

    def __init__(self, rid: int) -> None:
        self._id = rid
        self.w = _world(0.0, Possession.NONE)
        self.skills: list[tuple[float, str]] = []

    @property
    def robot_id(self) -> int:
        return self._id

    def world(self) -> WorldState:
        return self.w

    def run_skill(self, skill: str, args: Mapping[str, Value]) -> SkillStatus:
        self.skills.append((self.w.t_s, skill))
        return SkillStatus.RUNNING

    def decide(self, decision: str, args: Mapping[str, Value]) -> Value:
        return 3 if self._id != 3 else 2


def _world(t: float, possession: Possession) -> WorldState:
    own = tuple(RobotState(i, POSITIONS[i], 1.57) for i in range(4))
    return WorldState(t, BallState((0.0, -5.0)), own, (), possession)


def _team(switch_cost: int | None = None) -> tuple[list[Agent], list[Recorder], SimulatedNetwork]:
    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    kw = {} if switch_cost is None else {"switch_cost": switch_cost}
    cfg = AgentConfig(key=b"play change team key", **kw)  # type: ignore[arg-type]
    robots = [Recorder(i) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]
    return agents, robots, net


def _run(agents: list[Agent], robots: list[Recorder], net: SimulatedNetwork, t0: float,
         t1: float, possession: Possession) -> list[list]:
    ticks = []
    t = t0
    while t < t1 - 1e-9:
        net.set_time(t)
        anns = []
        for a, rb in zip(agents, robots, strict=True):
            rb.w = _world(t, possession)
            anns.append(a.tick(t))
        ticks.append(anns)
        t = round(t + 0.05, 6)
    return ticks


def test_a_play_that_ends_is_left_for_the_default_play_at_once() -> None:
    agents, robots, net = _team()
    ticks0 = _run(agents, robots, net, 0.0, 0.6, Possession.OURS)
    assert {a.play for a in ticks0[-1]} == {"AttackWithThree"}
    # the invariant (ourBall) breaks at 0.625, in the middle of a decision cycle
    ticks = _run(agents, robots, net, 0.625, 0.925, Possession.THEIRS)
    for anns in ticks:
        assert {a.play for a in anns} == {"MSLDefault"}, [a.play for a in anns]
        assert all(a.role is not None for a in anns)
    assert not any(skill == "stop" for rb in robots for t, skill in rb.skills if t >= 0.625)
    for a in agents:
        assert [(h.play, h.outcome) for h in a.history] == [("AttackWithThree", "aborted")]


def test_a_new_play_keeps_a_robot_in_a_role_of_the_kind_it_held_against_a_marginal_gain(
        ) -> None:
    # without hysteresis the new play gives the ball to robot 0 (a gain of < 1 cm)
    agents, robots, net = _team(switch_cost=0)
    _run(agents, robots, net, 0.0, 0.5, Possession.NONE)
    default_roles = {i: agents[i].tick(0.5).role for i in range(4)}
    assert default_roles[2] == 1  # robot 2 is MSLDefault's AttackerMain
    ticks = _run(agents, robots, net, 0.55, 1.2, Possession.OURS)
    assert {a.play for a in ticks[-1]} == {"AttackWithThree"}
    assert ticks[-1][0].role == 1
    # with it, robot 2 keeps the AttackerMain role across the play change
    agents, robots, net = _team()
    _run(agents, robots, net, 0.0, 0.5, Possession.NONE)
    assert agents[2].tick(0.5).role == 1
    ticks = _run(agents, robots, net, 0.55, 1.2, Possession.OURS)
    last = ticks[-1]
    assert {a.play for a in last} == {"AttackWithThree"}
    assert last[2].role == 1 and len({a.assignment for a in last}) == 1


def test_a_play_kept_by_its_invariant_alone_keeps_its_assignment() -> None:
    agents, robots, net = _team()
    ticks = _run(agents, robots, net, 0.0, 0.6, Possession.OURS)
    assert {a.play for a in ticks[-1]} == {"AttackWithThree"} and ticks[-1][2].role == 1
    before = ticks[-1][0].assignment

    def run(t0: float, t1: float, ball: tuple[float, float], r3: tuple[float, float]) -> list:
        out = []
        t = t0
        while t < t1 - 1e-9:
            net.set_time(t)
            anns = []
            for a, rb in zip(agents, robots, strict=True):
                own = tuple(RobotState(i, r3 if i == 3 else POSITIONS[i], 1.57) for i in range(4))
                rb.w = WorldState(t, BallState(ball), own, (), Possession.OURS)
                anns.append(a.tick(t))
            out.append(anns)
            t = round(t + 0.05, 6)
        return out

    # the ball (ours) leaves zone 1 for robot 3: the precondition is false, the
    # invariant holds, the play is kept, and its roles stay where they were
    kept = run(0.6, 1.2, (-4.0, 5.0), (-4.0, 5.3))
    assert all({a.play for a in anns} == {"AttackWithThree"} for anns in kept)
    assert all(a.assignment == before for anns in kept for a in anns)
    assert kept[-1][0].reason == "keep"
    # back in zone 1 (the precondition holds again), roles follow the ball
    moved = run(1.2, 1.8, (-4.0, -4.0), (-4.0, -4.3))
    assert {a.play for a in moved[-1]} == {"AttackWithThree"}
    assert moved[-1][3].role == 1 and len({a.assignment for a in moved[-1]}) == 1


def test_a_default_play_role_is_taken_afresh_a_selected_plays_continues() -> None:
    # docs/semantics.md, "Events": the default play is regular game play, whose roles
    # a robot takes from their first tactic; a selected play's roles carry their state
    from stp.runtime.tactics import RoleState

    agents, robots, net = _team()
    _run(agents, robots, net, 0.0, 0.6, Possession.NONE)
    a = agents[0]
    assert a.current is not None and a.current.default
    a._progress[1] = (a.node.cycle or 0, RoleState(0, "wait_to_end_play", 0.0))
    assert a._takeover(a.plays[a.current.name], 1) is None
    _run(agents, robots, net, 0.6, 1.2, Possession.OURS)
    assert a.current is not None and not a.current.default
    a._progress[1] = (a.node.cycle or 0, RoleState(0, "wait_to_end_play", 0.0))
    assert a._takeover(a.plays[a.current.name], 1) == RoleState(0, "wait_to_end_play", 0.0)


def test_a_robot_that_loses_its_role_stands_still() -> None:
    """``docs/semantics.md`` ("Play robots and applicability"): a robot beyond the filled roles holds no role
    and stands still. Robot 3 holds a role of MSLDefault; then robot 0 (the lowest
    id, whose assignment the team follows) sees it inactive and assigns without it:
    robot 3 is told to stop once, instead of keeping its last skill's command."""
    agents, robots, net = _team()
    ticks0 = _run(agents, robots, net, 0.0, 0.6, Possession.NONE)
    assert ticks0[-1][3].role is not None
    t = 0.6
    for _ in range(12):
        net.set_time(t)
        anns = []
        for a, rb in zip(agents, robots, strict=True):
            w = _world(t, Possession.NONE)
            if rb.robot_id != 3:  # the others see robot 3 inactive
                own = tuple(RobotState(x.id, x.pos, x.heading, active=x.id != 3) for x in w.own)
                w = WorldState(w.t_s, w.ball, own, (), w.possession)
            rb.w = w
            anns.append(a.tick(t))
        t = round(t + 0.05, 6)
    assert anns[3].role is None
    after = [skill for tt, skill in robots[3].skills if tt >= 0.6]
    assert after.count("stop") == 1 and after[-1] == "stop", after
