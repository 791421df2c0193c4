"""Taking over a role continues its state (``docs/semantics.md``, "Events"): the new
holder does not enter the state again, so its emits are not sent a second time;
and a role's state outlives its old holder's next beacon, which may already report
another role. Both were found by the conformance test (``test_conformance.py``)."""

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
