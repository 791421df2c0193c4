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
           "PhysicsEvent", "G_MPS2", "kick_reach_m", "kick_speed_for"]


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


_FALCONS_VC = "Falcons-Robocup/code config/VelocityControl.yaml, commit 2281a856"


@dataclass(frozen=True, slots=True)
class RobotLimits:
    """Motion limits of one robot, in the robot's own frame (forward = along its
    heading, sideways = across it), without and with the ball.

    Source: a public MSL team's motion configuration, the Falcons' open code,
    ``config/VelocityControl.yaml`` at commit 2281a856 (repository
    Falcons-Robocup/code). Motion type ``NORMAL`` for driving without the ball
    (``maxVelYforward`` 1.8, ``maxVelYbackward`` 1.3, ``maxVelX`` 0.7 m/s,
    ``maxAccYforward`` 3.0, ``maxAccYbackward`` 2.0, ``maxAccX`` 1.0 m/s^2,
    ``maxDecY`` 10, ``maxDecX`` 20 m/s^2, ``maxVelRz`` 2.0 rad/s, ``maxAccRz``
    2.0, ``maxDecRz`` 60 rad/s^2) and ``WITH_BALL`` while holding it (1.2, 0.5,
    0.5 m/s; 3.0, 1.5, 1.0 m/s^2; 3.0 rad/s, 3.0 rad/s^2). The Falcons' Y axis
    is forward and X sideways. Another version of the file (commit dca3ffdf) has
    1.6 m/s in every direction, 1.0 m/s^2 and 2.5 m/s^2 braking: the limits are a
    team's tuning, not physics, and differ between versions.

    The physics clips a commanded velocity to the box of these limits (keeping
    its direction) and reaches it with the acceleration limit of the direction
    of the change (braking when the change opposes the motion along an axis)."""

    max_speed_mps: float = 1.8
    """Forward speed limit (``NORMAL.maxVelYforward``)."""
    max_accel_mps2: float = 3.0
    """Forward acceleration (``NORMAL.maxAccYforward``)."""
    max_turn_rate_radps: float = 2.0
    """``NORMAL.maxVelRz``."""
    max_turn_accel_radps2: float = 2.0
    """``NORMAL.maxAccRz``."""
    holding_speed_mps: float = 1.2
    """Forward speed limit while holding the ball (``WITH_BALL.maxVelYforward``)."""
    max_kick_speed_mps: float = 10.0
    """Kicker limit: ball speed along the heading. Estimate: MSL kickers shoot at
    up to about 10 m/s (the figure the project's issue states; no team file
    gives it in m/s)."""
    backward_speed_mps: float = 1.3
    """``NORMAL.maxVelYbackward``."""
    sideways_speed_mps: float = 0.7
    """``NORMAL.maxVelX``."""
    backward_accel_mps2: float = 2.0
    """``NORMAL.maxAccYbackward``."""
    sideways_accel_mps2: float = 1.0
    """``NORMAL.maxAccX``."""
    brake_forward_mps2: float = 10.0
    """Braking along the heading (``NORMAL.maxDecY``)."""
    brake_sideways_mps2: float = 20.0
    """Braking across the heading (``NORMAL.maxDecX``)."""
    turn_brake_radps2: float = 60.0
    """``NORMAL.maxDecRz``."""
    holding_backward_speed_mps: float = 0.5
    """``WITH_BALL.maxVelYbackward``."""
    holding_sideways_speed_mps: float = 0.5
    """``WITH_BALL.maxVelX``."""
    holding_turn_rate_radps: float = 3.0
    """``WITH_BALL.maxVelRz``."""
    holding_accel_mps2: float = 3.0
    """``WITH_BALL.maxAccYforward``."""
    holding_backward_accel_mps2: float = 1.5
    """``WITH_BALL.maxAccYbackward``."""
    holding_sideways_accel_mps2: float = 1.0
    """``WITH_BALL.maxAccX``."""

    def __post_init__(self) -> None:
        for name in ("max_speed_mps", "backward_speed_mps", "sideways_speed_mps"):
            _check(self, name, 0, 10, " m/s")
        for name in ("max_accel_mps2", "backward_accel_mps2", "sideways_accel_mps2",
                     "brake_forward_mps2", "brake_sideways_mps2", "holding_accel_mps2",
                     "holding_backward_accel_mps2", "holding_sideways_accel_mps2"):
            _check(self, name, 0, 50, " m/s^2")
        _check(self, "max_turn_rate_radps", 0, 50, " rad/s")
        _check(self, "holding_turn_rate_radps", 0, 50, " rad/s")
        _check(self, "max_turn_accel_radps2", 0, 500, " rad/s^2")
        _check(self, "turn_brake_radps2", 0, 500, " rad/s^2")
        _check(self, "holding_speed_mps", 0, self.max_speed_mps, " m/s", why=" (max_speed_mps)")
        _check(self, "holding_backward_speed_mps", 0, 10, " m/s")
        _check(self, "holding_sideways_speed_mps", 0, 10, " m/s")
        _check(self, "max_kick_speed_mps", 0, 20, " m/s")

    def speeds(self, holding: bool) -> tuple[float, float, float]:
        """(forward, backward, sideways) speed limits."""
        if holding:
            return (self.holding_speed_mps, self.holding_backward_speed_mps,
                    self.holding_sideways_speed_mps)
        return (self.max_speed_mps, self.backward_speed_mps, self.sideways_speed_mps)

    def accels(self, holding: bool) -> tuple[float, float, float, float, float]:
        """(forward, backward, sideways, forward braking, sideways braking) limits."""
        if holding:
            return (self.holding_accel_mps2, self.holding_backward_accel_mps2,
                    self.holding_sideways_accel_mps2, self.brake_forward_mps2,
                    self.brake_sideways_mps2)
        return (self.max_accel_mps2, self.backward_accel_mps2, self.sideways_accel_mps2,
                self.brake_forward_mps2, self.brake_sideways_mps2)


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


G_MPS2 = 9.81
"""Standard gravity."""


@dataclass(frozen=True, slots=True)
class BallSpec:
    """The ball: FIFA size 5 (diameter 0.22 m, 0.43 kg), which the MSL rules use.

    After a kick the ball **slides**, then **rolls**:

    - ``rolling_decel_mps2`` = 0.6 m/s^2: rolling resistance as a constant
      deceleration. Source of the range: the FIFA quality test for artificial turf
      (a ball rolled off a 1 m ramp must roll 4-10 m) implies 0.6-1.5 m/s^2; an MSL
      field is short-pile carpet, on which a ball rolls far, so we take the lower
      end of the range.
    - ``sliding_friction`` = 0.4: the kinetic friction coefficient while the ball
      slides (deceleration ``mu g`` = 3.9 m/s^2). Estimate: rubber-like ball cover
      on synthetic carpet, typically 0.3-0.6; no MSL source measures it.
    - ``rolling_fraction`` = 0.6: a ball kicked without spin slides until it rolls,
      which for a thin spherical shell (moment of inertia ``2/3 m r^2``) happens
      at 3/5 of the kick speed (rigid-body mechanics: friction slows the centre at
      ``mu g`` while it spins the ball up at ``3 mu g / (2 r)``)."""

    radius_m: float = 0.11
    mass_kg: float = 0.43
    rolling_decel_mps2: float = 0.6
    elasticity: float = 1.0
    """Multiplied by the other shape's elasticity (Chipmunk multiplies)."""
    friction: float = 0.3
    sliding_friction: float = 0.4
    rolling_fraction: float = 0.6

    def __post_init__(self) -> None:
        _check(self, "radius_m", 0, 0.25, " m")
        _check(self, "mass_kg", 0, 2, " kg")
        _check(self, "rolling_decel_mps2", 0, 10, " m/s^2", lo_open=False)
        _check(self, "elasticity", 0, 1, lo_open=False)
        _check(self, "friction", 0, 10, lo_open=False)
        _check(self, "sliding_friction", 0, 2, lo_open=False)
        _check(self, "rolling_fraction", 0, 1, lo_open=False)

    @property
    def sliding_decel_mps2(self) -> float:
        """Deceleration while sliding, ``mu g``."""
        return self.sliding_friction * G_MPS2

    def reach_m(self, kick_speed_mps: float) -> float:
        """How far a ball kicked at ``kick_speed_mps`` travels on open ground."""
        return kick_reach_m(kick_speed_mps, self.sliding_decel_mps2, self.rolling_fraction,
                            self.rolling_decel_mps2)


def kick_reach_m(v0: float, slide_decel: float, rolling_fraction: float,
                 roll_decel: float) -> float:
    """Distance a ball kicked at ``v0`` travels: sliding down to
    ``rolling_fraction * v0`` at ``slide_decel``, then rolling to rest at ``roll_decel``."""
    vr = rolling_fraction * v0
    slide = (v0 * v0 - vr * vr) / (2 * slide_decel) if slide_decel > 0 else 0.0
    roll = vr * vr / (2 * roll_decel) if roll_decel > 0 else math.inf
    return slide + roll


def kick_speed_for(distance_m: float, arrive_mps: float, slide_decel: float,
                   rolling_fraction: float, roll_decel: float) -> float:
    """The kick speed at which the ball still moves at ``arrive_mps`` after
    ``distance_m`` under the sliding-then-rolling model."""
    a_s, a_r, f = slide_decel, roll_decel, rolling_fraction
    if a_s > 0 and f < 1:
        # arriving while rolling: (f v0)^2 - 2 a_r (d - d_s(v0)) = v^2
        v0 = math.sqrt((arrive_mps ** 2 + 2 * a_r * distance_m) / (f * f + (1 - f * f) * a_r / a_s))
        if (v0 * v0 * (1 - f * f)) / (2 * a_s) <= distance_m:
            return v0
        return math.sqrt(arrive_mps ** 2 + 2 * a_s * distance_m)  # still sliding there
    return math.sqrt(arrive_mps ** 2 + 2 * a_r * distance_m)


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
