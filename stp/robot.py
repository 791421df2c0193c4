"""The robot interface: what the runtime calls and what the simulator (or a real
robot) implements.

Skills and decision functions are *declared* once, with typed parameters, in the
vocabulary (``skill`` and ``decision`` items of ``stp/lang/prelude/msl.stp``).
The language type-checks tactic actions against those declarations; the
runtime evaluates the arguments on the robot's world model and calls
:meth:`Robot.run_skill` / :meth:`Robot.decide` with plain Python values:

========== ==========================================
IR type    Python value passed here
========== ==========================================
point      ``tuple[float, float]`` (metres, MSL axes)
zone       :class:`stp.geometry.Zone`
role       ``int``: the id of the robot holding the role
real/int   ``float`` / ``int``
bool       ``bool``
symbol     ``str``
========== ==========================================

Skills act on the robot's own world model, never on the true state.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from stp.geometry import Zone
from stp.world import Vec, WorldState

__all__ = ["SkillStatus", "Command", "Value", "Robot"]

Value = bool | int | float | str | Vec | Zone
"""A concrete argument or decision result."""


class SkillStatus(enum.Enum):
    """What a skill reports after one control tick."""

    RUNNING = "running"
    """Still working towards its goal."""
    SUCCEEDED = "succeeded"
    """Goal reached (ball intercepted, pass kicked, target reached)."""
    FAILED = "failed"
    """Gave up (ball lost, target unreachable)."""


@dataclass(frozen=True, slots=True)
class Command:
    """A low-level command for one control period. Velocities are in the world
    frame; ``kick_speed_mps`` > 0 fires the kicker along the robot's heading;
    ``dribble`` turns the ball handler's dribbler on (off by default: a skill turns it
    on only while it receives or holds the ball, and a robot whose dribbler is off
    does not catch the ball, which bounces off it)."""

    vel: Vec = (0.0, 0.0)
    omega: float = 0.0
    kick_speed_mps: float = 0.0
    dribble: bool = False


@runtime_checkable
class Robot(Protocol):
    """One robot, as the runtime sees it."""

    @property
    def robot_id(self) -> int:
        """This robot's id (unique in its team)."""
        ...

    def world(self) -> WorldState:
        """This robot's current belief about the world."""
        ...

    def run_skill(self, skill: str, args: Mapping[str, Value]) -> SkillStatus:
        """Run one control tick of ``skill`` with ``args`` (named as declared in the
        vocabulary); the resulting command is applied at the next physics step.
        Unknown skills or bad arguments raise :class:`stp.errors.RobotInterfaceError`."""
        ...

    def decide(self, decision: str, args: Mapping[str, Value]) -> Value:
        """Evaluate a decision function (``choose_pass_receiver``...)."""
        ...
