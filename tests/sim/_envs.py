"""Helpers: a SimEnv on a hand-made set-up, with nobody driving (idle policies)."""

from __future__ import annotations

from stp.robot import Command
from stp.sim.env import SimConfig, SimEnv
from stp.sim.referee import EventKind
from stp.sim.scenarios import FreeSetup, Placement, RobotPlacement
from stp.sim.sensing import SensingConfig
from stp.sim.teams import Team
from stp.world import Vec

EXACT = SimConfig(sensing=SensingConfig.exact())


def setup_env(ours: list[tuple[int, Vec, float]], theirs: list[tuple[int, Vec, float]] = (),  # type: ignore[assignment]
              ball: Vec = (0.0, 0.0), holder: tuple[Team, int] | None = None,
              config: SimConfig = EXACT, seed: int = 0) -> SimEnv:
    robots = tuple([RobotPlacement(Team.OURS, i, p, h) for i, p, h in ours]
                   + [RobotPlacement(Team.THEIRS, i, p, h) for i, p, h in theirs])
    sc = FreeSetup(name="test", own_ids=tuple(i for i, _, _ in ours),
                   opp_ids=tuple(i for i, _, _ in theirs), own_policy="idle", opp_policy="idle",
                   time_limit_s=None, placement=Placement(ball, robots, holder=holder))
    env = SimEnv(sc, config)
    env.reset(seed=seed)
    return env


def steps(env: SimEnv, seconds: float, commands: dict[int, Command] | None = None,
          opp: dict[int, Command] | None = None) -> None:
    for _ in range(int(round(seconds / env.dt_s))):
        env.step(commands, opp)


def kinds(env: SimEnv) -> list[str]:
    return [e.kind.value for e in env.events if e.kind is not EventKind.KICK]
