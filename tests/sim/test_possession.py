"""Team possession: kept through a completed pass, lost on an interception,
nobody's when the ball leaves the field or comes to rest unclaimed."""

from __future__ import annotations

import math

from stp.robot import Command
from stp.sim.possession import PossessionTracker
from stp.sim.referee import EventKind
from stp.sim.teams import Team
from stp.world import Possession
from tests.sim._envs import setup_env, steps

US, T = Team.OURS, Team.THEIRS
KICK4 = {2: Command(kick_speed_mps=4.0)}


def test_tracker_rules() -> None:
    p = PossessionTracker()
    assert p.view(US) is Possession.NONE
    assert p.on_capture(US) and p.view(US) is Possession.OURS and p.view(T) is Possession.THEIRS
    assert not p.on_kick(US) and p.in_flight
    assert not p.on_ball_speed(3.0)
    assert p.on_ball_speed(0.05) and p.team is None
    p.on_capture(T)
    assert not p.on_ball_speed(0.0), "a held ball is not in flight"
    assert p.on_out() and p.view(US) is Possession.NONE
    p.on_capture(US)
    assert p.on_loss() and p.team is None


def test_possession_kept_through_a_completed_pass() -> None:
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (0.0, 1.0), -math.pi / 2)],
                    holder=(US, 2))
    assert env.true_state().possession is Possession.OURS
    env.step(KICK4)
    seen = set()
    for _ in range(300):
        env.step({3: Command(dribble=True)})  # the receiver has its dribbler on
        seen.add(env.true_state().possession)
    assert seen == {Possession.OURS}
    assert env.holder() == (US, 3)
    ks = [e.kind for e in env.events]
    assert EventKind.PASS in ks and EventKind.PASS_COMPLETED in ks
    assert EventKind.POSSESSION not in ks, "possession never changed"
    done = [e for e in env.events if e.kind is EventKind.PASS_COMPLETED][0]
    assert done.robots == (2, 3) and done.team == "ours"


def test_possession_lost_on_interception() -> None:
    env = setup_env([(2, (0.0, -4.0), math.pi / 2), (3, (0.0, 3.0), -math.pi / 2)],
                    [(1, (0.0, -1.0), -math.pi / 2)], holder=(US, 2))
    env.step(KICK4)
    steps(env, 2.0, opp={1: Command(dribble=True)})
    assert env.holder() == (T, 1)
    assert env.true_state().possession is Possession.THEIRS
    assert env.opponents_view().possession is Possession.OURS
    icp = [e for e in env.events if e.kind is EventKind.INTERCEPTION]
    assert len(icp) == 1 and icp[0].team == "theirs" and icp[0].robots == (1, 2)
    pos = [e for e in env.events if e.kind is EventKind.POSSESSION]
    assert [e.team for e in pos] == ["theirs"]


def test_possession_nobodys_when_the_ball_leaves_the_field() -> None:
    env = setup_env([(2, (5.0, 0.0), 0.0)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=5.0)})
    steps(env, 1.5)
    assert env.true_state().possession is Possession.NONE
    out = [e for e in env.events if e.kind is EventKind.OUT]
    assert len(out) == 1 and out[0].team == "ours" and out[0].data["line"] == "touch line"


def test_unclaimed_pass_that_stops_is_nobodys() -> None:
    env = setup_env([(2, (0.0, -4.0), math.pi / 2)], holder=(US, 2))
    env.step({2: Command(kick_speed_mps=1.5)})
    steps(env, 1.0)
    assert env.true_state().possession is Possession.OURS, "still rolling: in flight"
    steps(env, 4.0)
    assert env.true_state().possession is Possession.NONE
