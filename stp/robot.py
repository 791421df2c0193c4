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

from stp.errors import ConfigError
from stp.geometry import Zone
from stp.world import Vec, WorldState

__all__ = ["SkillStatus", "Command", "Value", "Robot", "MotionLimits", "MotionLimited",
           "DEFAULT_MOTION_LIMITS", "motion_limits_of", "SkillRestart", "restart_skill"]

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


@dataclass(frozen=True, slots=True)
class MotionLimits:
    """A robot's translational limits, used for time-based role-assignment cost.
    Defaults: 2 m/s and 3 m/s^2, the simulator's default robot
    (:class:`stp.sim.specs.RobotLimits`, which cites published MSL configurations)."""

    max_speed_mps: float = 2.0
    max_accel_mps2: float = 3.0

    def __post_init__(self) -> None:
        for name in ("max_speed_mps", "max_accel_mps2"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not v > 0 or v == float("inf"):
                raise ConfigError(f"MotionLimits.{name} must be a positive finite number, got {v!r}")

    def travel_time_s(self, distance_m: float) -> float:
        """Time to cover ``distance_m`` from standstill to standstill under a
        trapezoidal (or, when too short to reach top speed, triangular) profile."""
        d = abs(distance_m)
        v, a = self.max_speed_mps, self.max_accel_mps2
        if d * a <= v * v:  # never reaches top speed: accelerate d/2, brake d/2
            return 2.0 * (d / a) ** 0.5
        return d / v + v / a


DEFAULT_MOTION_LIMITS = MotionLimits()
"""The limits assumed for a robot that does not report its own."""


@runtime_checkable
class MotionLimited(Protocol):
    """Optional addition to :class:`Robot`: a robot that reports its motion limits.
    It is a separate protocol so that existing implementations of :class:`Robot`
    stay valid; :func:`motion_limits_of` falls back to :data:`DEFAULT_MOTION_LIMITS`."""

    def motion_limits(self) -> MotionLimits:
        """This robot's speed and acceleration limits."""
        ...


def motion_limits_of(robot: object) -> MotionLimits:
    """The robot's own limits if it reports them (:class:`MotionLimited`), else
    :data:`DEFAULT_MOTION_LIMITS`."""
    if isinstance(robot, MotionLimited):
        lim = robot.motion_limits()
        if isinstance(lim, MotionLimits):
            return lim
    return DEFAULT_MOTION_LIMITS


@runtime_checkable
class SkillRestart(Protocol):
    """Optional addition to :class:`Robot`: end the running skill's activation, so
    that the next :meth:`Robot.run_skill` starts it afresh (a tactic state entered
    again restarts its skill, ``docs/semantics.md``)."""

    def reset_skill(self) -> None:
        """Forget the current skill activation."""
        ...


def restart_skill(robot: object) -> bool:
    """Restart the robot's skill if it supports :class:`SkillRestart`; ``False``
    otherwise (its skills then restart only when the skill name changes)."""
    if isinstance(robot, SkillRestart):
        robot.reset_skill()
        return True
    return False
