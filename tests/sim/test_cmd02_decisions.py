"""The cmd02 dialect's decision functions on hand-made world states, directly and
through SimRobot.decide."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from stp.errors import RobotInterfaceError
from stp.geometry import Disc, Polygon
from stp.sim.robot_impl import SimRobot
from stp.sim.skills import SkillConfig
from stp.sim.skills import cmd02_decisions as c
from stp.world import BallState, RobotState, Vec, WorldState

CFG = SkillConfig()  # MSL pitch: our goal at y = -11, goal half width 1 m


def world(ball: Vec, opps: list[tuple[int, Vec]], own: list[tuple[int, Vec]] | None = None,
          inactive: tuple[int, ...] = ()) -> WorldState:
    mine = own if own is not None else [(0, (0.0, -5.0))]
    return WorldState(
        t_s=0.0, ball=BallState(ball),
        own=tuple(RobotState(i, p, 0.0) for i, p in mine),
        opponents=tuple(RobotState(i, p, 0.0, active=i not in inactive) for i, p in opps))


def decide(w: WorldState, name: str, **args: object) -> object:
    r = SimRobot(0, CFG)
    r.observe(w)
    return r.decide(name, args)  # type: ignore[arg-type]


# ------------------------------------------------------------------ OROLE functions


def test_positional_choices() -> None:
    w = world((3.0, 0.0), [(1, (0.0, 4.0)), (2, (4.0, 1.5)), (3, (1.2, -6.0)), (4, (0.0, 9.0))])
    assert decide(w, "most_downfield") == 4
    assert decide(w, "most_upfield") == 3
    assert decide(w, "closest_to_ball") == 2
    # the ball-to-our-goal segment runs from (3, 0) to (0, -11): robot 3 is nearest
    assert decide(w, "closest_to_shot") == 3


def test_inactive_opponents_are_never_chosen_and_none_gives_minus_one() -> None:
    w = world((0.0, 0.0), [(1, (0.0, 0.1)), (2, (0.0, 5.0))], inactive=(1,))
    assert decide(w, "closest_to_ball") == 2
    empty = world((0.0, 0.0), [(1, (0.0, 0.1))], inactive=(1,))
    for name in ("best_shot", "most_downfield", "most_upfield", "closest_to_ball",
                 "closest_to_shot", "best_pass", "goalie"):
        assert decide(empty, name) == c.NO_OPPONENT


def test_ties_go_to_the_lower_id() -> None:
    w = world((0.0, 0.0), [(5, (1.0, 0.0)), (2, (-1.0, 0.0))])
    assert decide(w, "closest_to_ball") == 2


def test_best_shot_prefers_the_open_shooter() -> None:
    # Robot 1 stands straight in front of our goal but our robot blocks it completely;
    # robot 2 is further out with a clear view.
    w = world((0.0, 0.0), [(1, (0.0, -8.0)), (2, (4.0, -6.0))], own=[(0, (0.0, -9.0))])
    assert c.shot_openness(w, w.opponents[0], CFG) < c.shot_openness(w, w.opponents[1], CFG)
    assert decide(w, "best_shot") == 2
    # Without the blocker the nearer, central robot has the wider goal.
    w2 = world((0.0, 0.0), [(1, (0.0, -8.0)), (2, (4.0, -6.0))], own=[(0, (6.0, 5.0))])
    assert decide(w2, "best_shot") == 1


def test_best_pass_is_the_nearest_open_opponent() -> None:
    # Robot 1 is at the ball but fully blocked; robot 2 is open.
    w = world((0.0, -7.0), [(1, (0.0, -7.5)), (2, (3.0, -6.0))], own=[(0, (0.0, -8.2))])
    assert c.shot_openness(w, w.opponents[0], CFG) == 0.0
    assert decide(w, "best_pass") == 2
    # Nobody open (robot 1 blocks robot 2's shot, ours blocks robot 1's): the nearest
    # the ball.
    w2 = world((0.0, -7.0), [(1, (0.0, -7.5)), (2, (0.0, -6.0))], own=[(0, (0.0, -8.2))])
    assert all(c.shot_openness(w2, o, CFG) == 0.0 for o in w2.opponents)
    assert decide(w2, "best_pass") == 1


def test_goalie_is_in_their_penalty_area() -> None:
    w = world((0.0, 0.0), [(1, (0.0, 8.0)), (2, (2.0, 10.2)), (3, (0.0, 0.0))])
    assert decide(w, "goalie") == 2
    # Nobody in the area: the nearest their goal.
    w2 = world((0.0, 0.0), [(1, (0.0, 8.0)), (3, (0.0, 0.0))])
    assert decide(w2, "goalie") == 1


# ------------------------------------------------------------------ sides


def test_side_ball_mirrors_to_the_ball_side() -> None:
    p = (-2.0, 3.0)  # written for the ball on the -x side
    assert decide(world((-1.0, 0.0), []), "side_ball", p=p) == (-2.0, 3.0)
    assert decide(world((1.0, 0.0), []), "side_ball", p=p) == (2.0, 3.0)
    assert decide(world((1.0, 0.0), []), "side_gui", p=p) == (-2.0, 3.0)


def test_side_strong_counts_opponents() -> None:
    p = (-2.0, 3.0)
    right = world((-5.0, 0.0), [(1, (1.0, 0.0)), (2, (2.0, 1.0)), (3, (-1.0, 0.0))])
    assert decide(right, "side_strong", p=p) == (2.0, 3.0)
    left = world((5.0, 0.0), [(1, (-1.0, 0.0)), (2, (2.0, 1.0)), (3, (-1.0, 0.0))])
    assert decide(left, "side_strong", p=p) == (-2.0, 3.0)
    tie = world((5.0, 0.0), [(1, (-1.0, 0.0)), (2, (2.0, 1.0))])
    assert decide(tie, "side_strong", p=p) == (-2.0, 3.0)


def test_side_ball_or_strong() -> None:
    p = (-2.0, 3.0)
    opps_right = [(1, (1.0, 0.0)), (2, (2.0, 1.0))]
    # ball clearly left: ball side wins over the strong (right) side
    assert decide(world((-3.0, 0.0), opps_right), "side_ball_or_strong", p=p) == (-2.0, 3.0)
    # ball central (|x| < 0.7 m on the MSL field): strong side
    assert decide(world((-0.2, 0.0), opps_right), "side_ball_or_strong", p=p) == (2.0, 3.0)


def test_angles_mirror_as_headings() -> None:
    w = world((1.0, 0.0), [])
    got = decide(w, "side_ball_angle", a=0.3)
    assert isinstance(got, float)
    assert math.isclose(math.cos(got), -math.cos(0.3)) and math.isclose(math.sin(got),
                                                                          math.sin(0.3))
    assert decide(world((-1.0, 0.0), []), "side_ball_angle", a=0.3) == 0.3
    assert decide(w, "side_gui_angle", a=0.3) == 0.3
    assert decide(w, "dynamic_angle", a=0.3) == 0.3
    assert decide(w, "dynamic", p=(1.5, -2.0)) == (1.5, -2.0)


@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(-7, 7))
def test_mirroring_twice_is_the_identity(x: float, y: float, bx: float) -> None:
    w = world((bx, 0.0), [])
    once = c.side_point((x, y), c.ball_side(w))
    assert c.side_point(once, c.ball_side(w)) == (x, y)
    assert once[1] == y and abs(once[0]) == abs(x)


# ------------------------------------------------------------------ regions


def test_seg_region_is_the_widened_segment() -> None:
    z = decide(world((0.0, 0.0), []), "seg_region", p1=(0.0, 0.0), p2=(0.0, 2.0), half_width=0.5)
    assert isinstance(z, Polygon)
    assert z.contains((0.4, 1.0)) and z.contains((-0.4, 0.1)) and z.contains((0.0, 2.0))
    assert not z.contains((0.6, 1.0)) and not z.contains((0.0, 2.1))
    diag = c.seg_region((0.0, 0.0), (3.0, 4.0), 1.0)
    assert diag.contains((1.5 - 0.8 * 0.99, 2.0 + 0.6 * 0.99))  # 0.99 m off the middle
    assert not diag.contains((1.5 - 0.8 * 1.01, 2.0 + 0.6 * 1.01))
    point = c.seg_region((1.0, 1.0), (1.0, 1.0), 0.2)
    assert point.contains((1.19, 0.81)) and not point.contains((1.3, 1.0))


def test_circle_region() -> None:
    z = decide(world((0.0, 0.0), []), "circle_region", center=(1.0, 2.0), radius=0.5)
    assert z == Disc((1.0, 2.0), 0.5)


def test_negative_sizes_are_clear_errors() -> None:
    with pytest.raises(RobotInterfaceError, match="half_width"):
        decide(world((0.0, 0.0), []), "seg_region", p1=(0.0, 0.0), p2=(1.0, 0.0),
               half_width=-1.0)
    with pytest.raises(RobotInterfaceError, match="radius"):
        c.circle_region((0.0, 0.0), -0.1)
    with pytest.raises(RobotInterfaceError, match="expects a point"):
        decide(world((0.0, 0.0), []), "side_ball", p=3.0)
