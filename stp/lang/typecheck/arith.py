"""The arithmetic pass: expressions stay in linear arithmetic (``E125``) and never
divide by zero (``E126``).

The checker hands conditions to z3 in linear real/integer arithmetic, where
satisfiability is decidable and fast; a product of two non-constant terms
(``r * r``, ``ball_pos.x * ball_pos.y``) or a division by a non-constant term
(``1 / r``) would leave it. A constant times anything is linear: constants are
literals, ``const`` declarations and expressions of them (see
:mod:`stp.lang.typecheck._consteval`). Zones (a point in a disc is quadratic) are the
checker's own business; only arithmetic written by the user is restricted.

>>> from fractions import Fraction as F
>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> r = ir.Name("r")
>>> body = ir.Compare(ir.CmpOp.GT, ir.Arith(ir.ArithOp.MUL, r, r), ir.NumLit(F(1)))
>>> prog, _ = link([ir.Module((ir.PredicateDecl("q", (ir.Param("r", ir.RealType()),), body),))])
>>> [d.code for d in check_arithmetic(prog)]
['E125']
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import Program
from stp.lang.typecheck._consteval import ConstEval
from stp.lang.typecheck._types import show

__all__ = ["check_arithmetic", "program_items", "local_names"]



def program_items(prog: Program) -> Iterator[Any]:
    """Every declaration of ``prog`` that may hold expressions."""
    yield from prog.vocabulary.values()
    yield from prog.constraints.values()
    yield from prog.settings.values()
    yield from prog.role_types.values()
    yield from prog.tactics.values()
    yield from prog.plays.values()
    yield from prog.playbooks.values()


_LEAVES = frozenset({str, int, bool, Fraction, type(None), ir.Name, ir.NumLit, ir.BoolLit,
                     ir.Symbol, ir.OnTimeout, ir.OnSkill, ir.OnEvent, ir.Import, ir.EnumDecl,
                     ir.GameStatesDecl, ir.BoolType, ir.IntType, ir.RealType, ir.EnumType,
                     ir.PointType, ir.ZoneType, ir.RoleRefType, ir.RobotType, ir.OpponentRole,
                     ir.Outcome, ir.TerminalKind, ir.SkillOutcome, ir.CmpOp, ir.ArithOp,
                     ir.BoolOperator, ir.Collection, ir.SelectionMode})
_FIELDS: dict[type, tuple[str, ...]] = {}


def _fields(cls: type) -> tuple[str, ...]:
    """The child fields of an IR class (none for leaves and non-IR values)."""
    names = _FIELDS.get(cls)
    if names is None:
        if cls in _LEAVES or not dataclasses.is_dataclass(cls):
            names = ()
        else:
            names = tuple(f.name for f in dataclasses.fields(cls) if f.name not in ("span", "comments"))
        _FIELDS[cls] = names
    return names


def local_names(item: Any) -> set[str]:
    """Names bound inside ``item`` that are never constants: parameters, state
    bindings, count variables, role and opponent-role names."""
    out: set[str] = set()
    stack = [item]
    while stack:
        node = stack.pop()
        cls = type(node)
        if cls is tuple:
            stack.extend(node)
            continue
        if isinstance(node, ir.OpponentRole):
            out.add(f"opp{node.index}")
            continue
        if isinstance(node, ir.Param | ir.Binding | ir.Role):
            out.add(node.name)
        elif isinstance(node, ir.Count):
            out.add(node.var)
        stack.extend(getattr(node, f) for f in _fields(cls))
    return out


def _error(code: str, span: Span | None, message: str, *notes: str) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, span, message, check="types", notes=notes)


_LINEAR_HELP = ("note: conditions stay in linear arithmetic, which the checker (z3) decides "
                "exactly; multiply or divide by constants only")


def check_arithmetic(prog: Program) -> list[Diagnostic]:
    """``E125`` for non-linear arithmetic, ``E126`` for a division by (constant) zero."""
    diags: list[Diagnostic] = []
    ce = ConstEval(prog)
    for item in program_items(prog):
        local: set[str] | None = None
        stack: list[Any] = [item]
        pop, push, extend = stack.pop, stack.append, stack.extend
        while stack:
            node = pop()
            cls = type(node)
            if cls is tuple:
                extend(node)
                continue
            if cls is ir.Arith and node.op in (ir.ArithOp.MUL, ir.ArithOp.DIV):
                if local is None:
                    local = local_names(item)
                problem = _arith_problem(ce, node, local, node.span or getattr(item, "span", None))
                if problem is not None:
                    diags.append(problem)
                    continue
            for f in _fields(cls):
                push(getattr(node, f))
    return diags


def _arith_problem(ce: ConstEval, e: ir.Arith, local: set[str], span: Span | None) -> Diagnostic | None:
    right_const = ce.is_constant(e.right, local)
    if e.op == ir.ArithOp.DIV:
        if right_const:
            if ce.value(e.right, local) == 0:
                return _error("E126", span, f"division by zero: `{show(e)}`")
            return None
        return _error("E125", span, f"division by a non-constant term: `{show(e)}` divides by "
                      f"`{show(e.right)}`", _LINEAR_HELP)
    if right_const or ce.is_constant(e.left, local):
        return None
    return _error("E125", span, f"non-linear arithmetic: `{show(e)}` multiplies two non-constant "
                  f"terms, `{show(e.left)}` and `{show(e.right)}`", _LINEAR_HELP)

