"""A small harness for tests that drive SimRobots through SimEnv with skill policies."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from stp.robot import SkillStatus, Value
from stp.sim.env import SimConfig, SimEnv
from stp.sim.referee import EventKind
from stp.sim.robot_impl import SkillPlan, SkillPolicy
from stp.sim.scenarios import FreeSetup, Placement, RobotPlacement
from stp.sim.sensing import SensingConfig
from stp.sim.teams import Team
from stp.world import Vec, WorldState

__all__ = ["US", "THEM", "UP", "DOWN", "Plan", "Run", "holds"]

US, THEM = Team.OURS, Team.THEIRS
UP, DOWN = math.pi / 2, -math.pi / 2
Plan = Mapping[int, tuple[str, Mapping[str, Value]] | SkillPlan]


class Run:
    """One simulated run with skill policies for both teams (positions in the field
    frame; ``opp_policy`` replaces the opponents' skill plan)."""

    def __init__(self, robots: list[tuple[Team, int, Vec, float]], ball: Vec, plan: Plan,
                 opp_plan: Plan | None = None, *, ball_vel: Vec = (0.0, 0.0),
                 holder: tuple[Team, int] | None = None, exact: bool = True,
                 seed: int = 1, opp_policy: object | None = None) -> None:
        pl = Placement(ball, tuple(RobotPlacement(t, i, p, h) for t, i, p, h in robots),
                       ball_vel, holder)
        sc = FreeSetup(placement=pl, own_ids=tuple(sorted(i for t, i, _, _ in robots if t is US)),
                       opp_ids=tuple(sorted(i for t, i, _, _ in robots if t is THEM)),
                       own_policy=None, opp_policy=None)
        self.policy = SkillPolicy(plan)
        self.opp_policy = opp_policy if opp_policy is not None else SkillPolicy(opp_plan or {})
        cfg = SimConfig(sensing=SensingConfig.exact()) if exact else SimConfig()
        self.env = SimEnv(sc, cfg, own_policy=self.policy, opp_policy=self.opp_policy)
        self.env.reset(seed=seed)
        self.states: list[WorldState] = []

    def until(self, cond: Callable[[Run], bool], t_max_s: float) -> bool:
        """Step until ``cond`` holds (checked after every step) or ``t_max_s``."""
        while self.env.t_s < t_max_s:
            self.env.step()
            self.states.append(self.env.true_state())
            if cond(self):
                return True
        return False

    def for_(self, t_s: float) -> None:
        self.until(lambda r: False, self.env.t_s + t_s)

    @property
    def state(self) -> WorldState:
        return self.states[-1]

    def kinds(self) -> list[EventKind]:
        return [e.kind for e in self.env.events]

    def status(self, rid: int) -> SkillStatus | None:
        return self.policy.status.get(rid)

    def own(self, rid: int) -> Vec:
        r = self.state.robot(rid)
        assert r is not None
        return r.pos


def holds(team: Team, rid: int) -> Callable[[Run], bool]:
    return lambda r: r.env.holder() == (team, rid)


