"""Agreement with the runtime: on drawn world states, z3's value of every condition
(the encoding with every variable fixed to the state's value) equals the reference
evaluator's, boundaries included (exact rationals on both sides)."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from functools import cache
from typing import Any

import z3
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.checker.encode import Encoding, q
from stp.lang.ir import resolved as r
from stp.lang.loader import compile_file
from stp.semantics.context import Context
from stp.semantics.reference import evaluate, read_binding
from stp.world import BallState, GameState, Possession, RobotState, WorldState

from .conftest import ROOT


@cache
def _program(path: str) -> Any:
    res = compile_file(ROOT / path).resolved
    enc = Encoding(res)
    exprs: list[tuple[str, r.Expr]] = [(f"pred {n}", p) for n, p in res.predicates.items()]
    for p in res.plays.values():
        exprs += [(f"pre {p.name}", p.precondition), (f"inv {p.name}", p.invariant)]
        exprs += [(f"done {p.name}", c) for _o, c in p.done]
    exprs += [(f"constraint {c.name}", c.expr) for c in res.constraints]
    return res, enc, [(label, e, enc.expr(e)) for label, e in exprs]


def _fix(enc: Encoding, w: WorldState) -> list[Any]:
    res = enc.res
    out = []
    for sv in res.state.values():
        if not isinstance(sv, r.StateVar):
            continue
        v = enc.state_var(sv)
        if sv.binding == "ball.pos":
            out += [v[0] == q(Fraction(w.ball.pos[0])), v[1] == q(Fraction(w.ball.pos[1]))]
        elif sv.binding == "ball.vel":
            out += [v[0] == q(Fraction(w.ball.vel[0])), v[1] == q(Fraction(w.ball.vel[1]))]
        elif sv.binding == "possession":
            out.append(v == enc.enum_index[sv.ty.enum or ""][w.possession.value])
        elif sv.binding == "game":
            out.append(v == enc.enum_index[sv.ty.enum or ""][w.game.value])
        else:  # any other world-model field (ball.age_s...), read as the evaluator reads it
            val = read_binding(w, sv.binding)
            if isinstance(val, bool):
                out.append(v == val)
            elif isinstance(val, int | float):
                out.append(v == q(Fraction(val)))
    for slots, robots in ((enc.own, w.own), (enc.opponents, w.opponents)):
        for s, rb in zip(slots, robots, strict=True):
            out += [s.x == q(Fraction(rb.pos[0])), s.y == q(Fraction(rb.pos[1])),
                    s.active == rb.active, s.has_ball == rb.has_ball]
    return out


_COORD = st.one_of(st.sampled_from([-7.0, -3.0, -2.0, 0.0, 2.0, 4.0, 7.0, 0.4, -0.4]),
                   st.floats(-9.0, 9.0, allow_nan=False))
_COORD_Y = st.one_of(st.sampled_from([-11.0, -8.0, -3.0, -2.0, 0.0, 4.0, 4.5, 11.0, 0.4]),
                     st.floats(-13.0, 13.0, allow_nan=False))


@st.composite
def worlds(draw: Any, own: int, opp: int) -> WorldState:
    def robot(i: int) -> RobotState:
        return RobotState(i, (draw(_COORD), draw(_COORD_Y)), 0.0, active=draw(st.booleans()),
                          has_ball=draw(st.booleans()))

    ball = BallState((draw(_COORD), draw(_COORD_Y)))
    if "age_s" in BallState.__dataclass_fields__:
        ball = replace(ball, age_s=draw(st.sampled_from([0.0, 0.1, 0.05, 0.5, 2.0])))
    return WorldState(0.0, ball,
                      tuple(robot(i) for i in range(own)), tuple(robot(i) for i in range(opp)),
                      draw(st.sampled_from(list(Possession))),
                      draw(st.sampled_from(list(GameState))))


def _agree(path: str, w: WorldState) -> None:
    res, enc, exprs = _program(path)
    names = res.enums.get("GameState", ())
    if names and w.game.value not in names:
        return
    s = z3.Solver()
    s.add(*_fix(enc, w))
    ctx = Context(w, settled=True)
    for label, e, term in exprs:
        want = bool(evaluate(e, ctx))
        s.push()
        s.add(z3.Not(term) if want else term)
        got = s.check()
        s.pop()
        assert got == z3.unsat, f"{label}: reference says {want}, z3 disagrees on {w}"


_SETTINGS = settings(max_examples=40, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow])


@_SETTINGS
@given(worlds(5, 5))
def test_agreement_native_demo(w: WorldState) -> None:
    _agree("playbooks/native_demo.stp", w)


@_SETTINGS
@given(worlds(5, 5))
def test_agreement_cmd02(w: WorldState) -> None:
    _agree("playbooks/cmd02/main.plb", w)


@_SETTINGS
@given(worlds(6, 6))
def test_agreement_table1(w: WorldState) -> None:
    _agree("playbooks/paper/table1.cmd", w)
