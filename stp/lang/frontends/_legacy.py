"""Helpers shared by the legacy front ends (``tu``, ``cmd``, ``cmd02``).

- :class:`ExprBuilder` turns the condition/position sub-trees of ``tu.lark`` and
  ``cmd.lark`` (they share their expression rules) into IR expressions;
- :func:`number` builds exact numeric literals the way the native parser reads
  them back (``-2`` is the literal minus two, ``NumLit(-2)``, as in the native
  language), so that printing a legacy IR natively and parsing it again gives the
  same IR;
- small diagnostic helpers with the codes the legacy front ends use.

Diagnostic codes made by the legacy front ends (``check="legacy"``):

- ``E030`` a ``.plb`` playbook names a play that has no ``.ply`` file
- ``E031`` a malformed ``.plb`` line (weight or name missing, weight not a number)
- ``E032`` a malformed header line (unknown DONE outcome, duplicate PRECOND,
  NUMROBOTS out of order, role numbers out of sequence ...)
- ``E033`` a malformed cmd02 tactic parameter (coordinate, region, number)
- ``W030`` a cmd02 play without APPLICABLE lines (it is never selected)
- ``W031`` a cmd02 role block not ended by ``none``
"""

from __future__ import annotations

import os
import re
from fractions import Fraction

from stp.diagnostics import Diagnostic, Severity, Span
from stp.lang import ir
from stp.lang.frontends._syntax import CODE_TOO_DEEP, SyntaxProblem, Token, Tree, span_of

__all__ = [
    "ExprBuilder",
    "number",
    "negated",
    "ensure_final_newline",
    "error",
    "warning",
    "fraction_of",
    "integer_of",
    "identifier",
    "base_name",
    "comments_before",
    "CHECK",
    "MAX_EXPR_DEPTH",
    "printed_depth_problem",
]

CHECK = "legacy"


def ensure_final_newline(text: str) -> str:
    """The line grammars want every line, the last one too, to end with a newline."""
    return text if text.endswith("\n") else text + "\n"


def identifier(text: str, kind: str = "play") -> str:
    """``text`` as a name of the native language: runs of other characters become
    one ``_`` (``Two Attackers, Corner Pass`` -> ``Two_Attackers_Corner_Pass``)."""
    ident = re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_")
    if not ident or ident[0].isdigit():
        ident = f"{kind}_{ident}" if ident else kind
    return ident


def comments_before(text: str, line: int) -> tuple[str, ...]:
    """The block of ``#`` comment lines (blank lines allowed) just above ``line``
    (1-based), as item comments: without ``#`` and one space."""
    lines = text.splitlines()
    out: list[str] = []
    n = min(line - 1, len(lines))
    while n >= 1:
        stripped = lines[n - 1].strip()
        if stripped.startswith("#"):
            body = stripped[1:]
            out.append((body[1:] if body.startswith(" ") else body).rstrip())
        elif stripped:
            break
        n -= 1
    return tuple(reversed(out))


def base_name(path: str) -> str:
    """A play's name from its file's base name (for plays without a name line)."""
    return identifier(os.path.splitext(os.path.basename(path))[0], "play")


def error(code: str, span: Span | None, message: str, *notes: str) -> Diagnostic:
    """An error diagnostic of a legacy front end."""
    return Diagnostic(code, Severity.ERROR, span, message, check=CHECK, notes=tuple(notes))


def warning(code: str, span: Span | None, message: str, *notes: str) -> Diagnostic:
    """A warning diagnostic of a legacy front end."""
    return Diagnostic(code, Severity.WARNING, span, message, check=CHECK, notes=tuple(notes))


MAX_NUMBER_DIGITS = 400
"""Longer number literals, or exponents beyond +-400, are refused (``E124``, as
natively): nothing on a field needs them, and exact arithmetic on them is slow."""

_NUMBER = re.compile(r"^[+-]?([0-9]*)\.?([0-9]*)(?:[eE]([+-]?[0-9]+))?$")


def fraction_of(text: str, span: Span | None) -> Fraction:
    """The exact value of a decimal literal (never via float)."""
    m = _NUMBER.match(text)
    if m is None or not (m.group(1) or m.group(2)):
        raise SyntaxProblem(f"`{text}` is not a number", span, "E033")
    exponent = m.group(3) or "0"
    if len(m.group(1)) + len(m.group(2)) > MAX_NUMBER_DIGITS or \
            len(exponent.lstrip("+-")) > 4 or abs(int(exponent)) > MAX_NUMBER_DIGITS:
        raise SyntaxProblem(f"the number `{text[:20]}{'...' if len(text) > 20 else ''}` is too large",
                            span, "E124",
                            (f"note: at most {MAX_NUMBER_DIGITS} digits and an exponent of at "
                             f"most {MAX_NUMBER_DIGITS}",))
    return Fraction(text)


def integer_of(text: str, span: Span | None, what: str = "a whole number") -> int:
    """The value of an integer literal, refusing absurdly long ones."""
    value = fraction_of(text, span)
    if value.denominator != 1:
        raise SyntaxProblem(f"expected {what}, found `{text}`", span, "E032")
    return int(value)


def number(value: Fraction, span: Span | None = None) -> ir.Expr:
    """An exact numeric literal (negative values included, like the native ``-2``)."""
    return ir.NumLit(value, span=span)


def negated(expr: ir.Expr, span: Span | None = None) -> ir.Expr:
    """``-expr``; minus a number literal is a negative literal, as natively."""
    if isinstance(expr, ir.NumLit):
        return ir.NumLit(-expr.value, span=span)
    return ir.Neg(expr, span=span)


_CMP = {op.value: op for op in ir.CmpOp}
_ARITH = {"add": ir.ArithOp.ADD, "sub": ir.ArithOp.SUB, "mul": ir.ArithOp.MUL,
          "div": ir.ArithOp.DIV}


MAX_EXPR_DEPTH = 200
"""The native parser's limit (:data:`stp.lang.frontends.native.MAX_EXPR_DEPTH`, equal by a
test; not imported, to keep compiling legacy files light). A legacy expression
is refused (``E013``) when it, or its native translation with the parentheses the
printer adds, would be nested deeper: ``--format stp`` must always compile."""

_TOO_DEEP_HELP = ("help: split it into named predicates or constants",)

_P_OR, _P_AND, _P_NOT, _P_CMP, _P_SUM, _P_PRODUCT, _P_UNARY, _P_ATOM = range(8)


def _children(e: ir.Expr) -> tuple[int, list[tuple[ir.Expr, int, int]]]:
    """The precedence the printer gives ``e`` and its sub-expressions, each with the
    precedence it must have and extra parentheses forced around it (mirrors
    :mod:`stp.lang.ir.printer`)."""
    if isinstance(e, ir.NumLit):
        return (_P_UNARY if e.value < 0 else _P_ATOM), []
    if isinstance(e, ir.Attr):
        return _P_ATOM, [(e.value, _P_ATOM, 1 if isinstance(e.value, ir.NumLit) else 0)]
    if isinstance(e, ir.Call):
        return _P_ATOM, [(a, 0, 0) for a in e.args]
    if isinstance(e, ir.PointLit):
        return _P_ATOM, [(e.x, 0, 0), (e.y, 0, 0)]
    if isinstance(e, ir.Count):
        return _P_ATOM, [(e.condition, 0, 0)]
    if isinstance(e, ir.Not):
        return _P_NOT, [(e.operand, _P_NOT if isinstance(e.operand, ir.Not) else _P_UNARY, 0)]
    if isinstance(e, ir.BoolOp):
        if e.op is ir.BoolOperator.AND:
            return _P_AND, [(o, _P_NOT, 0) for o in e.operands]
        return _P_OR, [(o, _P_AND, 0) for o in e.operands]
    if isinstance(e, ir.Compare):
        return _P_CMP, [(e.left, _P_SUM, 0), (e.right, _P_SUM, 0)]
    if isinstance(e, ir.InZone):
        return _P_CMP, [(e.point, _P_SUM, 0), (e.zone, _P_SUM, 0)]
    if isinstance(e, ir.Arith):
        prec = _P_SUM if e.op in (ir.ArithOp.ADD, ir.ArithOp.SUB) else _P_PRODUCT
        return prec, [(e.left, prec, 0), (e.right, prec + 1, 0)]
    if isinstance(e, ir.Neg):
        return _P_UNARY, [(e.operand, _P_UNARY, 1 if isinstance(e.operand, ir.NumLit) else 0)]
    return _P_ATOM, []


def printed_depth_problem(e: ir.Expr, limit: int = MAX_EXPR_DEPTH) -> ir.Expr | None:
    """The first sub-expression at which the native text of ``e`` (as the printer
    writes it, each parenthesis a level) is nested deeper than ``limit``, else ``None``.
    ``e`` itself must be at most ``limit`` levels deep (the builder ensures it)."""
    stack: list[tuple[ir.Expr, int, int]] = [(e, 0, 0)]
    while stack:
        node, min_prec, depth = stack.pop()
        prec, kids = _children(node)
        depth += 1 + (1 if prec < min_prec else 0)
        if depth > limit:
            return node
        for child, want, forced in reversed(kids):
            stack.append((child, want, depth + forced))
    return None


class ExprBuilder:
    """Builds IR expressions from the shared expression rules of the line grammars,
    refusing (``E013``) expressions nested deeper than :data:`MAX_EXPR_DEPTH`."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.depth = 0

    def span(self, node: Tree | Token) -> Span | None:
        """The span of a tree or token in this file."""
        return span_of(node, self.path)

    def expr(self, node: Tree | Token) -> ir.Expr:
        """The IR of one expression sub-tree."""
        self.depth += 1
        try:
            if self.depth > MAX_EXPR_DEPTH:
                raise SyntaxProblem(f"expression nested more than {MAX_EXPR_DEPTH} levels deep",
                                    self.span(node), CODE_TOO_DEEP, _TOO_DEEP_HELP)
            out = self._expr(node)
        finally:
            self.depth -= 1
        if self.depth == 0:
            deep = printed_depth_problem(out)
            if deep is not None:
                raise SyntaxProblem(
                    f"expression nested more than {MAX_EXPR_DEPTH} levels deep, counting "
                    "the parentheses of its native form", getattr(deep, "span", None)
                    or self.span(node), CODE_TOO_DEEP, _TOO_DEEP_HELP)
        return out

    def _expr(self, node: Tree | Token) -> ir.Expr:
        sp = self.span(node)
        if isinstance(node, Token):
            if node.type == "NUMBER" or node.type == "INT":
                return ir.NumLit(fraction_of(str(node), sp), span=sp)
            return ir.Name(str(node), span=sp)
        kind = node.data
        kids = [c for c in node.children if c is not None]
        if kind == "number":
            return ir.NumLit(fraction_of(str(kids[0]), sp), span=sp)
        if kind == "negnumber":
            return ir.NumLit(-fraction_of(str(kids[0]), sp), span=sp)
        if kind == "true":
            return ir.BoolLit(True, span=sp)
        if kind == "false":
            return ir.BoolLit(False, span=sp)
        if kind == "name":
            return ir.Name(str(kids[0]), span=sp)
        if kind == "call":
            func = str(kids[0])
            return ir.Call(func, tuple(self.expr(k) for k in kids[1:]), span=sp)
        if kind == "point":
            return ir.PointLit(self.expr(kids[0]), self.expr(kids[1]), span=sp)
        if kind == "or_":
            return ir.BoolOp(ir.BoolOperator.OR, tuple(self.expr(k) for k in kids), span=sp)
        if kind == "and_":
            return ir.BoolOp(ir.BoolOperator.AND, tuple(self.expr(k) for k in kids), span=sp)
        if kind == "not_":
            return ir.Not(self.expr(kids[0]), span=sp)
        if kind == "neg":
            return negated(self.expr(kids[0]), sp)
        if kind == "compare":
            left, op, right = kids
            return ir.Compare(_CMP[str(op)], self.expr(left), self.expr(right), span=sp)
        if kind == "attr":
            return ir.Attr(self.expr(kids[0]), str(kids[1]), span=sp)
        if kind == "in_zone":
            return ir.InZone(self.expr(kids[0]), self.expr(kids[1]), span=sp)
        if kind in _ARITH:
            return ir.Arith(_ARITH[kind], self.expr(kids[0]), self.expr(kids[1]), span=sp)
        raise SyntaxProblem(f"unexpected `{kind}` in an expression", sp)
