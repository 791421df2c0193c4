"""Shared pieces of the skill controllers: configuration, small vector helpers, the
controller base class and the motion primitive (drive to a point avoiding robots).

Everything here works on plain tuples and floats: the controllers run at the
control rate for up to 22 robots, so a call must cost tens of microseconds, not
milliseconds (numpy's per-call overhead is larger than the work on 2-vectors).

Frames: a controller always works in its team's frame, MSL axes: our goal at
``y = -half_length``, the goal we attack at ``y = +half_length``. The scripted
opponents reuse the controllers by mirroring their world (see
:mod:`stp.sim.opponents`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from stp.robot import Command, SkillStatus, Value
from stp.sim.field import MSL_22x14
from stp.world import RobotState, Vec, WorldState

__all__ = [
    "Pitch",
    "MotionConfig",
    "BallModel",
    "BallHandlingConfig",
    "KickConfig",
    "DefenceConfig",
    "PositionConfig",
    "SkillConfig",
    "RobotMemory",
    "SkillController",
    "STOP",
    "drive_velocity",
    "face_omega",
    "angle_to",
    "wrap_angle",
    "dist_point_segment",
    "ball_position_at",
    "ball_stop_time",
]


# --------------------------------------------------------------------------- configuration


@dataclass(frozen=True, slots=True)
class Pitch:
    """The field facts the skills need, in metres. Defaults: the simulator's
    ``MSL_22x14`` field (one source: :mod:`stp.sim.field`, which cites its numbers)."""

    half_length_m: float = MSL_22x14.length_m / 2
    half_width_m: float = MSL_22x14.width_m / 2
    goal_half_width_m: float = MSL_22x14.goal_width_m / 2
    penalty_area_half_width_m: float = MSL_22x14.penalty_area_width_m / 2
    penalty_area_depth_m: float = MSL_22x14.penalty_area_depth_m
    goal_area_half_width_m: float = MSL_22x14.goal_area_width_m / 2
    goal_area_depth_m: float = MSL_22x14.goal_area_depth_m

    @property
    def our_goal(self) -> Vec:
        """Centre of our goal line."""
        return (0.0, -self.half_length_m)

    @property
    def their_goal(self) -> Vec:
        """Centre of the goal line we attack."""
        return (0.0, self.half_length_m)

    def in_our_penalty_area(self, p: Vec) -> bool:
        """True if ``p`` lies in our penalty area."""
        return (abs(p[0]) <= self.penalty_area_half_width_m
                and p[1] <= -self.half_length_m + self.penalty_area_depth_m)

    @classmethod
    def from_field(cls, geometry: Any) -> Pitch:
        """Build from the simulator's ``FieldGeometry`` (duck-typed: reads its length,
        width, goal width and area sizes)."""
        g = geometry
        return cls(
            half_length_m=float(g.length_m) / 2,
            half_width_m=float(g.width_m) / 2,
            goal_half_width_m=float(g.goal_width_m) / 2,
            penalty_area_half_width_m=float(g.penalty_area_width_m) / 2,
            penalty_area_depth_m=float(g.penalty_area_depth_m),
            goal_area_half_width_m=float(g.goal_area_width_m) / 2,
            goal_area_depth_m=float(g.goal_area_depth_m),
        )


@dataclass(frozen=True, slots=True)
class MotionConfig:
    """Driving. Speeds and accelerations match the simulator's default robot's
    forward limits (:class:`stp.sim.specs.RobotLimits`, from a published MSL team
    configuration); the physics enforces the real, direction-dependent limits, the
    controller uses these to brake in time."""

    max_speed_mps: float = 1.8
    max_accel_mps2: float = 3.0
    max_omega_radps: float = 2.0
    heading_gain_per_s: float = 10.0
    """Proportional gain of the heading controller (rad/s per rad of error)."""
    arrive_tolerance_m: float = 0.1
    """go_to_target succeeds within this distance (the catalogue's 0.1 m)."""
    robot_radius_m: float = 0.26
    """Half the 0.52 m footprint: used for clearance when avoiding robots."""
    avoid_margin_m: float = 0.2
    """Extra clearance kept from other robots' bodies when driving past them."""
    avoid_lookahead_m: float = 3.0
    """Robots further along the path than this are ignored for avoidance."""
    mouth_offset_m: float = 0.37
    """Robot centre to ball centre when the ball is in the mouth (0.26 m half
    footprint + 0.11 m ball radius)."""


@dataclass(frozen=True, slots=True)
class BallModel:
    """What the skills assume about the ball (must match the physics for good
    predictions)."""

    rolling_decel_mps2: float = 0.6
    """Constant rolling deceleration (the simulator's default)."""
    radius_m: float = 0.11
    sliding_decel_mps2: float = 0.4 * 9.81
    """Deceleration while a kicked ball slides (the simulator's default)."""
    rolling_fraction: float = 0.6
    """A kicked ball slides until it has slowed to this fraction of its kick speed."""


@dataclass(frozen=True, slots=True)
class KickConfig:
    """Passing and shooting."""

    max_kick_speed_mps: float = 10.0
    """Kicker limit (about 10 m/s, as the issue states for MSL kickers)."""
    shoot_speed_mps: float = 10.0
    """Shots are kicked at the kicker's limit."""
    pass_arrival_speed_mps: float = 3.0
    """Pass speed is chosen so that the ball still rolls at about this speed at the
    receiver: a firm pass (a slow one gives defenders seconds to reach its path),
    well inside what the ball handler absorbs (7 m/s closing speed)."""
    min_pass_speed_mps: float = 3.0
    max_pass_speed_mps: float = 8.0
    pass_aim_tolerance_rad: float = 0.05
    """Kick when the heading is within this of the aim (0.25 m off at 5 m)."""
    shoot_aim_tolerance_rad: float = 0.04
    lead_iterations: int = 3
    """Fixed-point iterations when leading a moving receiver."""
    max_lead_m: float = 1.5
    """The aim is never further than this ahead of the receiver: receivers slow down
    and stop (and receive_pass steps onto the ball's line), so extrapolating their
    velocity over the whole flight overshoots."""
    regain_radius_m: float = 1.0
    """A kicking skill without the ball collects it when it is this close, and fails
    otherwise."""


@dataclass(frozen=True, slots=True)
class DefenceConfig:
    """Blocking, goalkeeping and marking."""

    block_distance_m: float = 1.2
    """block stands this far from the ball on the ball-to-goal line."""
    keeper_depth_m: float = 0.4
    """keep_goal stands on an arc of this radius around our goal centre (inside
    the 0.75 m deep goal area)."""
    keeper_post_margin_m: float = 0.15
    """The keeper stays this far inside the posts across the goal."""
    keeper_shot_speed_mps: float = 1.0
    """A ball moving towards the goal line faster than this is treated as a shot."""
    mark_distance_m: float = 0.8
    """mark stands this far from the opponent, on its line to the ball."""


@dataclass(frozen=True, slots=True)
class PositionConfig:
    """Open-position search (find_optimal_position, position_in_zone)."""

    grid_n: int = 5
    """Candidate points per axis of the zone's bounding box."""
    refresh_s: float = 0.5
    """position_in_zone re-runs the search at most this often (the chosen point is
    kept in between, which also stops it jittering)."""
    opponent_cap_m: float = 3.0
    """Distances to opponents beyond this do not add openness."""
    lane_cap_m: float = 1.5
    """Lane clearance beyond this does not add openness."""
    target_weight: float = 0.5
    """Cost per metre from the requested target in position_in_zone."""
    goal_weight: float = 0.05
    """Reward per metre closer to the goal we attack."""


@dataclass(frozen=True, slots=True)
class BallHandlingConfig:
    """Getting, receiving and carrying the ball."""

    predict_step_s: float = 0.2
    """Time step of the intercept search along the predicted ball path."""
    predict_horizon_s: float = 6.0
    reaction_s: float = 0.3
    """Allowance for turning and accelerating when estimating the time to reach a
    point (at 3 m/s^2 a robot needs about 0.7 s to reach 2 m/s, half of it lost)."""
    slow_radius_m: float = 0.8
    """Within this distance of the ball the approach slows down."""
    approach_speed_mps: float = 0.8
    """Final approach speed relative to the ball, so that the handler can take it."""
    facing_tolerance_rad: float = 0.4
    """Closer than ``slow_radius_m`` the robot creeps until it faces the ball this well."""
    dribble_speed_mps: float = 1.2
    """Speed while carrying the ball (below the physics' holding limit)."""
    dribble_omega_radps: float = 3.0
    """Turn rate limit while carrying the ball."""
    dribble_tolerance_m: float = 0.2
    """dribble_to succeeds when the ball is this close to the target."""
    receive_min_speed_mps: float = 0.5
    """A slower ball is not a pass: receive_pass goes and gets it instead."""
    cushion_fraction: float = 0.3
    """While a pass arrives the receiver backs off at this fraction of the ball speed
    (less relative speed for the handler)."""
    cushion_radius_m: float = 1.2


@dataclass(frozen=True, slots=True)
class SkillConfig:
    """Every skill parameter, grouped by family."""

    pitch: Pitch = field(default_factory=Pitch)
    motion: MotionConfig = field(default_factory=MotionConfig)
    ball: BallModel = field(default_factory=BallModel)
    handling: BallHandlingConfig = field(default_factory=BallHandlingConfig)
    kick: KickConfig = field(default_factory=KickConfig)
    defence: DefenceConfig = field(default_factory=DefenceConfig)
    position: PositionConfig = field(default_factory=PositionConfig)
    carry_limit_m: float = 2.7
    """dribble_to never carries the ball further than this from where the robot took
    it: the rules allow 3 m; 0.3 m is kept as a margin for sensing error."""


# --------------------------------------------------------------------------- controller base


@dataclass(slots=True)
class RobotMemory:
    """Facts a robot remembers across skills (kept by the :class:`SimRobot`)."""

    carry_start: Vec | None = None
    """Where the robot took the ball (None when it does not hold it)."""


STOP = Command(vel=(0.0, 0.0), omega=0.0)


class SkillController:
    """Base class of the skill controllers.

    A controller instance lives for one *activation* of a skill on one robot (the
    robot makes a fresh one when the skill changes), so it may keep memory. The
    lifecycle is ``initialise`` (first tick), ``update`` (every tick) and
    ``terminate`` (when the robot switches away); :meth:`tick` runs it and is not
    overridden.
    """

    name: ClassVar[str] = ""
    params: ClassVar[tuple[tuple[str, str], ...]] = ()
    """(parameter name, kind) in declaration order; kinds: point, zone, role, real, symbol."""

    def __init__(self, cfg: SkillConfig, robot_id: int) -> None:
        self.cfg = cfg
        self.robot_id = robot_id
        self._started = False

    def tick(self, world: WorldState, args: Mapping[str, Value],
             mem: RobotMemory, me: RobotState | None = None) -> tuple[Command, SkillStatus]:
        """Run one control tick on ``world`` (this robot's belief). ``me``, when given,
        must be ``world.robot(robot_id)`` (a caller that already looked it up)."""
        if me is None:
            me = world.robot(self.robot_id)
            if me is None:
                return STOP, SkillStatus.FAILED
        if not self._started:
            self._started = True
            self.initialise(world, me, args)
        return self.update(world, me, args, mem)

    def initialise(self, world: WorldState, me: RobotState, args: Mapping[str, Value]) -> None:
        """Called once, on the first tick of an activation."""

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        """One tick: the command and the status."""
        raise NotImplementedError

    def terminate(self) -> None:
        """Called when the robot switches to another skill."""


# --------------------------------------------------------------------------- geometry helpers


_PI = math.pi
_TWO_PI = 2 * math.pi


def wrap_angle(a: float) -> float:
    """``a`` wrapped into [-pi, pi)."""
    return (a + _PI) % _TWO_PI - _PI


def angle_to(p: Vec, q: Vec) -> float:
    """Heading from ``p`` towards ``q``."""
    return math.atan2(q[1] - p[1], q[0] - p[0])


def dist_point_segment(p: Vec, a: Vec, b: Vec) -> float:
    """Distance from ``p`` to the segment ``a``-``b``."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    n = dx * dx + dy * dy
    if n == 0.0:
        return math.hypot(p[0] - ax, p[1] - ay)
    t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / n
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def ball_stop_time(speed_mps: float, decel_mps2: float) -> float:
    """Time until a rolling ball stops."""
    return speed_mps / decel_mps2 if decel_mps2 > 0 else math.inf


def ball_position_at(pos: Vec, vel: Vec, t_s: float, decel_mps2: float) -> Vec:
    """Predicted ball position after ``t_s`` under constant rolling deceleration
    (walls and robots ignored)."""
    s = math.hypot(vel[0], vel[1])
    if s < 1e-9:
        return pos
    t = min(t_s, ball_stop_time(s, decel_mps2))
    d = s * t - 0.5 * decel_mps2 * t * t
    return (pos[0] + vel[0] / s * d, pos[1] + vel[1] / s * d)


def face_omega(me: RobotState, heading: float, m: MotionConfig) -> float:
    """Turn rate that turns ``me`` towards ``heading`` (P control, clamped)."""
    w = ((heading - me.heading + _PI) % _TWO_PI - _PI) * m.heading_gain_per_s
    lim = m.max_omega_radps
    return lim if w > lim else (-lim if w < -lim else w)


def drive_velocity(world: WorldState, me: RobotState, target: Vec, m: MotionConfig,
                   *, speed_cap_mps: float | None = None, avoid: bool = True,
                   ignore_ids: tuple[int, ...] = ()) -> Vec:
    """World-frame velocity that drives ``me`` to ``target``: full speed, braking so as
    to stop at the target, and steering round the first robot (ours or theirs) that
    blocks the straight path. ``ignore_ids`` are own robot ids not avoided."""
    px, py = me.pos
    tx, ty = target
    dx, dy = tx - px, ty - py
    hypot = math.hypot
    dist = hypot(dx, dy)
    if dist < 1e-6:
        return (0.0, 0.0)
    ux, uy = dx / dist, dy / dist
    if avoid:
        clearance = 2 * m.robot_radius_m + m.avoid_margin_m
        lookahead = m.avoid_lookahead_m
        reach = lookahead if lookahead < dist else dist
        half = clearance * 0.5
        best_along = math.inf
        block: tuple[float, float, float] | None = None
        my_id = me.id
        # The same test for both teams (two loops: this runs for every robot, every tick).
        for r in world.own:
            if not r.active or r.id == my_id or r.id in ignore_ids:
                continue
            ox, oy = r.pos
            rx, ry = ox - px, oy - py
            along = rx * ux + ry * uy
            if along <= 0.0 or along > reach or along >= best_along:
                continue
            lateral = ux * ry - uy * rx
            if -clearance < lateral < clearance:
                # Do not detour round a robot standing on the target itself.
                if hypot(tx - ox, ty - oy) < half:
                    continue
                best_along, block = along, (ox, oy, lateral)
        for r in world.opponents:
            if not r.active:
                continue
            ox, oy = r.pos
            rx, ry = ox - px, oy - py
            along = rx * ux + ry * uy
            if along <= 0.0 or along > reach or along >= best_along:
                continue
            lateral = ux * ry - uy * rx
            if -clearance < lateral < clearance:
                if hypot(tx - ox, ty - oy) < half:
                    continue
                best_along, block = along, (ox, oy, lateral)
        if block is not None:
            bx, by, lateral = block
            side = -1.0 if lateral >= 0.0 else 1.0  # pass on the side away from it
            # Normal to the path, pointing to the side we pass on.
            nx, ny = -uy * side, ux * side
            wx, wy = bx + nx * clearance * 1.1 - px, by + ny * clearance * 1.1 - py
            wn = hypot(wx, wy)
            if wn > 1e-6:
                ux, uy = wx / wn, wy / wn
    # Brake so as to stop at the target: v = sqrt(2 a d), capped.
    speed = math.sqrt(2.0 * m.max_accel_mps2 * 0.8 * dist)
    top = m.max_speed_mps
    if not speed < top:  # min(top, speed)
        speed = top
    if speed_cap_mps is not None and speed > speed_cap_mps:
        speed = speed_cap_mps
    return (ux * speed, uy * speed)
