"""The simulator's skill controllers and decision functions: the catalogue of
/work/notes/skills.md (declared in ``stp/lang/prelude/msl.stp``), implemented on
the robot's own world model.

:data:`SKILLS` maps each skill name to its controller class (which carries its
parameter names and kinds); :data:`DECISIONS` maps each decision function name to
a :class:`DecisionSpec`. :class:`stp.sim.robot_impl.SimRobot` dispatches through
them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from stp.robot import Value
from stp.sim.skills import cmd02_decisions
from stp.sim.skills._common import (
    BallHandlingConfig,
    BallModel,
    DefenceConfig,
    KickConfig,
    MotionConfig,
    Pitch,
    PositionConfig,
    RobotMemory,
    SkillConfig,
    SkillController,
)
from stp.sim.skills.ball import DribbleTo, InterceptBall, ReceivePass
from stp.sim.skills.decisions import choose_pass_receiver, find_optimal_position
from stp.sim.skills.defence import Block, KeepGoal, Mark
from stp.sim.skills.kicking import PassTo, PassToPoint, ShootAtTarget
from stp.sim.skills.motion import GoToTarget, PositionInZone, Stop
from stp.world import WorldState

__all__ = [
    "SKILLS",
    "DECISIONS",
    "DecisionSpec",
    "SkillController",
    "SkillConfig",
    "Pitch",
    "MotionConfig",
    "BallModel",
    "BallHandlingConfig",
    "KickConfig",
    "DefenceConfig",
    "PositionConfig",
    "RobotMemory",
    "choose_pass_receiver",
    "find_optimal_position",
]

SKILLS: dict[str, type[SkillController]] = {
    c.name: c
    for c in (GoToTarget, InterceptBall, DribbleTo, PassTo, PassToPoint, ShootAtTarget,
              ReceivePass, Block, KeepGoal, Mark, PositionInZone, Stop)
}
"""Skill name -> controller class (``params`` gives the parameter names and kinds)."""


@dataclass(frozen=True, slots=True)
class DecisionSpec:
    """A decision function: parameters (name, kind), result kind, implementation
    ``fn(world, robot_id, args, cfg)``."""

    name: str
    params: tuple[tuple[str, str], ...]
    result: str
    fn: Callable[[WorldState, int, Mapping[str, Value], SkillConfig], Value]


def _choose(world: WorldState, me: int, args: Mapping[str, Value], cfg: SkillConfig) -> Value:
    return choose_pass_receiver(world, me, cfg)


def _optimal(world: WorldState, me: int, args: Mapping[str, Value], cfg: SkillConfig) -> Value:
    zone = args["zone"]
    assert not isinstance(zone, (bool, int, float, str, tuple))
    return find_optimal_position(world, me, zone, cfg)


def _cmd02(name: str) -> Callable[[WorldState, int, Mapping[str, Value], SkillConfig], Value]:
    def fn(world: WorldState, me: int, args: Mapping[str, Value], cfg: SkillConfig) -> Value:
        return cmd02_decisions.decide(name, world, me, args, cfg)

    return fn


DECISIONS: dict[str, DecisionSpec] = {
    d.name: d
    for d in (
        DecisionSpec("choose_pass_receiver", (), "role", _choose),
        DecisionSpec("find_optimal_position", (("zone", "zone"),), "point", _optimal),
        *(DecisionSpec(n, ps, res, _cmd02(n)) for n, ps, res in cmd02_decisions.CMD02_DECISIONS),
    )
}
"""Decision function name -> spec: the MSL catalogue's, then the cmd02 dialect's
(:mod:`stp.sim.skills.cmd02_decisions`)."""
