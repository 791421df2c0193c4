"""Checker-side types and the short expression text used in messages."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction

from stp.lang import ir

__all__ = ["Ty", "BOOL", "INT", "REAL", "POINT", "ZONE", "ROLE", "ROBOT", "SYMBOL", "ANY",
           "from_ir", "describe", "compatible", "is_numeric", "show", "suggest"]


@dataclass(frozen=True, slots=True)
class Ty:
    """A checker type: ``kind`` is bool, int, real, enum, point, zone, role, robot,
    symbol or any (``any`` stands for an expression already reported as wrong)."""

    kind: str
    enum: str | None = None


BOOL = Ty("bool")
INT = Ty("int")
REAL = Ty("real")
POINT = Ty("point")
ZONE = Ty("zone")
ROLE = Ty("role")
ROBOT = Ty("robot")
SYMBOL = Ty("symbol")
ANY = Ty("any")


def from_ir(t: ir.Type | None) -> Ty:
    """The checker type of an IR type (``None`` is the parameter kind ``symbol``)."""
    if t is None:
        return SYMBOL
    if isinstance(t, ir.BoolType):
        return BOOL
    if isinstance(t, ir.IntType):
        return INT
    if isinstance(t, ir.RealType):
        return REAL
    if isinstance(t, ir.EnumType):
        return Ty("enum", t.name)
    if isinstance(t, ir.PointType):
        return POINT
    if isinstance(t, ir.ZoneType):
        return ZONE
    if isinstance(t, ir.RoleRefType):
        return ROLE
    return ROBOT


def describe(t: Ty) -> str:
    """``a point``, ``an int``, ``a `Possession` value``."""
    return {
        "bool": "a bool", "int": "an int", "real": "a real", "point": "a point",
        "zone": "a zone", "role": "a role", "robot": "a robot", "symbol": "a bare word",
        "any": "an invalid expression",
    }.get(t.kind, f"a `{t.enum}` value")


def is_numeric(t: Ty) -> bool:
    """int or real (or already wrong)."""
    return t.kind in ("int", "real", "any")


def compatible(got: Ty, want: Ty) -> bool:
    """Whether a value of type ``got`` can stand where ``want`` is expected (int -> real)."""
    if got.kind == "any" or want.kind == "any":
        return True
    if want.kind == "real":
        return got.kind in ("int", "real")
    return got == want


def _num(v: Fraction) -> str:
    if max(v.numerator.bit_length(), v.denominator.bit_length()) > 256:
        return "<a very large number>"
    if v.denominator == 1:
        return str(v.numerator)
    # Exact decimal if the denominator has only factors 2 and 5.
    d = v.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    if d == 1:
        s = f"{float(v):.12f}".rstrip("0")
        if Fraction(s) == v:
            return s
    return f"{v.numerator}/{v.denominator}"


_PREC = {"||": 1, "&&": 2, "cmp": 3, "+": 4, "-": 4, "*": 5, "/": 5}


def show(e: ir.Expr, limit: int = 60) -> str:
    """A short text for an expression, for messages (not the canonical printer)."""
    s = _show(e, 0)
    return s if len(s) <= limit else s[: limit - 3] + "..."


def _show(e: ir.Expr, depth: int) -> str:  # noqa: C901 - a flat dispatch
    if depth > 30:
        return "..."
    d = depth + 1
    if isinstance(e, ir.BoolLit):
        return "true" if e.value else "false"
    if isinstance(e, ir.NumLit):
        return _num(e.value)
    if isinstance(e, ir.Symbol):
        return f"'{e.text}'"
    if isinstance(e, ir.Name):
        return e.id
    if isinstance(e, ir.Attr):
        return f"{_show(e.value, d)}.{e.attr}"
    if isinstance(e, ir.Call):
        return f"{e.func}({', '.join(_show(a, d) for a in e.args)})"
    if isinstance(e, ir.Not):
        return f"!{_show(e.operand, d)}"
    if isinstance(e, ir.BoolOp):
        return f" {e.op.value} ".join(_show(o, d) for o in e.operands)
    if isinstance(e, ir.Compare):
        return f"{_show(e.left, d)} {e.op.value} {_show(e.right, d)}"
    if isinstance(e, ir.Arith):
        return f"{_show(e.left, d)} {e.op.value} {_show(e.right, d)}"
    if isinstance(e, ir.Neg):
        return f"-{_show(e.operand, d)}"
    if isinstance(e, ir.PointLit):
        return f"{{{_show(e.x, d)}, {_show(e.y, d)}}}"
    if isinstance(e, ir.InZone):
        return f"{_show(e.point, d)} in {_show(e.zone, d)}"
    return f"count({e.var} in {e.collection.value}: {_show(e.condition, d)})"


def suggest(name: str, candidates: Iterable[str]) -> str | None:
    """The nearest candidate to ``name`` (case-insensitive match first), or ``None``."""
    cands = sorted(set(candidates))
    lower = {c.lower(): c for c in cands}
    if name.lower() in lower and lower[name.lower()] != name:
        return lower[name.lower()]
    close = difflib.get_close_matches(name, cands, n=1, cutoff=0.6)
    if close:
        return close[0]
    close = difflib.get_close_matches(name.lower(), list(lower), n=1, cutoff=0.6)
    return lower[close[0]] if close else None
