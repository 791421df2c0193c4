"""Resolution: the type-checked program becomes the resolved, typed IR
(:mod:`stp.lang.ir.resolved`), once, for the checker, the runtime and the tools.

:func:`resolve` is pure: it takes a :class:`~stp.lang.ir.program.Program` that the
type checker accepted (and the root module, for the implied playbook) and returns
a :class:`Resolved`. It links every name to its declaration, folds constants
exactly, substitutes the arguments of parameterised predicates, lowers zones to
exact shapes, binds tactic arguments to parameters (defaults and the role's zone
and target filled in, ``docs/semantics.md`` "Arguments"), and applies the
vocabulary's team, default play and role types. Later passes never look a name
up by string again.

>>> from stp.lang.loader import compile_text
>>> r = compile_text('import "tu"\\npred p = ourBall && ballZone1', "<doc>")
>>> pred = r.resolved.predicates["p"]
>>> [type(o).__name__ for o in pred.body.operands]
['Pred', 'Pred']
>>> pred.body.operands[1].body.zone.vertices[0].value
(Fraction(-7, 1), Fraction(-8, 1))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from stp.diagnostics import Span
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.program import GAME_STATE_ENUM, GAME_STATE_VAR, Program
from stp.lang.typecheck._types import BOOL, INT, POINT, REAL, ROBOT, ZONE, Ty, from_ir
from stp.lang.typecheck.check import DEFAULT_PLAY_SETTING

__all__ = ["Resolved", "resolve", "resolve_expr", "ResolveError", "DEFAULT_PLAY_SETTING",
           "ACTIVE_BINDINGS"]



ACTIVE_BINDINGS: Mapping[str, ir.Collection] = {
    "n_own_active": ir.Collection.OWN,
    "n_opponents_active": ir.Collection.OPPONENTS,
}
"""State bindings that are counts of active robots over the declared team."""

_ROBOT_ATTRS: Mapping[str, Ty] = {
    "pos": POINT, "vel": POINT, "heading": REAL, "active": BOOL, "has_ball": BOOL, "id": INT,
}


class ResolveError(Exception):
    """The program cannot be resolved; only raised for programs the type checker
    rejected (a bug elsewhere, never a user error)."""


@dataclass(frozen=True, slots=True)
class Resolved:
    """Everything a playbook means, resolved. Dicts are in declaration order.

    ``state`` maps each state variable (and ``game``) to its node; ``predicates``
    holds the 0-ary predicates; ``zones`` the lowered named zones; ``plays`` every
    play; ``playbooks`` every playbook, the implied one included; ``default_play``
    is the vocabulary's (``setting default_play``)."""

    team: r.Team
    state: Mapping[str, r.StateVar | r.ActiveCount]
    enums: Mapping[str, tuple[str, ...]]
    predicates: Mapping[str, r.Pred]
    zones: Mapping[str, r.Zone]
    constraints: tuple[r.Constraint, ...]
    tactics: Mapping[str, r.Tactic]
    plays: Mapping[str, r.Play]
    playbooks: Mapping[str, r.Playbook]
    default_play: str | None
    skills: Mapping[str, frozenset[ir.SkillOutcome]] = field(default_factory=dict)

    def playbook(self, name: str | None = None) -> r.Playbook:
        """The playbook called ``name``; without a name, the only (or implied) one.
        Raises ``KeyError`` with the names in scope when there is no such playbook."""
        if name is not None:
            if name not in self.playbooks:
                raise KeyError(f"no playbook `{name}`; the playbooks are "
                               f"{', '.join(self.playbooks) or '(none)'}")
            return self.playbooks[name]
        if len(self.playbooks) == 1:
            return next(iter(self.playbooks.values()))
        raise KeyError("name a playbook: the file defines "
                       f"{', '.join(self.playbooks) or 'none'}")


_ALL_OUTCOMES = frozenset(ir.SkillOutcome)
Scope = dict[str, r.Expr]


def _q(v: Fraction) -> r.Const:
    return r.Const(v, INT if v.denominator == 1 else REAL)


def _num_ty(a: Ty, b: Ty, op: ir.ArithOp | None = None) -> Ty:
    if a == INT and b == INT and op != ir.ArithOp.DIV:
        return INT
    return REAL


def _at(node: r.Expr, span: Span | None) -> r.Expr:
    """A predicate or state variable reached by name carries the span of the name
    (its use), as a predicate called with arguments does; its declaration's span stays
    on the node of ``Resolved.predicates`` / ``Resolved.state``. Spans take no part in
    equality, so the two nodes are equal."""
    if span is not None and isinstance(node, r.Pred | r.StateVar | r.ActiveCount):
        return replace(node, span=span)
    return node


class _Resolver:
    def __init__(self, prog: Program) -> None:
        self.prog = prog
        decl = prog.team_decl()
        self.team_decl = decl
        self.members: dict[str, str] = {}
        for m, enums in prog.enum_members().items():
            self.members[m] = enums[0]
        self._global: dict[str, r.Expr] = {}
        self._busy: set[str] = set()
        self._zones: dict[str, r.Zone] = {}

    # -- names ------------------------------------------------------------------------
    def name(self, e: ir.Name, scope: Scope) -> r.Expr:
        if e.id in scope:
            return scope[e.id]
        if e.id in self._global:
            return _at(self._global[e.id], e.span)
        decl = self.prog.vocabulary.get(e.id)
        if decl is not None:
            if e.id in self._busy:
                raise ResolveError(f"`{e.id}` is defined in terms of itself")
            self._busy.add(e.id)
            try:
                out = self._decl(decl)
            finally:
                self._busy.discard(e.id)
            self._global[e.id] = out
            return _at(out, e.span)
        if e.id == GAME_STATE_VAR and self.prog.game_states is not None:
            return r.StateVar(GAME_STATE_VAR, GAME_STATE_VAR, Ty("enum", GAME_STATE_ENUM))
        enum_name = self.members.get(e.id)
        if enum_name is not None:
            return r.EnumValue(enum_name, e.id, span=e.span)
        raise ResolveError(f"unknown name `{e.id}`")

    def _decl(self, decl: Any) -> r.Expr:
        if isinstance(decl, ir.ConstDecl | ir.PointDecl):
            v = self.expr(decl.value, {})
            if isinstance(v, r.Const):
                return r.Const(v.value, v.ty, decl.name, span=decl.span)
            return v
        if isinstance(decl, ir.StateVarDecl):
            binding = decl.binding or decl.name
            if binding in ACTIVE_BINDINGS:
                coll = ACTIVE_BINDINGS[binding]
                size = self.team_decl.own if coll == ir.Collection.OWN else self.team_decl.opponents
                return r.ActiveCount(coll, size, decl.name, span=decl.span)
            t = decl.type
            lo = hi = None
            if isinstance(t, ir.IntType | ir.RealType):
                lo = None if t.lo is None else Fraction(t.lo)
                hi = None if t.hi is None else Fraction(t.hi)
            return r.StateVar(decl.name, binding, from_ir(t), decl.sensed_error, lo, hi,
                              span=decl.span)
        if isinstance(decl, ir.ZoneDecl):
            return r.ZoneValue(self.named_zone(decl.name), span=decl.span)
        if isinstance(decl, ir.PredicateDecl):
            if decl.params:
                raise ResolveError(f"predicate `{decl.name}` needs arguments")
            body = self.expr(decl.body, {}) if decl.body is not None else None
            return r.Pred(decl.name, body, decl.hold_s, span=decl.span)
        raise ResolveError(f"`{getattr(decl, 'name', decl)}` is not a value")

    # -- expressions --------------------------------------------------------------------
    def expr(self, e: ir.Expr, scope: Scope) -> r.Expr:  # noqa: C901
        sp = getattr(e, "span", None)
        if isinstance(e, ir.BoolLit):
            return r.Const(e.value, BOOL, span=sp)
        if isinstance(e, ir.NumLit):
            return r.Const(e.value, INT if e.value.denominator == 1 else REAL, span=sp)
        if isinstance(e, ir.Symbol):
            return r.Symbol(e.text, span=sp)
        if isinstance(e, ir.Name):
            return self.name(e, scope)
        if isinstance(e, ir.Attr):
            base = self.expr(e.value, scope)
            if base.ty == POINT:
                if isinstance(base, r.Const) and isinstance(base.value, tuple):
                    return _q(base.value[0] if e.attr == "x" else base.value[1])
                if isinstance(base, r.PointOf):
                    return base.x if e.attr == "x" else base.y
                return r.Attr(base, e.attr, REAL, span=sp)
            if base.ty == ROBOT and e.attr in _ROBOT_ATTRS:
                return r.Attr(base, e.attr, _ROBOT_ATTRS[e.attr], span=sp)
            raise ResolveError(f"no attribute `{e.attr}`")
        if isinstance(e, ir.Not):
            return r.Not(self.expr(e.operand, scope), span=sp)
        if isinstance(e, ir.BoolOp):
            return r.BoolOp(e.op, tuple(self.expr(o, scope) for o in e.operands), span=sp)
        if isinstance(e, ir.Compare):
            return self._compare(e, scope)
        if isinstance(e, ir.Arith):
            return self._arith(e, scope)
        if isinstance(e, ir.Neg):
            v = self.expr(e.operand, scope)
            if isinstance(v, r.Const):
                if isinstance(v.value, tuple):
                    return r.Const((-v.value[0], -v.value[1]), POINT, span=sp)
                if isinstance(v.value, Fraction):
                    return r.Const(-v.value, v.ty, span=sp)
            return r.Neg(v, v.ty, span=sp)
        if isinstance(e, ir.PointLit):
            x, y = self.expr(e.x, scope), self.expr(e.y, scope)
            if isinstance(x, r.Const) and isinstance(y, r.Const):
                assert isinstance(x.value, Fraction) and isinstance(y.value, Fraction)
                return r.Const((x.value, y.value), POINT, span=sp)
            return r.PointOf(x, y, span=sp)
        if isinstance(e, ir.InZone):
            return r.InZone(self.expr(e.point, scope), self.zone(e.zone, scope), span=sp)
        if isinstance(e, ir.Count):
            inner = dict(scope)
            inner[e.var] = r.RobotVar(e.var)
            size = self.team_decl.own if e.collection == ir.Collection.OWN else self.team_decl.opponents
            return r.Count(e.var, e.collection, self.expr(e.condition, inner), size, span=sp)
        if isinstance(e, ir.Call):
            return self._call(e, scope)
        raise ResolveError(f"cannot resolve {type(e).__name__}")

    def _compare(self, e: ir.Compare, scope: Scope) -> r.Expr:
        sp = e.span
        if _is_dist(e.left, self.prog):
            assert isinstance(e.left, ir.Call)
            a, b = (self.expr(x, scope) for x in e.left.args)
            return r.DistCompare(e.op, a, b, self.expr(e.right, scope), span=sp)
        if _is_dist(e.right, self.prog):
            assert isinstance(e.right, ir.Call)
            a, b = (self.expr(x, scope) for x in e.right.args)
            return r.DistCompare(_FLIP[e.op], a, b, self.expr(e.left, scope), span=sp)
        return r.Compare(e.op, self.expr(e.left, scope), self.expr(e.right, scope), span=sp)

    def _arith(self, e: ir.Arith, scope: Scope) -> r.Expr:
        a, b = self.expr(e.left, scope), self.expr(e.right, scope)
        sp = e.span
        ty = POINT if POINT in (a.ty, b.ty) else _num_ty(a.ty, b.ty, e.op)
        if isinstance(a, r.Const) and isinstance(b, r.Const):
            folded = _fold(e.op, a.value, b.value)
            if folded is not None:
                return r.Const(folded, ty if not isinstance(folded, Fraction)
                               else (INT if ty == INT and folded.denominator == 1 else
                                     REAL if ty != INT else INT), span=sp)
        return r.Arith(e.op, a, b, ty, span=sp)

    def _call(self, e: ir.Call, scope: Scope) -> r.Expr:
        sp = e.span
        if e.func in ("abs", "min", "max") and e.func not in self.prog.vocabulary:
            args = tuple(self.expr(a, scope) for a in e.args)
            ty = INT if all(a.ty == INT for a in args) else REAL
            if all(isinstance(a, r.Const) and isinstance(a.value, Fraction) for a in args):
                vals = [a.value for a in args if isinstance(a, r.Const) and isinstance(a.value, Fraction)]
                v = abs(vals[0]) if e.func == "abs" else min(vals) if e.func == "min" else max(vals)
                return r.Const(v, ty, span=sp)
            return r.Func(e.func, args, ty, span=sp)
        if e.func == "dist" and e.func not in self.prog.vocabulary:
            raise ResolveError("`dist` outside a comparison (E130)")
        decl = self.prog.vocabulary.get(e.func)
        if isinstance(decl, ir.PredicateDecl):
            args = tuple(self.expr(a, scope) for a in e.args)
            inner: Scope = {}
            for p, a in zip(decl.params, args, strict=False):
                inner[p.name] = a
            for p in decl.params[len(args):]:
                if p.default is None:
                    raise ResolveError(f"missing argument `{p.name}`")
                inner[p.name] = self.expr(p.default, {})
            body = self.expr(decl.body, inner) if decl.body is not None else None
            return r.Pred(decl.name, body, decl.hold_s, args, span=sp)
        if isinstance(decl, ir.DecisionDecl):
            args = tuple(self.expr(a, scope) for a in e.args)
            return r.Decision(decl.name, args, from_ir(decl.returns), span=sp)
        raise ResolveError(f"`{e.func}` cannot be called")

    # -- zones --------------------------------------------------------------------------
    def named_zone(self, name: str) -> r.Zone:
        z = self._zones.get(name)
        if z is None:
            decl = self.prog.vocabulary.get(name)
            if not isinstance(decl, ir.ZoneDecl):
                raise ResolveError(f"`{name}` is not a zone")
            z = self.shape(decl.shape, {}, name)
            self._zones[name] = z
        return z

    def zone(self, e: ir.Expr, scope: Scope) -> r.Zone:
        v = self.expr(e, scope)
        if isinstance(v, r.ZoneValue):
            return v.zone
        if isinstance(v, r.Local | r.Decision) and v.ty == ZONE:
            return r.OpaqueZone(v, span=getattr(e, "span", None))
        raise ResolveError("not a zone")

    def shape(self, s: ir.Shape, scope: Scope, name: str | None) -> r.Zone:
        sp = s.span
        if isinstance(s, ir.RectShape):
            c1, c2 = self.expr(s.corner1, scope), self.expr(s.corner2, scope)
            if isinstance(c1, r.Const) and isinstance(c2, r.Const):
                (x1, y1), (x2, y2) = c1.value, c2.value  # type: ignore[misc]
                lx, hx, ly, hy = min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2)
                corners_q = ((lx, ly), (hx, ly), (hx, hy), (lx, hy))
                return r.Polygon(tuple(r.Const(v, POINT) for v in corners_q), name, span=sp)
            xs = (_coord(c1, "x"), _coord(c2, "x"))
            ys = (_coord(c1, "y"), _coord(c2, "y"))
            lo_x, hi_x = r.Func("min", xs, REAL), r.Func("max", xs, REAL)
            lo_y, hi_y = r.Func("min", ys, REAL), r.Func("max", ys, REAL)
            corners = ((lo_x, lo_y), (hi_x, lo_y), (hi_x, hi_y), (lo_x, hi_y))
            return r.Polygon(tuple(r.PointOf(x, y) for x, y in corners), name, span=sp)
        if isinstance(s, ir.PolygonShape):
            verts = tuple(self.expr(v, scope) for v in s.vertices)
            if all(isinstance(v, r.Const) for v in verts):
                pts: list[Any] = [v.value for v in verts if isinstance(v, r.Const)]
                if _signed_area2(pts) < 0:
                    verts = tuple(reversed(verts))
            return r.Polygon(verts, name, span=sp)
        if isinstance(s, ir.RotatedRectShape):
            return self._rotrect(s, scope, name)
        return r.Disc(self.expr(s.center, scope), self.expr(s.radius, scope), name, span=sp)

    def _rotrect(self, s: ir.RotatedRectShape, scope: Scope, name: str | None) -> r.Zone:
        angle = self.expr(s.angle, scope)
        if not (isinstance(angle, r.Const) and isinstance(angle.value, Fraction)):
            raise ResolveError("a rotated rectangle's angle must be a constant (E131)")
        a = float(angle.value)
        c, sn = math.cos(a), math.sin(a)
        center = self.expr(s.center, scope)
        length, width = self.expr(s.length, scope), self.expr(s.width, scope)
        signs = ((1, 1), (-1, 1), (-1, -1), (1, -1))
        if all(isinstance(v, r.Const) for v in (center, length, width)):
            assert isinstance(center, r.Const) and isinstance(length, r.Const)
            assert isinstance(width, r.Const)
            cx, cy = center.value  # type: ignore[misc]
            hl, hw = Fraction(length.value) / 2, Fraction(width.value) / 2  # type: ignore[arg-type]
            fc, fs = Fraction(c), Fraction(sn)
            pts = []
            for sl, sw in signs:
                x = cx + sl * hl * fc - sw * hw * fs
                y = cy + sl * hl * fs + sw * hw * fc
                pts.append((_round(x, r.MICROMETRE), _round(y, r.MICROMETRE)))
            if _signed_area2(pts) < 0:
                pts.reverse()
            return r.Polygon(tuple(r.Const(p, POINT) for p in pts), name, span=s.span)
        qc, qs = _round(Fraction(c), r.ROTATION_PRECISION), _round(Fraction(sn), r.ROTATION_PRECISION)
        half = Fraction(1, 2)

        def lin(k: Fraction, term: r.Expr) -> r.Expr:
            return r.Arith(ir.ArithOp.MUL, _q(k), term, REAL)

        out = []
        for sl, sw in signs:
            dx = r.Arith(ir.ArithOp.SUB, lin(sl * half * qc, length), lin(sw * half * qs, width), REAL)
            dy = r.Arith(ir.ArithOp.ADD, lin(sl * half * qs, length), lin(sw * half * qc, width), REAL)
            out.append(r.PointOf(r.Arith(ir.ArithOp.ADD, _coord(center, "x"), dx, REAL),
                                 r.Arith(ir.ArithOp.ADD, _coord(center, "y"), dy, REAL)))
        return r.Polygon(tuple(out), name, span=s.span)

    # -- tactics --------------------------------------------------------------------------
    def bind_args(self, params: Sequence[ir.Param], args: Sequence[ir.Arg], scope: Scope,
                  when: Any, role_ctx: Mapping[str, r.Expr | r.Zone] | None = None
                  ) -> tuple[r.Argument, ...]:
        bound: dict[str, r.Argument] = {}
        positional = 0
        for a in args:
            if a.name is None:
                p = params[positional]
                positional += 1
            else:
                p = next(q for q in params if q.name == a.name)
            bound[p.name] = self._argument(p, a.value, scope, when, a.span)
        out = []
        for p in params:
            if p.name in bound:
                out.append(bound[p.name])
                continue
            ctx_value = (role_ctx or {}).get(p.name)
            want = from_ir(p.type)
            if ctx_value is not None and _fits(ctx_value, want):
                value: r.Expr = (r.ZoneValue(ctx_value) if isinstance(ctx_value, r.Polygon | r.Disc
                                                                      | r.OpaqueZone)
                                 else ctx_value)
                out.append(r.Argument(p.name, value, r.EvalTime.TACTIC_START))
            elif p.default is not None:
                out.append(self._argument(p, p.default, {}, r.EvalTime.TACTIC_START, p.span))
            else:
                raise ResolveError(f"missing argument `{p.name}`")
        return tuple(out)

    def _argument(self, p: ir.Param, value: ir.Expr, scope: Scope, when: Any,
                  span: Any) -> r.Argument:
        if when == "tactic":
            when = r.EvalTime.TICK if _has_dynamic(value) else r.EvalTime.TACTIC_START
        if from_ir(p.type) == ZONE:
            return r.Argument(p.name, r.ZoneValue(self.zone(value, scope)), when, span=span)
        return r.Argument(p.name, self.expr(value, scope), when, span=span)

    def tactic(self, t: ir.Tactic) -> r.Tactic:
        scope: Scope = {p.name: r.Local(p.name, r.LocalKind.PARAM, from_ir(p.type))
                        for p in t.params}
        states = []
        for st in t.states:
            local = dict(scope)
            bindings = []
            for b in st.bindings:
                v = self.expr(b.value, local)
                bindings.append(r.Binding(b.name, v, span=b.span))
                local[b.name] = r.Local(b.name, r.LocalKind.BINDING, v.ty)
            emits = tuple(r.Emit(em.event, self.expr(em.arg, local) if em.arg is not None else None,
                                 span=em.span) for em in st.emits)
            action = None
            if st.action is not None:
                decl = self.prog.vocabulary[st.action.skill]
                assert isinstance(decl, ir.SkillDecl)
                args = self.bind_args(decl.params, st.action.args, local, r.EvalTime.TICK)
                outcomes = _ALL_OUTCOMES if decl.outcomes is None else frozenset(decl.outcomes)
                action = r.SkillAction(decl.name, args, outcomes, span=st.action.span)
            transitions = tuple(
                r.Transition(tr.trigger, tr.target,
                             self.expr(tr.trigger.condition, local)
                             if isinstance(tr.trigger, ir.WhenCond) else None, span=tr.span)
                for tr in st.transitions)
            states.append(r.State(st.name, tuple(bindings), emits, action, transitions, st.terminal,
                                  span=st.span))
        return r.Tactic(t.name, t.params, t.initial, tuple(states), span=t.span)

    def tactic_call(self, call: ir.TacticCall, scope: Scope,
                    role_ctx: Mapping[str, r.Expr | r.Zone] | None) -> r.TacticCall:
        t = self.prog.tactics[call.tactic]
        return r.TacticCall(call.tactic, self.bind_args(t.params, call.args, scope, "tactic",
                                                        role_ctx), span=call.span)

    # -- plays ------------------------------------------------------------------------------
    def play(self, p: ir.Play) -> r.Play:
        scope: Scope = {role.name: r.RoleValue(role.index, role.name) for role in p.roles}
        for o in p.opponent_roles:
            scope[f"opp{o.index}"] = r.Local(f"opp{o.index}", r.LocalKind.OPPONENT_ROLE, ROBOT)
        roles = []
        for role in p.roles:
            target_e = self.prog.target_of(role)
            zone_e = self.prog.zone_of(role)
            target = self.expr(target_e, scope) if target_e is not None else None
            zone = self.zone(zone_e, scope) if zone_e is not None else None
            ctx: dict[str, r.Expr | r.Zone] = {}
            if target is not None:
                ctx["target"] = target
            if zone is not None:
                ctx["zone"] = zone
            calls = tuple(self.tactic_call(c, scope, ctx) for c in self.prog.tactics_of(role))
            roles.append(r.Role(role.index, role.name, role.role_type, calls, target, zone,
                                role.pinned_robot, span=role.span))
        return r.Play(
            p.name, self.expr(p.precondition, scope), self.expr(p.invariant, scope),
            p.min_robots, p.max_robots, tuple(roles), p.timeout_s, p.weight,
            tuple((d.outcome, self.expr(d.condition, scope)) for d in p.done),
            p.opponent_roles, p.fixed_roles, span=p.span)


_FLIP = {ir.CmpOp.LT: ir.CmpOp.GT, ir.CmpOp.GT: ir.CmpOp.LT, ir.CmpOp.LE: ir.CmpOp.GE,
         ir.CmpOp.GE: ir.CmpOp.LE, ir.CmpOp.EQ: ir.CmpOp.EQ, ir.CmpOp.NE: ir.CmpOp.NE}


DYNAMIC = "dynamic"
"""The cmd02 decision that marks a coordinate recomputed every tick (``{... d}``)."""


def _has_dynamic(e: Any) -> bool:
    if isinstance(e, ir.Call):
        return e.func == DYNAMIC or any(_has_dynamic(a) for a in e.args)
    if isinstance(e, ir.Arith | ir.Compare):
        return _has_dynamic(e.left) or _has_dynamic(e.right)
    if isinstance(e, ir.Neg | ir.Not):
        return _has_dynamic(e.operand)
    if isinstance(e, ir.PointLit):
        return _has_dynamic(e.x) or _has_dynamic(e.y)
    if isinstance(e, ir.Attr):
        return _has_dynamic(e.value)
    if isinstance(e, ir.BoolOp):
        return any(_has_dynamic(o) for o in e.operands)
    return False


def _is_dist(e: ir.Expr, prog: Program) -> bool:
    return (isinstance(e, ir.Call) and e.func == "dist" and e.func not in prog.vocabulary
            and len(e.args) == 2)


def _fits(v: r.Expr | r.Zone, want: Ty) -> bool:
    if isinstance(v, r.Polygon | r.Disc | r.OpaqueZone):
        return want == ZONE
    return v.ty == want or (want == REAL and v.ty == INT)


def _coord(p: r.Expr, axis: str) -> r.Expr:
    if isinstance(p, r.Const) and isinstance(p.value, tuple):
        return _q(p.value[0] if axis == "x" else p.value[1])
    if isinstance(p, r.PointOf):
        return p.x if axis == "x" else p.y
    return r.Attr(p, axis, REAL)


def _round(v: Fraction, grid: Fraction) -> Fraction:
    return round(v / grid) * grid


def _signed_area2(pts: Sequence[tuple[Fraction, Fraction]]) -> Fraction:
    n = len(pts)
    return sum((pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1]
                for i in range(n)), Fraction(0))


def _fold(op: ir.ArithOp, a: r.ConstValue, b: r.ConstValue) -> r.ConstValue | None:
    if isinstance(a, bool) or isinstance(b, bool):
        return None
    if isinstance(a, tuple) and isinstance(b, tuple):
        if op == ir.ArithOp.ADD:
            return (a[0] + b[0], a[1] + b[1])
        if op == ir.ArithOp.SUB:
            return (a[0] - b[0], a[1] - b[1])
        return None
    if isinstance(a, tuple) and isinstance(b, Fraction):
        if op == ir.ArithOp.MUL:
            return (a[0] * b, a[1] * b)
        if op == ir.ArithOp.DIV and b != 0:
            return (a[0] / b, a[1] / b)
        return None
    if isinstance(a, Fraction) and isinstance(b, tuple):
        return (a * b[0], a * b[1]) if op == ir.ArithOp.MUL else None
    assert isinstance(a, Fraction) and isinstance(b, Fraction)
    if op == ir.ArithOp.ADD:
        return a + b
    if op == ir.ArithOp.SUB:
        return a - b
    if op == ir.ArithOp.MUL:
        return a * b
    return a / b if b != 0 else None


def _team(res: _Resolver) -> r.Team:
    d = res.team_decl
    outside = []
    for o in d.outside:
        t = res.prog.tactics[o.tactic]
        outside.append(r.OutsideRobot(o.robot, r.TacticCall(
            o.tactic, res.bind_args(t.params, (), {}, "tactic"), span=o.span)))
    return r.Team(d.own, d.opponents, d.opponent_error, tuple(outside))


def resolve(prog: Program, root: ir.Module | None = None) -> Resolved:
    """Resolve a type-checked program. ``root`` is the module given on the command
    line: when it declares plays but no playbook, it implies one (priority in file
    order, the vocabulary's default play), named after the file."""
    res = _Resolver(prog)
    state: dict[str, r.StateVar | r.ActiveCount] = {}
    preds: dict[str, r.Pred] = {}
    zones: dict[str, r.Zone] = {}
    skills: dict[str, frozenset[ir.SkillOutcome]] = {}
    for name, decl in prog.vocabulary.items():
        if isinstance(decl, ir.StateVarDecl):
            v = res.name(ir.Name(name), {})
            assert isinstance(v, r.StateVar | r.ActiveCount)
            state[name] = v
        elif isinstance(decl, ir.PredicateDecl) and not decl.params:
            p = res.name(ir.Name(name), {})
            assert isinstance(p, r.Pred)
            preds[name] = p
        elif isinstance(decl, ir.ZoneDecl):
            zones[name] = res.named_zone(name)
        elif isinstance(decl, ir.SkillDecl):
            skills[name] = _ALL_OUTCOMES if decl.outcomes is None else frozenset(decl.outcomes)
    if prog.game_states is not None:
        g = res.name(ir.Name(GAME_STATE_VAR), {})
        assert isinstance(g, r.StateVar)
        state[GAME_STATE_VAR] = g
    enums: dict[str, tuple[str, ...]] = {}
    for name, decl in prog.vocabulary.items():
        members = prog.enum(name)
        if members is not None and isinstance(decl, ir.EnumDecl | ir.GameStatesDecl):
            enums[name] = members
    constraints = tuple(r.Constraint(c.name, res.expr(c.expr, {}), span=c.span)
                        for c in prog.constraints.values())
    tactics = {name: res.tactic(t) for name, t in prog.tactics.items()}
    plays = {name: res.play(p) for name, p in prog.plays.items()}
    default = None
    setting = prog.settings.get(DEFAULT_PLAY_SETTING)
    if setting is not None and isinstance(setting.value, ir.Name):
        default = setting.value.id
    playbooks: dict[str, r.Playbook] = {}
    for name, pb in prog.playbooks.items():
        playbooks[name] = r.Playbook(
            name, tuple((p.name, w) for p, w in prog.plays_of(pb)), pb.selection,
            pb.default_play if pb.default_play is not None else default,
            res.expr(pb.coverage, {}) if pb.coverage is not None else None, span=pb.span)
    if root is not None and not root.of_type(ir.Playbook) and root.of_type(ir.Play):
        own = root.of_type(ir.Play)
        name = _implied_name(root.path)
        selection = ir.SelectionMode.PRIORITY
        playbooks.setdefault(name, r.Playbook(
            name, tuple((p.name, p.weight) for p in own), selection, default, None, implied=True))
    return Resolved(_team(res), state, enums, preds, zones, constraints, tactics, plays,
                    playbooks, default, skills)


def resolve_expr(prog: Program, e: ir.Expr) -> r.Expr:
    """Resolve one expression of the vocabulary's global scope (a condition typed
    against ``prog``; for tools and tests that build conditions of their own)."""
    return _Resolver(prog).expr(e, {})


def _implied_name(path: str) -> str:
    stem = path.replace("\\", "/").rsplit("/", 1)[-1]
    stem = stem.split(".", 1)[0] or "playbook"
    return stem
