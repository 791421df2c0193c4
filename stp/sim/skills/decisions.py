"""Decision functions (Algorithm 2 of the paper): choose a pass receiver and find an
open position. Pure functions of the robot's world model.

Openness is measured the same way in both: how far the nearest opponent is from a
point (capped), and how far the nearest opponent is from the lanes that matter
(ball to point for a pass, point to the goal for a shot), also capped so that one
very open lane does not outweigh a closed one.
"""

from __future__ import annotations

import math

import numpy as np

from stp.geometry import Disc, Polygon, Zone
from stp.sim.skills._common import SkillConfig, dist_point_segment
from stp.world import RobotState, Vec, WorldState

__all__ = ["choose_pass_receiver", "find_optimal_position", "lane_clearance", "open_points"]


def lane_clearance(a: Vec, b: Vec, opponents: tuple[RobotState, ...], cap_m: float) -> float:
    """Distance from the segment ``a``-``b`` to the nearest active opponent, capped at
    ``cap_m``."""
    best = cap_m
    for o in opponents:
        if o.active:
            d = dist_point_segment(o.pos, a, b)
            if d < best:
                best = d
    return best


def _nearest(p: Vec, robots: tuple[RobotState, ...], cap_m: float, skip_id: int = -1) -> float:
    best = cap_m
    for r in robots:
        if r.active and r.id != skip_id:
            d = math.hypot(r.pos[0] - p[0], r.pos[1] - p[1])
            if d < best:
                best = d
    return best


def choose_pass_receiver(world: WorldState, me_id: int, cfg: SkillConfig) -> int:
    """The teammate with the most open passing lane from the ball.

    Score: lane clearance (capped at ``position.lane_cap_m``) plus the distance
    from the receiver to its nearest opponent (capped at ``position.opponent_cap_m``),
    plus ``position.goal_weight`` per metre upfield. Teammates in our penalty area
    (the goalkeeper) and teammates closer than 1 m are not considered. Returns our
    own id when there is no candidate."""
    pc = cfg.position
    ball = world.ball.pos
    best_id, best_score = me_id, -math.inf
    for r in world.own:
        if not r.active or r.id == me_id or cfg.pitch.in_our_penalty_area(r.pos):
            continue
        if math.hypot(r.pos[0] - ball[0], r.pos[1] - ball[1]) < 1.0:
            continue
        lane = lane_clearance(ball, r.pos, world.opponents, pc.lane_cap_m)
        free = _nearest(r.pos, world.opponents, pc.opponent_cap_m)
        score = 2.0 * lane + free + pc.goal_weight * r.pos[1]
        if score > best_score or (score == best_score and r.id < best_id):
            best_id, best_score = r.id, score
    return best_id


_POINTS_CACHE: dict[tuple[Zone, int], tuple[list[Vec], np.ndarray]] = {}


def open_points(zone: Zone, n: int) -> list[Vec]:
    """Candidate points of ``zone``: the centres of an ``n`` x ``n`` grid of cells over
    its bounding box (so they keep off the edges), kept if inside, after its
    centroid."""
    return _candidates(zone, n)[0]


def _candidates(zone: Zone, n: int) -> tuple[list[Vec], np.ndarray]:
    key = (zone, n)
    hit = _POINTS_CACHE.get(key)
    if hit is not None:
        return hit
    if isinstance(zone, Disc):
        cx, cy = zone.center
        x0, x1, y0, y1 = cx - zone.radius, cx + zone.radius, cy - zone.radius, cy + zone.radius
    else:
        assert isinstance(zone, Polygon)
        xs = [v[0] for v in zone.vertices]
        ys = [v[1] for v in zone.vertices]
        x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pts = [zone.centroid()]
    if n >= 2:
        for i in range(n):
            for j in range(n):
                p = (x0 + (x1 - x0) * (i + 0.5) / n, y0 + (y1 - y0) * (j + 0.5) / n)
                if zone.contains(p):
                    pts.append(p)
    if len(_POINTS_CACHE) > 256:
        _POINTS_CACHE.clear()
    hit = (pts, np.array(pts, dtype=float))
    _POINTS_CACHE[key] = hit
    return hit


def _lane_many(a: np.ndarray, b: np.ndarray, q: np.ndarray, cap: float) -> np.ndarray:
    """For each segment ``a[k]``-``b[k]`` the distance to the nearest row of ``q``, capped."""
    ab = b - a                                   # (K, 2)
    aq = q[None, :, :] - a[:, None, :]           # (K, M, 2)
    n = np.einsum("ij,ij->i", ab, ab)
    n[n == 0.0] = 1.0
    t = np.einsum("kmj,kj->km", aq, ab) / n[:, None]
    np.clip(t, 0.0, 1.0, out=t)
    d = aq - t[:, :, None] * ab[:, None, :]
    return np.minimum(np.sqrt(np.einsum("kmj,kmj->km", d, d).min(axis=1)), cap)


_BASE_CACHE: dict[tuple[object, ...], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
"""Per (zone, grid, weights, target, goal): the parts of the score and of the lane
arrays that do not depend on the robots (computed with the same operations)."""


def _base(zone: Zone, cand: np.ndarray, cfg: SkillConfig, target: Vec | None,
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    pc = cfg.position
    goal = cfg.pitch.their_goal
    key = (zone, pc.grid_n, pc.goal_weight, pc.target_weight, target, goal)
    hit = _BASE_CACHE.get(key)
    if hit is not None:
        return hit
    score = pc.goal_weight * cand[:, 1]
    if target is not None:
        score = score - pc.target_weight * np.hypot(cand[:, 0] - target[0], cand[:, 1] - target[1])
    k = len(cand)
    # Both lanes at once: ball -> candidate (a filled in per call), then candidate -> goal.
    a = np.empty((2 * k, 2))
    b = np.empty((2 * k, 2))
    b[:k] = cand
    a[k:] = cand
    b[k:] = goal
    for arr in (score, a, b):
        arr.flags.writeable = False
    if len(_BASE_CACHE) > 256:
        _BASE_CACHE.clear()
    hit = (score, a, b)
    _BASE_CACHE[key] = hit
    return hit


def find_optimal_position(world: WorldState, me_id: int, zone: Zone, cfg: SkillConfig,
                          target: Vec | None = None) -> Vec:
    """An open point of ``zone``: far from opponents, with an open lane from the ball
    and an open lane to the goal we attack, away from teammates, and (when
    ``target`` is given) near ``target``. Deterministic: ties go to the first
    candidate (the centroid, then the grid in order). Vectorised over the
    candidates (numpy), as this is the costliest call of the catalogue; the parts
    that depend only on the zone and the target are computed once."""
    pc = cfg.position
    pts, cand = _candidates(zone, pc.grid_n)
    k = len(pts)
    opp_list = [o.pos for o in world.opponents if o.active]
    mate_list = [r.pos for r in world.own if r.active and r.id != me_id]
    score, a_tpl, b = _base(zone, cand, cfg, target)
    if not opp_list:
        score = score + pc.opponent_cap_m + 3.0 * pc.lane_cap_m
    if mate_list or opp_list:
        q = np.array(opp_list + mate_list, dtype=float)
        diff = cand[:, None, :] - q[None, :, :]
        dist = np.sqrt(np.einsum("kmj,kmj->km", diff, diff))
        m = len(opp_list)
        if m:
            score = score + np.minimum(dist[:, :m].min(axis=1), pc.opponent_cap_m)
        if mate_list:
            score = score + 0.5 * np.minimum(dist[:, m:].min(axis=1), pc.opponent_cap_m)
        else:
            score = score + 0.5 * pc.opponent_cap_m
        if m:
            a = a_tpl.copy()
            a[:k] = world.ball.pos
            lanes = _lane_many(a, b, q[:m], pc.lane_cap_m)
            score = score + 2.0 * lanes[:k] + lanes[k:]
    else:
        score = score + 0.5 * pc.opponent_cap_m
    return pts[int(np.argmax(score))]
