"""Expression typing and argument checking for :mod:`stp.lang.typecheck.check`."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import GAME_STATE_ENUM, GAME_STATE_VAR, Program
from stp.lang.typecheck._types import (
    ANY,
    BOOL,
    INT,
    POINT,
    REAL,
    ROBOT,
    SYMBOL,
    ZONE,
    Ty,
    compatible,
    describe,
    from_ir,
    is_numeric,
    show,
    suggest,
)

__all__ = ["ExprChecker", "Scope", "BUILTIN_FUNCTIONS", "ROBOT_ATTRS", "POINT_ATTRS",
           "BARE_INT_SETTING", "non_negative"]

Scope = dict[str, Ty]

BARE_INT_SETTING = "bare_int_in_condition"
"""``setting bare_int_in_condition = n`` reads a bare integer conjunct ``k`` as ``n >= k``."""

BUILTIN_FUNCTIONS = ("dist", "abs", "min", "max")
"""Functions every vocabulary has: ``dist(p, q)``, ``abs(x)``, ``min(x, y, ...)``, ``max(...)``."""

POINT_ATTRS: dict[str, Ty] = {"x": REAL, "y": REAL}
ROBOT_ATTRS: dict[str, Ty] = {
    "pos": POINT, "vel": POINT, "heading": REAL, "active": BOOL, "has_ball": BOOL, "id": INT,
}


class ExprChecker:
    """Types expressions against a :class:`Program`, appending diagnostics to ``diags``."""

    def __init__(self, prog: Program, diags: list[Diagnostic]) -> None:
        self.prog = prog
        self.diags = diags
        self.members = prog.enum_members()
        self._const_types: dict[str, Ty] = {}
        self._const_busy: set[str] = set()
        setting = prog.settings.get(BARE_INT_SETTING)
        self.bare_int_target: str | None = None
        if setting is not None and isinstance(setting.value, ir.Name):
            self.bare_int_target = setting.value.id

    # -- reporting -----------------------------------------------------------------
    def error(self, code: str, span: Span | None, message: str, *notes: str,
              related: tuple[Related, ...] = ()) -> None:
        """Append an error."""
        self.diags.append(Diagnostic(code, Severity.ERROR, span, message, check="types",
                                     notes=tuple(notes), related=related))

    def warn(self, code: str, span: Span | None, message: str, *notes: str) -> None:
        """Append a warning."""
        self.diags.append(Diagnostic(code, Severity.WARNING, span, message, check="types",
                                     notes=tuple(notes)))

    def note(self, code: str, span: Span | None, message: str, *notes: str) -> None:
        """Append a note (information only)."""
        self.diags.append(Diagnostic(code, Severity.NOTE, span, message, check="types",
                                     notes=tuple(notes)))

    def unknown(self, what: str, name: str, span: Span | None, candidates: Sequence[str]) -> None:
        """``E101 unknown <what> `name```, with the nearest candidate as help."""
        from stp.lang._vocab_hints import import_hint

        near = suggest(name, candidates)
        notes: tuple[str, ...] = (f"help: did you mean `{near}`?",) if near else ()
        hint = import_hint(what, name)
        if hint is not None:  # a shipped vocabulary defines it: the import is missing
            notes = (hint,)
        self.error("E101", span, f"unknown {what} `{name}`", *notes)

    # -- names -----------------------------------------------------------------------
    def value_names(self, scope: Scope, expected: Ty | None = None) -> list[str]:
        """Every name an expression may use here; with ``expected``, only those
        of a compatible type (so a condition is not offered an enum member)."""
        def fits(t: Ty | None) -> bool:
            return expected is None or t is None or compatible(t, expected)

        names = [n for n, t in scope.items() if fits(t)]
        names += [m for m, enums in self.members.items()
                  if expected is None or (expected.kind == "enum" and expected.enum in enums)]
        for n, d in self.prog.vocabulary.items():
            if isinstance(d, ir.SkillDecl | ir.GameStatesDecl | ir.EnumDecl):
                continue
            if isinstance(d, ir.PredicateDecl | ir.DecisionDecl) and (
                    expected is not None and (d.params or isinstance(d, ir.DecisionDecl))):
                continue  # must be called: not a name here
            if fits(self._decl_type(d)):
                names.append(n)
        if self.prog.game_states is not None and fits(Ty("enum", GAME_STATE_ENUM)):
            names.append(GAME_STATE_VAR)
        return names

    def _decl_type(self, d: object) -> Ty | None:
        """The type of a named value, when it is known without checking anything."""
        if isinstance(d, ir.StateVarDecl):
            return from_ir(d.type)
        if isinstance(d, ir.PredicateDecl):
            return BOOL
        if isinstance(d, ir.PointDecl):
            return POINT
        if isinstance(d, ir.ZoneDecl):
            return ZONE
        if isinstance(d, ir.ConstDecl):
            return self._const_types.get(d.name)
        return None

    def const_type(self, decl: ir.ConstDecl, span: Span | None) -> Ty:
        """The type of a constant's value (cycles are reported once, as ``E122``)."""
        if decl.name in self._const_types:
            return self._const_types[decl.name]
        if decl.name in self._const_busy:
            self.error("E122", span or decl.span, f"constant `{decl.name}` is defined in terms of itself")
            return ANY
        self._const_busy.add(decl.name)
        t = self.infer(decl.value, {}, None, decl.span)
        self._const_busy.discard(decl.name)
        self._const_types[decl.name] = t
        return t

    def name_type(self, e: ir.Name, scope: Scope, expected: Ty | None, ctx: Span | None) -> Ty:
        """The type of a bare name."""
        span = e.span or ctx
        if e.id in scope:
            return scope[e.id]
        decl = self.prog.vocabulary.get(e.id)
        if decl is not None:
            if isinstance(decl, ir.ConstDecl):
                return self.const_type(decl, span)
            if isinstance(decl, ir.StateVarDecl):
                return from_ir(decl.type)
            if isinstance(decl, ir.PointDecl):
                return POINT
            if isinstance(decl, ir.ZoneDecl):
                return ZONE
            if isinstance(decl, ir.PredicateDecl):
                if decl.params:
                    self.error("E117", span, f"predicate `{e.id}` takes {len(decl.params)} "
                               f"argument{'s' if len(decl.params) != 1 else ''}",
                               f"help: call it as `{e.id}(...)`")
                    return ANY
                return BOOL
            if isinstance(decl, ir.DecisionDecl):
                self.error("E117", span, f"decision function `{e.id}` must be called",
                           f"help: write `{e.id}(...)`")
                return ANY
            kind = "a skill" if isinstance(decl, ir.SkillDecl) else "a type"
            self.error("E117", span, f"`{e.id}` is {kind}, not a value")
            return ANY
        if e.id == GAME_STATE_VAR and self.prog.game_states is not None:
            return Ty("enum", GAME_STATE_ENUM)
        enums = self.members.get(e.id)
        if enums:
            if expected is not None and expected.kind == "enum" and expected.enum in enums:
                return expected
            return Ty("enum", enums[0])
        self.unknown("name", e.id, span, self.value_names(scope, expected))
        return ANY

    # -- expressions -----------------------------------------------------------------
    def infer(self, e: ir.Expr, scope: Scope, expected: Ty | None, ctx: Span | None) -> Ty:
        """The type of ``e``; reports what is wrong inside it."""
        span = getattr(e, "span", None) or ctx
        if isinstance(e, ir.BoolLit):
            return BOOL
        if isinstance(e, ir.NumLit):
            return INT if e.value.denominator == 1 else REAL
        if isinstance(e, ir.Symbol):
            return SYMBOL
        if isinstance(e, ir.Name):
            return self.name_type(e, scope, expected, ctx)
        if isinstance(e, ir.Attr):
            return self._attr(e, scope, span)
        if isinstance(e, ir.Call):
            return self.call(e, scope, span)
        if isinstance(e, ir.Not):
            self.expect_bool(e.operand, scope, span)
            return BOOL
        if isinstance(e, ir.BoolOp):
            for operand in e.operands:
                if isinstance(operand, ir.NumLit):
                    self.bare_int(operand, span)
                else:
                    self.expect_bool(operand, scope, span)
            return BOOL
        if isinstance(e, ir.Compare):
            return self._compare(e, scope, span)
        if isinstance(e, ir.Arith):
            return self._arith(e, scope, span)
        if isinstance(e, ir.Neg):
            t = self.infer(e.operand, scope, None, span)
            if not (is_numeric(t) or t == POINT):
                self.mismatch("a number or a point", e.operand, t, span)
                return ANY
            return t
        if isinstance(e, ir.PointLit):
            self.expect(e.x, REAL, scope, span, "a number")
            self.expect(e.y, REAL, scope, span, "a number")
            return POINT
        if isinstance(e, ir.InZone):
            self.expect(e.point, POINT, scope, span)
            self.expect(e.zone, ZONE, scope, span)
            return BOOL
        inner = dict(scope)
        inner[e.var] = ROBOT
        self.expect_bool(e.condition, inner, span)
        return INT

    def mismatch(self, want: str, e: ir.Expr, got: Ty, ctx: Span | None) -> None:
        """``E102 expected a zone, got `BALL_POS` (a point)``."""
        self.error("E102", getattr(e, "span", None) or ctx,
                   f"expected {want}, got `{show(e)}` ({describe(got)})")

    def expect(self, e: ir.Expr, want: Ty, scope: Scope, ctx: Span | None,
               want_text: str | None = None) -> Ty:
        """Check that ``e`` has type ``want`` (int promotes to real)."""
        if want == BOOL:
            return self.expect_bool(e, scope, ctx)
        got = self.infer(e, scope, want, ctx)
        if not compatible(got, want):
            self.mismatch(want_text or describe(want), e, got, ctx)
        return got

    def expect_bool(self, e: ir.Expr, scope: Scope, ctx: Span | None) -> Ty:
        """Check a condition; an int there is ``E115`` (with the explicit form as help)."""
        got = self.infer(e, scope, BOOL, ctx)
        if got.kind == "int":
            self.error("E115", getattr(e, "span", None) or ctx,
                       f"an int where a bool is expected: `{show(e)}`",
                       "help: compare it, for example `n_own_active >= "
                       f"{show(e)}`")
        elif not compatible(got, BOOL):
            self.mismatch("a bool", e, got, ctx)
        return BOOL

    def bare_int(self, lit: ir.NumLit, ctx: Span | None) -> None:
        """A numeric literal as a conjunct (Table 2's ``&& 4``)."""
        span = lit.span or ctx
        k = show(lit)
        if self.bare_int_target is not None and lit.value.denominator == 1:
            # a note, not a warning: the vocabulary documents this reading (the
            # paper's Table 2 then compiles verbatim without a warning)
            self.note("W102", span,
                      f"bare number `{k}` in a condition is read as `{self.bare_int_target} >= {k}`",
                      f"help: write `{self.bare_int_target} >= {k}` to say so explicitly",
                      f"note: the vocabulary's `setting {BARE_INT_SETTING} = "
                      f"{self.bare_int_target}` gives this reading")
        else:
            self.error("E115", span, f"an int where a bool is expected: `{k}`",
                       f"help: write a comparison such as `n_own_active >= {k}`, or declare "
                       f"`setting {BARE_INT_SETTING} = <state variable>` in the vocabulary")

    def _attr(self, e: ir.Attr, scope: Scope, span: Span | None) -> Ty:
        base = self.infer(e.value, scope, None, span)
        if base.kind == "any":
            return ANY
        table = POINT_ATTRS if base == POINT else ROBOT_ATTRS if base == ROBOT else None
        if table is None:
            self.error("E102", span, f"`{show(e.value)}` ({describe(base)}) has no attribute `{e.attr}`")
            return ANY
        if e.attr not in table:
            self.unknown(f"attribute of {describe(base)}", e.attr, span, list(table))
            return ANY
        return table[e.attr]

    def _compare(self, e: ir.Compare, scope: Scope, span: Span | None) -> Ty:
        lt = self.infer(e.left, scope, None, span)
        rt = self.infer(e.right, scope, lt if lt.kind == "enum" else None, span)
        if lt.kind == "any" or rt.kind == "any":
            return BOOL
        if e.op in (ir.CmpOp.EQ, ir.CmpOp.NE):
            if (is_numeric(lt) and is_numeric(rt)) or lt == rt:
                if lt.kind in ("point", "zone"):
                    self.error("E102", span, f"`{e.op.value}` does not compare {describe(lt)}s",
                               "help: compare the coordinates, or use `dist(p, q) < eps`")
                return BOOL
            self.mismatch(describe(lt), e.right, rt, span)
            return BOOL
        for side, t in ((e.left, lt), (e.right, rt)):
            if not is_numeric(t):
                self.mismatch("a number", side, t, span)
        return BOOL

    def _arith(self, e: ir.Arith, scope: Scope, span: Span | None) -> Ty:
        lt = self.infer(e.left, scope, None, span)
        rt = self.infer(e.right, scope, None, span)
        if lt.kind == "any" or rt.kind == "any":
            return ANY
        if is_numeric(lt) and is_numeric(rt):
            return INT if lt == INT and rt == INT and e.op != ir.ArithOp.DIV else REAL
        if e.op in (ir.ArithOp.ADD, ir.ArithOp.SUB) and lt == POINT and rt == POINT:
            return POINT
        if e.op == ir.ArithOp.MUL and {lt.kind, rt.kind} <= {"point", "int", "real"} and POINT in (lt, rt):
            if lt == POINT and rt == POINT:
                self.mismatch("a number", e.right, rt, span)
                return ANY
            return POINT
        if e.op == ir.ArithOp.DIV and lt == POINT and is_numeric(rt):
            return POINT
        bad, t = (e.left, lt) if not is_numeric(lt) else (e.right, rt)
        self.mismatch("a number", bad, t, span)
        return ANY

    # -- calls -----------------------------------------------------------------------
    def call(self, e: ir.Call, scope: Scope, span: Span | None) -> Ty:
        """A predicate, decision function or built-in call."""
        if e.func in BUILTIN_FUNCTIONS and e.func not in self.prog.vocabulary:
            return self._builtin(e, scope, span)
        decl = self.prog.vocabulary.get(e.func)
        if isinstance(decl, ir.PredicateDecl | ir.DecisionDecl):
            kind = "predicate" if isinstance(decl, ir.PredicateDecl) else "decision function"
            self.check_args(kind, e.func, decl.params, [ir.Arg(None, a, span=getattr(a, "span", None))
                                                      for a in e.args], scope, span)
            return BOOL if isinstance(decl, ir.PredicateDecl) else from_ir(decl.returns)
        if decl is not None:
            self.error("E117", span, f"`{e.func}` is not a function: it cannot be called",
                       "help: only predicates with parameters, decision functions and "
                       f"{', '.join(BUILTIN_FUNCTIONS)} can be called in an expression")
            return ANY
        cands = [n for n, d in self.prog.vocabulary.items()
                 if isinstance(d, ir.PredicateDecl | ir.DecisionDecl)] + list(BUILTIN_FUNCTIONS)
        self.unknown("function", e.func, span, cands)
        for a in e.args:
            self.infer(a, scope, None, span)
        return ANY

    def _builtin(self, e: ir.Call, scope: Scope, span: Span | None) -> Ty:
        types = [self.infer(a, scope, None, span) for a in e.args]
        want = {"dist": 2, "abs": 1}.get(e.func)
        if want is not None and len(e.args) != want:
            self.error("E103", span, f"`{e.func}` takes {want} argument{'s' if want > 1 else ''}, "
                       f"got {len(e.args)}")
            return ANY
        if e.func == "dist":
            for a, t in zip(e.args, types, strict=True):
                if not compatible(t, POINT):
                    self.mismatch("a point", a, t, span)
            return REAL
        if e.func in ("min", "max") and len(e.args) < 2:
            self.error("E103", span, f"`{e.func}` takes at least 2 arguments, got {len(e.args)}")
            return ANY
        for a, t in zip(e.args, types, strict=True):
            if not is_numeric(t):
                self.mismatch("a number", a, t, span)
                return ANY
        return INT if all(t == INT for t in types) else REAL

    def check_args(self, kind: str, name: str, params: Sequence[ir.Param],
                   args: Sequence[ir.Arg], scope: Scope, ctx: Span | None) -> None:
        """Arity, parameter names and types of a call of a skill, tactic, predicate or decision."""
        bound: dict[str, ir.Arg] = {}
        by_name = {p.name: p for p in params}
        positional = 0
        for arg in args:
            span = arg.span or getattr(arg.value, "span", None) or ctx
            if arg.name is None:
                if positional >= len(params):
                    self.error("E103", span, f"{kind} `{name}` takes {len(params)} argument"
                               f"{'s' if len(params) != 1 else ''}, got {len(args)}",
                               f"help: its parameters are ({_sig(params)})")
                    self.infer(arg.value, scope, None, span)
                    continue
                param = params[positional]
                positional += 1
            else:
                if arg.name not in by_name:
                    self.unknown(f"parameter of {kind} `{name}`", arg.name, span, list(by_name))
                    self.infer(arg.value, scope, None, span)
                    continue
                param = by_name[arg.name]
            if param.name in bound:
                self.error("E104", span, f"parameter `{param.name}` of {kind} `{name}` is given twice")
                continue
            bound[param.name] = arg
            self.check_param_value(kind, name, param, arg.value, scope, span)
        missing = [p.name for p in params if p.name not in bound and p.default is None]
        if missing:
            self.error("E103", ctx, f"{kind} `{name}` is missing argument"
                       f"{'s' if len(missing) > 1 else ''} {', '.join(f'`{m}`' for m in missing)}",
                       f"help: its parameters are ({_sig(params)})")

    def check_param_value(self, kind: str, name: str, param: ir.Param, value: ir.Expr,
                          scope: Scope, ctx: Span | None) -> None:
        """One argument against its parameter; bare words only for ``symbol`` parameters."""
        want = from_ir(param.type)
        if want == SYMBOL:
            if not isinstance(value, ir.Symbol):
                got = self.infer(value, scope, None, ctx)
                self.error("E105", getattr(value, "span", None) or ctx,
                           f"parameter `{param.name}` of {kind} `{name}` takes a bare word, "
                           f"got `{show(value)}` ({describe(got)})")
            return
        if isinstance(value, ir.Symbol):
            self.error("E105", value.span or ctx,
                       f"bare word `{value.text}` given for parameter `{param.name}` of {kind} "
                       f"`{name}`, which takes {describe(want)}",
                       "help: bare words are only accepted by parameters of kind `symbol`")
            return
        self.expect(value, want, scope, ctx)


def _sig(params: Sequence[ir.Param]) -> str:
    def one(p: ir.Param) -> str:
        t = from_ir(p.type)
        kind = "symbol" if t == SYMBOL else t.enum if t.kind == "enum" else t.kind
        return f"{p.name}: {kind}" + (" = ..." if p.default is not None else "")
    return ", ".join(one(p) for p in params)


def non_negative(ec: ExprChecker, value: Fraction | int | None, what: str, span: Span | None) -> None:
    """``E116`` when ``value`` is negative."""
    if value is not None and value < 0:
        ec.error("E116", span, f"{what} must not be negative, got {value}")

