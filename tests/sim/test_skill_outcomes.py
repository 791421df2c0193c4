"""The skills' declared outcomes (the `outcomes` clauses of stp/lang/prelude/msl_base.stp)
against the simulator's controllers: each declared outcome is produced by a scenario
here, and no controller reports an outcome its skill does not declare
(docs/semantics.md, "Skill outcomes")."""

from __future__ import annotations

import math
from collections.abc import Mapping

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.geometry import rect
from stp.lang import ir
from stp.lang.loader import compile_file, prelude_path
from stp.robot import SkillStatus, Value
from stp.sim.robot_impl import SimRobot
from stp.world import BallState, Possession, RobotState, WorldState

DECLARED = compile_file(prelude_path("msl")).resolved.skills
S, F = ir.SkillOutcome.SUCCEEDED, ir.SkillOutcome.FAILED
UP = math.pi / 2


def _w(own: list[RobotState], opp: list[RobotState] | None = None, ball: tuple[float, float] = (0, 0),
       vel: tuple[float, float] = (0.0, 0.0), poss: Possession = Possession.NONE) -> WorldState:
    return WorldState(0.0, BallState(ball, vel), tuple(own), tuple(opp or ()), poss)


def _r(i: int, x: float, y: float, heading: float = UP, **kw: object) -> RobotState:
    return RobotState(i, (x, y), heading, **kw)  # type: ignore[arg-type]


def _run(world: WorldState, skill: str, args: Mapping[str, Value], ticks: int = 1) -> set[str]:
    robot = SimRobot(0)
    robot.observe(world)
    return {robot.run_skill(skill, args).value for _ in range(ticks)}


# One scenario per declared outcome: (skill, outcome) -> (world, args).
_HOLDING = _r(0, 0.0, 0.0, has_ball=True)
SCENARIOS: dict[tuple[str, ir.SkillOutcome], tuple[WorldState, dict[str, Value]]] = {
    ("go_to_target", S): (_w([_r(0, 0.0, 0.0)]), {"target": (0.0, 0.05)}),
    ("intercept_ball", S): (_w([_HOLDING], ball=(0.0, 0.3)), {}),
    ("dribble_to", S): (_w([_HOLDING], ball=(0.0, 0.3)), {"target": (0.0, 0.3)}),
    ("dribble_to", F): (_w([_r(0, 0.0, 0.0)], ball=(5.0, 5.0)), {"target": (0.0, 3.0)}),
    ("pass_to", S): (_w([_HOLDING, _r(1, 0.0, 5.0)], ball=(0.0, 0.3)), {"receiver": 1}),
    ("pass_to", F): (_w([_HOLDING], ball=(0.0, 0.3)), {"receiver": 7}),
    ("pass_to_point", S): (_w([_HOLDING], ball=(0.0, 0.3)), {"target": (0.0, 6.0)}),
    ("pass_to_point", F): (_w([_r(0, 0.0, 0.0)], ball=(5.0, 5.0)), {"target": (0.0, 6.0)}),
    ("shoot_at_target", S): (_w([_HOLDING], ball=(0.0, 0.3)), {"target": (0.0, 11.0)}),
    ("shoot_at_target", F): (_w([_r(0, 0.0, 0.0)], ball=(5.0, 5.0)), {"target": (0.0, 11.0)}),
    ("receive_pass", S): (_w([_HOLDING], ball=(0.0, 0.3)), {}),
    ("receive_pass", F): (_w([_r(0, 0.0, 0.0)], [_r(0, 3.0, 3.0, has_ball=True)], ball=(3.0, 3.3),
                             poss=Possession.THEIRS), {}),
    ("mark", F): (_w([_r(0, 0.0, 0.0)], [_r(0, 3.0, 3.0)]), {"opponent": 3}),
    ("stop", S): (_w([_r(0, 0.0, 0.0)]), {}),
}


@pytest.mark.parametrize("skill, outcome", sorted(SCENARIOS, key=lambda k: (k[0], k[1].value)),
                         ids=lambda v: v if isinstance(v, str) else v.value)
def test_each_scenario_gives_its_declared_outcome(skill: str, outcome: ir.SkillOutcome) -> None:
    assert outcome in DECLARED[skill], f"{skill} does not declare {outcome.value}"
    world, args = SCENARIOS[(skill, outcome)]
    assert outcome.value in _run(world, skill, args, ticks=3)


def test_every_declared_outcome_has_a_scenario() -> None:
    declared = {(s, o) for s, outs in DECLARED.items() for o in outs}
    assert declared == set(SCENARIOS)


def test_the_msl_declarations_are_as_the_issue_reads_the_controllers() -> None:
    assert DECLARED["block"] == DECLARED["keep_goal"] == DECLARED["position_in_zone"] == frozenset()
    assert DECLARED["mark"] == {F}
    assert DECLARED["stop"] == DECLARED["intercept_ball"] == {S}


_ZONE = rect(-3.0, 2.0, 3.0, 6.0)


def _args(skill: str, rid: int, p: tuple[float, float]) -> dict[str, Value]:
    return {"go_to_target": {"target": p}, "dribble_to": {"target": p},
            "pass_to": {"receiver": rid}, "pass_to_point": {"target": p},
            "shoot_at_target": {"target": p}, "mark": {"opponent": rid},
            "position_in_zone": {"zone": _ZONE, "target": p}}.get(skill, {})


_coord = st.tuples(st.floats(-6.5, 6.5), st.floats(-10.5, 10.5))


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted(DECLARED)), _coord, _coord, _coord, st.booleans(), st.booleans(),
       st.sampled_from(Possession), st.integers(-1, 3), _coord, st.floats(-3.2, 3.2))
def test_no_controller_reports_an_undeclared_outcome(
        skill: str, me: tuple[float, float], mate: tuple[float, float], ball: tuple[float, float],
        has_ball: bool, opp_has: bool, poss: Possession, rid: int, target: tuple[float, float],
        heading: float) -> None:
    own = [_r(0, *me, heading, has_ball=has_ball), _r(1, *mate)]
    bpos = (me[0], me[1] + 0.3) if has_ball else ball
    opp = [_r(0, ball[0] + 0.5, ball[1], has_ball=opp_has and not has_ball), _r(1, 0.0, 8.0)]
    world = _w(own, opp, ball=bpos, poss=poss)
    allowed = {o.value for o in DECLARED[skill]} | {SkillStatus.RUNNING.value}
    assert _run(world, skill, _args(skill, rid, target), ticks=4) <= allowed
