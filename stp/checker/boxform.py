"""Box-form plays: exact overlap decisions without a z3 search (``docs/checker.md``,
"Speed").

A play is in *box form* when its precondition is a conjunction (through predicates)
of conditions on independent variables only:

- the ball in a constant axis-aligned rectangle (closed, of positive area);
- an enum state variable equal (or not equal) to a member;
- the number of active own robots compared with a constant;
- ``true`` or ``false``.

When, moreover, the vocabulary's domain is in box form (every constraint is the
ball in a constant rectangle, no robot is kept outside plays, every bounded
variable's range is non-empty and the count covers the whole team), the settled
states where a play applies are a product: a box of ball positions, a set of
values per enum variable and a set of numbers of play robots. Two plays then
overlap exactly when every factor intersects; they overlap *at the margin* (the
z3 encoding's :meth:`~stp.checker.encode.Encoding.robust`: every rectangle edge at
least ``m * 1.000001`` inside, counts and enums exact) when the boxes shrunk by
that much still intersect. These are the answers z3 gives on the same encoding; a
test checks them against z3 on every pair of generated playbooks.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.lang.typecheck._types import INT, REAL

from .encode import DEFAULT_MARGIN_M

__all__ = ["Form", "Domain", "Near", "domain_form", "play_form", "overlap", "edge_margin",
           "applies_at", "applies_with", "covered", "expr_form", "within"]

Rect = tuple[Fraction, Fraction, Fraction, Fraction]


def edge_margin(m: Fraction = DEFAULT_MARGIN_M) -> Fraction:
    """How far inside an axis-aligned edge the margin encoding puts the ball: the
    encoding's upper bound of the edge's length is the length times 1.000001."""
    return m * Fraction(10**6 + 1, 10**6)


@dataclass(frozen=True, slots=True)
class Domain:
    """The domain in box form: the ball's rectangle (``None``: unbounded), the enum
    variables' members, the numbers of play robots a state can have."""

    box: Rect | None
    enums: dict[str, tuple[str, ...]]
    counts: frozenset[int]
    own: int


@dataclass(frozen=True, slots=True)
class Form:
    """A play in box form: its ball box (``None``: any), the allowed members of the
    enum variables it reads, the numbers of play robots under which it applies."""

    box: Rect | None
    enums: tuple[tuple[str, frozenset[str]], ...]
    counts: frozenset[int]


_WORLD_ENUMS = {"possession": "possession", "game": "game"}
"""Enum bindings a world state carries directly (``WorldState`` field names)."""


def applies_at(form: Form, world: Any, n_play: int) -> bool | None:
    """Whether a box-form play applies in a settled world state with ``n_play``
    play robots, read exactly off its factors (the ball as an exact rational: a
    closed box, as zones are closed). ``None`` when the form reads an enum the world
    state does not carry by that name (then an evaluator decides)."""
    if n_play not in form.counts:
        return False
    for binding, allowed in form.enums:
        field = _WORLD_ENUMS.get(binding)
        if field is None:
            return None
        if getattr(world, field).value not in allowed:
            return False
    if form.box is None:
        return True
    x, y = Fraction(world.ball.pos[0]), Fraction(world.ball.pos[1])
    b = form.box
    return b[0] <= x <= b[1] and b[2] <= y <= b[3]


def _rect(z: Any) -> Rect | None:
    if not (isinstance(z, r.Polygon) and z.constant and len(z.vertices) == 4):
        return None
    pts = [v.value for v in z.vertices if isinstance(v, r.Const)]
    for i in range(4):
        (x1, y1), (x2, y2) = pts[i], pts[(i + 1) % 4]  # type: ignore[misc]
        if x1 != x2 and y1 != y2:
            return None
    xs = [p[0] for p in pts]  # type: ignore[index]
    ys = [p[1] for p in pts]  # type: ignore[index]
    box = (min(xs), max(xs), min(ys), max(ys))
    if box[0] >= box[1] or box[2] >= box[3]:
        return None
    # four axis-aligned edges of a non-degenerate box: the polygon is the box
    if sorted(set(xs)) != [box[0], box[1]] or sorted(set(ys)) != [box[2], box[3]]:
        return None
    return box


def _is_ball(e: Any) -> bool:
    return isinstance(e, r.StateVar) and e.binding == "ball.pos"


def _meet(a: Rect | None, b: Rect | None) -> Rect | None:
    if a is None:
        return b
    if b is None:
        return a
    return (max(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), min(a[3], b[3]))


def domain_form(res: Resolved) -> Domain | None:
    """The domain in box form, or ``None``."""
    if res.team.outside or res.team.own < 1:
        return None
    box: Rect | None = None
    for c in res.constraints:
        e = c.expr
        if not (isinstance(e, r.InZone) and _is_ball(e.point)):
            return None
        rc = _rect(e.zone)
        if rc is None:
            return None
        box = _meet(box, rc)
    enums: dict[str, tuple[str, ...]] = {}
    for sv in res.state.values():
        if not isinstance(sv, r.StateVar):
            continue
        if sv.ty.kind == "enum":
            members = tuple(res.enums.get(sv.ty.enum or "", ()))
            if not members:
                return None
            enums[sv.binding] = members
        elif sv.ty in (INT, REAL) and sv.lo is not None and sv.hi is not None and sv.lo > sv.hi:
            return None
    if box is not None and (box[0] > box[1] or box[2] > box[3]):
        return None
    return Domain(box, enums, frozenset(range(1, res.team.own + 1)), res.team.own)


_FLIP = {ir.CmpOp.LT: ir.CmpOp.GT, ir.CmpOp.GT: ir.CmpOp.LT, ir.CmpOp.LE: ir.CmpOp.GE,
         ir.CmpOp.GE: ir.CmpOp.LE, ir.CmpOp.EQ: ir.CmpOp.EQ, ir.CmpOp.NE: ir.CmpOp.NE}


def _holds(op: ir.CmpOp, a: Any, b: Any) -> bool:
    return {ir.CmpOp.LT: a < b, ir.CmpOp.LE: a <= b, ir.CmpOp.GT: a > b, ir.CmpOp.GE: a >= b,
            ir.CmpOp.EQ: a == b, ir.CmpOp.NE: a != b}[op]


def play_form(dom: Domain, play: r.Play) -> Form | None:
    """The play in box form over ``dom``, or ``None``."""
    return expr_form(dom, play.precondition, frozenset(
        n for n in dom.counts if play.min_robots <= n <= play.max_robots))


def expr_form(dom: Domain, e: r.Expr, counts: frozenset[int] | None = None) -> Form | None:
    """A condition in box form over ``dom`` (the numbers of play robots within
    ``counts``, by default any), or ``None``."""
    box: Rect | None = None
    enums: dict[str, frozenset[str]] = {}
    counts = dom.counts if counts is None else counts
    stack: list[Any] = [e]
    while stack:
        c = stack.pop()
        if isinstance(c, r.Pred):
            if c.body is None:
                return None
            stack.append(c.body)
        elif isinstance(c, r.BoolOp) and c.op == ir.BoolOperator.AND:
            stack.extend(c.operands)
        elif isinstance(c, r.Const) and isinstance(c.value, bool):
            if not c.value:
                counts = frozenset()
        elif isinstance(c, r.InZone) and _is_ball(c.point):
            rc = _rect(c.zone)
            if rc is None:
                return None
            box = _meet(box, rc)
        elif isinstance(c, r.Compare):
            left, right, op = c.left, c.right, c.op
            if isinstance(left, (r.EnumValue, r.Const)):
                left, right, op = right, left, _FLIP[op]
            if isinstance(left, r.StateVar) and left.ty.kind == "enum" and isinstance(
                    right, r.EnumValue) and op in (ir.CmpOp.EQ, ir.CmpOp.NE):
                members = dom.enums.get(left.binding)
                if members is None or right.member not in members:
                    return None
                keep = frozenset(m for m in members if (m == right.member) == (op == ir.CmpOp.EQ))
                enums[left.binding] = enums.get(left.binding, frozenset(members)) & keep
            elif isinstance(left, r.ActiveCount) and left.collection == ir.Collection.OWN and \
                    left.size == dom.own and isinstance(right, r.Const) and isinstance(
                        right.value, Fraction):
                k = right.value
                counts = frozenset(n for n in counts if _holds(op, Fraction(n), k))
            else:
                return None
        else:
            return None
    return Form(box, tuple(sorted(enums.items())), counts)


def _nonempty(boxes: list[Rect | None], shrink: Fraction) -> bool:
    lo_x = lo_y = None
    hi_x = hi_y = None
    for b in boxes:
        if b is None:
            continue
        lo_x = b[0] if lo_x is None else max(lo_x, b[0])
        hi_x = b[1] if hi_x is None else min(hi_x, b[1])
        lo_y = b[2] if lo_y is None else max(lo_y, b[2])
        hi_y = b[3] if hi_y is None else min(hi_y, b[3])
    if lo_x is None:
        return True
    assert hi_x is not None and lo_y is not None and hi_y is not None
    return lo_x + shrink <= hi_x - shrink and lo_y + shrink <= hi_y - shrink


def applies_with(dom: Domain, a: Form, counts: frozenset[int] | None = None) -> bool:
    """Whether the play applies in some settled state (with a number of play robots
    in ``counts``, if given): every factor of its box form is non-empty."""
    if not (a.counts if counts is None else a.counts & counts):
        return False
    if any(not v for _k, v in a.enums):
        return False
    return _nonempty([dom.box, a.box], Fraction(0))


def covered(dom: Domain, b: Form, others: list[Form]) -> bool | None:
    """Whether some play of ``others`` applies in every settled state where ``b``
    applies (``b`` is shadowed by them), decided exactly off the box forms; ``None``
    when ``b``'s ball box (within the domain's) is unbounded or of zero area (then
    z3 decides).

    For each number of play robots and each choice of the enum values ``b`` allows,
    the plays that allow them must cover ``b``'s closed box with their closed boxes.
    The box is cut into cells at every edge of theirs (exact rationals, ranked): a
    box covers a cell's interior whole or not at all, and covering every open cell
    covers the closed box (a finite union of closed boxes is closed)."""
    eff = _meet(dom.box, b.box)
    if eff is None or eff[0] >= eff[1] or eff[2] >= eff[3]:
        return None
    keys = sorted({k for k, _v in b.enums} | {k for o in others for k, _v in o.enums})
    mine = dict(b.enums)
    theirs = []
    for o in others:
        bx = o.box if o.box is not None else eff
        if bx[0] <= eff[1] and bx[1] >= eff[0] and bx[2] <= eff[3] and bx[3] >= eff[2]:
            theirs.append((o, dict(o.enums), bx))
    xs = sorted({eff[0], eff[1]} | {c for _o, _e, bx in theirs for c in bx[:2]
                                    if eff[0] < c < eff[1]})
    ys = sorted({eff[2], eff[3]} | {c for _o, _e, bx in theirs for c in bx[2:]
                                    if eff[2] < c < eff[3]})
    rank_x = {c: i for i, c in enumerate(xs)}
    rank_y = {c: i for i, c in enumerate(ys)}

    def cells(bx: Rect) -> tuple[int, int, int, int]:
        # the cells a closed box spans: cut ranks, clipped to ``eff``
        return (rank_x[bx[0]] if bx[0] > eff[0] else 0,
                rank_x[bx[1]] if bx[1] < eff[1] else len(xs) - 1,
                rank_y[bx[2]] if bx[2] > eff[2] else 0,
                rank_y[bx[3]] if bx[3] < eff[3] else len(ys) - 1)

    spans = [cells(bx) for _o, _e, bx in theirs]
    values = [sorted(mine.get(k, frozenset(dom.enums[k]))) for k in keys]
    seen: dict[tuple[int, ...], bool] = {}
    for n in sorted(b.counts):
        for combo in itertools.product(*values):
            which = tuple(i for i, (o, en, _bx) in enumerate(theirs) if n in o.counts and all(
                v in en.get(k, (v,)) for k, v in zip(keys, combo, strict=True)))
            hit = seen.get(which)
            if hit is None:
                import numpy as np  # only here: `stp lint` starts without numpy

                grid = np.zeros((len(xs) - 1, len(ys) - 1), dtype=bool)
                for i in which:
                    x0, x1, y0, y1 = spans[i]
                    grid[x0:x1, y0:y1] = True
                hit = seen[which] = bool(grid.all())
            if not hit:
                return False
    return True


def within(dom: Domain, a: Form, b: Form) -> bool:
    """Whether every settled state where ``a`` holds satisfies ``b`` (exact: the
    states are products of independent factors, so ``a``'s set lies in ``b``'s when
    it is empty or each of its factors lies in ``b``'s)."""
    if not applies_with(dom, a):
        return True
    if not a.counts <= b.counts:
        return False
    mine = dict(a.enums)
    for k, allowed in b.enums:
        if not mine.get(k, frozenset(dom.enums[k])) <= allowed:
            return False
    if b.box is None:
        return True
    eff = _meet(dom.box, a.box)
    if eff is None:
        return False
    return b.box[0] <= eff[0] and eff[1] <= b.box[1] and b.box[2] <= eff[2] and eff[3] <= b.box[3]


def overlap(dom: Domain, a: Form, b: Form, margin: Fraction = DEFAULT_MARGIN_M
            ) -> tuple[bool, bool]:
    """``(exact, at_margin)``: whether the two plays apply in a common settled state,
    and whether in one with every atom at the margin."""
    if not (a.counts & b.counts):
        return False, False
    ea, eb = dict(a.enums), dict(b.enums)
    for k in set(ea) & set(eb):
        if not (ea[k] & eb[k]):
            return False, False
    for e in (ea, eb):
        if any(not v for v in e.values()):
            return False, False
    boxes = [dom.box, a.box, b.box]
    if not _nonempty(boxes, Fraction(0)):
        return False, False
    return True, _nonempty(boxes, edge_margin(margin))


class Near:
    """A float prefilter over the forms' ball boxes: :meth:`near` is false only for
    two boxes clearly apart (by more than 1e-6 m, so by exact arithmetic too).
    Plays without a form or a box are near every play."""

    def __init__(self, forms: list[Form | None]) -> None:
        inf = float("inf")
        self._b: list[tuple[float, float, float, float]] = []
        for f in forms:
            b = f.box if f is not None else None
            self._b.append((-inf, inf, -inf, inf) if b is None else (
                float(b[0]) - 1e-6, float(b[1]) + 1e-6, float(b[2]) - 1e-6, float(b[3]) + 1e-6))

    def near(self, i: int, j: int) -> bool:
        """Whether boxes ``i`` and ``j`` may meet."""
        a, b = self._b[i], self._b[j]
        return a[0] <= b[1] and b[0] <= a[1] and a[2] <= b[3] and b[2] <= a[3]
