"""Every skill and decision function against the physics: SimRobots driven through
SimEnv (exact sensing unless stated, so that failures are about the controllers)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import pytest

from stp.geometry import rect
from stp.robot import SkillStatus, Value
from stp.sim.referee import EventKind
from stp.sim.robot_impl import SimRobot, SkillPlan
from stp.sim.skills._common import dist_point_segment
from stp.world import WorldState
from tests.sim._skillrun import DOWN, THEM, UP, US, Run, holds


def test_go_to_target_arrives_and_avoids_a_robot_in_the_way() -> None:
    run = Run([(US, 1, (0.0, -4.0), UP), (US, 2, (0.05, 0.0), 0.0)], (5.0, 5.0),
              {1: ("go_to_target", {"target": (0.0, 4.0)})})
    assert run.until(lambda r: r.status(1) is SkillStatus.SUCCEEDED, 10.0)
    assert math.dist(run.own(1), (0.0, 4.0)) <= 0.1
    closest = min(math.dist(s.own[0].pos, s.own[1].pos) for s in run.states)
    assert closest > 0.68  # two 0.52 m robots never came close to touching
    assert math.dist(run.own(2), (0.05, 0.0)) < 0.05  # and the other was not pushed


def test_go_to_target_avoids_an_opponent_too() -> None:
    run = Run([(US, 1, (-3.0, 0.0), 0.0), (THEM, 1, (0.0, 0.0), 0.0)], (5.0, 5.0),
              {1: ("go_to_target", {"target": (3.0, 0.0)})})
    assert run.until(lambda r: r.status(1) is SkillStatus.SUCCEEDED, 10.0)
    assert min(math.dist(s.own[0].pos, s.opponents[0].pos) for s in run.states) > 0.68
    assert math.dist(run.state.opponents[0].pos, (0.0, 0.0)) < 0.05  # not pushed


def test_intercept_reaches_a_rolling_ball() -> None:
    run = Run([(US, 1, (2.0, 0.0), math.pi)], (-2.0, -3.0), {1: ("intercept_ball", {})},
              ball_vel=(1.0, 2.5))
    assert run.until(holds(US, 1), 6.0)
    assert run.until(lambda r: r.status(1) is SkillStatus.SUCCEEDED, run.env.t_s + 0.2)


def test_intercept_a_ball_rolling_away() -> None:
    run = Run([(US, 1, (0.0, -2.0), UP)], (0.0, 0.0), {1: ("intercept_ball", {})},
              ball_vel=(0.0, 1.2))
    assert run.until(holds(US, 1), 8.0)


def test_dribble_to_carries_the_ball_to_the_target() -> None:
    run = Run([(US, 1, (0.0, 0.0), UP)], (0.0, 0.37), {1: ("dribble_to", {"target": (1.5, 1.5)})},
              holder=(US, 1))
    assert run.until(lambda r: r.status(1) is SkillStatus.SUCCEEDED, 8.0)
    assert math.dist(run.state.ball.pos, (1.5, 1.5)) <= 0.25
    assert run.env.holder() == (US, 1)
    assert EventKind.CARRY_LIMIT not in run.kinds()


def test_dribble_to_stops_at_the_carry_limit() -> None:
    run = Run([(US, 1, (0.0, 0.0), UP)], (0.0, 0.37), {1: ("dribble_to", {"target": (0.0, 6.0)})},
              holder=(US, 1))
    assert run.until(lambda r: r.status(1) is SkillStatus.FAILED, 10.0)
    run.for_(1.0)
    assert run.env.holder() == (US, 1)
    assert run.env.carry_distance_m() < 3.0
    assert EventKind.CARRY_LIMIT not in run.kinds()


def _pass_then_receive(plan_receiver_before: tuple[str, Mapping[str, Value]]) -> SkillPlan:
    def plan(robot: SimRobot, world: WorldState) -> tuple[str, Mapping[str, Value]]:
        if any(r.has_ball for r in world.own) or math.hypot(*world.ball.vel) < 0.5:
            return plan_receiver_before
        return ("receive_pass", {})
    return plan


def test_pass_between_two_robots_5_m_apart_arrives() -> None:
    run = Run([(US, 1, (0.0, 0.0), 0.0), (US, 2, (0.0, 5.0), DOWN)], (0.0, 0.37),
              {1: ("pass_to", {"receiver": 2}), 2: ("receive_pass", {})}, holder=(US, 1))
    assert run.until(holds(US, 2), 8.0)
    assert run.status(1) is SkillStatus.SUCCEEDED
    kinds = run.kinds()
    assert EventKind.PASS in kinds and EventKind.PASS_COMPLETED in kinds
    assert math.dist(run.own(2), (0.0, 5.0)) < 1.0


def test_pass_with_noisy_sensing_arrives() -> None:
    run = Run([(US, 1, (0.0, 0.0), 0.0), (US, 2, (0.0, 5.0), DOWN)], (0.0, 0.37),
              {1: ("pass_to", {"receiver": 2}), 2: ("receive_pass", {})}, holder=(US, 1),
              exact=False, seed=3)
    assert run.until(holds(US, 2), 8.0)


def test_pass_leads_a_moving_receiver() -> None:
    def passer(robot: SimRobot, world: WorldState) -> tuple[str, Mapping[str, Value]]:
        return ("stop", {}) if world.t_s < 1.0 else ("pass_to", {"receiver": 2})

    receiver = _pass_then_receive(("go_to_target", {"target": (5.0, 6.0)}))
    run = Run([(US, 1, (0.0, 0.0), UP), (US, 2, (-4.0, 6.0), 0.0)], (0.0, 0.37),
              {1: passer, 2: receiver}, holder=(US, 1))
    assert run.until(lambda r: EventKind.KICK in r.kinds(), 4.0)
    at_kick = run.state.robot(2)
    assert at_kick is not None and at_kick.vel[0] > 0.5  # running across
    # The ball was aimed ahead of the receiver: it left the passer heading to the
    # right of where the receiver was at the kick. (Whether the receiver then takes
    # it depends on its turn: at the cited 2 rad/s it often meets the ball with its
    # side, so the catch is not asserted here.)
    run.for_(0.3)
    kick_dir = math.atan2(run.state.ball.pos[1], run.state.ball.pos[0])
    assert kick_dir < math.atan2(at_kick.pos[1], at_kick.pos[0])


def test_pass_to_point_rolls_through_the_point() -> None:
    run = Run([(US, 1, (0.0, 0.0), 0.0)], (0.0, 0.37), {1: ("pass_to_point", {"target": (3.0, 4.0)})},
              holder=(US, 1))
    assert run.until(lambda r: r.status(1) is SkillStatus.SUCCEEDED, 4.0)
    run.for_(4.0)
    closest = min(math.dist(s.ball.pos, (3.0, 4.0)) for s in run.states)
    assert closest < 0.3


def test_shoot_at_an_open_goal_scores() -> None:
    run = Run([(US, 1, (2.0, 5.0), 0.0)], (2.0, 5.37), {1: ("shoot_at_target", {"target": (0.4, 11.0)})},
              holder=(US, 1))
    assert run.until(lambda r: EventKind.GOAL in r.kinds(), 5.0)
    kick = next(e for e in run.env.events if e.kind is EventKind.KICK)
    assert kick.data["speed_mps"] == pytest.approx(10.0)
    assert run.status(1) is SkillStatus.SUCCEEDED


def test_receive_pass_takes_a_ball_rolling_past() -> None:
    # A 4 m/s ball rolling along x = 0; the receiver waits 0.6 m to the side.
    run = Run([(US, 1, (0.6, 3.0), DOWN)], (0.0, -2.0), {1: ("receive_pass", {})},
              ball_vel=(0.0, 4.0))
    assert run.until(holds(US, 1), 5.0)
    assert run.status(1) in (SkillStatus.RUNNING, SkillStatus.SUCCEEDED)
    assert run.own(1)[1] < 4.5


def test_block_stands_on_the_ball_goal_line() -> None:
    run = Run([(US, 1, (4.0, -4.0), UP)], (-2.0, -3.0), {1: ("block", {})})
    run.for_(9.0)  # it faces the ball as it moves: mostly sideways, at 0.7-1.0 m/s
    ball, me = run.state.ball.pos, run.own(1)
    assert dist_point_segment(me, ball, (0.0, -11.0)) < 0.2
    assert me[1] < ball[1]
    assert run.status(1) is SkillStatus.RUNNING


def test_keep_goal_stays_in_the_goal_area_and_stops_a_shot() -> None:
    # The ball rolls across the field in front of the goal, then is shot at the goal.
    run = Run([(US, 1, (0.0, -10.5), UP)], (-5.0, -6.0), {1: ("keep_goal", {})},
              ball_vel=(2.5, 0.0))
    run.for_(4.0)
    run.env.physics.place_ball((0.0, -5.0), (-0.4, -6.0))  # type: ignore[union-attr]
    run.for_(3.0)
    for s in run.states:
        x, y = s.own[0].pos
        assert abs(x) <= 1.75 and -11.0 < y <= -10.25
    assert EventKind.GOAL not in run.kinds()


def test_mark_stays_close_to_its_opponent() -> None:
    run = Run([(US, 1, (0.0, -3.0), UP), (THEM, 1, (3.0, 2.0), 0.0)], (0.0, -1.0),
              {1: ("mark", {"opponent": 0})}, {1: ("go_to_target", {"target": (3.0, -4.0)})})
    # Opponent 1 (in its frame, going to (3, -4)) runs to (-3, 4) in ours; the marker
    # faces the ball, so it follows mostly sideways (0.7 m/s) and arrives later.
    run.for_(16.0)
    late = run.states[len(run.states) // 2:]
    assert max(math.dist(s.own[0].pos, s.opponents[0].pos) for s in late) < 1.5
    s = run.state
    assert dist_point_segment(s.own[0].pos, s.opponents[0].pos, s.ball.pos) < 0.3


def test_position_in_zone_gets_into_the_zone_and_stays() -> None:
    zone = rect(1.0, 2.0, 6.0, 8.0)
    run = Run([(US, 1, (-3.0, -2.0), UP), (THEM, 1, (3.0, 5.0), DOWN)], (0.0, 0.0),
              {1: ("position_in_zone", {"zone": zone, "target": (3.5, 5.0)})})
    run.for_(9.0)
    assert all(zone.contains(s.own[0].pos) for s in run.states[-200:])
    assert math.dist(run.own(1), run.state.opponents[0].pos) > 1.5
    assert run.status(1) is SkillStatus.RUNNING


def test_stop_brings_the_robot_to_rest() -> None:
    run = Run([(US, 1, (0.0, 0.0), UP)], (5.0, 5.0), {1: ("go_to_target", {"target": (0.0, 5.0)})})
    run.for_(1.0)
    run.policy.plan[1] = ("stop", {})
    run.for_(1.5)
    assert math.hypot(*run.state.own[0].vel) < 0.05
    assert run.status(1) is SkillStatus.SUCCEEDED


def test_stop_keeps_a_ball_the_robot_holds() -> None:
    # standing still is no reason to let the ball go (a robot with no play yet, or
    # none agreed, runs `stop`): the dribbler stays on while the robot has the ball
    run = Run([(US, 1, (0.0, 0.0), UP)], (0.0, 0.37), {1: ("stop", {})}, holder=(US, 1))
    run.for_(2.0)
    assert run.env.holder() == (US, 1)
    assert EventKind.LOSS not in run.kinds()


def test_choose_pass_receiver_picks_the_uncovered_teammate_and_the_pass_arrives() -> None:
    def passer(robot: SimRobot, world: WorldState) -> tuple[str, Mapping[str, Value]]:
        rid = robot.decide("choose_pass_receiver", {})
        assert isinstance(rid, int)
        if world.own[0].has_ball:
            chosen.append(rid)
        return ("pass_to", {"receiver": rid})

    chosen: list[int] = []
    # Teammate 2 is covered by an opponent standing in its lane; teammate 3 is free.
    run = Run([(US, 1, (0.0, 0.0), UP), (US, 2, (-3.0, 4.0), DOWN), (US, 3, (3.0, 4.0), DOWN),
               (THEM, 1, (-1.5, 2.0), 0.0)], (0.0, 0.37),
              {1: passer, 2: ("receive_pass", {}), 3: ("receive_pass", {})}, holder=(US, 1))
    assert run.until(lambda r: r.env.holder() in ((US, 2), (US, 3)), 8.0)
    assert set(chosen) == {3}
    assert run.env.holder() == (US, 3)


def test_find_optimal_position_then_go_there() -> None:
    zone = rect(-6.0, 2.0, 6.0, 8.0)

    def positioner(robot: SimRobot, world: WorldState) -> tuple[str, Mapping[str, Value]]:
        p = robot.decide("find_optimal_position", {"zone": zone})
        assert isinstance(p, tuple)
        spots.append(p)
        return ("go_to_target", {"target": p})

    spots: list[tuple[float, float]] = []
    # Opponents (in their frame) stand on the right of our attacking half.
    run = Run([(US, 1, (0.0, 0.0), UP), (THEM, 1, (-3.0, -4.0), DOWN), (THEM, 2, (-4.0, -6.0), DOWN)],
              (0.0, -1.0), {1: positioner})
    run.for_(6.0)
    me = run.own(1)
    assert zone.contains(me)
    assert min(math.dist(me, o.pos) for o in run.state.opponents) > 3.0
    assert me[0] < 0.0  # the open side
