"""Resolved expressions as short text for messages (``ourBall && n_own_active >= 4``)."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r

__all__ = ["show", "num"]

_OPS = {ir.CmpOp.LT: "<", ir.CmpOp.LE: "<=", ir.CmpOp.GT: ">", ir.CmpOp.GE: ">=",
        ir.CmpOp.EQ: "==", ir.CmpOp.NE: "!="}
_AR = {ir.ArithOp.ADD: "+", ir.ArithOp.SUB: "-", ir.ArithOp.MUL: "*", ir.ArithOp.DIV: "/"}


def num(v: Fraction | float) -> str:
    """A number without trailing zeros."""
    f = float(v)
    s = f"{f:.3f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def show(e: Any, depth: int = 0) -> str:  # noqa: C901
    """``e`` as source-like text; predicates by name."""
    if depth > 6:
        return "..."
    d = depth + 1
    if isinstance(e, r.Const):
        if e.name:
            return e.name
        v = e.value
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, tuple):
            return f"{{{num(v[0])}, {num(v[1])}}}"
        return num(v)
    if isinstance(e, r.EnumValue):
        return e.member
    if isinstance(e, r.StateVar | r.ActiveCount):
        return e.name
    if isinstance(e, r.Pred):
        if e.args:
            return f"{e.name}({', '.join(show(a, d) for a in e.args)})"
        return e.name
    if isinstance(e, r.Local | r.RoleValue | r.RobotVar):
        return e.name
    if isinstance(e, r.Attr):
        return f"{show(e.value, d)}.{e.attr}"
    if isinstance(e, r.Not):
        return f"!{_paren(e.operand, d)}"
    if isinstance(e, r.BoolOp):
        op = " && " if e.op == ir.BoolOperator.AND else " || "
        return op.join(_paren(o, d) for o in e.operands)
    if isinstance(e, r.Compare):
        return f"{show(e.left, d)} {_OPS[e.op]} {show(e.right, d)}"
    if isinstance(e, r.DistCompare):
        return f"dist({show(e.a, d)}, {show(e.b, d)}) {_OPS[e.op]} {show(e.bound, d)}"
    if isinstance(e, r.Arith):
        return f"{_paren(e.left, d)} {_AR[e.op]} {_paren(e.right, d)}"
    if isinstance(e, r.Neg):
        return f"-{_paren(e.operand, d)}"
    if isinstance(e, r.PointOf):
        return f"{{{show(e.x, d)}, {show(e.y, d)}}}"
    if isinstance(e, r.Func | r.Decision):
        name = e.func if isinstance(e, r.Func) else e.name
        return f"{name}({', '.join(show(a, d) for a in e.args)})"
    if isinstance(e, r.InZone):
        z = e.zone
        zn = z.name if getattr(z, "name", None) else type(z).__name__.lower()
        return f"{show(e.point, d)} in {zn}"
    if isinstance(e, r.Count):
        return f"count({e.var} in {e.collection.value}: {show(e.condition, d)})"
    if isinstance(e, r.Symbol):
        return e.text
    return type(e).__name__


def _paren(e: Any, depth: int) -> str:
    s = show(e, depth)
    return f"({s})" if isinstance(e, r.BoolOp | r.Arith) else s
