"""The fast evaluator equals the reference evaluator away from boundaries, and at
boundary points built here the reference follows docs/semantics.md."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.lang.ir import resolved as r
from stp.lang.loader import compile_file, compile_text
from stp.semantics import (
    BOUNDARY_TOLERANCE,
    Context,
    HoldTimers,
    compile_expr,
    evaluate,
    evaluate_with_margin,
    held_predicates,
)
from stp.testing import conditions, world_states
from stp.world import BallState, Possession, RobotState, WorldState

SECTION5 = compile_file("playbooks/paper/section5.stp")
TABLE1 = compile_file("playbooks/paper/table1.cmd")
CMD02 = compile_file("playbooks/cmd02/main.plb")
GUARD = Fraction(10) ** -6  # compounded float rounding stays far below this


def _agree(result: object, world: WorldState, cond: r.Expr, timers: list[float | None]) -> None:
    holds = HoldTimers()
    for pred, back in zip(held_predicates([cond]), timers, strict=False):
        if back is not None:
            holds.update(world.t_s - back, {pred: True})
    ctx = Context(world, holds=holds)
    ref, margin = evaluate_with_margin(cond, ctx)
    fast = compile_expr(cond)(ctx)
    if margin > GUARD:
        assert fast == ref, (cond, world, margin)


_TIMERS = st.lists(st.none() | st.floats(0, 0.6), max_size=4)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data(), _TIMERS)
def test_fast_equals_reference_section5(data: st.DataObject, timers: list[float | None]) -> None:
    world = data.draw(world_states(SECTION5.resolved))
    cond = data.draw(conditions(SECTION5))
    _agree(SECTION5, world, cond, timers)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data(), _TIMERS)
def test_fast_equals_reference_other_vocabularies(data: st.DataObject,
                                                  timers: list[float | None]) -> None:
    result = data.draw(st.sampled_from([TABLE1, CMD02]))
    world = data.draw(world_states(result.resolved))
    cond = data.draw(conditions(result))
    _agree(result, world, cond, timers)


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_every_play_condition_agrees(data: st.DataObject) -> None:
    result = data.draw(st.sampled_from([SECTION5, TABLE1, CMD02]))
    res = result.resolved
    world = data.draw(world_states(res))
    ctx = Context(world, settled=data.draw(st.booleans()), holds=HoldTimers())
    for play in res.plays.values():
        for cond in (play.precondition, play.invariant, *(c for _, c in play.done)):
            ref, margin = evaluate_with_margin(cond, ctx)
            if margin > GUARD:
                assert compile_expr(cond)(ctx) == ref


def test_the_property_tests_do_compare_values() -> None:
    # a falsifiable check: the fast evaluator of a different condition disagrees
    res = SECTION5.resolved
    w = WorldState(1.0, BallState((0.0, -5.0)), (), (), Possession.OURS)
    a, b = res.predicates["ball_in_own_half"], res.predicates["ball_in_their_half"]
    assert compile_expr(a)(Context(w)) != evaluate(b, Context(w))


# -- boundaries built here, where the reference follows the written rules -------------------

def _w(ball: tuple[float, float], opponents: tuple[RobotState, ...] = ()) -> WorldState:
    return WorldState(0.0, BallState(ball), (RobotState(0, (0.0, -9.0), 0.0),), opponents,
                      Possession.OURS)


def _cond(text: str) -> r.Expr:
    res = compile_text('import "tu"\npred c = ' + text, "<t>")
    assert res.ok, res.render_diagnostics()
    return res.resolved.predicates["c"]


@pytest.mark.parametrize("ball", [(-7.0, -8.0), (7.0, -8.0), (7.0, -3.0), (-7.0, -3.0),
                                  (0.0, -3.0), (7.0, -5.0)])
def test_zone_boundary_is_inside(ball: tuple[float, float]) -> None:
    assert evaluate(_cond("BALL_POS in BALL_ZONE_1"), Context(_w(ball))) is True


@pytest.mark.parametrize("ball", [(-7.0, -8.5), (7.5, -5.0), (0.0, -2.75)])
def test_outside_the_zone(ball: tuple[float, float]) -> None:
    assert evaluate(_cond("BALL_POS in BALL_ZONE_1"), Context(_w(ball))) is False


@pytest.mark.parametrize("op, expected", [("<", False), ("<=", True), (">", False), (">=", True),
                                          ("==", True), ("!=", False)])
def test_dist_on_its_boundary(op: str, expected: bool) -> None:
    # (3, 4) is exactly 5 from the centre spot
    assert evaluate(_cond(f"dist(BALL_POS, CENTER_SPOT) {op} 5"), Context(_w((3.0, 4.0)))) is expected


@pytest.mark.parametrize("op, expected", [("<", False), ("<=", False), (">", True), (">=", True),
                                          ("==", False), ("!=", True)])
def test_dist_against_a_negative_bound(op: str, expected: bool) -> None:
    assert evaluate(_cond(f"dist(BALL_POS, CENTER_SPOT) {op} 0 - 1"),
                    Context(_w((0.0, 0.0)))) is expected


def test_disc_boundary_is_inside() -> None:
    assert evaluate(_cond("BALL_POS in CENTER_CIRCLE"), Context(_w((0.0, 2.0)))) is True
    assert evaluate(_cond("BALL_POS in CENTER_CIRCLE"), Context(_w((0.0, 2.0000001)))) is False


def test_comparisons_keep_their_strictness() -> None:
    assert evaluate(_cond("BALL_POS.y >= -3"), Context(_w((0.0, -3.0)))) is True
    assert evaluate(_cond("BALL_POS.y > -3"), Context(_w((0.0, -3.0)))) is False


def test_floats_are_compared_by_their_exact_value() -> None:
    # the float 0.1 is a little more than the literal 0.1 = 1/10: the reference says so,
    # and the two evaluators may differ by this much (it is within the tolerance)
    cond = _cond("BALL_POS.x <= 0.1")
    ctx = Context(_w((0.1, 0.0)))
    value, margin = evaluate_with_margin(cond, ctx)
    assert value is False and margin < BOUNDARY_TOLERANCE
    assert compile_expr(cond)(ctx) is True


def test_rotated_rectangle_corners_are_rounded_to_micrometres() -> None:
    res = compile_text('import "msl"\nzone Z = rotrect({0, 0}, 2, 1, 0.5)', "<t>").resolved
    z = res.zones["Z"]
    assert isinstance(z, r.Polygon) and z.constant
    for v in z.vertices:
        assert isinstance(v, r.Const) and isinstance(v.value, tuple)
        for c in v.value:
            assert (c / r.MICROMETRE).denominator == 1


def test_counts_range_over_the_declared_team() -> None:
    opp = tuple(RobotState(i, (0.0, -5.0), 0.0, active=i != 1) for i in range(7))
    ctx = Context(_w((0.0, 0.0), opp))
    # msl declares 5 opponents: robots 5 and 6 are outside the team, robot 1 inactive
    assert evaluate(_cond("count(o in opponents: o.pos in OWN_HALF) >= 4"), ctx) is True
    assert evaluate(_cond("count(o in opponents: o.pos in OWN_HALF) >= 5"), ctx) is False
    assert evaluate(_cond("n_opponents_active == 4"), ctx) is True
