"""cmd02 `OROLE` in the simulator: the shipped Defend_The_Goal runs through
`stp.runtime.run`; its opponent roles are bound on each robot's world model when the
play starts, and the `mark` roles mark the opponents their roles chose (not the
opponent numbered 0, which `mark 0` would mean read literally)."""

from __future__ import annotations

import math

from stp.runtime.run import team_for_file
from stp.sim.env import SimEnv
from stp.sim.robot_impl import skill_config_for
from stp.sim.scenarios import FreeSetup, Placement, RobotPlacement
from stp.sim.skills.cmd02_decisions import best_pass, closest_to_ball, closest_to_shot
from stp.sim.skills.defence import mark_point
from stp.sim.teams import Team

OWN = [(0.0, -10.5), (-3.0, -6.0), (3.0, -7.0), (0.9, -5.15), (0.6, -6.6)]
# opponent 3 is nearest the ball (and the shot line: a repeat, so OROLE 1 is none);
# our robot 3 blocks its shot, so the best pass is opponent 2
OPP = [(0.0, 10.5), (-5.0, -2.0), (4.0, -3.0), (1.0, -4.5), (-2.0, 1.0)]
BALL = (1.5, -4.0)


def _run(seconds: float):  # type: ignore[no-untyped-def]
    team, name = team_for_file("playbooks/cmd02/defend_the_goal.ply")
    robots = [RobotPlacement(Team.OURS, i, p) for i, p in enumerate(OWN)]
    robots += [RobotPlacement(Team.THEIRS, i, p) for i, p in enumerate(OPP)]
    scenario = FreeSetup(placement=Placement(BALL, tuple(robots)), own_ids=(0, 1, 2, 3, 4),
                         opp_ids=(0, 1, 2, 3, 4), own_policy=None, opp_policy=None)
    env = SimEnv(scenario, own_policy=team)
    env.reset(seed=1)
    start = env.observe(1)
    for _ in range(int(seconds / env.dt_s)):
        env.step()
    return team, env, start, name


def test_mark_roles_mark_the_opponents_their_roles_chose() -> None:
    team, env, start, name = _run(5.0)
    assert name == "defend_the_goal"
    cfg = skill_config_for(env)
    assert (closest_to_ball(start), closest_to_shot(start, cfg), best_pass(start, cfg)) == (3, 3, 2)
    last = team.log[-1]
    markers = {rid: a for rid, a in last.items() if a.tactic == "mark"}
    assert len(markers) == 2 and all(a.play == "Defend_The_Goal" for a in markers.values())
    agents = team.agents
    want = {2: 3, 3: 2}  # role index (ROLE 3: mark 0, ROLE 4: mark 2) -> opponent id
    state = env.observe(0)
    for rid, ann in markers.items():
        runner = agents[rid].runner
        assert runner is not None
        assert runner.opponents == {"opp0": 3, "opp1": None, "opp2": 2}
        opp_id = want[ann.role]
        opp = next(o for o in state.opponents if o.id == opp_id)
        assert runner.locals["opponent"] == state.opponents.index(opp)
        me = next(x for x in state.own if x.id == rid)
        target = mark_point(opp.pos, state.ball.pos, cfg)
        assert math.dist(me.pos, target) < 0.5, (rid, me.pos, target)
        # read literally, `mark 0` would mark opponent 0 (their keeper, 15 m away);
        # (`mark 2` and opp2 happen to be the same opponent here)
        literal = state.opponents[0 if ann.role == 2 else 2]
        if literal.id != opp_id:
            assert math.dist(me.pos, mark_point(literal.pos, state.ball.pos, cfg)) > 5.0
