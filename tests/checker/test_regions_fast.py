"""The gap cell maps move the ball by the constructors (``regions._ball_at``), not by
``dataclasses.replace``: the same world state, every field copied (a field added to
:class:`~stp.world.WorldState` or :class:`~stp.world.BallState` fails here until
``_ball_at`` copies it too)."""

from __future__ import annotations

from dataclasses import fields, replace
from fractions import Fraction

from stp.checker.regions import BALL_FIELDS, WORLD_FIELDS, _ball_at, _with_ball
from stp.world import BallState, GameState, Possession, RobotState, WorldState


def test_fields_are_all_copied() -> None:
    assert tuple(f.name for f in fields(WorldState)) == WORLD_FIELDS
    assert tuple(f.name for f in fields(BallState)) == BALL_FIELDS


def test_same_world_as_replace() -> None:
    own = (RobotState(0, (1.0, 2.0), 0.5, active=False), RobotState(1, (-3.0, 0.0), 0.0))
    opp = (RobotState(0, (4.0, 4.0), 1.0, has_ball=True),)
    w = WorldState(2.5, BallState((0.0, 1.0), (0.3, -0.2), 0.7), own, opp,
                   list(Possession)[-1], list(GameState)[-1])
    for x, y in ((Fraction(1, 3), Fraction(-7, 2)), (Fraction(0), Fraction(11, 1))):
        ref = replace(w, ball=replace(w.ball, pos=(float(x), float(y))))
        assert _with_ball(w, x, y) == ref
        assert _ball_at(w, float(x), float(y)) == ref
        assert _ball_at(w, float(x), float(y)).ball.pos == (float(x), float(y))
