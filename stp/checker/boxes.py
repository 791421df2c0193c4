"""Ball boxes: a sound over-approximation of the ball positions under which a
condition can hold, read off its top-level conjuncts (``docs/checker.md``, "Speed").

They prune work without changing an answer:

- two plays whose boxes are apart cannot overlap (no z3 query is asked);
- an evaluator need not run a play's precondition at a ball position clearly
  outside the play's box (:class:`BallFilter`), when the precondition is *total*
  (its evaluation can never raise :class:`~stp.semantics.context.EvalError`), so
  that skipping it gives the same result as running it.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r

__all__ = ["Box", "ball_box", "disjoint", "total", "BallFilter", "SLACK_M"]

Box = tuple[Fraction | None, Fraction | None, Fraction | None, Fraction | None]
"""``(lo_x, hi_x, lo_y, hi_y)``; ``None``: unbounded on that side."""

SLACK_M = 1e-6
"""A position is *clearly* outside a box when it is this far out: a thousand times
the fast evaluator's boundary tolerance (1e-9), so a pruned play is one that every
evaluator finds false there."""

_SAFE_BINDINGS = frozenset({"ball.pos", "ball.vel", "possession", "game"})


def _is_ball(e: Any) -> bool:
    return isinstance(e, r.StateVar) and e.binding == "ball.pos"


def ball_box(e: Any, box: Box | None = None) -> Box:
    """An over-approximation of the ball positions under which ``e`` can hold, from
    its top-level conjuncts (through predicates): zones the ball must be in, and
    comparisons of a ball coordinate with a constant. ``None``: unbounded."""
    lo_x, hi_x, lo_y, hi_y = box or (None, None, None, None)

    def tighten(lo: Any, hi: Any, v_lo: Any, v_hi: Any) -> tuple[Any, Any]:
        if v_lo is not None:
            lo = v_lo if lo is None else max(lo, v_lo)
        if v_hi is not None:
            hi = v_hi if hi is None else min(hi, v_hi)
        return lo, hi

    stack = [e]
    while stack:
        c = stack.pop()
        if isinstance(c, r.Pred) and c.body is not None:
            stack.append(c.body)
        elif isinstance(c, r.BoolOp) and c.op == ir.BoolOperator.AND:
            stack.extend(c.operands)
        elif isinstance(c, r.InZone) and _is_ball(c.point):
            z = c.zone
            pts: list[Any] = []
            if isinstance(z, r.Polygon) and z.constant:
                pts = [v.value for v in z.vertices if isinstance(v, r.Const)]
            elif isinstance(z, r.Disc) and z.constant:
                assert isinstance(z.center, r.Const) and isinstance(z.radius, r.Const)
                cv, rv = z.center.value, z.radius.value
                assert isinstance(cv, tuple) and isinstance(rv, Fraction)
                pts = [(cv[0] - rv, cv[1] - rv), (cv[0] + rv, cv[1] + rv)]
            if pts:
                lo_x, hi_x = tighten(lo_x, hi_x, min(p[0] for p in pts), max(p[0] for p in pts))
                lo_y, hi_y = tighten(lo_y, hi_y, min(p[1] for p in pts), max(p[1] for p in pts))
        elif isinstance(c, r.Compare) and c.op not in (ir.CmpOp.NE,):
            for side, other, flip in ((c.left, c.right, False), (c.right, c.left, True)):
                if isinstance(side, r.Attr) and _is_ball(side.value) and isinstance(
                        other, r.Const) and isinstance(other.value, Fraction):
                    v = other.value
                    op = c.op
                    upper = op in (ir.CmpOp.LT, ir.CmpOp.LE)
                    if flip:
                        upper = op in (ir.CmpOp.GT, ir.CmpOp.GE)
                    lo, hi = (None, v) if upper else (v, None)
                    if op == ir.CmpOp.EQ:
                        lo, hi = v, v
                    if side.attr == "x":
                        lo_x, hi_x = tighten(lo_x, hi_x, lo, hi)
                    else:
                        lo_y, hi_y = tighten(lo_y, hi_y, lo, hi)
    return lo_x, hi_x, lo_y, hi_y


def disjoint(a: Box, b: Box) -> bool:
    """Whether two (closed) boxes have no point in common."""
    def apart(lo1: Any, hi1: Any, lo2: Any, hi2: Any) -> bool:
        return (hi1 is not None and lo2 is not None and hi1 < lo2) or (
            hi2 is not None and lo1 is not None and hi2 < lo1)

    return apart(a[0], a[1], b[0], b[1]) or apart(a[2], a[3], b[2], b[3])


def total(e: Any) -> bool:
    """Whether evaluating ``e`` on a settled world state can never raise: it reads
    only constants, enum values, the ball, possession and the game state, robot
    counts, and constant zones, through predicates with bodies."""
    stack = [e]
    seen: set[int] = set()
    while stack:
        c = stack.pop()
        if id(c) in seen:
            continue
        seen.add(id(c))
        if isinstance(c, (r.Const, r.EnumValue, r.ActiveCount)):
            continue
        if isinstance(c, r.StateVar):
            if c.binding not in _SAFE_BINDINGS:
                return False
        elif isinstance(c, r.Pred):
            if c.body is None:
                return False
            stack.append(c.body)
        elif isinstance(c, r.BoolOp):
            stack.extend(c.operands)
        elif isinstance(c, r.Not):
            stack.append(c.operand)
        elif isinstance(c, r.Compare):
            stack += [c.left, c.right]
        elif isinstance(c, r.Attr):
            if not isinstance(c.value, r.StateVar) or c.attr not in ("x", "y"):
                return False
            stack.append(c.value)
        elif isinstance(c, r.InZone):
            z = c.zone
            if not (isinstance(z, (r.Polygon, r.Disc)) and z.constant):
                return False
            stack.append(c.point)
        else:
            return False
    return True


class BallFilter:
    """For a list of conditions, the ones that need evaluating at a ball position:
    all but the total ones whose ball box the position is clearly outside of."""

    def __init__(self, exprs: Sequence[Any]) -> None:
        self._boxes: list[tuple[float, float, float, float] | None] = []
        inf = float("inf")
        for e in exprs:
            if not total(e):
                self._boxes.append(None)
                continue
            b = ball_box(e)
            self._boxes.append((
                -inf if b[0] is None else float(b[0]) - SLACK_M,
                inf if b[1] is None else float(b[1]) + SLACK_M,
                -inf if b[2] is None else float(b[2]) - SLACK_M,
                inf if b[3] is None else float(b[3]) + SLACK_M))
        self._memo: dict[tuple[float, float], tuple[int, ...]] = {}

    def candidates(self, pos: tuple[float, float]) -> tuple[int, ...]:
        """The indices (in order) of the conditions that may hold at ``pos``."""
        hit = self._memo.get(pos)
        if hit is None:
            x, y = pos
            hit = tuple(i for i, b in enumerate(self._boxes)
                        if b is None or (b[0] <= x <= b[1] and b[2] <= y <= b[3]))
            if len(self._memo) < 100_000:
                self._memo[pos] = hit
        return hit
