"""The fast evaluator: a resolved expression compiled once into a plain Python
closure over floats (no tree walk per cycle), for the runtime.

It agrees with the reference evaluator (:mod:`stp.semantics.reference`) on every
state whose margin (distance from the nearest boundary of a comparison or zone
test) exceeds :data:`BOUNDARY_TOLERANCE`; nearer to a boundary, float rounding may
flip a comparison (``docs/semantics.md``, "Numbers"). A property test holds it
to that.

>>> from stp.lang.loader import compile_text
>>> from stp.world import BallState, WorldState
>>> from stp.semantics.context import Context
>>> res = compile_text('import "tu"', "<doc>").resolved
>>> f = compile_expr(res.predicates["ballZone2"])
>>> f(Context(WorldState(0.0, BallState((1.0, 0.5)), (), ())))
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

from stp.geometry import Disc as GeoDisc
from stp.geometry import Polygon as GeoPolygon
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.semantics.context import Context, EvalError

__all__ = ["compile_expr", "compile_expr_cached", "compile_zone", "Compiled", "BOUNDARY_TOLERANCE"]

BOUNDARY_TOLERANCE = 1e-9
"""Within this margin of a boundary (metres, or the comparison's own unit; squared
metres for discs and distances) the fast evaluator may disagree with the reference."""

Compiled = Callable[[Context], Any]
"""A compiled expression: ``f(ctx) -> value`` (floats for numbers, ``(x, y)`` for
points, member names for enums, :mod:`stp.geometry` zones for zones)."""


def _f(v: Any) -> Any:
    if isinstance(v, bool):
        return v
    if isinstance(v, Fraction):
        return float(v)
    if isinstance(v, tuple):
        return (float(v[0]), float(v[1]))
    return v


def _getter(binding: str) -> Compiled:  # noqa: C901
    if binding == "ball.pos":
        return lambda c: c.world.ball.pos
    if binding == "ball.vel":
        return lambda c: c.world.ball.vel
    if binding == "possession":  # an enum's ``_value_`` is its ``value`` without the
        return lambda c: c.world.possession._value_  # property's descriptor call
    if binding == "game":
        return lambda c: c.world.game._value_
    if binding == "t_s":
        return lambda c: c.world.t_s
    parts = binding.split(".")

    def get(c: Context) -> Any:
        obj: Any = c.world
        for part in parts:
            try:
                obj = getattr(obj, part)
            except AttributeError:
                raise EvalError(f"the world model has no field `{binding}`") from None
        if hasattr(obj, "name") and hasattr(obj, "value"):
            return obj.value
        return obj

    return get


_CMP: dict[ir.CmpOp, Callable[[Any, Any], bool]] = {
    ir.CmpOp.LT: lambda a, b: a < b,
    ir.CmpOp.LE: lambda a, b: a <= b,
    ir.CmpOp.GT: lambda a, b: a > b,
    ir.CmpOp.GE: lambda a, b: a >= b,
    ir.CmpOp.EQ: lambda a, b: a == b,
    ir.CmpOp.NE: lambda a, b: a != b,
}


class _Compiler:
    def __init__(self) -> None:
        self.robots: dict[str, list[Any]] = {}

    def expr(self, e: Any) -> Compiled:  # noqa: C901
        if isinstance(e, r.Const):
            v = _f(e.value)
            return lambda c: v
        if isinstance(e, r.EnumValue):
            m = e.member
            return lambda c: m
        if isinstance(e, r.StateVar):
            return _getter(e.binding)
        if isinstance(e, r.ActiveCount):
            size = e.size
            if e.collection == ir.Collection.OWN:
                return lambda c: sum(1 for x in c.world.own[:size] if x.active)
            return lambda c: sum(1 for x in c.world.opponents[:size] if x.active)
        if isinstance(e, r.Pred):
            return self.pred(e)
        if isinstance(e, r.Local):
            name = e.name

            def local(c: Context) -> Any:
                try:
                    return c.locals[name]
                except KeyError:
                    raise EvalError(f"`{name}` is not bound in this context") from None
            return local
        if isinstance(e, r.RoleValue):
            i = e.index
            return lambda c: i
        if isinstance(e, r.RobotVar):
            cell = self.robots.setdefault(e.name, [None])
            return lambda c: cell[0]
        if isinstance(e, r.Attr):
            return self.attr(e)
        if isinstance(e, r.Not):
            f = self.expr(e.operand)
            return lambda c: not f(c)
        if isinstance(e, r.BoolOp):
            return self.boolop(e)
        if isinstance(e, r.Compare):
            return self.compare(e)
        if isinstance(e, r.DistCompare):
            return self.dist_compare(e)
        if isinstance(e, r.Arith):
            return self.arith(e)
        if isinstance(e, r.Neg):
            f = self.expr(e.operand)
            if e.ty == r.POINT:
                return lambda c: (-f(c)[0], -f(c)[1])
            return lambda c: -f(c)
        if isinstance(e, r.PointOf):
            fx, fy = self.expr(e.x), self.expr(e.y)
            return lambda c: (fx(c), fy(c))
        if isinstance(e, r.Func):
            fs = [self.expr(a) for a in e.args]
            if e.func == "abs":
                f0 = fs[0]
                return lambda c: abs(f0(c))
            agg = min if e.func == "min" else max
            return lambda c: agg(f(c) for f in fs)
        if isinstance(e, r.InZone):
            return self.in_zone(e)
        if isinstance(e, r.Count):
            return self.count(e)
        if isinstance(e, r.Decision):
            name = e.name
            fs = [self.expr(a) for a in e.args]

            def decide(c: Context) -> Any:
                if c.decide is None:
                    raise EvalError(f"decision `{name}` needs the robot's decision functions")
                return c.decide(name, tuple(f(c) for f in fs))
            return decide
        if isinstance(e, r.Symbol):
            t = e.text
            return lambda c: t
        if isinstance(e, r.ZoneValue):
            return compile_zone(e.zone, self)
        raise EvalError(f"cannot compile {type(e).__name__}")

    def pred(self, p: r.Pred) -> Compiled:
        if p.body is None:
            name = p.name

            def fact(c: Context) -> bool:
                try:
                    return bool(c.facts[name])
                except KeyError:
                    raise EvalError(f"free predicate `{name}` is not supplied by the world "
                                    "model") from None
            body: Compiled = fact
        else:
            body = self.expr(p.body)
        if not p.hold_s:
            return body
        hold = float(p.hold_s)

        def held(c: Context) -> bool:
            if not body(c):
                return False
            if c.settled:
                return True
            h = c.holds
            if h is None:
                return False
            since = h.since(p)
            return since is not None and c.now - since >= hold
        return held

    def attr(self, e: r.Attr) -> Compiled:
        f = self.expr(e.value)
        a = e.attr
        if e.value.ty == r.POINT:
            i = 0 if a == "x" else 1
            return lambda c: f(c)[i]
        return lambda c: getattr(f(c), a)

    def boolop(self, e: r.BoolOp) -> Compiled:
        fs = tuple(self.expr(o) for o in e.operands)
        if e.op == ir.BoolOperator.AND:
            if len(fs) == 2:
                a, b = fs
                return lambda c: bool(a(c) and b(c))
            if len(fs) == 3:
                a, b, d = fs
                return lambda c: bool(a(c) and b(c) and d(c))

            def all_(c: Context) -> bool:
                return all(f(c) for f in fs)
            return all_
        if len(fs) == 2:
            a, b = fs
            return lambda c: bool(a(c) or b(c))

        def any_(c: Context) -> bool:
            return any(f(c) for f in fs)
        return any_

    def compare(self, e: r.Compare) -> Compiled:
        fl, fr = self.expr(e.left), self.expr(e.right)
        op = _CMP[e.op]
        if isinstance(e.right, r.Const | r.EnumValue):
            k = fr(None)  # type: ignore[arg-type]
            if e.op == ir.CmpOp.EQ:
                return lambda c: fl(c) == k
            if e.op == ir.CmpOp.GE:
                return lambda c: fl(c) >= k
            if e.op == ir.CmpOp.GT:
                return lambda c: fl(c) > k
            if e.op == ir.CmpOp.LT:
                return lambda c: fl(c) < k
            if e.op == ir.CmpOp.LE:
                return lambda c: fl(c) <= k
        return lambda c: op(fl(c), fr(c))

    def dist_compare(self, e: r.DistCompare) -> Compiled:
        fa, fb, fk = self.expr(e.a), self.expr(e.b), self.expr(e.bound)
        op = e.op

        def dist(c: Context) -> bool:
            a, b, k = fa(c), fb(c), fk(c)
            dx, dy = a[0] - b[0], a[1] - b[1]
            d2, k2 = dx * dx + dy * dy, k * k
            if op == ir.CmpOp.LT:
                return k > 0 and d2 < k2
            if op == ir.CmpOp.LE:
                return k >= 0 and d2 <= k2
            if op == ir.CmpOp.GT:
                return k < 0 or d2 > k2
            if op == ir.CmpOp.GE:
                return k <= 0 or d2 >= k2
            eq = k >= 0 and d2 == k2
            return eq if op == ir.CmpOp.EQ else not eq
        return dist

    def arith(self, e: r.Arith) -> Compiled:
        fa, fb = self.expr(e.left), self.expr(e.right)
        op = e.op
        lp, rp = e.left.ty == r.POINT, e.right.ty == r.POINT
        if lp and rp:
            if op == ir.ArithOp.ADD:
                return lambda c: _vadd(fa(c), fb(c))
            return lambda c: _vsub(fa(c), fb(c))
        if lp:
            if op == ir.ArithOp.MUL:
                return lambda c: _vscale(fa(c), fb(c))
            return lambda c: _vscale(fa(c), 1.0 / fb(c))
        if rp:
            return lambda c: _vscale(fb(c), fa(c))
        if op == ir.ArithOp.ADD:
            return lambda c: fa(c) + fb(c)
        if op == ir.ArithOp.SUB:
            return lambda c: fa(c) - fb(c)
        if op == ir.ArithOp.MUL:
            return lambda c: fa(c) * fb(c)

        def div(c: Context) -> float:
            d = fb(c)
            if d == 0:
                raise EvalError("division by zero")
            return float(fa(c)) / d
        return div

    def in_zone(self, e: r.InZone) -> Compiled:
        fp = self.expr(e.point)
        z = e.zone
        if isinstance(z, r.Polygon) and z.constant:
            edges = _edges([_f(v.value) for v in z.vertices if isinstance(v, r.Const)])

            def in_poly(c: Context) -> bool:
                px, py = fp(c)
                for x1, y1, dx, dy in edges:  # noqa: SIM110 (a plain loop is faster than all())
                    if dx * (py - y1) - dy * (px - x1) < 0:
                        return False
                return True
            return in_poly
        if isinstance(z, r.Disc) and z.constant:
            assert isinstance(z.center, r.Const) and isinstance(z.radius, r.Const)
            cx, cy = _f(z.center.value)
            rad = float(z.radius.value)  # type: ignore[arg-type]
            r2 = rad * rad

            def in_disc(c: Context) -> bool:
                px, py = fp(c)
                return rad >= 0 and (px - cx) ** 2 + (py - cy) ** 2 <= r2
            return in_disc
        fz = compile_zone(z, self)

        def in_any(c: Context) -> bool:
            return _contains(fz(c), fp(c))
        return in_any

    def count(self, e: r.Count) -> Compiled:
        cell = self.robots.setdefault(e.var, [None])
        cond = self.expr(e.condition)
        size = e.size
        own = e.collection == ir.Collection.OWN

        def count(c: Context) -> int:
            robots = c.world.own if own else c.world.opponents
            outer = cell[0]
            n = 0
            for robot in robots[:size]:
                if robot.active:
                    cell[0] = robot
                    if cond(c):
                        n += 1
            cell[0] = outer
            return n
        return count


def _vadd(a: Any, b: Any) -> tuple[float, float]:
    return (a[0] + b[0], a[1] + b[1])


def _vsub(a: Any, b: Any) -> tuple[float, float]:
    return (a[0] - b[0], a[1] - b[1])


def _vscale(a: Any, k: float) -> tuple[float, float]:
    return (a[0] * k, a[1] * k)


def _edges(vs: Sequence[tuple[float, float]]) -> tuple[tuple[float, float, float, float], ...]:
    n = len(vs)
    return tuple((vs[i][0], vs[i][1], vs[(i + 1) % n][0] - vs[i][0], vs[(i + 1) % n][1] - vs[i][1])
                 for i in range(n))


def _contains(zone: Any, p: Any) -> bool:
    if isinstance(zone, GeoDisc):
        rad = zone.radius
        return rad >= 0 and (p[0] - zone.center[0]) ** 2 + (p[1] - zone.center[1]) ** 2 <= rad * rad
    if isinstance(zone, GeoPolygon):
        for x1, y1, dx, dy in _edges(zone.vertices):
            if dx * (p[1] - y1) - dy * (p[0] - x1) < 0:
                return False
        return True
    raise EvalError(f"not a zone: {zone!r}")


def compile_zone(z: r.Zone, comp: _Compiler | None = None) -> Compiled:
    """A zone compiled to ``f(ctx) -> stp.geometry zone`` (what skills receive).
    Constant zones are built once."""
    comp = comp or _Compiler()
    if isinstance(z, r.Polygon):
        if z.constant:
            poly = GeoPolygon(tuple(_f(v.value) for v in z.vertices if isinstance(v, r.Const)))
            return lambda c: poly
        fs = [comp.expr(v) for v in z.vertices]

        def polygon(c: Context) -> GeoPolygon:
            return GeoPolygon(tuple(f(c) for f in fs))
        return polygon
    if isinstance(z, r.Disc):
        fc, fr = comp.expr(z.center), comp.expr(z.radius)
        if z.constant:
            disc = GeoDisc(fc(None), fr(None))  # type: ignore[arg-type]
            return lambda c: disc
        return lambda c: GeoDisc(fc(c), fr(c))
    fsrc = comp.expr(z.source)

    def opaque(c: Context) -> Any:
        v = fsrc(c)
        if not isinstance(v, GeoPolygon | GeoDisc):
            raise EvalError(f"zone `{z.name or 'value'}` is not a zone: {v!r}")
        return v
    return opaque


def compile_expr(e: r.Expr) -> Compiled:
    """Compile a resolved expression once; call the result on a :class:`Context`
    every tick."""
    return _Compiler().expr(e)


_CACHE: dict[int, tuple[Any, Compiled]] = {}


def compile_expr_cached(e: Any) -> Compiled:
    """:func:`compile_expr`, once per resolved node and process. A compiled
    expression is a pure closure, so it can be shared; the node is kept alive with
    it so that its id stays its own. The runtime makes new agents and role runners
    for the same playbook at every attack and play start."""
    hit = _CACHE.get(id(e))
    if hit is not None and hit[0] is e:
        return hit[1]
    if len(_CACHE) >= 4096:
        _CACHE.clear()
    f = compile_expr(e)
    _CACHE[id(e)] = (e, f)
    return f
