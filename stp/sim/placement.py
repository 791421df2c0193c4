"""Where a set-up may put robots and the ball (:func:`placement_bounds`): the
numbers the set-up reader and the referee accept, in a module light enough for the
checker to import (field geometry and body specs only; no pymunk, no numpy).
:mod:`stp.sim.setup_write` places set-ups with them."""

from __future__ import annotations

import math
from dataclasses import dataclass

from stp.sim.field import MSL_18x12, MSL_22x14
from stp.sim.specs import BallSpec, HandlerSpec, PhysicsConfig, RobotSpec

__all__ = ["ROBOT_GAP_M", "BALL_GAP_M", "CLEARANCE_M", "PlacementBounds", "placement_bounds"]

_FIELDS = {"msl22x14": MSL_22x14, "msl18x12": MSL_18x12}
"""The named fields (as in :mod:`stp.sim.setup_file`)."""

ROBOT_GAP_M = 0.6
"""Centre distance kept between two placed robots: the 0.52 m footprint's width
plus 8 cm (the reader refuses less than 0.55 m)."""

BALL_GAP_M = 0.5
"""Centre distance kept between the ball and a robot that does not hold it: half the
footprint's diagonal (0.37 m) plus the ball's radius (0.11 m), rounded up."""

CLEARANCE_M = 0.05
"""Kept between a placed robot or ball and the wall or the goal line, beyond touching
(an estimate: room for float rounding and a robot's first control tick)."""


@dataclass(frozen=True, slots=True)
class PlacementBounds:
    """Where a set-up may put robots and the ball so that the reader accepts it and
    the referee lets play go on, whatever a robot's heading (:func:`placement_bounds`):
    ``|x| <= robot_x``, ``|y| <= robot_y`` for a robot's centre; for the ball's,
    ``|x| <= ball_x`` and either ``|y| <= ball_y`` or, clear of the goal's posts
    and net (``|x| >= goal_clear_x``), ``|y| <= ball_y_line``; robots' centres at
    least ``robot_gap_m`` apart, a robot that does not hold the ball at least
    ``ball_gap_m`` from it, and one that holds it ``holder_reach_m`` from it
    (facing it, the ball in its mouth). A tool that chooses positions (the
    checker's witnesses) asks for these so that its choice can be placed as it is."""

    robot_x: float
    robot_y: float
    ball_x: float
    ball_y: float
    robot_gap_m: float = ROBOT_GAP_M
    ball_gap_m: float = BALL_GAP_M
    holder_reach_m: float = 0.0
    """How far a robot's centre stands from the ball it holds (:func:`holder_pose`)."""
    ball_y_line: float = 0.0
    """The ball's ``|y|`` limit away from the goal (``|x| >= goal_clear_x``): on the
    goal line, short of wholly over it."""
    goal_clear_x: float = 0.0
    """Where, in ``|x|``, a ball on the goal line is clear of the posts and the net."""


def placement_bounds(field: str = "msl22x14") -> PlacementBounds:
    """The bounds of :class:`PlacementBounds` on a named field: robots clear of the
    wall in x (the footprint's half-diagonal, the wall's radius and
    :data:`CLEARANCE_M`) and inside the goal lines in y (clear of the posts and the
    nets behind them at any x). The ball stays in play: it is out only when it has
    wholly crossed a line (FIFA Law 9, which the MSL rules adopt; the referee,
    :meth:`stp.sim.referee.Referee.check_ball`, calls it out when its centre is a
    radius beyond the line), so its centre may lie up to a radius less
    :data:`CLEARANCE_M` beyond a touch line, and beyond a goal line only clear of the
    goal (a ball over a line would be restarted by the referee, changing the game
    state the set-up gives); in front of the goal it stays a radius and the
    clearance inside the goal line, off the posts and the net."""
    g = _FIELDS[field]
    wx, _wy = g.wall_half_extents
    wall_r = PhysicsConfig().wall_radius_m
    reach = RobotSpec().size_m / math.sqrt(2)
    ball_r = BallSpec().radius_m
    hl = g.half_length_m
    return PlacementBounds(
        robot_x=round(wx - wall_r - reach - CLEARANCE_M, 3),
        robot_y=round(hl - g.post_radius_m - reach - CLEARANCE_M, 3),
        ball_x=round(g.half_width_m + ball_r - CLEARANCE_M, 3),
        ball_y=round(hl - ball_r - CLEARANCE_M, 3),
        holder_reach_m=round(RobotSpec().size_m / 2 + ball_r + HandlerSpec().hold_gap_m, 4),
        ball_y_line=round(hl + ball_r - CLEARANCE_M, 3),
        # the posts stand outside the goal's width (centres a radius out): clear of
        # their outer side
        goal_clear_x=round(g.goal_width_m / 2 + 2 * g.post_radius_m + ball_r + CLEARANCE_M, 3))
