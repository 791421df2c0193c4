"""The CMDragons'02 dialect's decision functions (declared in
``stp/lang/prelude/cmd02.stp``): the OROLE functions, which pick an opponent, and
the coordinate functions, which mirror points and build regions. Pure, cheap
functions of the robot's own world model (MSL axes: +y towards the goal we
attack, our goal at ``y = -half_length``, x across the field).

**OROLE functions** return the chosen opponent's id (``RobotState.id``), or
``-1`` when there is no active opponent. Inactive opponents are never chosen;
ties go to the lower id. Following the comments of ``cmd02.stp``,
``most_downfield`` is the opponent deepest towards *their own* goal (largest y)
and ``most_upfield`` the one nearest *our* goal (smallest y): "downfield" is our
attacking direction, as in the 2002 release, whoever the robot is.

**Side functions** mirror across the field's long axis (``x -> -x``; a heading
``a`` becomes ``pi - a``). A flagged 2002 point is written for the ball on the
attacker's left (2002 +y, which the quarter turn makes IR -x): it is kept when
the chosen side is ``x <= 0`` and mirrored when it is ``x > 0``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from stp.errors import RobotInterfaceError
from stp.geometry import Disc, Polygon
from stp.robot import Value
from stp.sim.skills._common import SkillConfig, dist_point_segment, wrap_angle
from stp.world import RobotState, Vec, WorldState

__all__ = [
    "CENTRAL_FRACTION",
    "GOAL_SAMPLES",
    "NO_OPPONENT",
    "shot_openness",
    "best_shot",
    "most_downfield",
    "most_upfield",
    "closest_to_ball",
    "closest_to_shot",
    "best_pass",
    "goalie",
    "ball_side",
    "strong_side",
    "ball_or_strong_side",
    "side_point",
    "side_angle",
    "seg_region",
    "circle_region",
    "CMD02_DECISIONS",
    "decide",
]

NO_OPPONENT = -1
"""What an OROLE function returns when there is no active opponent."""

GOAL_SAMPLES = 9
"""Points sampled across our goal mouth when measuring an open shot."""

CENTRAL_FRACTION = 0.1
"""``side_ball_or_strong``: the ball is central when ``|x|`` is below this fraction
of the half width (115 mm on the 2002 field, 0.7 m on the MSL field)."""


# --------------------------------------------------------------------------- OROLE functions


def _active(world: WorldState) -> list[RobotState]:
    return [o for o in world.opponents if o.active]


def _argmin(cands: list[RobotState], key: dict[int, float]) -> int:
    """The id with the smallest key, ties to the lower id; ``NO_OPPONENT`` if none."""
    if not cands:
        return NO_OPPONENT
    return min(cands, key=lambda o: (key[o.id], o.id)).id


def shot_openness(world: WorldState, shooter: RobotState, cfg: SkillConfig) -> float:
    """The open part of our goal as seen from ``shooter``, in radians: the angle the
    goal mouth subtends times the fraction of :data:`GOAL_SAMPLES` goal points
    whose lane from the shooter no other active robot (ours or theirs) comes
    within a robot radius plus a ball radius of."""
    pitch = cfg.pitch
    gy = -pitch.half_length_m
    gw = pitch.goal_half_width_m
    sx, sy = shooter.pos
    width = abs(math.atan2(gy - sy, gw - sx) - math.atan2(gy - sy, -gw - sx))
    if width > math.pi:
        width = 2 * math.pi - width
    clear = cfg.motion.robot_radius_m + cfg.ball.radius_m
    blockers = [r.pos for r in world.own if r.active]
    blockers += [o.pos for o in world.opponents if o.active and o.id != shooter.id]
    n_open = 0
    for k in range(GOAL_SAMPLES):
        g = (-gw + 2 * gw * k / (GOAL_SAMPLES - 1), gy)
        if all(dist_point_segment(b, shooter.pos, g) > clear for b in blockers):
            n_open += 1
    return width * n_open / GOAL_SAMPLES


def best_shot(world: WorldState, cfg: SkillConfig) -> int:
    """The opponent with the widest open shot at our goal (:func:`shot_openness`);
    among equally open ones (no shot at all, say) the nearest our goal."""
    cands = _active(world)
    goal = cfg.pitch.our_goal
    score = {o.id: -shot_openness(world, o, cfg) for o in cands}
    if not cands:
        return NO_OPPONENT
    return min(cands, key=lambda o: (score[o.id], math.dist(o.pos, goal), o.id)).id


def most_downfield(world: WorldState) -> int:
    """The opponent deepest towards their own goal (largest y)."""
    cands = _active(world)
    return _argmin(cands, {o.id: -o.pos[1] for o in cands})


def most_upfield(world: WorldState) -> int:
    """The opponent nearest our goal (smallest y)."""
    cands = _active(world)
    return _argmin(cands, {o.id: o.pos[1] for o in cands})


def closest_to_ball(world: WorldState) -> int:
    """The opponent nearest the ball."""
    cands = _active(world)
    ball = world.ball.pos
    return _argmin(cands, {o.id: math.dist(o.pos, ball) for o in cands})


def closest_to_shot(world: WorldState, cfg: SkillConfig) -> int:
    """The opponent nearest the segment from the ball to our goal centre."""
    cands = _active(world)
    ball, goal = world.ball.pos, cfg.pitch.our_goal
    return _argmin(cands, {o.id: dist_point_segment(o.pos, ball, goal) for o in cands})


def best_pass(world: WorldState, cfg: SkillConfig) -> int:
    """The opponent nearest the ball among those with an open shot at our goal
    (:func:`shot_openness` > 0); the nearest the ball if none has one."""
    cands = _active(world)
    open_ = [o for o in cands if shot_openness(world, o, cfg) > 0.0]
    pool = open_ or cands
    ball = world.ball.pos
    return _argmin(pool, {o.id: math.dist(o.pos, ball) for o in pool})


def goalie(world: WorldState, cfg: SkillConfig) -> int:
    """Their goalkeeper: the opponent nearest their goal centre, preferring one
    inside their penalty area."""
    cands = _active(world)
    p = cfg.pitch
    goal = p.their_goal

    def outside(o: RobotState) -> float:
        inside = (abs(o.pos[0]) <= p.penalty_area_half_width_m
                  and o.pos[1] >= p.half_length_m - p.penalty_area_depth_m)
        return 0.0 if inside else 1.0

    if not cands:
        return NO_OPPONENT
    return min(cands, key=lambda o: (outside(o), math.dist(o.pos, goal), o.id)).id


# --------------------------------------------------------------------------- sides


def ball_side(world: WorldState) -> int:
    """``-1`` when the ball is at ``x <= 0`` (the side flagged points are written
    for), ``+1`` when it is at ``x > 0``."""
    return 1 if world.ball.pos[0] > 0 else -1


def strong_side(world: WorldState) -> int:
    """The side with more active opponents: ``+1`` for ``x > 0``, ``-1`` otherwise
    (a tie, or opponents exactly on the axis, counts as ``-1``)."""
    right = sum(1 for o in world.opponents if o.active and o.pos[0] > 0)
    left = sum(1 for o in world.opponents if o.active and o.pos[0] < 0)
    return 1 if right > left else -1


def ball_or_strong_side(world: WorldState, cfg: SkillConfig) -> int:
    """The ball's side, or the strong side when the ball is central
    (``|x| <`` :data:`CENTRAL_FRACTION` of the half width)."""
    if abs(world.ball.pos[0]) < CENTRAL_FRACTION * cfg.pitch.half_width_m:
        return strong_side(world)
    return ball_side(world)


def side_point(p: Vec, side: int) -> Vec:
    """``p`` as written (``side == -1``) or mirrored across the long axis (``+1``)."""
    return (-p[0], p[1]) if side > 0 else (p[0], p[1])


def side_angle(a: float, side: int) -> float:
    """Heading ``a`` as written (``side == -1``) or mirrored (``pi - a``, wrapped)."""
    return wrap_angle(math.pi - a) if side > 0 else a


# --------------------------------------------------------------------------- regions


def seg_region(p1: Vec, p2: Vec, half_width: float) -> Polygon:
    """The segment ``p1``-``p2`` widened by ``half_width`` on each side (a rectangle;
    for ``p1 == p2`` the axis-aligned square of half side ``half_width``). A
    negative width is a :class:`RobotInterfaceError`."""
    if half_width < 0:
        raise RobotInterfaceError(f"seg_region: `half_width` must be >= 0, got {half_width}")
    dx, dy = p2[0] - p1[0], p2[1] - p1[1]
    n = math.hypot(dx, dy)
    if n == 0.0:
        (x, y), w = p1, half_width
        return Polygon(((x - w, y - w), (x + w, y - w), (x + w, y + w), (x - w, y + w)))
    nx, ny = -dy / n * half_width, dx / n * half_width
    return Polygon(((p1[0] - nx, p1[1] - ny), (p2[0] - nx, p2[1] - ny),
                    (p2[0] + nx, p2[1] + ny), (p1[0] + nx, p1[1] + ny)))


def circle_region(center: Vec, radius: float) -> Disc:
    """The disc of ``radius`` around ``center``; a negative radius is a
    :class:`RobotInterfaceError`."""
    if radius < 0:
        raise RobotInterfaceError(f"circle_region: `radius` must be >= 0, got {radius}")
    return Disc((center[0], center[1]), radius)


# --------------------------------------------------------------------------- registry adapters

def _pt(args: Mapping[str, Value], name: str) -> Vec:
    v = args[name]
    assert isinstance(v, tuple)
    return (float(v[0]), float(v[1]))


def _num(args: Mapping[str, Value], name: str) -> float:
    v = args[name]
    assert isinstance(v, (int, float))
    return float(v)


def _side_fns(world: WorldState, cfg: SkillConfig) -> dict[str, int]:
    return {"side_ball": ball_side(world), "side_strong": strong_side(world),
            "side_ball_or_strong": ball_or_strong_side(world, cfg), "side_gui": -1}


def _decide(name: str, world: WorldState, me: int, args: Mapping[str, Value],
            cfg: SkillConfig) -> Value:
    """Evaluate cmd02 decision ``name`` (the registry's entry point)."""
    if name == "best_shot":
        return best_shot(world, cfg)
    if name == "most_downfield":
        return most_downfield(world)
    if name == "most_upfield":
        return most_upfield(world)
    if name == "closest_to_ball":
        return closest_to_ball(world)
    if name == "closest_to_shot":
        return closest_to_shot(world, cfg)
    if name == "best_pass":
        return best_pass(world, cfg)
    if name == "goalie":
        return goalie(world, cfg)
    if name == "dynamic":
        return _pt(args, "p")
    if name == "dynamic_angle":
        return _num(args, "a")
    if name == "seg_region":
        return seg_region(_pt(args, "p1"), _pt(args, "p2"), _num(args, "half_width"))
    if name == "circle_region":
        return circle_region(_pt(args, "center"), _num(args, "radius"))
    if name.endswith("_angle"):
        base = name[: -len("_angle")]
        side = -1 if base == "side_gui" else _side_fns(world, cfg)[base]
        return side_angle(_num(args, "a"), side)
    side = -1 if name == "side_gui" else _side_fns(world, cfg)[name]
    return side_point(_pt(args, "p"), side)


_P = (("p", "point"),)
_A = (("a", "real"),)

CMD02_DECISIONS: tuple[tuple[str, tuple[tuple[str, str], ...], str], ...] = (
    ("best_shot", (), "role"),
    ("most_downfield", (), "role"),
    ("most_upfield", (), "role"),
    ("closest_to_ball", (), "role"),
    ("closest_to_shot", (), "role"),
    ("best_pass", (), "role"),
    ("goalie", (), "role"),
    ("side_ball", _P, "point"),
    ("side_strong", _P, "point"),
    ("side_ball_or_strong", _P, "point"),
    ("side_gui", _P, "point"),
    ("side_ball_angle", _A, "real"),
    ("side_strong_angle", _A, "real"),
    ("side_ball_or_strong_angle", _A, "real"),
    ("side_gui_angle", _A, "real"),
    ("dynamic", _P, "point"),
    ("dynamic_angle", _A, "real"),
    ("seg_region", (("p1", "point"), ("p2", "point"), ("half_width", "real")), "zone"),
    ("circle_region", (("center", "point"), ("radius", "real")), "zone"),
)
"""(name, parameters as (name, kind), result kind) of every cmd02 decision; the
registry (:data:`stp.sim.skills.DECISIONS`) wraps each with :func:`decide`."""


def decide(name: str, world: WorldState, me: int, args: Mapping[str, Value],
           cfg: SkillConfig) -> Value:
    """Evaluate the cmd02 decision ``name`` with checked ``args`` on ``world``."""
    return _decide(name, world, me, args, cfg)
