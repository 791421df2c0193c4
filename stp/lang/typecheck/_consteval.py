"""Exact evaluation of constant expressions, for the checker passes.

An expression is *constant* when it is made of literals, constants (``const``),
points declared from constants, ``-``, ``+ - * /``, point literals, ``.x``/``.y``
of constant points and ``abs``/``min``/``max`` of constants. Its value is an exact
:class:`~fractions.Fraction` (or a pair of them for a point). Anything else
(state, parameters, predicates) is not constant, and neither is a division by
zero nor a value too large to compute (those are reported by other passes).

>>> from fractions import Fraction as F
>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> prog, _ = link([ir.Module((ir.ConstDecl("R", ir.NumLit(F(2))),
...                            ir.StateVarDecl("b", ir.PointType())))])
>>> ce = ConstEval(prog)
>>> ce.value(ir.Arith(ir.ArithOp.DIV, ir.Name("R"), ir.NumLit(F(3))))
Fraction(2, 3)
>>> ce.value(ir.Attr(ir.Name("b"), "x")) is None
True
"""

from __future__ import annotations

from collections.abc import Collection
from fractions import Fraction

from stp.lang import ir
from stp.lang.ir.program import Program

__all__ = ["ConstEval", "Value", "MAX_EVAL_BITS"]

Value = Fraction | tuple[Fraction, Fraction]
"""A constant number, or a constant point ``(x, y)``."""

MAX_EVAL_BITS = 4096
"""Intermediate values needing more bits are treated as not constant (no blow-up
through chains of constants such as ``B = A * A``, ``C = B * B``...)."""

_MAX_DEPTH = 400


class _NotConst(Exception):
    pass


def _fit(v: Fraction) -> Fraction:
    if max(v.numerator.bit_length(), v.denominator.bit_length()) > MAX_EVAL_BITS:
        raise _NotConst
    return v


class ConstEval:
    """Evaluates constant expressions of a linked :class:`Program` (memoised per name)."""

    def __init__(self, prog: Program) -> None:
        self.prog = prog
        self._names: dict[str, Value | None] = {}
        self._busy: set[str] = set()

    def value(self, e: ir.Expr, local: Collection[str] = ()) -> Value | None:
        """The exact value of ``e``, or ``None`` if it is not constant. Names in
        ``local`` (parameters, bindings) are never constant."""
        try:
            return self._eval(e, local, 0)
        except (_NotConst, RecursionError):
            return None

    def number(self, e: ir.Expr, local: Collection[str] = ()) -> Fraction | None:
        """The value of ``e`` if it is a constant number."""
        v = self.value(e, local)
        return v if isinstance(v, Fraction) else None

    def point(self, e: ir.Expr, local: Collection[str] = ()) -> tuple[Fraction, Fraction] | None:
        """The value of ``e`` if it is a constant point."""
        v = self.value(e, local)
        return v if isinstance(v, tuple) else None

    def is_constant(self, e: ir.Expr, local: Collection[str] = ()) -> bool:
        """Whether ``e`` is a constant expression."""
        return self.value(e, local) is not None

    def _name(self, name: str) -> Value:
        if name in self._names:
            v = self._names[name]
            if v is None:
                raise _NotConst
            return v
        decl = self.prog.vocabulary.get(name)
        if not isinstance(decl, ir.ConstDecl | ir.PointDecl) or name in self._busy:
            raise _NotConst
        self._busy.add(name)
        try:
            v = self._eval(decl.value, (), 0)
        except _NotConst:
            self._names[name] = None
            raise
        finally:
            self._busy.discard(name)
        self._names[name] = v
        return v

    def _eval(self, e: ir.Expr, local: Collection[str], depth: int) -> Value:  # noqa: C901
        if depth > _MAX_DEPTH:
            raise _NotConst
        d = depth + 1
        if isinstance(e, ir.NumLit):
            return _fit(e.value)
        if isinstance(e, ir.Name):
            if e.id in local:
                raise _NotConst
            return self._name(e.id)
        if isinstance(e, ir.Neg):
            v = self._eval(e.operand, local, d)
            return (-v[0], -v[1]) if isinstance(v, tuple) else -v
        if isinstance(e, ir.PointLit):
            return (self._num(e.x, local, d), self._num(e.y, local, d))
        if isinstance(e, ir.Attr) and e.attr in ("x", "y"):
            p = self._eval(e.value, local, d)
            if not isinstance(p, tuple):
                raise _NotConst
            return p[0] if e.attr == "x" else p[1]
        if isinstance(e, ir.Arith):
            return self._arith(e, local, d)
        if (isinstance(e, ir.Call) and e.func in ("abs", "min", "max") and e.args
                and e.func not in self.prog.vocabulary):
            vals = [self._num(a, local, d) for a in e.args]
            if e.func == "abs":
                if len(vals) != 1:
                    raise _NotConst
                return abs(vals[0])
            return min(vals) if e.func == "min" else max(vals)
        raise _NotConst

    def _num(self, e: ir.Expr, local: Collection[str], depth: int) -> Fraction:
        v = self._eval(e, local, depth)
        if isinstance(v, tuple):
            raise _NotConst
        return v

    def _arith(self, e: ir.Arith, local: Collection[str], depth: int) -> Value:
        a = self._eval(e.left, local, depth)
        b = self._eval(e.right, local, depth)
        op = e.op
        if op in (ir.ArithOp.ADD, ir.ArithOp.SUB):
            sign = 1 if op == ir.ArithOp.ADD else -1
            if isinstance(a, tuple) and isinstance(b, tuple):
                return (_fit(a[0] + sign * b[0]), _fit(a[1] + sign * b[1]))
            if isinstance(a, Fraction) and isinstance(b, Fraction):
                return _fit(a + sign * b)
            raise _NotConst
        if op == ir.ArithOp.MUL:
            if isinstance(a, tuple) and isinstance(b, Fraction):
                return (_fit(a[0] * b), _fit(a[1] * b))
            if isinstance(a, Fraction) and isinstance(b, tuple):
                return (_fit(a * b[0]), _fit(a * b[1]))
            if isinstance(a, Fraction) and isinstance(b, Fraction):
                return _fit(a * b)
            raise _NotConst
        if not isinstance(b, Fraction) or b == 0:
            raise _NotConst
        if isinstance(a, tuple):
            return (_fit(a[0] / b), _fit(a[1] / b))
        return _fit(a / b)
