"""Referee events: goals, out of play, shots, passes, completed passes,
interceptions, possession changes, the carry limit; scenario outcomes."""

from __future__ import annotations

import math

import pytest

from stp.robot import Command
from stp.sim.field import MSL_22x14
from stp.sim.referee import Event, EventKind, Referee, restart_after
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
    steps(env, 2.0, {3: Command(dribble=True)})  # the receiver has its dribbler on
    p = [e for e in env.events if e.kind is EventKind.PASS]
    assert len(p) == 1 and p[0].robots == (2, 3)
    c = [e for e in env.events if e.kind is EventKind.PASS_COMPLETED]
    assert len(c) == 1 and c[0].robots == (2, 3)


def test_capture_loss_and_carry_limit_events() -> None:
    env = setup_env([(2, (0.0, -5.0), math.pi / 2)], holder=(US, 2))
    steps(env, 3.2, {2: Command(vel=(0.0, 1.2), dribble=True)})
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
    steps(env, 3.0, opp={1: Command(vel=(0.0, 0.8), dribble=True)})  # their frame: to the ball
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


def test_a_ball_back_from_the_wall_is_not_in_play_until_a_restart() -> None:
    r = Referee(MSL_22x14, [(US, 1)], 0.11, 0.4)
    r.reset()
    assert r.check_ball(1.0, 7.2, 0.0)
    assert not r.check_ball(1.1, 7.3, 0.0), "already out: no second event"
    assert not r.check_ball(2.0, 0.0, 0.0)
    assert not r.ball_in_play and r.game is GameState.STOPPED
    assert not r.check_ball(3.0, 0.0, 11.5), "no goal from a dead ball"
    assert [e.kind for e in r.log] == [EventKind.OUT]
    r.on_restart(4.0, (6.5, 0.0), GameState.THROWIN_OURS)
    assert r.ball_in_play and r.game is GameState.THROWIN_OURS
    r.set_piece_tick(4.1, (6.5, 0.0), touched=False)
    assert r.game is GameState.THROWIN_OURS
    r.set_piece_tick(4.2, (6.5, 0.0), touched=True)
    assert r.game is GameState.RUNNING


def test_out_is_credited_to_the_last_touch_including_deflections() -> None:
    r = Referee(MSL_22x14, [(US, 1), (T, 1)], 0.11, 0.4)
    r.reset()
    # the last handler event was ours, but the ball last bounced off their robot
    assert r.check_ball(1.0, 7.2, 0.0, last_touch=1)
    out = r.log[-1]
    assert out.kind is EventKind.OUT and out.team == "theirs" and out.robots == (1,)


@pytest.mark.parametrize("line, x, y, toucher, game, spot", [
    ("touch line", 7.2, 3.0, "ours", GameState.THROWIN_THEIRS, (6.5, 3.0)),
    ("touch line", -7.2, -4.0, "theirs", GameState.THROWIN_OURS, (-6.5, -4.0)),
    ("goal line", 3.0, 11.2, "ours", GameState.GOALKICK_THEIRS, (1.95, 10.25)),
    ("goal line", -3.0, 11.2, "theirs", GameState.CORNER_OURS, (-6.5, 10.5)),
    ("goal line", 3.0, -11.2, "theirs", GameState.GOALKICK_OURS, (1.95, -10.25)),
    ("goal line", 3.0, -11.2, "ours", GameState.CORNER_THEIRS, (6.5, -10.5)),
])
def test_restarts_follow_the_rules(line: str, x: float, y: float, toucher: str,
                                   game: GameState, spot: tuple[float, float]) -> None:
    e = Event(1.0, EventKind.OUT, toucher, (1,), {"line": line, "x_m": x, "y_m": y})
    got, pos = restart_after(MSL_22x14, e)
    assert got is game and pos == pytest.approx(spot)
    assert restart_after(MSL_22x14, Event(1.0, EventKind.GOAL, "ours"))[0] is GameState.KICKOFF_THEIRS
    assert restart_after(MSL_22x14, Event(1.0, EventKind.GOAL, "theirs"))[0] is GameState.KICKOFF_OURS


def test_pass_leading_a_running_receiver_is_a_pass() -> None:
    """The receiver runs across; the kick aims where it will be, not where it is."""
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (-4.0, 0.0), 0.0)],
                    holder=(US, 2))
    steps(env, 1.5, {3: Command(vel=(2.0, 0.0))})  # the receiver runs forwards at full speed
    x3 = env.true_state().robot(3).pos[0]  # type: ignore[union-attr]
    assert x3 < -1.5, "still well off the kick's line"
    env.step({2: Command(kick_speed_mps=4.0)})
    p = [e for e in env.events if e.kind is EventKind.PASS]
    assert len(p) == 1 and p[0].robots == (2, 3)


def test_a_kick_a_teammate_takes_is_a_completed_pass_and_opponents_intercept_kicks() -> None:
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (0.0, -1.5), -math.pi / 2)],
                    holder=(US, 2))
    env.step({2: Command(kick_speed_mps=1.2)})  # travels 0.55 m: the teammate is out of reach
    assert "pass" not in kinds(env) and "kick" in [e.kind.value for e in env.events]
    steps(env, 2.0, {3: Command(vel=(0.0, -1.5), dribble=True)})  # the teammate runs onto it
    assert env.holder() == (US, 3)
    c = [e for e in env.events if e.kind is EventKind.PASS_COMPLETED]
    assert len(c) == 1 and c[0].data["announced"] is False and c[0].robots == (2, 3)
    env2 = setup_env([(2, (3.0, -4.0), math.pi / 2)], [(1, (3.0, -1.0), -math.pi / 2)],
                     holder=(US, 2))
    env2.step({2: Command(kick_speed_mps=4.0)})
    steps(env2, 1.5, opp={1: Command(dribble=True)})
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
    assert rs[0].team == "theirs" and rs[0].data["game"] == "throwin_theirs"
    assert env.true_state().game is GameState.THROWIN_THEIRS
    assert env.observe(1, T).game is GameState.THROWIN_OURS, "their view: their throw-in"
    steps(env, 7.5)
    assert env.true_state().game is GameState.RUNNING, "nobody took it: running after 7 s"
    env.physics.place_ball((0.5, 9.0), (0.0, 6.0))  # type: ignore[union-attr]
    steps(env, 3.0)
    assert "goal" in kinds(env)
    assert [e.data["x_m"] for e in env.events if e.kind is EventKind.RESTART][-1] == 0.0
    assert Attack().restart(Event(0.0, EventKind.GOAL, "ours")) is None


def test_a_5v5_match_plays_on_through_restarts_with_set_piece_states() -> None:
    from stp.sim.env import SimEnv
    from stp.sim.scenarios import Match

    env = SimEnv(Match(name="5v5"))
    env.reset(seed=3)
    states: set[GameState] = set()
    while env.t_s < 100.0:
        env.step()
        if env.step_count % 10 == 0:
            states.add(env.true_state().game)
    restarts = [e for e in env.events if e.kind is EventKind.RESTART]
    assert len(restarts) >= 2
    set_pieces = {GameState(str(e.data["game"])) for e in restarts}
    assert set_pieces <= {g for g in GameState if g.value.endswith(("_ours", "_theirs"))
                          or g is GameState.DROPPED_BALL}
    assert states & set_pieces, "the world models saw a set-piece state"
    assert GameState.STOPPED in states and GameState.RUNNING in states
    for r in restarts[:-1]:  # every restart is taken, and play goes on after it
        later = [e for e in env.events if e.t_s > r.t_s]
        assert any(e.kind is EventKind.RUNNING for e in later)
        assert any(e.kind in (EventKind.KICK, EventKind.CAPTURE) for e in later)
    for r in restarts:  # the team that did not touch the ball last takes it
        out = [e for e in env.events if e.kind in (EventKind.OUT, EventKind.GOAL)
               and e.t_s < r.t_s][-1]
        if out.kind is EventKind.OUT and out.team is not None:
            assert r.team != out.team
