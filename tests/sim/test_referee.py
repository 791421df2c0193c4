"""Referee events: goals, out of play, shots, passes, completed passes,
interceptions, possession changes, the carry limit; scenario outcomes."""

from __future__ import annotations

import math

from stp.robot import Command
from stp.sim.field import MSL_22x14
from stp.sim.referee import Event, EventKind, Referee
from stp.sim.scenarios import Attack
from stp.sim.teams import Team
from stp.world import GameState
from tests.sim._envs import kinds, setup_env, steps

US, T = Team.OURS, Team.THEIRS


def test_goal_is_scored_and_the_shot_logged() -> None:
    env = setup_env([(2, (0.5, 5.0), math.pi / 2)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=8.0)})
    steps(env, 1.5)
    ks = kinds(env)
    assert ks.index("shot") < ks.index("goal")
    goal = [e for e in env.events if e.kind is EventKind.GOAL][0]
    assert goal.team == "ours" and goal.robots == (2,)
    assert env.referee.goals[US] == 1
    assert env.true_state().ball.pos[1] > MSL_22x14.half_length_m, "the ball is in the net"


def test_own_goal_counts_for_them() -> None:
    env = setup_env([(2, (0.0, -6.0), -math.pi / 2)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=8.0)})
    steps(env, 2.0)
    goal = [e for e in env.events if e.kind is EventKind.GOAL]
    assert len(goal) == 1 and goal[0].team == "theirs"
    assert "shot" not in kinds(env), "a kick at one's own goal is no shot"


def test_wide_kick_is_no_shot_and_goes_out_over_the_goal_line() -> None:
    env = setup_env([(2, (3.0, 6.0), math.pi / 2)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=6.0)})
    steps(env, 2.0)
    ks = kinds(env)
    assert "shot" not in ks and "goal" not in ks
    out = [e for e in env.events if e.kind is EventKind.OUT]
    assert len(out) == 1 and out[0].data["line"] == "goal line"


def test_shot_needs_the_reach() -> None:
    env = setup_env([(2, (0.0, -9.0), math.pi / 2)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=2.0)})  # rolls 5 m: cannot reach the goal 20 m away
    assert "shot" not in kinds(env)


def test_pass_to_the_teammate_in_the_lane_and_its_completion() -> None:
    env = setup_env([(2, (-3.0, -3.0), math.pi / 4), (3, (0.3, 0.4), -3 * math.pi / 4),
                     (4, (3.0, -3.0), 0.0)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=4.0)})
    steps(env, 2.0)
    p = [e for e in env.events if e.kind is EventKind.PASS]
    assert len(p) == 1 and p[0].robots == (2, 3)
    c = [e for e in env.events if e.kind is EventKind.PASS_COMPLETED]
    assert len(c) == 1 and c[0].robots == (2, 3)


def test_capture_loss_and_carry_limit_events() -> None:
    env = setup_env([(2, (0.0, -5.0), math.pi / 2)], holder=(US, 2))
    steps(env, 2.5, {2: Command(vel=(0.0, 1.5))})
    assert "carry_limit" in kinds(env)
    lim = [e for e in env.events if e.kind is EventKind.CARRY_LIMIT][0]
    assert lim.robots == (2,) and float(lim.data["distance_m"]) > 3.0
    env.step({2: Command(dribble=False)})
    loss = [e for e in env.events if e.kind is EventKind.LOSS]
    assert len(loss) == 1 and loss[0].data["reason"] == "dribbler off"
    assert kinds(env)[-1] == "possession"


def test_possession_events_on_a_loose_ball() -> None:
    env = setup_env([(2, (0.0, -1.0), math.pi / 2)], [(1, (0.0, 3.0), -math.pi / 2)],
                    ball=(0.0, 1.5))
    steps(env, 3.0, opp={1: Command(vel=(0.0, 0.8))})  # in their frame: towards the ball
    assert env.holder() == (T, 1)
    pos = [e for e in env.events if e.kind is EventKind.POSSESSION]
    assert [e.team for e in pos] == ["theirs"]


def _log(*kinds_teams: tuple[EventKind, str | None]) -> list[Event]:
    return [Event(float(k), kind, team) for k, (kind, team) in enumerate(kinds_teams)]


def test_attack_outcomes() -> None:
    a = Attack()
    assert a.outcome(_log((EventKind.CAPTURE, "ours"))) is None
    assert a.outcome(_log((EventKind.SHOT, "ours"), (EventKind.GOAL, "ours"))) == "goal"
    assert a.outcome(_log((EventKind.SHOT, "ours"), (EventKind.OUT, "ours"))) == "attempt"
    assert a.outcome(_log((EventKind.SHOT, "ours"), (EventKind.POSSESSION, "theirs"))) == "attempt"
    assert a.outcome(_log((EventKind.POSSESSION, "theirs"))) == "lost"
    assert a.outcome(_log((EventKind.OUT, "ours"))) == "lost"
    assert a.outcome(_log(*[(EventKind.PASS_COMPLETED, "ours")] * 4)) == "possession"
    assert a.outcome(_log(*[(EventKind.PASS_COMPLETED, "ours")] * 3)) is None


def test_ball_back_in_play_after_out() -> None:
    r = Referee(MSL_22x14, [(US, 1)], 0.11, 0.4)
    r.reset()
    assert r.check_ball(1.0, 7.2, 0.0)
    assert not r.check_ball(1.1, 7.3, 0.0), "already out: no second event"
    assert not r.check_ball(2.0, 0.0, 0.0)
    assert r.ball_in_play
    assert [e.kind for e in r.log] == [EventKind.OUT]


def test_pass_leading_a_running_receiver_is_a_pass() -> None:
    """The receiver runs across; the kick aims where it will be, not where it is."""
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (-4.0, 0.0), -math.pi / 2)],
                    holder=(US, 2))
    steps(env, 1.5, {3: Command(vel=(2.0, 0.0))})  # the receiver reaches full speed
    x3 = env.true_state().robot(3).pos[0]  # type: ignore[union-attr]
    assert x3 < -1.5, "still well off the kick's line"
    env.step({2: Command(kick_speed_mps=4.0)})
    p = [e for e in env.events if e.kind is EventKind.PASS]
    assert len(p) == 1 and p[0].robots == (2, 3)


def test_a_kick_a_teammate_takes_is_a_completed_pass_and_opponents_intercept_kicks() -> None:
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (0.0, 1.5), -math.pi / 2)],
                    holder=(US, 2))
    env.step({2: Command(kick_speed_mps=1.2)})  # rolls 1.8 m: the teammate is out of reach
    assert "pass" not in kinds(env) and "kick" in [e.kind.value for e in env.events]
    steps(env, 2.5, {3: Command(vel=(0.0, -1.5))})  # the teammate runs onto it
    assert env.holder() == (US, 3)
    c = [e for e in env.events if e.kind is EventKind.PASS_COMPLETED]
    assert len(c) == 1 and c[0].data["announced"] is False and c[0].robots == (2, 3)
    env2 = setup_env([(2, (3.0, -4.0), math.pi / 2)], [(1, (3.0, -1.0), -math.pi / 2)],
                     holder=(US, 2))
    env2.step({2: Command(kick_speed_mps=4.0)})
    steps(env2, 1.5)
    i = [e for e in env2.events if e.kind is EventKind.INTERCEPTION]
    assert len(i) == 1 and i[0].data["of"] == "kick"


def test_match_restarts_after_out_and_goal() -> None:
    from stp.sim.env import SimEnv
    from stp.sim.scenarios import Match, Placement, RobotPlacement

    sc = Match(own_ids=(2,), opp_ids=(1,), own_policy=None, opp_policy=None)
    pl = Placement((0.0, 0.0), (RobotPlacement(US, 2, (5.0, 0.0), 0.0),
                                RobotPlacement(T, 1, (0.0, 8.0), -math.pi / 2)), holder=(US, 2))
    env = SimEnv(sc)
    env.reset(seed=0, options={"placement": pl})
    env.step({2: Command(kick_speed_mps=5.0)})
    steps(env, 1.0)
    assert "out" in kinds(env) and "restart" not in kinds(env)
    assert env.true_state().game is GameState.STOPPED
    assert env.observe(1, T).game is GameState.STOPPED
    steps(env, 2.0)
    rs = [e for e in env.events if e.kind is EventKind.RESTART]
    assert len(rs) == 1 and rs[0].data["x_m"] == 6.5 and abs(float(rs[0].data["y_m"])) < 0.5
    assert env.referee.ball_in_play and MSL_22x14.in_field(env.true_state().ball.pos)
    assert env.true_state().game is GameState.RUNNING
    env.physics.place_ball((0.5, 9.0), (0.0, 6.0))  # type: ignore[union-attr]
    steps(env, 3.0)
    assert "goal" in kinds(env)
    assert [e.data["x_m"] for e in env.events if e.kind is EventKind.RESTART][-1] == 0.0
    assert Attack().restart(Event(0.0, EventKind.GOAL, "ours")) is None
