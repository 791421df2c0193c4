"""Witnesses: a z3 model becomes a world state a person can picture and the
evaluators can run (``docs/checker.md``, "Witnesses").

A :class:`Witness` holds a :class:`~stp.world.WorldState` plus what a world state
does not carry: the values of free predicates (``facts``), tactic locals and the
results of decision functions. :meth:`Witness.context` gives the settled
:class:`~stp.semantics.context.Context` on which the reference evaluator shows the
finding.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import z3
from z3 import z3core as _C

from stp.geometry import Disc as GeoDisc
from stp.lang.ir import resolved as r
from stp.lang.typecheck._types import BOOL, POINT, ROBOT
from stp.semantics.context import Context, HoldTimers
from stp.world import BallState, GameState, Possession, RobotState, WorldState

from .encode import Encoding, RobotSlot

__all__ = ["Witness", "from_model", "model_value", "describe_world", "world_to_json", "default_spot"]


@dataclass(frozen=True, slots=True)
class Witness:
    """A concrete settled world state, with the free values it needs.
    ``boundary_only``: no state at the margin exists; this one lies on a boundary."""

    world: WorldState
    facts: Mapping[str, bool] = field(default_factory=dict)
    locals: Mapping[str, Any] = field(default_factory=dict)
    decisions: Mapping[tuple[str, tuple[Any, ...]], Any] = field(default_factory=dict)
    boundary_only: bool = False
    holds: Mapping[r.Pred, bool] | None = None
    """Transient witnesses only: whether each held predicate's timer has run out."""
    free_robots: frozenset[tuple[str, int]] = frozenset()
    """Robots (``("own", id)`` / ``("opp", id)``) that stand at their default spots,
    where the model left their position free (read from the positions, without asking
    z3 again: evaluating more terms of a model can change what later queries find); a
    simulator set-up may move them."""

    def context(self, settled: bool | None = None) -> Context:
        """The evaluation context of this witness: settled, or, for a transient
        witness, with hold timers that have run out (or just started) as it says."""
        decisions = dict(self.decisions)
        holds = None
        if self.holds is not None and not settled:
            holds = HoldTimers()
            now = self.world.t_s
            for p, ran_out in self.holds.items():
                if ran_out:
                    holds.update(now - float(p.hold_s or 0) - 1.0, {p: True})
                elif p.body is not None:
                    holds.update(now, {p: True})

        def decide(name: str, args: tuple[Any, ...]) -> Any:
            for (n, _a), v in decisions.items():
                if n == name:
                    return v
            return None

        return Context(self.world, holds=holds, settled=holds is None, locals=dict(self.locals),
                       facts=dict(self.facts), decide=decide)

    def to_json(self) -> dict[str, Any]:
        """A JSON object (``docs/checker.schema.json``, ``witness``)."""
        out = world_to_json(self.world)
        if self.facts:
            out["facts"] = dict(sorted(self.facts.items()))
        if self.locals:
            out["locals"] = {k: _jsonable(v) for k, v in sorted(self.locals.items())}
        if self.holds is not None:
            out["hold_timers"] = {p.name: ("run out" if v else "just started")
                                  for p, v in sorted(self.holds.items(), key=lambda kv: kv[0].name)}
        out["boundary_only"] = self.boundary_only
        return out


def _jsonable(v: Any) -> Any:
    if isinstance(v, tuple):
        return [_jsonable(x) for x in v]
    if isinstance(v, Fraction):
        return float(v)
    if isinstance(v, RobotState):
        return {"id": v.id, "pos": list(v.pos)}
    return v


def world_to_json(w: WorldState) -> dict[str, Any]:
    """The parts of a world state a finding is about, as JSON."""
    return {
        "ball": {"pos": list(w.ball.pos), "vel": list(w.ball.vel)},
        "possession": w.possession.value,
        "game": w.game.value,
        "n_own_active": w.n_own_active,
        "own": [{"id": x.id, "pos": list(x.pos), "active": x.active, "has_ball": x.has_ball}
                for x in w.own],
        "opponents": [{"id": x.id, "pos": list(x.pos), "active": x.active} for x in w.opponents],
    }


def model_value(model: z3.ModelRef, v: Any) -> Any:
    """The model's value of the z3 constant ``v`` (a ``Fraction`` for a number, a
    pair for a point), ``None`` when the model leaves it free."""
    return _val(model, v)


def _val(model: z3.ModelRef, v: Any) -> Any:
    """The model's value of ``v`` (``None`` when the model leaves it free)."""
    if isinstance(v, tuple):
        a, b = _val(model, v[0]), _val(model, v[1])
        if a is None and b is None:
            return None
        return (a if a is not None else Fraction(0), b if b is not None else Fraction(0))
    # The last model read stays alive until another is read, as it did when the
    # model's values were cached per model: what z3 frees, and when, decides the ids
    # of the terms it makes next and so the models of later queries, and witnesses
    # are compared byte for byte with the checker before this fast path.
    _LAST_MODEL[0] = model
    d = _const_decl(v)
    if d is None:
        return None
    # read through z3's C interface: a witness reads a few hundred values, and the
    # Python wrappers (an object per value, per test and per numerator) were most of
    # the time of a consensus finding's witness pair
    ctx = model.ctx.ref()
    a = _C.Z3_model_get_const_interp(ctx, model.model, d.ast)
    if a.value is None:
        return None
    if _C.Z3_is_numeral_ast(ctx, a):
        kind = _C.Z3_get_sort_kind(ctx, _C.Z3_get_sort(ctx, a))
        if kind == z3.Z3_INT_SORT:
            return Fraction(int(_C.Z3_get_numeral_string(ctx, a)))
        if kind == z3.Z3_REAL_SORT:
            return Fraction(_part(ctx, _C.Z3_get_numerator(ctx, a)),
                            _part(ctx, _C.Z3_get_denominator(ctx, a)))
    b = _C.Z3_get_bool_value(ctx, a)
    if b == z3.Z3_L_TRUE:
        return True
    if b == z3.Z3_L_FALSE:
        return False
    return _slow_val(z3.z3._to_expr_ref(a, model.ctx))


def _part(ctx: Any, n: Any) -> int:
    """A numerator or denominator z3 has just made, read and released as z3's
    ``RatNumRef.numerator_as_long`` does (making and releasing the same terms in the
    same order keeps z3's term ids as they were; see :func:`_val`)."""
    _C.Z3_inc_ref(ctx, n)
    try:
        return int(_C.Z3_get_numeral_string(ctx, n))
    finally:
        _C.Z3_dec_ref(ctx, n)


def _slow_val(x: Any) -> Any:
    """A model value through z3's Python interface (what :func:`_val` does not read
    directly: algebraic numbers, other sorts)."""
    if z3.is_true(x):
        return True
    if z3.is_false(x):
        return False
    if z3.is_int_value(x):
        return Fraction(x.as_long())
    if z3.is_rational_value(x):
        return Fraction(x.numerator_as_long(), x.denominator_as_long())
    if z3.is_algebraic_value(x):
        return Fraction(x.approx(20).as_fraction())
    return None


_DECLS: dict[int, tuple[Any, Any]] = {}
_LAST_MODEL: list[Any] = [None]


def _const_decl(v: Any) -> Any:
    """The declaration of ``v`` if it is an uninterpreted constant (a variable), else
    ``None`` (cached by object: the encoding's variables live as long as it does;
    the entry keeps its object alive, so the id is not reused)."""
    hit = _DECLS.get(id(v))
    if hit is None or hit[0] is not v:
        d = None
        try:
            if z3.is_const(v) and v.decl().kind() == z3.Z3_OP_UNINTERPRETED:
                d = v.decl()
        except (z3.Z3Exception, AttributeError):
            d = None
        hit = (v, d)
        if len(_DECLS) > 200_000:
            _DECLS.clear()
        _DECLS[id(v)] = hit
    return hit[1]


# Default spots for robots the finding says nothing about: spread over each half,
# clear of each other, the ball's usual places and the walls (metres, MSL axes).
_OWN_SPOTS = ((0.0, -10.0), (-3.0, -7.0), (3.0, -7.0), (-5.0, -4.0), (5.0, -4.0), (-1.5, -2.5),
              (1.5, -2.5), (-6.0, -9.0), (6.0, -9.0), (-4.0, -1.5), (4.0, -1.5))
_OPP_SPOTS = ((0.0, 10.0), (-3.0, 7.0), (3.0, 7.0), (-5.0, 4.0), (5.0, 4.0), (-1.5, 2.5),
              (1.5, 2.5), (-6.0, 9.0), (6.0, 9.0), (-4.0, 1.5), (4.0, 1.5))


def default_spot(side: str, index: int) -> tuple[float, float]:
    """Where a witness puts robot ``index`` of ``side`` (``"own"`` / ``"opp"``) when
    the model leaves its position free."""
    spots = _OWN_SPOTS if side == "own" else _OPP_SPOTS
    return spots[index % len(spots)]


def _robot(model: z3.ModelRef, s: RobotSlot, spot: tuple[float, float], rid: int,
           default_active: bool = True) -> RobotState:
    x, y = _val(model, s.x), _val(model, s.y)
    vx, vy = _val(model, s.vx), _val(model, s.vy)
    act = _val(model, s.active)
    hb = _val(model, s.has_ball)
    hd = _val(model, s.heading)
    return RobotState(
        rid, (float(x) if x is not None else spot[0], float(y) if y is not None else spot[1]),
        float(hd) if hd is not None else 0.0,
        (float(vx) if vx is not None else 0.0, float(vy) if vy is not None else 0.0),
        active=bool(act) if act is not None else default_active,
        has_ball=bool(hb) if hb is not None else False)


def from_model(enc: Encoding, model: z3.ModelRef, boundary_only: bool = False) -> Witness:
    """The witness of a z3 model of ``enc``'s variables."""
    res = enc.res
    ball = (Fraction(0), Fraction(0))
    vel = (Fraction(0), Fraction(0))
    possession = Possession.NONE
    game = GameState.RUNNING
    for sv in res.state.values():
        if not isinstance(sv, r.StateVar):
            continue
        v = _val(model, enc.state_var(sv))
        if v is None:
            continue
        if sv.binding == "ball.pos":
            ball = v
        elif sv.binding == "ball.vel":
            vel = v
        elif sv.binding == "possession":
            possession = Possession(res.enums[sv.ty.enum or ""][int(v)])
        elif sv.binding == "game":
            game = GameState(res.enums[sv.ty.enum or ""][int(v)])
    extra: list[tuple[str, Any]] = []
    for sv in res.state.values():
        if isinstance(sv, r.StateVar) and sv.binding not in (
                "ball.pos", "ball.vel", "possession", "game"):
            v = _val(model, enc.state_var(sv))
            if v is not None:
                extra.append((sv.binding, v))
    own = tuple(_robot(model, s, _OWN_SPOTS[i % len(_OWN_SPOTS)], i)
                for i, s in enumerate(enc.own))
    opp = tuple(_robot(model, s, _OPP_SPOTS[i % len(_OPP_SPOTS)], i)
                for i, s in enumerate(enc.opponents))
    # a robot is free where the model gave its position no value (it stands at its spot)
    free = frozenset([("own", x.id) for x, spot in zip(own, _OWN_SPOTS * 2, strict=False)
                      if x.pos == spot]
                     + [("opp", x.id) for x, spot in zip(opp, _OPP_SPOTS * 2, strict=False)
                        if x.pos == spot])
    world = WorldState(0.0, BallState((float(ball[0]), float(ball[1])),
                                      (float(vel[0]), float(vel[1]))),
                       own, opp, possession, game)
    for binding, v in extra:
        world = _set(world, binding.split("."), v)
    facts: dict[str, bool] = {}
    locals_: dict[str, Any] = {}
    decisions: dict[tuple[str, tuple[Any, ...]], Any] = {}
    holds: dict[r.Pred, bool] = {}
    for key, var in enc.free_items():
        kind = key[0]
        if kind == "held":
            v = _val(model, var)
            holds[key[1]] = bool(v) if v is not None else True
        elif kind == "pred":
            v = _val(model, var)
            facts[key[1].name] = bool(v) if v is not None else False
        elif kind == "local":
            if isinstance(var, RobotSlot):
                locals_[key[1]] = _robot(model, var, (0.0, 0.0), 99)
            else:
                v = _val(model, var)
                locals_[key[1]] = _py(v, key[2] if len(key) > 2 else None)
        elif kind == "decision":
            d: r.Decision = key[1]
            if isinstance(var, RobotSlot):
                decisions[(d.name, ())] = _robot(model, var, (0.0, 0.0), 99)
            else:
                decisions[(d.name, ())] = _py(_val(model, var), None)
        elif kind == "zone":
            # an unknown convex zone: a small disc around the point, or far from it
            inside = bool(_val(model, var))
            src = key[1]
            if isinstance(src, r.Decision):
                decisions[(src.name, ())] = (GeoDisc((float(ball[0]), float(ball[1])), 0.5)
                                             if inside else GeoDisc((1000.0, 1000.0), 0.5))
    return Witness(world, facts, locals_, decisions, boundary_only,
                   holds if enc.transient else None, free)


def _set(obj: Any, path: list[str], v: Any) -> Any:
    """``obj`` with the field at ``path`` set to ``v`` (numbers as floats); a path the
    world state does not have is left alone (the evaluators then report it)."""
    import dataclasses

    if not path or not dataclasses.is_dataclass(obj) or isinstance(obj, type) or \
            not hasattr(obj, path[0]):
        return obj
    inst: Any = obj
    if len(path) == 1:
        cur = getattr(obj, path[0])
        if isinstance(cur, bool):
            val: Any = bool(v)
        elif isinstance(cur, int | float) and isinstance(v, Fraction):
            val = float(v)
        elif isinstance(cur, tuple) and isinstance(v, tuple):
            val = (float(v[0]), float(v[1]))
        else:
            return obj
        return dataclasses.replace(inst, **{path[0]: val})
    return dataclasses.replace(inst, **{path[0]: _set(getattr(obj, path[0]), path[1:], v)})


def _py(v: Any, _kind: Any) -> Any:
    if v is None:
        return Fraction(0)
    return v


def describe_world(w: Witness, res: Any = None) -> str:
    """The witness in words: "ball at (1.2, 4.0) m, our ball, 4 robots active"."""
    world = w.world
    poss = {"ours": "our ball", "theirs": "their ball", "none": "loose ball"}[
        world.possession.value]
    n = world.n_own_active
    parts = [f"ball at ({_fmt(world.ball.pos[0])}, {_fmt(world.ball.pos[1])}) m", poss,
             f"{n} own robot{'s' if n != 1 else ''} active"]
    if world.game != GameState.RUNNING:
        parts.append(f"game {world.game.value}")
    for k, v in sorted(w.facts.items()):
        parts.append(f"{k} {'true' if v else 'false'}")
    if w.holds:
        waiting = sorted({p.name for p, v in w.holds.items() if not v})
        if waiting:
            parts.append("hold timer not run out for " + ", ".join(f"`{n}`" for n in waiting))
    if w.boundary_only:
        parts.append("(on a boundary)")
    return ", ".join(parts)


def _fmt(v: float) -> str:
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


_ = (BOOL, POINT, ROBOT)
