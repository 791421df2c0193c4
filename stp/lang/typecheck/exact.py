"""The exactness pass: forms whose meaning could not be computed exactly.

- ``E130``: ``dist(a, b)`` may only be one side of a comparison whose other side
  is a constant or a linear term (no ``dist`` in it). Both sides are then squared,
  so z3 and both evaluators decide it exactly (``docs/semantics.md``, "Numbers").
- ``E131``: a rotated rectangle's angle must be a constant; its corners are
  rounded once, at compile time, to rationals (``stp.lang.ir.resolved.MICROMETRE``).

>>> from stp.lang.loader import compile_text
>>> r = compile_text('import "msl"\\npred far = dist(BALL_POS, OWN_GOAL) + 1 > 3', "<doc>")
>>> [d.code for d in r.diagnostics]
['E130']
"""

from __future__ import annotations

import dataclasses
import enum
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import Program
from stp.lang.typecheck._consteval import ConstEval

__all__ = ["check_exactness"]

_LEAVES = frozenset({str, int, bool, Fraction, type(None), Span, ir.Name, ir.NumLit, ir.BoolLit,
                     ir.Symbol, ir.OnTimeout, ir.OnSkill, ir.OnEvent, ir.Import, ir.EnumDecl,
                     ir.GameStatesDecl, ir.BoolType, ir.IntType, ir.RealType, ir.EnumType,
                     ir.PointType, ir.ZoneType, ir.RoleRefType, ir.RobotType, ir.OpponentRole,
                     ir.TeamDecl, ir.OutsideRobot})
_FIELDS: dict[type, tuple[str, ...]] = {}


def _fields(cls: type) -> tuple[str, ...]:
    names = _FIELDS.get(cls)
    if names is None:
        names = tuple(f.name for f in dataclasses.fields(cls) if f.name not in ("span", "comments"))
        _FIELDS[cls] = names
    return names


def _is_dist(e: Any, prog: Program) -> bool:
    return isinstance(e, ir.Call) and e.func == "dist" and "dist" not in prog.vocabulary


def _has_dist(e: Any, prog: Program) -> bool:
    if _is_dist(e, prog):
        return True
    if isinstance(e, tuple):
        return any(_has_dist(x, prog) for x in e)
    if dataclasses.is_dataclass(e) and not isinstance(e, type):
        return any(_has_dist(getattr(e, f.name), prog) for f in dataclasses.fields(e)
                   if f.name not in ("span", "comments"))
    return False


def check_exactness(prog: Program) -> list[Diagnostic]:
    """``E130`` for ``dist`` outside a comparison with a linear term, ``E131`` for a
    rotated rectangle whose angle is not a constant."""
    diags: list[Diagnostic] = []
    ce = ConstEval(prog)

    def err(code: str, span: Span | None, msg: str, *notes: str) -> None:
        diags.append(Diagnostic(code, Severity.ERROR, span, msg, check="types", notes=notes))

    def walk(node: Any, span: Span | None) -> None:
        cls = type(node)
        if cls in _LEAVES:
            return
        if cls is tuple:
            for x in node:
                walk(x, span)
            return
        if isinstance(node, enum.Enum) or not dataclasses.is_dataclass(node):
            return
        here = getattr(node, "span", None) or span
        if isinstance(node, ir.Compare):
            sides: tuple[tuple[Any, Any], ...] = ((node.left, node.right), (node.right, node.left))
            for side, other in sides:
                if _is_dist(side, prog) and not _has_dist(other, prog):
                    walk(side.args, here)
                else:
                    walk(side, here)
            return
        if isinstance(node, ir.Call) and _is_dist(node, prog):
            err("E130", here, "`dist(...)` may only be compared with a constant or a linear term",
                "help: write `dist(p, q) < r` (or `>`, `<=`, `>=`), with no other `dist` and no "
                "arithmetic on the distance; both sides are then squared exactly",
                "note: a distance is a square root, which neither z3 nor an exact evaluator "
                "can compute inside arithmetic")
            walk(node.args, here)
            return
        if isinstance(node, ir.RotatedRectShape) and ce.number(node.angle) is None:
            err("E131", node.angle.span if hasattr(node.angle, "span") and node.angle.span
                else here, "the angle of a rotated rectangle must be a constant",
                "help: use a literal or a `const`; its corners are rounded once, at compile "
                "time, to rationals (1 µm)")
        for name in _fields(cls):
            walk(getattr(node, name), here)

    items: list[Any] = [*prog.vocabulary.values(), *prog.role_types.values(), *prog.tactics.values(),
                        *prog.plays.values(), *prog.playbooks.values(), *prog.constraints.values()]
    for item in items:
        walk(item, getattr(item, "span", None))
    return diags
