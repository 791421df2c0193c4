"""The zone-geometry pass (``E127``): zones whose coordinates are constant are
checked exactly (in :class:`~fractions.Fraction`).

- a polygon needs three vertices that are not collinear, and must be convex
  (every vertex on the inner side of, or on, every edge; this also refuses
  self-intersecting stars);
- a disc needs a positive radius, a rotated rectangle a positive length and width,
  an axis-aligned rectangle corners that differ in both coordinates.

Zones that depend on the world (``disc(BALL_POS, 1)``) are not known before the
match and are skipped.

>>> from fractions import Fraction as F
>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> def pt(x: int, y: int) -> ir.PointLit:
...     return ir.PointLit(ir.NumLit(F(x)), ir.NumLit(F(y)))
>>> z = ir.ZoneDecl("Z", ir.PolygonShape((pt(0, 0), pt(1, 1), pt(2, 2))))
>>> prog, _ = link([ir.Module((z,))])
>>> [d.message for d in check_geometry(prog)]
['polygon `Z` is degenerate: its vertices are collinear (it has no area)']
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from stp.diagnostics import Diagnostic, Severity
from stp.lang import ir
from stp.lang.ir.program import Program
from stp.lang.typecheck._consteval import ConstEval

__all__ = ["check_geometry", "polygon_problem"]

Pt = tuple[Fraction, Fraction]


def _cross(o: Pt, a: Pt, b: Pt) -> Fraction:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def polygon_problem(vertices: Sequence[Pt]) -> str | None:
    """Why the polygon is not a proper convex one (``None`` if it is)."""
    n = len(vertices)
    if n < 3:
        return f"it has only {n} vertices"
    area2 = sum((vertices[i][0] * vertices[(i + 1) % n][1] - vertices[(i + 1) % n][0] * vertices[i][1]
                 for i in range(n)), Fraction(0))
    if all(_cross(vertices[0], vertices[i], vertices[j]) == 0
           for i in range(1, n) for j in range(i + 1, n)):
        return "its vertices are collinear (it has no area)"
    if area2 == 0:
        return "it is not convex (its edges cross)"
    sign = 1 if area2 > 0 else -1
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        if a == b:
            continue
        for j in range(n):
            if sign * _cross(a, b, vertices[j]) < 0:
                return (f"it is not convex (vertex {j + 1} lies outside the edge from vertex "
                        f"{i + 1} to vertex {(i + 1) % n + 1})")
    return None


def check_geometry(prog: Program) -> list[Diagnostic]:
    """``E127`` for every constant zone that is degenerate or not convex."""
    diags: list[Diagnostic] = []
    ce = ConstEval(prog)
    for decl in prog.vocabulary.values():
        if not isinstance(decl, ir.ZoneDecl):
            continue
        s = decl.shape
        span = s.span or decl.span
        problem = _shape_problem(ce, decl.name, s)
        if problem is not None:
            diags.append(Diagnostic("E127", Severity.ERROR, span, problem, check="types"))
    return diags


def _shape_problem(ce: ConstEval, name: str, s: ir.Shape) -> str | None:
    if isinstance(s, ir.PolygonShape):
        pts = [ce.point(v) for v in s.vertices]
        if len(pts) < 3 or any(p is None for p in pts):
            return None  # too few vertices is E103; world-relative vertices are not known yet
        why = polygon_problem([p for p in pts if p is not None])
        if why is None:
            return None
        kind = "degenerate" if "convex" not in why else "not convex"
        return f"polygon `{name}` is {kind}: {why}"
    if isinstance(s, ir.DiscShape):
        r = ce.number(s.radius)
        if r is not None and r <= 0:
            return f"disc `{name}` has radius {_n(r)}: a radius must be positive"
        return None
    if isinstance(s, ir.RotatedRectShape):
        for what, e in (("length", s.length), ("width", s.width)):
            v = ce.number(e)
            if v is not None and v <= 0:
                return f"rotated rectangle `{name}` has {what} {_n(v)}: it must be positive"
        return None
    a, b = ce.point(s.corner1), ce.point(s.corner2)
    if a is not None and b is not None and (a[0] == b[0] or a[1] == b[1]):
        axis = "x" if a[0] == b[0] else "y"
        return (f"rectangle `{name}` has no area: its corners have the same {axis} "
                f"({_n(a[0] if axis == 'x' else a[1])})")
    return None


def _n(v: Fraction) -> str:
    if v.denominator == 1:
        return str(v.numerator)
    f = float(v)
    return str(f) if Fraction(str(f)) == v else f"{v.numerator}/{v.denominator}"

