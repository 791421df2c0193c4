"""The simulator's physical specifications: robots, ball, ball handler, solver.

Every default is documented with where it comes from. Frozen dataclasses; pass
modified copies (``dataclasses.replace``) to :class:`stp.sim.env.SimConfig`.

Every spec checks its values when it is built (``__post_init__``, a few
comparisons): a non-finite or out-of-range value raises
:class:`stp.errors.ConfigError` naming the class, the field, the allowed range
and the value. Ranges: the MSL rules' robot (square footprint up to 0.52 m,
30-40 kg); everything else within generous physical bounds (stated per field in
the error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from stp.errors import ConfigError
from stp.sim.teams import Team
from stp.world import Vec

__all__ = ["RobotLimits", "RobotSpec", "BallSpec", "HandlerSpec", "PhysicsConfig", "RobotSetup",
           "PhysicsEvent"]


def _check(obj: object, name: str, lo: float, hi: float, unit: str = "", *,
           lo_open: bool = True, why: str = "") -> None:
    """Raise ConfigError unless ``obj.name`` is a finite number in (lo, hi] (or
    [lo, hi] with ``lo_open=False``)."""
    v = getattr(obj, name)
    cls = type(obj).__name__
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ConfigError(f"{cls}.{name} must be a finite number, got {v!r}")
    if v < lo or (lo_open and v == lo) or v > hi:
        rng = f"{'greater than' if lo_open else 'at least'} {lo:g} and at most {hi:g}{unit}"
        raise ConfigError(f"{cls}.{name} must be {rng}{why}, got {v!r}")


@dataclass(frozen=True, slots=True)
class RobotLimits:
    """Motion limits of one robot. Defaults: about 2 m/s and 3 m/s^2 as published MSL
    team configurations use for normal play (the figures the issue cites); 6 rad/s
    turn rate and 20 rad/s^2 turn acceleration are in the range omni-wheel MSL
    platforms reach."""

    max_speed_mps: float = 2.0
    max_accel_mps2: float = 3.0
    max_turn_rate_radps: float = 6.0
    max_turn_accel_radps2: float = 20.0
    holding_speed_mps: float = 1.5
    """Speed cap while holding the ball (a dribbling robot must drive slower)."""
    max_kick_speed_mps: float = 10.0
    """Kicker limit: ball speed along the heading (MSL kickers reach about 10 m/s)."""

    def __post_init__(self) -> None:
        _check(self, "max_speed_mps", 0, 10, " m/s")
        _check(self, "max_accel_mps2", 0, 50, " m/s^2")
        _check(self, "max_turn_rate_radps", 0, 50, " rad/s")
        _check(self, "max_turn_accel_radps2", 0, 500, " rad/s^2")
        _check(self, "holding_speed_mps", 0, self.max_speed_mps, " m/s", why=" (max_speed_mps)")
        _check(self, "max_kick_speed_mps", 0, 20, " m/s")


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """One robot's body: a square footprint (MSL maximum 0.52 m), mass 30-40 kg."""

    size_m: float = 0.52
    mass_kg: float = 35.0
    limits: RobotLimits = field(default_factory=RobotLimits)
    elasticity: float = 0.3
    friction: float = 0.5

    def __post_init__(self) -> None:
        _check(self, "size_m", 0, 0.52, " m", why=" (the MSL rules' footprint)")
        _check(self, "mass_kg", 30, 40, " kg", lo_open=False, why=" (the MSL rules' robot)")
        _check(self, "elasticity", 0, 1, lo_open=False)
        _check(self, "friction", 0, 10, lo_open=False)
        if not isinstance(self.limits, RobotLimits):
            raise ConfigError(f"RobotSpec.limits must be a RobotLimits, got {type(self.limits).__name__}")


@dataclass(frozen=True, slots=True)
class BallSpec:
    """The ball: FIFA size 5 (diameter 0.22 m, 0.43 kg).

    ``rolling_decel_mps2`` = 0.4 m/s^2: rolling resistance as a constant
    deceleration ``mu g`` with ``mu ~ 0.04``. The FIFA quality test for artificial
    turf (ball rolled off a 1 m ramp must roll 4-10 m) implies 0.6-1.5 m/s^2 on
    long-pile turf; an MSL field is short-pile carpet, on which a ball rolls
    further, so we take the lower value 0.4 m/s^2 (a 4 m/s pass rolls 20 m)."""

    radius_m: float = 0.11
    mass_kg: float = 0.43
    rolling_decel_mps2: float = 0.4
    elasticity: float = 1.0
    """Multiplied by the other shape's elasticity (Chipmunk multiplies)."""
    friction: float = 0.3

    def __post_init__(self) -> None:
        _check(self, "radius_m", 0, 0.25, " m")
        _check(self, "mass_kg", 0, 2, " kg")
        _check(self, "rolling_decel_mps2", 0, 10, " m/s^2", lo_open=False)
        _check(self, "elasticity", 0, 1, lo_open=False)
        _check(self, "friction", 0, 10, lo_open=False)


@dataclass(frozen=True, slots=True)
class HandlerSpec:
    """Ball handler (dribbler) and carrying rules."""

    mouth_half_width_m: float = 0.15
    """A ball touching the front face within this lateral offset is in the mouth."""
    capture_speed_mps: float = 1.5
    """The ball is taken when in the mouth and slower than this relative to the robot."""
    catch_speed_mps: float = 7.0
    """A ball hitting the mouth slower than this is absorbed; faster ones bounce off."""
    release_distance_m: float = 0.15
    """The ball is lost when pushed this far from the mouth point."""
    grip_force_n: float = 30.0
    """Force with which the handler keeps the ball in the mouth (the ball still
    collides with the holder, so a robot pressing on it pushes the holder)."""
    hold_gap_m: float = 0.01
    """The held ball sits this far in front of the robot's face (so it does not
    rest in contact with its holder)."""
    tackle_time_s: float = 0.5
    """An opponent keeping the held ball in its own mouth this long takes it."""
    tackle_cooldown_s: float = 1.0
    """A robot that just lost the ball cannot tackle for it this long (no ping-pong
    between two robots pressing the ball from both sides)."""
    carry_limit_m: float = 3.0
    """The rules' limit on the distance a robot may carry the ball (reported)."""

    def __post_init__(self) -> None:
        for name, hi in (("mouth_half_width_m", 0.26), ("capture_speed_mps", 20), ("catch_speed_mps", 30),
                         ("release_distance_m", 1), ("grip_force_n", 1000), ("tackle_time_s", 60),
                         ("carry_limit_m", 100)):
            _check(self, name, 0, hi)
        _check(self, "hold_gap_m", 0, 0.1, " m", lo_open=False)
        _check(self, "tackle_cooldown_s", 0, 60, " s", lo_open=False)


@dataclass(frozen=True, slots=True)
class PhysicsConfig:
    """The world's physical constants and solver settings."""

    dt_s: float = 0.01
    """Physics step (pymunk recommends a fixed step)."""
    max_ball_travel_m: float = 0.06
    """Sub-steps are chosen so the ball moves at most this far per sub-step relative
    to a robot at full speed (half the smallest obstacle plus the ball's radius)."""
    iterations: int = 10
    """Chipmunk solver iterations (its default)."""
    collision_slop_m: float = 0.005
    """Overlap Chipmunk leaves uncorrected (its default, 0.1, assumes pixel units)."""
    ball: BallSpec = field(default_factory=BallSpec)
    handler: HandlerSpec = field(default_factory=HandlerSpec)
    wall_elasticity: float = 0.6
    post_elasticity: float = 0.5
    net_elasticity: float = 0.1
    """The net absorbs most of the ball's energy."""
    wall_radius_m: float = 0.05

    def __post_init__(self) -> None:
        _check(self, "dt_s", 0, 0.1, " s")
        _check(self, "max_ball_travel_m", 0, 1, " m")
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or self.iterations < 1:
            raise ConfigError(f"PhysicsConfig.iterations must be a positive integer, got {self.iterations!r}")
        _check(self, "collision_slop_m", 0, 0.1, " m", lo_open=False)
        for name in ("wall_elasticity", "post_elasticity", "net_elasticity"):
            _check(self, name, 0, 1, lo_open=False)
        _check(self, "wall_radius_m", 0, 0.5, " m")
        if not isinstance(self.ball, BallSpec) or not isinstance(self.handler, HandlerSpec):
            raise ConfigError("PhysicsConfig.ball and .handler must be a BallSpec and a HandlerSpec")


@dataclass(frozen=True, slots=True)
class RobotSetup:
    """Where one robot starts."""

    team: Team
    id: int
    pos: Vec
    heading: float = 0.0
    spec: RobotSpec = field(default_factory=RobotSpec)


@dataclass(frozen=True, slots=True)
class PhysicsEvent:
    """Something the ball handler did: ``capture``, ``release`` (``reason`` says
    why), ``kick`` (``speed_mps``), ``tackle``, ``carry_limit``; ``robot`` is the
    robot's index in the world (see :attr:`Physics.setups`)."""

    kind: str
    robot: int
    value: float = 0.0
    reason: str = ""
