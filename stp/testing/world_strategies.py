"""Hypothesis strategies over a vocabulary's meaning: type-correct world states and
type-correct conditions, for property tests of evaluators, the checker and the
runtime (``tests/semantics/test_evaluators.py`` uses them)::

    from hypothesis import given
    from stp.lang.loader import compile_file
    from stp.semantics import Context, compile_expr, evaluate
    from stp.testing import conditions, world_states

    result = compile_file("playbooks/paper/section5.stp")

    @given(world_states(result.resolved), conditions(result))
    def test_fast_equals_reference(world, cond):
        ...

A world state has the declared team sizes, every robot and the ball inside the
field with its run-off, and any possession and game state. Conditions are built
from the vocabulary's own names (0-ary predicates, state variables, points, zones,
enums) and resolved by :func:`stp.lang.ir.resolve.resolve_expr`, so they are what a
playbook could say.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved, resolve_expr
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = ["world_states", "conditions", "condition_irs", "field_box"]


def field_box(res: Resolved) -> tuple[float, float, float, float]:
    """``(x_lo, x_hi, y_lo, y_hi)`` of the field with its run-off (from the zone
    ``FIELD_WITH_RUNOFF`` or ``FIELD`` of the vocabulary; 22 x 14 m with 1.5 m of
    run-off when it has neither)."""
    for name in ("FIELD_WITH_RUNOFF", "FIELD"):
        z = res.zones.get(name)
        if isinstance(z, r.Polygon) and z.constant:
            xs = [float(v.value[0]) for v in z.vertices if isinstance(v, r.Const)
                  and isinstance(v.value, tuple)]
            ys = [float(v.value[1]) for v in z.vertices if isinstance(v, r.Const)
                  and isinstance(v.value, tuple)]
            return min(xs), max(xs), min(ys), max(ys)
    return -8.5, 8.5, -12.5, 12.5


def _coord(lo: float, hi: float) -> st.SearchStrategy[float]:
    # a mix of arbitrary floats and round values (which land on zone edges)
    return st.one_of(st.floats(lo, hi, allow_nan=False, allow_infinity=False),
                     st.integers(math.ceil(lo * 4), math.floor(hi * 4)).map(lambda k: k / 4))


def _robot(i: int, box: tuple[float, float, float, float]) -> st.SearchStrategy[RobotState]:
    x0, x1, y0, y1 = box
    return st.builds(RobotState, st.just(i), st.tuples(_coord(x0, x1), _coord(y0, y1)),
                     st.floats(-math.pi, math.pi), st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
                     st.just(0.0), st.booleans() | st.just(True), st.booleans())


@st.composite
def world_states(draw: Any, res: Resolved, t_s: float | None = None) -> WorldState:
    """A world state of the vocabulary ``res``: the declared team sizes (each robot
    active or not), ball and robots inside the field with run-off."""
    box = field_box(res)
    x0, x1, y0, y1 = box
    own = tuple(draw(_robot(i, box)) for i in range(res.team.own))
    opp = tuple(draw(_robot(i, box)) for i in range(res.team.opponents))
    ball = BallState(draw(st.tuples(_coord(x0, x1), _coord(y0, y1))),
                     draw(st.tuples(st.floats(-8, 8), st.floats(-8, 8))))
    t = draw(st.floats(0, 600)) if t_s is None else t_s
    return WorldState(t, ball, own, opp, draw(st.sampled_from(Possession)),
                      draw(st.sampled_from(GameState)))


def _num() -> st.SearchStrategy[ir.NumLit]:
    return st.builds(lambda n, d: ir.NumLit(Fraction(n, d)), st.integers(-120, 120),
                     st.sampled_from([1, 2, 4, 10, 3]))


@st.composite
def condition_irs(draw: Any, res: Resolved, depth: int = 3) -> ir.Expr:
    """An IR condition over the vocabulary's names (before resolution)."""
    preds = sorted(res.predicates)
    zones = sorted(z for z, v in res.zones.items() if not isinstance(v, r.OpaqueZone))
    enum_vars = [(n, v.ty.enum) for n, v in res.state.items()
                 if isinstance(v, r.StateVar) and v.ty.kind == "enum"]
    ball = ir.Name("BALL_POS")
    num_terms = [ir.Attr(ball, "x"), ir.Attr(ball, "y"), ir.Attr(ir.Name("ball_vel"), "x"),
                 ir.Name("n_own_active"), ir.Name("n_opponents_active")]

    def leaf() -> st.SearchStrategy[ir.Expr]:
        options: list[st.SearchStrategy[ir.Expr]] = [
            st.builds(lambda t, op, k: ir.Compare(op, t, k), st.sampled_from(num_terms),
                      st.sampled_from(list(ir.CmpOp)), _num()),
            st.builds(lambda a, b, op, k: ir.Compare(op, ir.Arith(ir.ArithOp.ADD, a,
                      ir.Arith(ir.ArithOp.MUL, ir.NumLit(Fraction(2)), b)), k),
                      st.sampled_from(num_terms), st.sampled_from(num_terms),
                      st.sampled_from([ir.CmpOp.LT, ir.CmpOp.GE]), _num()),
            st.builds(lambda x, y, op, k: ir.Compare(op, ir.Call("dist", (ball, ir.PointLit(x, y))),
                      k), _num(), _num(), st.sampled_from(list(ir.CmpOp)), _num()),
            st.builds(lambda k, z: ir.Compare(ir.CmpOp.GE, ir.Count(
                "o", ir.Collection.OPPONENTS, ir.InZone(ir.Attr(ir.Name("o"), "pos"), ir.Name(z))),
                ir.NumLit(Fraction(k))), st.integers(0, 3), st.sampled_from(zones or ["FIELD"])),
        ]
        if preds:
            options.append(st.sampled_from(preds).map(ir.Name))
        if zones:
            options.append(st.builds(lambda z: ir.InZone(ball, ir.Name(z)), st.sampled_from(zones)))
        for var, enum_name in enum_vars:
            members = res.enums.get(enum_name or "", ())
            if members:
                options.append(st.builds(lambda m, v=var: ir.Compare(ir.CmpOp.EQ, ir.Name(v),
                                                                      ir.Name(m)),
                                         st.sampled_from(members)))
        return st.one_of(options)

    def tree(d: int) -> st.SearchStrategy[ir.Expr]:
        if d <= 0:
            return leaf()
        sub = tree(d - 1)
        return st.one_of(
            leaf(),
            sub.map(ir.Not),
            st.builds(lambda op, xs: ir.BoolOp(op, tuple(xs)), st.sampled_from(list(ir.BoolOperator)),
                      st.lists(sub, min_size=2, max_size=3)),
        )

    return draw(tree(depth))


def conditions(result: Any, depth: int = 3) -> st.SearchStrategy[r.Expr]:
    """Resolved, type-correct conditions over the vocabulary of a compilation
    (a :class:`~stp.lang.loader.CompileResult` without errors)."""
    res: Resolved = result.resolved
    return condition_irs(res, depth).map(lambda e: resolve_expr(result.program, e))
