"""The reference evaluator: exact, small and obviously correct.

Every number is a :class:`~fractions.Fraction`: a float of the world state
converts to its exact rational value, literals are exact, and ``dist`` is only
ever compared after squaring both sides. It is the oracle of the fast evaluator's
and the checker's agreement tests, not the runtime's workhorse.

:func:`evaluate` returns the value; :func:`evaluate_with_margin` also returns the
*margin*: the smallest distance from flipping among the comparisons and zone tests
it made (0 on a boundary), with which a test tells "away from boundaries".

>>> from stp.lang.loader import compile_text
>>> from stp.world import BallState, WorldState
>>> res = compile_text('import "tu"', "<doc>").resolved
>>> w = WorldState(0.0, BallState((0.0, -3.0)), (), ())
>>> evaluate(res.predicates["ballZone1"], Context(w))   # y = -3 is on the zone's edge
True
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from stp.geometry import Disc as GeoDisc
from stp.geometry import Polygon as GeoPolygon
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.semantics.context import Context, EvalError
from stp.world import RobotState

__all__ = ["evaluate", "evaluate_with_margin", "zone_shape", "read_binding", "ExactZone"]

Q = Fraction
Pt = tuple[Fraction, Fraction]
ExactZone = tuple[str, Any]
"""A zone with exact coordinates: ``("polygon", vertices CCW)`` or ``("disc", (centre, radius))``."""

_INF = Fraction(10**30)


def _q(v: Any) -> Any:
    """A number or point of the world as an exact value."""
    if isinstance(v, bool):
        return v
    if isinstance(v, int | float):
        return Fraction(v)
    if isinstance(v, tuple) and len(v) == 2 and all(isinstance(x, int | float | Fraction) for x in v):
        return (Fraction(v[0]), Fraction(v[1]))
    return v


def read_binding(world: Any, binding: str) -> Any:
    """The world-model field a state variable is bound to (``ball.pos``,
    ``possession``...); enums read as their member name."""
    obj = world
    for part in binding.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise EvalError(f"the world model has no field `{binding}`") from None
    value = getattr(obj, "value", obj) if hasattr(obj, "name") and hasattr(obj, "value") else obj
    return value


class _Eval:
    def __init__(self, ctx: Context) -> None:
        self.ctx = ctx
        self.margin: Fraction = _INF
        self.robots: dict[str, RobotState] = {}

    def note(self, slack: Fraction) -> None:
        s = abs(slack)
        if s < self.margin:
            self.margin = s

    def ev(self, e: Any) -> Any:  # noqa: C901
        ctx = self.ctx
        if isinstance(e, r.Const):
            return e.value
        if isinstance(e, r.EnumValue):
            return e.member
        if isinstance(e, r.StateVar):
            return _q(read_binding(ctx.world, e.binding))
        if isinstance(e, r.ActiveCount):
            robots = ctx.world.own if e.collection == ir.Collection.OWN else ctx.world.opponents
            return Fraction(sum(1 for x in robots[: e.size] if x.active))
        if isinstance(e, r.Pred):
            return self.pred(e)
        if isinstance(e, r.Local):
            if e.name not in ctx.locals:
                raise EvalError(f"`{e.name}` ({e.kind.value}) is not bound in this context")
            return _q(ctx.locals[e.name])
        if isinstance(e, r.RoleValue):
            return e.index
        if isinstance(e, r.RobotVar):
            return self.robots[e.name]
        if isinstance(e, r.Attr):
            base = self.ev(e.value)
            if isinstance(base, RobotState):
                return _q(getattr(base, e.attr))
            return base[0] if e.attr == "x" else base[1]
        if isinstance(e, r.Not):
            return not self.ev(e.operand)
        if isinstance(e, r.BoolOp):
            if e.op == ir.BoolOperator.AND:
                return all(self.ev(o) for o in e.operands)
            return any(self.ev(o) for o in e.operands)
        if isinstance(e, r.Compare):
            return self.compare(e.op, self.ev(e.left), self.ev(e.right))
        if isinstance(e, r.DistCompare):
            return self.dist_compare(e)
        if isinstance(e, r.Arith):
            return _arith(e.op, self.ev(e.left), self.ev(e.right))
        if isinstance(e, r.Neg):
            v = self.ev(e.operand)
            return (-v[0], -v[1]) if isinstance(v, tuple) else -v
        if isinstance(e, r.PointOf):
            return (self.ev(e.x), self.ev(e.y))
        if isinstance(e, r.Func):
            vals = [self.ev(a) for a in e.args]
            return abs(vals[0]) if e.func == "abs" else min(vals) if e.func == "min" else max(vals)
        if isinstance(e, r.InZone):
            return self.in_zone(self.ev(e.point), e.zone)
        if isinstance(e, r.Count):
            robots = ctx.world.own if e.collection == ir.Collection.OWN else ctx.world.opponents
            n = 0
            outer = self.robots.get(e.var)
            for robot in robots[: e.size]:
                if not robot.active:
                    continue
                self.robots[e.var] = robot
                if self.ev(e.condition):
                    n += 1
            if outer is not None:
                self.robots[e.var] = outer
            else:
                self.robots.pop(e.var, None)
            return Fraction(n)
        if isinstance(e, r.Decision):
            if ctx.decide is None:
                raise EvalError(f"decision `{e.name}` needs the robot's decision functions")
            return _q(ctx.decide(e.name, tuple(self.ev(a) for a in e.args)))
        if isinstance(e, r.Symbol):
            return e.text
        if isinstance(e, r.ZoneValue):
            return self.zone(e.zone)
        raise EvalError(f"cannot evaluate {type(e).__name__}")

    def pred(self, p: r.Pred) -> bool:
        if p.body is None:
            if p.name not in self.ctx.facts:
                raise EvalError(f"free predicate `{p.name}` is not supplied by the world model")
            value = bool(self.ctx.facts[p.name])
        else:
            value = bool(self.ev(p.body))
        if not value or not p.hold_s or self.ctx.settled:
            return value
        holds = self.ctx.holds
        if holds is None:
            return False
        since = holds.since(p)
        if since is None:
            return False
        elapsed = Fraction(self.ctx.now) - Fraction(since)
        self.note(elapsed - p.hold_s)
        return elapsed >= p.hold_s

    def compare(self, op: ir.CmpOp, a: Any, b: Any) -> bool:
        if isinstance(a, Fraction) and isinstance(b, Fraction):
            self.note(a - b)
        return _cmp(op, a, b)

    def dist_compare(self, e: r.DistCompare) -> bool:
        a, b, k = self.ev(e.a), self.ev(e.b), self.ev(e.bound)
        d2 = (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2
        k2 = k * k
        self.note(d2 - k2)
        self.note(k)
        op = e.op
        if op == ir.CmpOp.LT:
            return bool(k > 0 and d2 < k2)
        if op == ir.CmpOp.LE:
            return bool(k >= 0 and d2 <= k2)
        if op == ir.CmpOp.GT:
            return bool(k < 0 or d2 > k2)
        if op == ir.CmpOp.GE:
            return bool(k <= 0 or d2 >= k2)
        eq = bool(k >= 0 and d2 == k2)
        return eq if op == ir.CmpOp.EQ else not eq

    def zone(self, z: r.Zone) -> ExactZone:
        if isinstance(z, r.Polygon):
            vs: list[Pt] = [self.ev(v) for v in z.vertices]
            if _area2(vs) < 0:
                vs.reverse()
            return ("polygon", tuple(vs))
        if isinstance(z, r.Disc):
            return ("disc", (self.ev(z.center), self.ev(z.radius)))
        value = self.ev(z.source)
        return exact_zone(value)

    def in_zone(self, p: Pt, z: r.Zone) -> bool:
        kind, data = self.zone(z)
        if kind == "disc":
            (cx, cy), rad = data
            d2 = (p[0] - cx) ** 2 + (p[1] - cy) ** 2
            self.note(d2 - rad * rad)
            return bool(rad >= 0 and d2 <= rad * rad)
        vs: Sequence[Pt] = data
        inside = True
        n = len(vs)
        for i in range(n):
            (x1, y1), (x2, y2) = vs[i], vs[(i + 1) % n]
            cross = (x2 - x1) * (p[1] - y1) - (y2 - y1) * (p[0] - x1)
            self.note(cross)
            if cross < 0:
                inside = False
        return inside


def exact_zone(value: Any) -> ExactZone:
    """A zone value of a decision function (:mod:`stp.geometry`) or of the reference
    evaluator, with exact coordinates."""
    if isinstance(value, tuple) and len(value) == 2 and value[0] in ("polygon", "disc"):
        return value
    if isinstance(value, GeoPolygon):
        vs = [(Fraction(x), Fraction(y)) for x, y in value.vertices]
        if _area2(vs) < 0:
            vs.reverse()
        return ("polygon", tuple(vs))
    if isinstance(value, GeoDisc):
        return ("disc", ((Fraction(value.center[0]), Fraction(value.center[1])),
                         Fraction(value.radius)))
    raise EvalError(f"not a zone: {value!r}")


def _area2(vs: Sequence[Pt]) -> Fraction:
    n = len(vs)
    return sum((vs[i][0] * vs[(i + 1) % n][1] - vs[(i + 1) % n][0] * vs[i][1]
                for i in range(n)), Fraction(0))


def _cmp(op: ir.CmpOp, a: Any, b: Any) -> bool:
    if op == ir.CmpOp.EQ:
        return bool(a == b)
    if op == ir.CmpOp.NE:
        return bool(a != b)
    if op == ir.CmpOp.LT:
        return bool(a < b)
    if op == ir.CmpOp.LE:
        return bool(a <= b)
    if op == ir.CmpOp.GT:
        return bool(a > b)
    return bool(a >= b)


def _arith(op: ir.ArithOp, a: Any, b: Any) -> Any:
    if isinstance(a, tuple) and isinstance(b, tuple):
        return (a[0] + b[0], a[1] + b[1]) if op == ir.ArithOp.ADD else (a[0] - b[0], a[1] - b[1])
    if isinstance(a, tuple):
        return (a[0] * b, a[1] * b) if op == ir.ArithOp.MUL else (a[0] / b, a[1] / b)
    if isinstance(b, tuple):
        return (a * b[0], a * b[1])
    if op == ir.ArithOp.ADD:
        return a + b
    if op == ir.ArithOp.SUB:
        return a - b
    if op == ir.ArithOp.MUL:
        return a * b
    if b == 0:
        raise EvalError("division by zero")
    return a / b


def evaluate(e: r.Expr, ctx: Context) -> Any:
    """The exact value of ``e`` in ``ctx``: a bool, a :class:`Fraction`, a point of
    Fractions, an enum member's name, a role index or an :data:`ExactZone`."""
    return _Eval(ctx).ev(e)


def evaluate_with_margin(e: r.Expr, ctx: Context) -> tuple[Any, Fraction]:
    """The value and the margin: the smallest slack of the comparisons and zone tests
    made (how far the state is from a boundary where the value could flip; in the
    units of the comparison, squared metres for discs and distances)."""
    ev = _Eval(ctx)
    return ev.ev(e), ev.margin


def zone_shape(z: r.Zone, ctx: Context) -> ExactZone:
    """The exact shape of a zone in ``ctx`` (its vertices or centre evaluated)."""
    return _Eval(ctx).zone(z)
