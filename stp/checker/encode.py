"""The z3 encoding of the resolved IR (``docs/checker.md``, "Encoding").

One :class:`Encoding` per resolved program: it owns the z3 variables of one world
state (what one robot believes) and turns resolved expressions into z3 terms.

- booleans, bounded ints and reals (their declared bounds asserted), enums as
  integers ``0..n-1`` in declaration order, points as two reals;
- the declared team as slots ``0..size-1`` (slot ``i`` is the robot with id ``i``),
  each with position, velocity, heading, ``active`` and ``has_ball``;
  ``n_*_active`` are sums of the ``active`` flags;
- polygons are linear constraints, discs and distances squared (nonlinear real
  arithmetic: exact when z3 answers; ``unknown`` is reported, never guessed);
- zones a decision function returns are unknown convex zones: membership of a point
  is a free boolean (an over-approximation: convexity is not encoded);
- free predicates, tactic parameters, ``let`` bindings and decisions are free
  variables of their type;
- held predicates equal their bodies (settled states, ``Context(settled=True)``).

:meth:`Encoding.robust` encodes an expression *with a margin*: every atom holds (or
fails) at least ``margin`` away from its boundary, so that a witness found with it
is not on an edge where sensing noise or float rounding could flip it.

>>> from stp.lang.loader import compile_text
>>> import z3
>>> res = compile_text('import "tu"', "<doc>").resolved
>>> enc = Encoding(res)
>>> s = z3.Solver(); s.add(enc.domain(), enc.expr(res.predicates["ourBall"]))
>>> s.add(enc.expr(res.predicates["theirBall"])); s.check()
unsat
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.lang.typecheck._types import BOOL, INT, POINT, REAL, ROBOT, ROLE, Ty

from .z3fast import And, Or

__all__ = ["Encoding", "Unsupported", "RobotSlot", "DEFAULT_MARGIN_M", "q", "EDGE_NAMES"]

DEFAULT_MARGIN_M = Fraction(5, 100)
"""How far inside every atom's boundary a witness is chosen by default: 5 cm.
Estimate: more than the simulator's ball sensing error (0.03 m standard error,
``msl_base.stp``) and far above the fast evaluator's 1e-9 tolerance, small against
the 1 m scale of the vocabularies' zones."""

EDGE_NAMES = ("lower", "right", "upper", "left")


class Unsupported(Exception):
    """An expression the encoding cannot express (reported, never guessed)."""


def q(v: Fraction | int | bool) -> z3.ExprRef:
    """An exact z3 constant."""
    if isinstance(v, bool):
        return z3.BoolVal(v)
    f = Fraction(v)
    return z3.RealVal(f"{f.numerator}/{f.denominator}") if f.denominator != 1 else z3.RealVal(
        f.numerator)


@dataclass(frozen=True, slots=True)
class RobotSlot:
    """The z3 variables of one robot slot."""

    side: str
    index: int
    x: z3.ArithRef
    y: z3.ArithRef
    vx: z3.ArithRef
    vy: z3.ArithRef
    heading: z3.ArithRef
    active: z3.BoolRef
    has_ball: z3.BoolRef


Val = Any  # z3 term, or a (x, y) pair of z3 terms for points, or a RobotSlot


class Encoding:
    """The z3 variables of one world state and the encoder of expressions."""

    def __init__(self, res: Resolved, prefix: str = "", transient: bool = False) -> None:
        self.res = res
        self.transient = transient
        self.prefix = prefix
        self.vars: dict[str, Any] = {}
        self.free: dict[Any, Any] = {}
        self.enum_index: dict[str, dict[str, int]] = {
            name: {m: i for i, m in enumerate(members)} for name, members in res.enums.items()}
        self.own = tuple(self._slot("own", i) for i in range(res.team.own))
        self.opponents = tuple(self._slot("opp", i) for i in range(res.team.opponents))
        self._cache: dict[tuple[int, Any], Any] = {}
        self._keep: list[Any] = []
        self.side: list[z3.BoolRef] = []
        self._rside: list[z3.BoolRef] = []
        self._rcache: dict[tuple[int, Fraction, bool], z3.BoolRef] = {}
        self._nplay: z3.ArithRef | None = None

    # -- variables ------------------------------------------------------------------
    def _slot(self, side: str, i: int) -> RobotSlot:
        p = f"{self.prefix}{side}{i}."
        return RobotSlot(side, i, z3.Real(p + "x"), z3.Real(p + "y"), z3.Real(p + "vx"),
                         z3.Real(p + "vy"), z3.Real(p + "heading"), z3.Bool(p + "active"),
                         z3.Bool(p + "has_ball"))

    def _var(self, key: str, ty: Ty) -> Val:
        if key in self.vars:
            return self.vars[key]
        name = self.prefix + key
        v: Val
        if ty == BOOL:
            v = z3.Bool(name)
        elif ty == POINT:
            v = (z3.Real(name + ".x"), z3.Real(name + ".y"))
        elif ty == REAL:
            v = z3.Real(name)
        elif ty.kind == "enum" or ty in (INT, ROLE):
            v = z3.Int(name)
        else:
            raise Unsupported(f"a free value of type `{ty}`")
        self.vars[key] = v
        return v

    def state_var(self, sv: r.StateVar) -> Val:
        """The variable of a state variable (keyed by its binding)."""
        return self._var(f"state:{sv.binding}", sv.ty)

    def slots(self, coll: ir.Collection) -> tuple[RobotSlot, ...]:
        """The robot slots of a side."""
        return self.own if coll == ir.Collection.OWN else self.opponents

    def active_count(self, coll: ir.Collection) -> z3.ArithRef:
        """The number of active robots of a side."""
        return z3.Sum([z3.If(s.active, 1, 0) for s in self.slots(coll)]) if self.slots(coll) \
            else z3.IntVal(0)

    def n_play_robots(self) -> z3.ArithRef:
        """Active own robots minus the active ones kept outside plays."""
        if self._nplay is None:
            outside = {o.robot for o in self.res.team.outside}
            ins = [s for s in self.own if s.index not in outside]
            self._nplay = z3.Sum([z3.If(s.active, 1, 0) for s in ins]) if ins else z3.IntVal(0)
        return self._nplay

    # -- the domain ------------------------------------------------------------------
    def domain(self) -> z3.BoolRef:
        """Type bounds, enum ranges, the vocabulary's constraints and the facts of a
        world state (the believing robot is active: at least one own robot)."""
        out: list[z3.BoolRef] = []
        for c in self.res.constraints:
            out.append(self.expr(c.expr))
        for sv in self.res.state.values():
            if isinstance(sv, r.StateVar):
                v = self.state_var(sv)
                if sv.ty.kind == "enum":
                    n = len(self.res.enums.get(sv.ty.enum or "", ()))
                    out += [v >= 0, v < n]
                elif sv.ty in (INT, REAL):
                    if sv.lo is not None:
                        out.append(v >= q(sv.lo))
                    if sv.hi is not None:
                        out.append(v <= q(sv.hi))
        if self.own:
            out.append(Or([s.active for s in self.own]))
        out += self.side_constraints()
        return And(out) if out else z3.BoolVal(True)

    def side_constraints(self) -> list[z3.BoolRef]:
        """Constraints the encoding itself added (enum ranges of free variables)."""
        return list(self.side)

    # -- expressions ----------------------------------------------------------------
    def expr(self, e: r.Expr) -> Any:
        """The exact z3 term of ``e`` (settled: held predicates equal their bodies)."""
        return self._ev(e, {}, None)

    def robust(self, e: r.Expr, margin: Fraction = DEFAULT_MARGIN_M,
               positive: bool = True) -> z3.BoolRef:
        """``e`` holds (``positive``) or fails, with every atom at least ``margin``
        from its boundary."""
        key = (id(e), margin, positive)
        hit = self._rcache.get(key)
        if hit is not None:
            return hit
        start = len(self._rside)
        f = self._rb(e, {}, margin, positive)
        extra = self._rside[start:]
        del self._rside[start:]
        out = And(f, *extra) if extra else f
        self._rcache[key] = out
        self._keep.append(e)
        return out

    def _ev(self, e: Any, robots: dict[str, RobotSlot], rb: Fraction | None) -> Any:  # noqa: C901
        key = (id(e), tuple(sorted((k, v.index, v.side) for k, v in robots.items())), rb)
        hit = self._cache.get(key)  # type: ignore[arg-type]
        if hit is not None:
            return hit
        out = self._ev1(e, robots, rb)
        self._cache[key] = out  # type: ignore[index]
        self._keep.append(e)
        return out

    def _ev1(self, e: Any, robots: dict[str, RobotSlot], rb: Fraction | None) -> Any:  # noqa: C901
        if isinstance(e, r.Const):
            v = e.value
            if isinstance(v, tuple):
                return (q(v[0]), q(v[1]))
            return q(v)
        if isinstance(e, r.EnumValue):
            return z3.IntVal(self.enum_index[e.enum][e.member])
        if isinstance(e, r.StateVar):
            return self.state_var(e)
        if isinstance(e, r.ActiveCount):
            return self.active_count(e.collection)
        if isinstance(e, r.Pred):
            if e.body is None:
                return self._free(("pred", e), BOOL, f"pred:{e.name}")
            if self.transient and e.hold_s:
                return self._held(e, robots)
            if rb is not None:
                raise AssertionError("robust predicates go through _rb")
            return self._ev(e.body, robots, None)
        if isinstance(e, r.Local):
            if e.ty == ROBOT:
                return self._free_robot(("local", e.name))
            return self._free(("local", e.name, e.kind), e.ty, f"local:{e.name}")
        if isinstance(e, r.RoleValue):
            return z3.IntVal(e.index)
        if isinstance(e, r.RobotVar):
            return robots[e.name]
        if isinstance(e, r.Attr):
            base = self._ev(e.value, robots, None)
            if isinstance(base, RobotSlot):
                return _robot_attr(base, e.attr)
            return base[0] if e.attr == "x" else base[1]
        if isinstance(e, r.Not):
            return z3.Not(self._ev(e.operand, robots, None))
        if isinstance(e, r.BoolOp):
            ops = [self._ev(o, robots, None) for o in e.operands]
            return And(ops) if e.op == ir.BoolOperator.AND else Or(ops)
        if isinstance(e, r.Compare):
            return _cmp(e.op, self._ev(e.left, robots, None), self._ev(e.right, robots, None))
        if isinstance(e, r.DistCompare):
            return self._dist(e, robots, None, True)
        if isinstance(e, r.Arith):
            return _arith(e.op, self._ev(e.left, robots, None), self._ev(e.right, robots, None))
        if isinstance(e, r.Neg):
            v = self._ev(e.operand, robots, None)
            return (-v[0], -v[1]) if isinstance(v, tuple) else -v
        if isinstance(e, r.PointOf):
            return (self._ev(e.x, robots, None), self._ev(e.y, robots, None))
        if isinstance(e, r.Func):
            vals = [self._ev(a, robots, None) for a in e.args]
            if e.func == "abs":
                return z3.If(vals[0] >= 0, vals[0], -vals[0])
            acc = vals[0]
            for v in vals[1:]:
                acc = z3.If(v < acc, v, acc) if e.func == "min" else z3.If(v > acc, v, acc)
            return acc
        if isinstance(e, r.InZone):
            return self._in_zone(e, robots, None, True)
        if isinstance(e, r.Count):
            return self._count(e, robots, None)
        if isinstance(e, r.Decision):
            if e.ty == ROBOT:
                return self._free_robot(("decision", e))
            return self._free(("decision", e), e.ty, f"decide:{e.name}")
        raise Unsupported(f"cannot encode {type(e).__name__}")

    def _free(self, key: Any, ty: Ty, label: str) -> Val:
        if key not in self.free:
            # named by what it is, not by when it was met: two encodings of two
            # versions of a playbook name it alike (``stp diff``)
            digest = hashlib.sha1(repr(key).encode()).hexdigest()[:10]
            v = self._var(f"{label}#{digest}", ty)
            self.free[key] = v
            if ty.kind == "enum":
                n = len(self.res.enums.get(ty.enum or "", ()))
                self.side += [v >= 0, v < n]
        return self.free[key]

    def _held(self, e: r.Pred, robots: dict[str, RobotSlot]) -> Any:
        """A held predicate in a transient state: a boolean that implies its body
        (it may be false while the body is true: the timer has not run out)."""
        key = ("held", e)
        if key not in self.free:
            v = self._free(key, BOOL, f"held:{e.name}")
            assert e.body is not None
            self.side.append(z3.Implies(v, self._ev(e.body, robots, None)))
        return self.free[key]

    def _free_robot(self, key: Any) -> RobotSlot:
        if key not in self.free:
            self.free[key] = self._slot(f"free{len(self.free)}", 0)
        out: RobotSlot = self.free[key]
        return out

    def free_items(self) -> Iterator[tuple[Any, Any]]:
        """The free variables made so far: (key, variable)."""
        return iter(list(self.free.items()))

    # -- atoms, exact or with a margin -------------------------------------------------
    def _dist(self, e: r.DistCompare, robots: dict[str, RobotSlot], m: Fraction | None,
              positive: bool) -> z3.BoolRef:
        a, b = self._ev(e.a, robots, None), self._ev(e.b, robots, None)
        k = self._ev(e.bound, robots, None)
        d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1])
        op = e.op if positive else _NEG[e.op]
        if m is None:
            if op == ir.CmpOp.LT:
                return And(k > 0, d2 < k * k)
            if op == ir.CmpOp.LE:
                return And(k >= 0, d2 <= k * k)
            if op == ir.CmpOp.GT:
                return Or(k < 0, d2 > k * k)
            if op == ir.CmpOp.GE:
                return Or(k <= 0, d2 >= k * k)
            eq = And(k >= 0, d2 == k * k)
            return eq if op == ir.CmpOp.EQ else z3.Not(eq)
        mm = q(m)
        if op in (ir.CmpOp.LT, ir.CmpOp.LE):
            return And(k >= mm, d2 <= (k - mm) * (k - mm))
        if op in (ir.CmpOp.GT, ir.CmpOp.GE):
            return Or(k <= -mm, And(k >= 0, d2 >= (k + mm) * (k + mm)))
        if op == ir.CmpOp.EQ:
            return And(k >= 0, d2 == k * k)
        return Or(k <= -mm, And(k >= 0, d2 >= (k + mm) * (k + mm)),
                     And(k >= mm, d2 <= (k - mm) * (k - mm)))

    def zone_parts(self, z: r.Zone, robots: dict[str, RobotSlot]) -> Any:
        """The z3 form of a zone: ``("polygon", [(x, y)...], area2)`` or ``("disc", c, r)``."""
        if isinstance(z, r.Polygon):
            vs = [self._ev(v, robots, None) for v in z.vertices]
            return ("polygon", vs, None)
        if isinstance(z, r.Disc):
            return ("disc", self._ev(z.center, robots, None), self._ev(z.radius, robots, None))
        return ("opaque", z, None)

    def _in_zone(self, e: r.InZone, robots: dict[str, RobotSlot], m: Fraction | None,
                 positive: bool) -> z3.BoolRef:
        p = self._ev(e.point, robots, None)
        z = e.zone
        if isinstance(z, r.OpaqueZone):
            b = self._free(("zone", z.source, e.point, tuple(sorted(robots))), BOOL, "inzone")
            return b if positive else z3.Not(b)
        kind, a, b = self.zone_parts(z, robots)
        if kind == "disc":
            (cx, cy), rad = a, b
            d2 = (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy)
            if m is None:
                inside = And(rad >= 0, d2 <= rad * rad)
                return inside if positive else z3.Not(inside)
            mm = q(m)
            if positive:
                return And(rad >= mm, d2 <= (rad - mm) * (rad - mm))
            return Or(rad < 0, d2 >= (rad + mm) * (rad + mm))
        vs = a
        assert isinstance(z, r.Polygon)
        n = len(vs)
        crosses: list[Any] = []
        lengths: list[Fraction] = []
        const = z.constant
        if const:
            crosses, lengths = self._const_crosses(z, p, robots)
        for i in range(n if not const else 0):
            (x1, y1), (x2, y2) = vs[i], vs[(i + 1) % n]
            crosses.append((x2 - x1) * (p[1] - y1) - (y2 - y1) * (p[0] - x1))
            if const:
                c1, c2 = z.vertices[i], z.vertices[(i + 1) % n]
                assert isinstance(c1, r.Const) and isinstance(c2, r.Const)
                (a1, b1), (a2, b2) = c1.value, c2.value  # type: ignore[misc]
                lengths.append(_length_bound(a2 - a1, b2 - b1))
            else:
                lengths.append(Fraction(1))
        if const:
            if m is None:
                inside = And([c >= 0 for c in crosses])
                return inside if positive else z3.Not(inside)
            if positive:
                return And([c >= q(m * ln) for c, ln in zip(crosses, lengths, strict=True)])
            return Or([c <= q(-m * ln) for c, ln in zip(crosses, lengths, strict=True)])
        area2 = z3.Sum([vs[i][0] * vs[(i + 1) % n][1] - vs[(i + 1) % n][0] * vs[i][1]
                        for i in range(n)])
        mm = q(m) if m is not None else q(0)
        ccw_in = And([c >= mm for c in crosses])
        cw_in = And([c <= -mm for c in crosses])
        if m is None:
            inside = z3.If(area2 < 0, cw_in, ccw_in)
            return inside if positive else z3.Not(inside)
        if positive:
            return z3.If(area2 < 0, cw_in, ccw_in)
        return z3.If(area2 < 0, Or([c >= mm for c in crosses]),
                     Or([c <= -mm for c in crosses]))

    def _const_crosses(self, z: r.Polygon, p: Any, robots: dict[str, RobotSlot]
                       ) -> tuple[list[Any], list[Fraction]]:
        """The edge cross products of a point against a constant polygon, as linear
        terms ``A*x + B*y + C`` with exact coefficients (equal to the textbook
        ``(x2-x1)(y-y1) - (y2-y1)(x-x1)``, with fewer z3 operations), and each
        edge's length bound; shared by the exact and the margin encodings."""
        key = ("cross", id(z), p[0].get_id(), p[1].get_id())
        hit = self._cache.get(key)  # type: ignore[arg-type]
        if hit is not None:
            return hit
        pts = []
        for v in z.vertices:
            assert isinstance(v, r.Const)
            pts.append(v.value)
        n = len(pts)
        crosses: list[Any] = []
        lengths: list[Fraction] = []
        for i in range(n):
            (x1, y1), (x2, y2) = pts[i], pts[(i + 1) % n]  # type: ignore[misc]
            ca, cb = -(y2 - y1), x2 - x1
            cc = (y2 - y1) * x1 - (x2 - x1) * y1
            terms = []
            for coef, var in ((ca, p[0]), (cb, p[1])):
                if coef == 1:
                    terms.append(var)
                elif coef == -1:
                    terms.append(-var)
                elif coef != 0:
                    terms.append(q(coef) * var)
            if cc != 0 or not terms:
                terms.append(q(cc))
            crosses.append(terms[0] if len(terms) == 1 else z3.Sum(terms))
            lengths.append(_length_bound(x2 - x1, y2 - y1))
        out = (crosses, lengths)
        self._cache[key] = out  # type: ignore[index]
        self._keep.append((z, p))  # alive: their ids are not reused
        return out

    def _count(self, e: r.Count, robots: dict[str, RobotSlot], m: Fraction | None) -> Any:
        terms = []
        for slot in self.slots(e.collection)[: e.size]:
            inner = dict(robots)
            inner[e.var] = slot
            if m is None:
                cond = self._ev(e.condition, inner, None)
            else:
                cond = self._rb(e.condition, inner, m, True)
                # each robot is clearly in or clearly out
                self._rside.append(z3.Implies(slot.active, Or(
                    cond, self._rb(e.condition, inner, m, False))))
            terms.append(z3.If(And(slot.active, cond), 1, 0))
        return z3.Sum(terms) if terms else z3.IntVal(0)

    def _num(self, e: Any, robots: dict[str, RobotSlot], m: Fraction) -> Any:
        """A number term under a robust encoding (counts count clear members only)."""
        if isinstance(e, r.Count):
            return self._count(e, robots, m)
        return self._ev(e, robots, None)

    def _rb(self, e: Any, robots: dict[str, RobotSlot], m: Fraction,  # noqa: C901
            positive: bool) -> z3.BoolRef:
        if isinstance(e, r.Pred):
            if e.body is None:
                b = self._ev(e, robots, None)
                return b if positive else z3.Not(b)
            if self.transient and e.hold_s:
                h = self._held(e, robots)
                return And(h, self._rb(e.body, robots, m, True)) if positive else z3.Not(h)
            return self._rb(e.body, robots, m, positive)
        if isinstance(e, r.Not):
            return self._rb(e.operand, robots, m, not positive)
        if isinstance(e, r.BoolOp):
            ops = [self._rb(o, robots, m, positive) for o in e.operands]
            conj = (e.op == ir.BoolOperator.AND) == positive
            return And(ops) if conj else Or(ops)
        if isinstance(e, r.InZone):
            return self._in_zone(e, robots, m, positive)
        if isinstance(e, r.DistCompare):
            return self._dist(e, robots, m, positive)
        if isinstance(e, r.Compare):
            lt, rt = e.left.ty, e.right.ty
            if lt == BOOL:
                a_t, a_f = self._rb(e.left, robots, m, True), self._rb(e.left, robots, m, False)
                b_t, b_f = self._rb(e.right, robots, m, True), self._rb(e.right, robots, m, False)
                same = Or(And(a_t, b_t), And(a_f, b_f))
                diff = Or(And(a_t, b_f), And(a_f, b_t))
                want_same = (e.op == ir.CmpOp.EQ) == positive
                return same if want_same else diff
            a, b = self._num(e.left, robots, m), self._num(e.right, robots, m)
            op = e.op if positive else _NEG[e.op]
            if lt.kind == "enum" or (lt in (INT, ROLE) and rt in (INT, ROLE)) or \
                    isinstance(a, tuple):
                return _cmp(op, a, b)
            mm = q(m)
            if op in (ir.CmpOp.LT, ir.CmpOp.LE):
                return a + mm <= b
            if op in (ir.CmpOp.GT, ir.CmpOp.GE):
                return a >= b + mm
            if op == ir.CmpOp.EQ:
                return a == b
            return Or(a + mm <= b, a >= b + mm)
        v = self._ev(e, robots, None)
        return v if positive else z3.Not(v)


_SCALE = 10**6


def _length_bound(dx: Fraction, dy: Fraction) -> Fraction:
    """An upper bound of the length of ``(dx, dy)`` with a small denominator (z3's
    simplex then works on small rationals), so that the margin is at least m: the
    length times 1.000001, exact for an axis-aligned edge, else rounded up to
    1e-6 (a float square root is far more accurate than that)."""
    if dx == 0 or dy == 0:
        return abs(dx + dy) * Fraction(_SCALE + 1, _SCALE)
    f = float(dx * dx + dy * dy) ** 0.5 * 1.000001
    return Fraction(math.ceil(f * _SCALE) + 1, _SCALE)


_NEG = {ir.CmpOp.LT: ir.CmpOp.GE, ir.CmpOp.GE: ir.CmpOp.LT, ir.CmpOp.LE: ir.CmpOp.GT,
        ir.CmpOp.GT: ir.CmpOp.LE, ir.CmpOp.EQ: ir.CmpOp.NE, ir.CmpOp.NE: ir.CmpOp.EQ}


def _robot_attr(s: RobotSlot, attr: str) -> Any:
    if attr == "pos":
        return (s.x, s.y)
    if attr == "vel":
        return (s.vx, s.vy)
    if attr == "heading":
        return s.heading
    if attr == "active":
        return s.active
    if attr == "has_ball":
        return s.has_ball
    if attr == "id":
        return z3.IntVal(s.index)
    raise Unsupported(f"robot attribute `{attr}`")


def _cmp(op: ir.CmpOp, a: Any, b: Any) -> z3.BoolRef:
    if isinstance(a, tuple):
        eq = And(a[0] == b[0], a[1] == b[1])
        if op == ir.CmpOp.EQ:
            return eq
        if op == ir.CmpOp.NE:
            return z3.Not(eq)
        raise Unsupported("ordering of points")
    if op == ir.CmpOp.EQ:
        return a == b
    if op == ir.CmpOp.NE:
        return a != b
    if op == ir.CmpOp.LT:
        return a < b
    if op == ir.CmpOp.LE:
        return a <= b
    if op == ir.CmpOp.GT:
        return a > b
    return a >= b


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
    return a / b
