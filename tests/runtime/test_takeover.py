"""Taking over a role continues its state (``docs/semantics.md``, "Events"): the new
holder does not enter the state again, so its emits are not sent a second time;
and a role's state outlives its old holder's next beacon, which may already report
another role. Both were found by the conformance test (``test_conformance.py``).
The state's ``after`` timers run on from the role's entry into the state (found while
tracing the experiment's takeovers, ``docs/experiments.md``)."""

from __future__ import annotations

from typing import Any

from stp.lang.loader import compile_file
from stp.runtime.tactics import RoleRunner, RoleState
from stp.semantics import Context
from stp.semantics.events import EventLatch

from .test_agent import WorldRobot, _world

COMP = compile_file("playbooks/paper/section5.stp")
PLAY = COMP.resolved.plays["AttackWithThree"]


def _ctx() -> Context:
    def decide(name: str, args: tuple[Any, ...]) -> Any:
        return 2  # the receiver: robot 2, holding role 2

    return Context(_world(0.0), me=1, roles={0: 0, 1: 1, 2: 2, 3: 3}, now_s=0.0, decide=decide)


def test_entering_give_pass_emits_the_pass() -> None:
    latch = EventLatch()
    rn = RoleRunner(COMP.resolved, PLAY, 1, WorldRobot(1, _world(0.0)), latch)
    rn.start(_ctx())
    rn._enter("give_pass", _ctx())
    assert latch.pending(2) == ("pass",)


def test_a_takeover_in_give_pass_does_not_pass_again() -> None:
    latch = EventLatch()
    rn = RoleRunner(COMP.resolved, PLAY, 1, WorldRobot(1, _world(0.0)), latch)
    rn.start(_ctx(), RoleState(0, "give_pass", 0.0))
    assert rn.state == "give_pass" and not latch.flags
    assert rn.locals["receiver"] == 2  # its `let` is evaluated for the new holder


def test_an_emit_to_a_decision_addresses_the_role_the_robot_holds() -> None:
    # docs/semantics.md: a role-valued decision returns a filled role other than the
    # caller; the interface answers with a robot id (here robot 7, holding role 2)
    from stp.lang.loader import compile_text

    cr = compile_text('import "tu"\ntactic T {\n  initial s\n  state s {\n'
                      '    emit pass(choose_pass_receiver())\n    do stop()\n  }\n}\n'
                      'play P {\n  pre ourBall\n  robots 1..3\n  role 0 a { tactics T }\n'
                      '  role 1 b { tactics T }\n  role 2 c { tactics T }\n}\n', "t.stp")
    assert cr.ok, cr.render_diagnostics()
    latch = EventLatch()

    def decide(name: str, args: tuple[Any, ...]) -> Any:
        return 7

    ctx = Context(_world(0.0), me=5, roles={0: 5, 1: 6, 2: 7}, now_s=0.0, decide=decide)
    rn = RoleRunner(cr.resolved, cr.resolved.plays["P"], 0, WorldRobot(5, _world(0.0)), latch)
    rn.start(ctx)
    assert latch.pending(2) == ("pass",) and not latch.pending(7)


def test_a_takeover_continues_the_state_from_when_the_role_entered_it() -> None:
    # docs/semantics.md, "Events": tactic state belongs to the role, and continuing is
    # not entering the state again; so an `after d` of the state counts from the
    # role's entry into it (docs/language.md: `after 3.5` is "3.5 s since entering the
    # state"), not from the takeover, and not from any other time. The clock starts at
    # 100 s so that a timer measured from any earlier reference would have run out.
    import numpy as np

    from stp.runtime.agent import Agent, AgentConfig, decision_params
    from stp.runtime.network import SimulatedNetwork
    from stp.world import BallState, Possession, RobotState, WorldState

    from .test_agent import ScriptedRobot

    res = COMP.resolved
    pb = res.playbook("section5")
    pos = {0: (0.0, -10.5), 1: (0.5, -5.5), 2: (-4.0, 1.0), 3: (4.0, 1.0)}

    def world(t: float) -> WorldState:
        own = tuple(RobotState(i, pos[i], 1.57) for i in range(4))
        return WorldState(t, BallState((0.0, -5.0)), own, (), Possession.OURS)

    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    cfg = AgentConfig(key=b"section5 team key")
    robots = [ScriptedRobot(i, world(100.0)) for i in range(4)]
    agents = [Agent(res, pb, rb, net.endpoint(rb.robot_id), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for rb in robots]

    def run(t0: float, t1: float) -> None:
        t = t0
        while t < t1 - 1e-9:
            net.set_time(t)
            for a, rb in zip(agents, robots, strict=True):
                rb.w = world(t)
                a.tick(t)
            t = round(t + 0.05, 6)

    run(100.0, 101.5)
    main, assist = agents[1].runner, agents[2].runner
    assert main is not None and (main.role, main.state) == (1, "wait_to_end_play")
    assert assist is not None and (assist.role, assist.state) == (2, "receive")
    main_entered, assist_entered = main.entered_s, assist.entered_s
    assert 100.0 < main_entered < 101.5 and 100.0 < assist_entered < 101.5
    # robots 1 and 2 trade places: the zone play's precondition holds, so the roles
    # are reassigned (Algorithm 1, lines 2-5) and each robot takes over the other's
    pos[1], pos[2] = (-4.0, 1.0), (0.3, -5.2)
    run(101.5, 101.8)
    took_main, took_assist = agents[2].runner, agents[1].runner
    assert took_main is not None and took_assist is not None
    assert (took_main.role, took_main.state) == (1, "wait_to_end_play")
    # `after 2 -> wait_to_end_play` has not run out since the role entered the state
    assert abs(took_main.entered_s - main_entered) < 1e-3
    # `after 4 -> position` neither: robot 1 continues to wait for the ball in receive
    assert (took_assist.role, took_assist.state) == (2, "receive")
    assert abs(took_assist.entered_s - assist_entered) < 1e-3
    # and the timers run on from the role's entry: 2 s after it the AttackerMain
    # re-enters its state, 4 s after it the assist gives up waiting
    run(101.8, main_entered + 2.1)
    assert agents[2].runner is took_main and abs(took_main.entered_s - main_entered - 2) < 0.06
    run(round(main_entered + 2.1, 6), assist_entered + 4.1)
    assert agents[1].runner is took_assist and took_assist.state == "position"
