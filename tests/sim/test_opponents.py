"""The scripted defenders (paper, Section 5) and the scripted own team, in the physics."""

from __future__ import annotations

import math

from stp.sim.env import SimEnv
from stp.sim.opponents import DefendersPolicy
from stp.sim.policy import make_policy
from stp.sim.referee import EventKind
from stp.sim.scenarios import Attack, Match
from stp.sim.skills._common import dist_point_segment
from tests.sim._skillrun import DOWN, THEM, UP, US, Run

THEIR_GOAL = (0.0, 11.0)  # the goal the defenders defend, in the field frame


def test_defenders_press_the_carrier_and_cover_the_goal() -> None:
    # Our robot 1 holds the ball and stands still; robot 2 waits upfield.
    run = Run([(US, 1, (0.0, 0.0), UP), (US, 2, (4.0, 5.0), UP),
               (THEM, 1, (-1.0, 6.0), DOWN), (THEM, 2, (2.0, 8.0), DOWN)], (0.0, 0.37),
              {1: ("stop", {}), 2: ("stop", {})}, holder=(US, 1), opp_policy=DefendersPolicy())
    run.for_(3.2)
    s = run.state
    ball = s.ball.pos
    d = sorted(math.dist(o.pos, ball) for o in s.opponents)
    assert d[0] < 1.5  # one defender is on the ball
    # the other stands in the lane from the ball to our robot 2, goal-side of the ball
    other = max(s.opponents, key=lambda o: math.dist(o.pos, ball))
    assert dist_point_segment(other.pos, ball, s.own[1].pos) < 0.5
    assert other.pos[1] > ball[1]


def test_defenders_tackle_a_ball_carrier() -> None:
    # the carrier stands still holding the ball (dribble_to its own spot: dribbler on)
    run = Run([(US, 1, (0.0, 0.0), UP), (THEM, 1, (0.5, 4.0), DOWN)], (0.0, 0.37),
              {1: ("dribble_to", {"target": (0.0, 0.37)})}, holder=(US, 1),
              opp_policy=DefendersPolicy())
    assert run.until(lambda r: r.env.holder() == (THEM, 1), 10.0)
    # Either the handler's tackle rule fired, or the defender pushed the ball out of
    # the carrier's mouth and took it at once: a tackle either way.
    ev = run.env.events
    took = next(e for e in ev if e.kind is EventKind.CAPTURE and e.team == "theirs")
    lost = [e for e in ev if e.kind in (EventKind.TACKLE, EventKind.LOSS)]
    assert lost and took.t_s - lost[0].t_s < 0.5


def test_defenders_follow_the_ball_between_it_and_their_goal() -> None:
    # Nobody holds the ball; it rolls slowly across, far from the defenders.
    run = Run([(US, 1, (0.0, -8.0), UP), (THEM, 1, (3.0, 7.0), DOWN), (THEM, 2, (-3.0, 8.0), DOWN)],
              (-4.0, 0.0), {1: ("stop", {})}, ball_vel=(1.0, 0.0), opp_policy=DefendersPolicy())
    run.for_(3.8)
    s = run.state
    ball = s.ball.pos
    presser = min(s.opponents, key=lambda o: math.dist(o.pos, ball))
    assert presser.pos[1] > ball[1]  # goal-side
    assert dist_point_segment(presser.pos, ball, THEIR_GOAL) < 0.4
    # The other one is on its way to the middle of the lane to our only robot.
    other = max(s.opponents, key=lambda o: math.dist(o.pos, ball))
    mid = ((ball[0] + s.own[0].pos[0]) / 2, (ball[1] + s.own[0].pos[1]) / 2)
    to_mid = (mid[0] - other.pos[0], mid[1] - other.pos[1])
    cos = (to_mid[0] * other.vel[0] + to_mid[1] * other.vel[1]) / (
        math.hypot(*to_mid) * math.hypot(*other.vel))
    assert cos > 0.9


def test_defenders_intercept_a_pass_through_their_lane() -> None:
    run = Run([(US, 1, (0.0, 0.0), UP), (US, 2, (0.0, 7.0), DOWN), (THEM, 1, (0.4, 3.5), DOWN)],
              (0.0, 0.37), {1: ("pass_to", {"receiver": 2}), 2: ("receive_pass", {})},
              holder=(US, 1), opp_policy=DefendersPolicy())
    assert run.until(lambda r: r.env.holder() is not None and r.env.holder() != (US, 1)
                     and EventKind.KICK in r.kinds(), 8.0)
    assert run.env.holder() == (THEM, 1)
    assert EventKind.INTERCEPTION in run.kinds()


def test_defender_clears_a_won_ball() -> None:
    run = Run([(US, 1, (0.0, -6.0), UP), (THEM, 1, (0.0, 2.0), DOWN)], (0.0, 1.63),
              {1: ("stop", {})}, holder=(THEM, 1), opp_policy=DefendersPolicy())
    assert run.until(lambda r: EventKind.KICK in r.kinds(), 3.0)
    run.for_(0.5)
    assert run.state.ball.vel[1] < -2.0  # upfield for them: towards our goal


def test_optional_keeper_stays_in_its_goal_area() -> None:
    # Opponents: robot 1 keeps goal, robot 2 defends; we shoot at once.
    run = Run([(US, 1, (-2.0, 6.0), UP), (THEM, 1, (0.0, 10.5), DOWN), (THEM, 2, (3.0, 3.0), DOWN)],
              (-2.0, 6.37), {1: ("shoot_at_target", {"target": (0.5, 11.0)})},
              holder=(US, 1), opp_policy=DefendersPolicy(keeper=True))
    run.for_(4.0)
    for s in run.states:
        keeper = next(o for o in s.opponents if o.id == 1)
        assert abs(keeper.pos[0]) <= 1.75 and 10.25 <= keeper.pos[1] < 11.0


def test_policies_are_registered_by_name() -> None:
    assert isinstance(make_policy("defenders"), DefendersPolicy)
    assert type(make_policy("scripted")).__name__ == "ScriptedPolicy"


def test_attack_scenario_runs_with_scripted_teams_to_an_outcome() -> None:
    outcomes = set()
    for seed in range(3):
        env = SimEnv(Attack(zone=1))
        env.reset(seed=seed)
        while True:
            r = env.step()
            if r.terminated or r.truncated:
                break
        outcomes.add(env.outcome)
        kinds = {e.kind for e in env.events}
        assert EventKind.CAPTURE in kinds
    assert outcomes <= {"goal", "attempt", "possession", "lost", None}


def test_match_runs_with_both_teams_scripted() -> None:
    env = SimEnv(Match(name="5v5"))
    env.reset(seed=2)
    for _ in range(1000):
        env.step()
    kinds = {e.kind for e in env.events}
    assert EventKind.CAPTURE in kinds
    # Nobody leaves the run-off area, and keepers stay near their goals.
    s = env.true_state()
    assert all(abs(r.pos[0]) < 8.5 and abs(r.pos[1]) < 12.5 for r in s.own + s.opponents)
    assert s.own[0].pos[1] < -9.5 and s.opponents[0].pos[1] > 9.5
