"""``consensus-fragility``: two robots, one moment, different votes
(``docs/checker.md``, "consensus-fragility").

Two world states that two robots could hold at the same moment (:class:`~stp.checker.views.Views`,
``skew`` ties) for which the play each votes for differs, or one votes for a play
and the other for none. Two ways (``docs/semantics.md``, "Selection and keeping"):

- ``selecting``: both select afresh (:class:`~stp.checker.selection_terms.SelectionTerms`);
- ``running P``: the team runs ``P``; one robot keeps it (its invariant holds in its
  view) while the other's invariant fails, and it selects a play other than ``P``.

The pairs are enumerated by z3 (a model gives a pair, the pair is blocked, until
unsat), at most :data:`MAX_PAIRS` per playbook and way. Each pair gets a witness pair
at the margin where one exists (else it is marked ``boundary_only``) and its share
of the field: the area of true ball positions at which the pair can happen,
divided by the field's area. The share is an **upper bound**: the field is cut at
every coordinate the conditions mention, shifted by the sensing and skew bounds,
and a cell counts whole unless z3 proves the pair impossible with the ball in it
(cells are split while the per-playbook budget :data:`CELL_BUDGET` lasts).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from stp.diagnostics import Related, Severity
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved

from .encode import DEFAULT_MARGIN_M, q
from .findings import Finding, make
from .selection_terms import SelectionTerms
from .show import num
from .views import Views
from .witness import Witness, describe_world
from .z3fast import And, Or

__all__ = ["consensus_fragility", "MAX_PAIRS", "CELL_BUDGET", "field_rect", "ball_box",
           "describe_pair", "Rect"]

MAX_PAIRS = 32
"""At most this many disagreeing pairs per playbook and way (the finding on the
playbook says when the enumeration stopped there)."""

CELL_BUDGET = 64
"""Solver queries per playbook spent on refining the shares (beyond it, a pair's
share is the bound of its unsplit cells)."""

PAIR_CELLS = 16
"""Solver queries per pair spent on refining its share."""

NEAR_M = Fraction(1, 2)
"""A witness pair at the margin is searched within this distance (per axis) of the
first pair z3 finds: only the plays that can apply there are encoded at the margin."""

Rect = tuple[Fraction, Fraction, Fraction, Fraction]


def field_rect(res: Resolved) -> Rect | None:
    """The field (zone ``FIELD``) as ``(x0, x1, y0, y1)``; ``None`` without one."""
    z = res.zones.get("FIELD")
    if isinstance(z, r.Polygon) and z.constant:
        pts = [v.value for v in z.vertices if isinstance(v, r.Const)]
        xs = [p[0] for p in pts if isinstance(p, tuple)]
        ys = [p[1] for p in pts if isinstance(p, tuple)]
        if xs and ys:
            return (min(xs), max(xs), min(ys), max(ys))
    return None


def _is_ball(e: Any) -> bool:
    return isinstance(e, r.StateVar) and e.binding == "ball.pos"


def ball_box(e: Any) -> tuple[Fraction | None, ...]:
    """An over-approximation ``(x0, x1, y0, y1)`` of the ball positions under which ``e``
    can hold, from its top-level conjuncts (``None``: unbounded)."""
    box: list[Fraction | None] = [None, None, None, None]

    def tighten(i: int, lo: Fraction | None, hi: Fraction | None) -> None:
        if lo is not None:
            box[i] = lo if box[i] is None else max(box[i], lo)  # type: ignore[type-var]
        if hi is not None:
            box[i + 1] = hi if box[i + 1] is None else min(box[i + 1], hi)  # type: ignore[type-var]

    stack = [e]
    while stack:
        c = stack.pop()
        if isinstance(c, r.Pred) and c.body is not None:
            stack.append(c.body)
        elif isinstance(c, r.BoolOp) and c.op == ir.BoolOperator.AND:
            stack.extend(c.operands)
        elif isinstance(c, r.InZone) and _is_ball(c.point):
            pts = _zone_points(c.zone)
            if pts:
                tighten(0, min(p[0] for p in pts), max(p[0] for p in pts))
                tighten(2, min(p[1] for p in pts), max(p[1] for p in pts))
        elif isinstance(c, r.Compare) and c.op != ir.CmpOp.NE:
            for side, other, flip in ((c.left, c.right, False), (c.right, c.left, True)):
                if isinstance(side, r.Attr) and _is_ball(side.value) and isinstance(
                        other, r.Const) and isinstance(other.value, Fraction):
                    upper = c.op in ((ir.CmpOp.GT, ir.CmpOp.GE) if flip
                                     else (ir.CmpOp.LT, ir.CmpOp.LE))
                    v = other.value
                    lo, hi = (v, v) if c.op == ir.CmpOp.EQ else ((None, v) if upper else (v, None))
                    tighten(0 if side.attr == "x" else 2, lo, hi)
    return tuple(box)


def _zone_points(z: Any) -> list[tuple[Fraction, Fraction]]:
    if isinstance(z, r.Polygon) and z.constant:
        return [v.value for v in z.vertices if isinstance(v, r.Const)
                and isinstance(v.value, tuple)]
    if isinstance(z, r.Disc) and z.constant and isinstance(z.center, r.Const) and \
            isinstance(z.radius, r.Const):
        c: Any = z.center.value
        rad: Any = z.radius.value
        return [(c[0] - rad, c[1] - rad), (c[0] + rad, c[1] + rad)]
    return []


def _coords(exprs: Iterable[Any]) -> tuple[set[Fraction], set[Fraction]]:
    """Every constant x and y a condition mentions (zone corners, disc extents,
    constants compared with a ball coordinate)."""
    xs: set[Fraction] = set()
    ys: set[Fraction] = set()
    seen: set[int] = set()
    stack = list(exprs)
    while stack:
        e = stack.pop()
        if e is None or isinstance(e, str | int | float | bool | Fraction) or id(e) in seen:
            continue
        if isinstance(e, tuple):
            stack.extend(e)
            continue
        seen.add(id(e))
        if isinstance(e, r.InZone):
            for p in _zone_points(e.zone):
                xs.add(p[0])
                ys.add(p[1])
        if isinstance(e, r.Compare):
            for side, other in ((e.left, e.right), (e.right, e.left)):
                if isinstance(side, r.Attr) and _is_ball(side.value) and isinstance(
                        other, r.Const) and isinstance(other.value, Fraction):
                    (xs if side.attr == "x" else ys).add(other.value)
        for name in getattr(e, "__slots__", ()):
            if name != "span":
                stack.append(getattr(e, name, None))
    return xs, ys


@dataclass(frozen=True, slots=True)
class _Pair:
    when: str | None  # None: selecting; else the play the team runs
    a: str | None
    b: str | None
    orient: tuple[str | None, str | None]  # what view 1 and view 2 vote for
    keeper: int = 0  # running: the view that keeps


def describe_pair(w1: Witness, w2: Witness) -> str:
    """The two views in words: what they share and where they differ."""
    b1, b2 = w1.world.ball.pos, w2.world.ball.pos
    out = (f"robot 1 sees the ball at ({num(b1[0])}, {num(b1[1])}) m, robot 2 at "
           f"({num(b2[0])}, {num(b2[1])}) m")
    moved = [i for i, (o1, o2) in enumerate(zip(w1.world.opponents, w2.world.opponents,
                                                strict=False)) if o1.pos != o2.pos]
    if moved:
        out += f"; they see opponent{'s' if len(moved) > 1 else ''} " + ", ".join(
            map(str, moved)) + " apart"
    return out + f"; both: {describe_world(w1).split(' m, ', 1)[1]}"


class _Run:
    def __init__(self, views: Views, res: Resolved, pb: r.Playbook) -> None:
        self.views = views
        self.res = res
        self.pb = pb
        self.sel = SelectionTerms(views, res, pb)
        self.inv = [[views.e[v].expr(p.invariant) for p in self.sel.plays] for v in (0, 1)]
        self.cells = CELL_BUDGET
        self.pair_cells = PAIR_CELLS
        self.unknown: list[str] = []
        self._coords: tuple[set[Fraction], set[Fraction]] | None = None
        self._boxes: list[tuple[Fraction | None, ...]] | None = None

    # -- the pairs ------------------------------------------------------------------
    def pairs(self) -> tuple[list[tuple[_Pair, z3.ModelRef]], list[str]]:
        v, sel = self.views, self.sel
        out: list[tuple[_Pair, z3.ModelRef]] = []
        capped: list[str] = []
        # the big terms are asserted once, behind literals; blocked pairs too
        differ = v.lit(("differ", self.pb.name), sel.differ())
        guard = z3.Bool(f"__block_select_{self.pb.name}")
        while True:
            if len(out) >= MAX_PAIRS:
                capped.append("selecting")
                break
            m = self._model(lits=(v.skew, differ, guard))
            if m is None:
                break
            i, j = _int(m, sel.sel(0)), _int(m, sel.sel(1))
            a, b = sorted((i, j), key=lambda n: (n == 0, n))
            out.append((_Pair(None, sel.name(a), sel.name(b), (sel.name(i), sel.name(j))), m))
            v.s.add(z3.Implies(guard, z3.Not(self._pair_cond(a, b))))
        if not sel.live:
            return out, capped
        cur = z3.Int(f"__current_{self.pb.name}")
        keeper = z3.Bool(f"__keeper_{self.pb.name}")
        other = z3.If(keeper, sel.sel(1), sel.sel(0))
        keeps = v.lit(("keeps", self.pb.name), And(Or(
            [And(cur == i + 1, z3.If(keeper, self._keep(i, 0), self._keep(i, 1)))
             for i in sel.live]), other != cur))
        guard = z3.Bool(f"__block_keep_{self.pb.name}")
        n_keep = 0
        while True:
            if n_keep >= MAX_PAIRS:
                capped.append("running")
                break
            m = self._model(lits=(v.skew, keeps, guard))
            if m is None:
                break
            c = _int(m, cur)
            kv = 0 if z3.is_true(m.eval(keeper, model_completion=True)) else 1
            o = _int(m, sel.sel(1 - kv))
            name = sel.name(c)
            orient = (name, sel.name(o)) if kv == 0 else (sel.name(o), name)
            out.append((_Pair(name, name, sel.name(o), orient, kv), m))
            n_keep += 1
            v.s.add(z3.Implies(guard, z3.Not(And(cur == c, other == o))))
        return out, capped

    def _keep(self, i: int, keeper: int) -> z3.BoolRef:
        return And(self.inv[keeper][i], z3.Not(self.inv[1 - keeper][i]))

    def _model(self, *conds: Any, lits: tuple[Any, ...] = ()) -> z3.ModelRef | None:
        v = self.views
        v.finish()
        if conds:
            v.s.push()
        try:
            v.s.add(*conds)
            v.queries += 1
            res = v.s.check(*lits)
            if res == z3.unknown:
                self.unknown.append(v.s.reason_unknown())
                return None
            return v.s.model() if res == z3.sat else None
        finally:
            if conds:
                v.s.pop()

    def witness_model(self, need: z3.BoolRef) -> tuple[z3.ModelRef | None, frozenset[str]]:
        """A model of ``need`` for a witness pair, asking for as much as it can get of
        (in this order of giving up): the robots the pair does not need at their
        default spots (:meth:`Views.spots`), the other sensed values equal in both
        views (:meth:`Views.calm`), two active robots (:meth:`Views.two_voters`) and a
        placement a set-up can show (:meth:`Views.placeable`). What z3's unsat core
        blames is given up, a group at a time; ``None`` when ``need`` alone is unsat
        (or unknown). Also the names of the groups given up, but the spots. Witness
        choice only: the finding is the same either way."""
        v = self.views
        names = ["spots", "calm", "two_voters", "placeable"]
        groups = [v.spots(), [v.calm_lit()], [v.two_voters()], [v.placeable()]]
        lost: set[str] = set()
        for _ in range(len(groups) + 8):
            lits = [need] + [x for g in groups for x in g]
            v.finish()
            v.queries += 1
            res = v.s.check(*lits)
            if res == z3.sat:
                return v.s.model(), frozenset(lost)
            if res == z3.unknown:
                self.unknown.append(v.s.reason_unknown())
                return None, frozenset(lost)
            core = {str(c) for c in v.s.unsat_core()}
            hit = next((k for k, g in enumerate(groups) if any(str(x) in core for x in g)), None)
            if hit is None:
                return None, frozenset(lost)  # ``need`` alone is unsat
            if hit == 0:
                # the spots z3 blames go; the others stay asked for
                groups[0] = [x for x in groups[0] if str(x) not in core]
            else:
                groups[hit] = []
                lost.add(names[hit])
        return None, frozenset(lost)

    def _num(self, name: str | None) -> int:
        return 0 if name is None else self.sel.names.index(name) + 1

    def _pair_cond(self, a: int, b: int) -> z3.BoolRef:
        s0, s1 = self.sel.sel(0), self.sel.sel(1)
        both = Or(And(s0 == a, s1 == b), And(s0 == b, s1 == a))
        return both if self.sel.priority else And(both, self.sel.sets_differ())

    def cond(self, p: _Pair) -> z3.BoolRef:
        """The exact condition of the pair (either orientation)."""
        if p.when is None:
            return And(self.views.skew, self._pair_cond(self._num(p.a), self._num(p.b)))
        i = self._num(p.when) - 1
        o = self._num(p.b)
        return And(self.views.skew, Or(
            And(self._keep(i, 0), self.sel.sel(1) == o),
            And(self._keep(i, 1), self.sel.sel(0) == o)))

    def oriented(self, p: _Pair) -> z3.BoolRef:
        """The exact condition of the pair in its witness's orientation (view 1 votes
        ``p.orient[0]``; running: view ``p.keeper`` keeps), without the margin."""
        sel = self.sel
        n1, n2 = self._num(p.orient[0]), self._num(p.orient[1])
        if p.when is None:
            both = And(sel.sel(0) == n1, sel.sel(1) == n2)
            if not sel.priority:
                both = And(both, sel.sets_differ())
            return And(self.views.skew, both)
        i = self._num(p.when) - 1
        kv = p.keeper
        other = n2 if kv == 0 else n1
        return And(self.views.skew, self._keep(i, kv), sel.sel(1 - kv) == other)

    def near(self, m: z3.ModelRef) -> tuple[frozenset[int] | None, list[Any]]:
        """The plays that can apply within :data:`NEAR_M` of the model's two ball
        estimates (by their ball boxes, with the margin), and that neighbourhood as
        constraints on both views' balls; every play without a ball."""
        ball = self.views.ball
        if ball is None:
            return None, []
        pts = [_frac(m, self.views.e[v].state_var(ball)[i]) for v in (0, 1) for i in (0, 1)]
        if any(x is None for x in pts):
            return None, []
        x0, x1 = min(pts[0], pts[2]) - NEAR_M, max(pts[0], pts[2]) + NEAR_M  # type: ignore[type-var,operator]
        y0, y1 = min(pts[1], pts[3]) - NEAR_M, max(pts[1], pts[3]) + NEAR_M  # type: ignore[type-var,operator]
        cons: list[Any] = []
        for v in (0, 1):
            bx, by = self.views.e[v].state_var(ball)
            cons += [bx >= q(x0), bx <= q(x1), by >= q(y0), by <= q(y1)]
        d = DEFAULT_MARGIN_M
        if self._boxes is None:
            self._boxes = [ball_box(pl.precondition) for pl in self.sel.plays]
        near = frozenset(i for i, bb in enumerate(self._boxes)
                         if _meets(bb, (x0 - d, x1 + d, y0 - d, y1 + d)))
        return near, cons

    def robust(self, p: _Pair, near: frozenset[int] | None = None) -> z3.BoolRef:
        """The pair, in its witness's orientation, with every atom at the margin (of
        the ``near`` plays' preconditions: the others cannot apply there)."""
        sel = self.sel
        n1, n2 = self._num(p.orient[0]), self._num(p.orient[1])
        if p.when is None:
            parts = [sel.robust_sel(0, n1, near), sel.robust_sel(1, n2, near)]
            if not sel.priority:
                parts.append(sel.robust_sets_differ(near))
            return And(self.views.skew, *parts, *self.views.robust_domain())
        i = self._num(p.when) - 1
        kv = p.keeper
        play = sel.plays[i]
        encs = self.views.e
        other = n2 if kv == 0 else n1
        return And(self.views.skew, encs[kv].robust(play.invariant),
                      encs[1 - kv].robust(play.invariant, positive=False),
                      sel.robust_sel(1 - kv, other, near), *self.views.robust_domain())

    # -- the share ------------------------------------------------------------------
    def share(self, p: _Pair, field: Rect | None) -> tuple[Fraction | None, int]:
        at = self.views.ball_at()
        if field is None or at is None:
            return None, 0
        st = self.views.settings
        err = self.views.ball.sensed_error if self.views.ball is not None else None
        e1 = st.k * err if err is not None else Fraction(0)
        e2 = e1 + (st.ball_travel_m if err is not None else Fraction(0))
        box = list(field)
        involved = [p.a, p.b] if p.when is None else [p.b]
        for name in involved:
            if name is None:
                continue
            bb = ball_box(self.res.plays[name].precondition)
            _clip(box, bb, e2)
        if p.when is not None:
            _clip(box, ball_box(self.res.plays[p.when].invariant), e2)
        if box[0] >= box[1] or box[2] >= box[3]:
            return Fraction(0), 0
        if self._coords is None:
            self._coords = _coords([pl.precondition for pl in self.sel.plays]
                                   + [pl.invariant for pl in self.sel.plays])
        xs0, ys0 = self._coords
        xs = sorted({c + d for c in xs0 for d in (e2, -e2)})
        ys = sorted({c + d for c in ys0 for d in (e2, -e2)})
        cond = self.views.lit(("pair", self.pb.name, p), self.cond(p))
        cells = [0]
        self.pair_cells = PAIR_CELLS
        area = self._area(cond, at, (box[0], box[1], box[2], box[3]), xs, ys, cells)
        fa = (field[1] - field[0]) * (field[3] - field[2])
        return area / fa, cells[0]

    def _area(self, cond: Any, at: Any, box: Rect, xs: list[Fraction], ys: list[Fraction],
              cells: list[int]) -> Fraction:
        x0, x1, y0, y1 = box
        ix = [c for c in xs if x0 < c < x1]
        iy = [c for c in ys if y0 < c < y1]
        whole = (x1 - x0) * (y1 - y0)
        if (not ix and not iy) or self.cells <= 0 or self.pair_cells <= 0:
            cells[0] += 1
            return whole
        if len(ix) >= len(iy):
            c = ix[len(ix) // 2]
            halves = [(x0, c, y0, y1), (c, x1, y0, y1)]
        else:
            c = iy[len(iy) // 2]
            halves = [(x0, x1, y0, c), (x0, x1, c, y1)]
        total = Fraction(0)
        for h in halves:
            self.cells -= 1
            self.pair_cells -= 1
            res = self.views.check(at[0] >= q(h[0]), at[0] <= q(h[1]),
                                   at[1] >= q(h[2]), at[1] <= q(h[3]), lits=(cond,))
            if res == z3.unsat:
                continue
            if res == z3.unknown:
                cells[0] += 1
                total += (h[1] - h[0]) * (h[3] - h[2])
                continue
            total += self._area(cond, at, h, xs, ys, cells)
        return total


def _clip(box: list[Fraction], bb: tuple[Fraction | None, ...], d: Fraction) -> None:
    if bb[0] is not None:
        box[0] = max(box[0], bb[0] - d)
    if bb[1] is not None:
        box[1] = min(box[1], bb[1] + d)
    if bb[2] is not None:
        box[2] = max(box[2], bb[2] - d)
    if bb[3] is not None:
        box[3] = min(box[3], bb[3] + d)


def _meets(bb: tuple[Fraction | None, ...], box: Rect) -> bool:
    """Whether a ball box (``None``: unbounded) meets ``box``."""
    return not ((bb[1] is not None and bb[1] < box[0]) or (bb[0] is not None and bb[0] > box[1])
                or (bb[3] is not None and bb[3] < box[2])
                or (bb[2] is not None and bb[2] > box[3]))


def _frac(m: z3.ModelRef, t: Any) -> Fraction | None:
    v = m.eval(t, model_completion=True)
    if z3.is_rational_value(v):
        return Fraction(v.numerator_as_long(), v.denominator_as_long())
    return None


def _int(m: z3.ModelRef, t: Any) -> int:
    return int(m.eval(t, model_completion=True).as_long())


def _vote(name: str | None) -> str:
    return f"`{name}`" if name is not None else "no play"


def consensus_fragility(views: Views, res: Resolved, pb: r.Playbook) -> tuple[
        list[Finding], list[str]]:
    """The ``consensus-fragility`` findings of one playbook, and the reasons of the
    queries z3 could not decide."""
    run = _Run(views, res, pb)
    pairs, capped = run.pairs()
    field = field_rect(res)
    st = views.settings
    out: list[Finding] = []
    sensed = ", ".join(f"{n} ({num(e)})" for n, e in views.sensed()) or "nothing"
    how = (f"each robot's sensed values within {num(st.k)} standard errors of the truth "
           f"(sensed: {sensed}), a {num(st.clock_skew_s * 1000)} ms clock skew at up to "
           f"{num(st.ball_speed_mps)} m/s for the ball")
    for p, m in sorted(pairs, key=lambda pm: (pm[0].when is not None, run._num(pm[0].when),
                                              run._num(pm[0].a) or 10 ** 6,
                                              run._num(pm[0].b) or 10 ** 6)):
        near, around = run.near(m)
        robust = views.lit(("robust", pb.name, p), And(run.robust(p, near), *around))
        rm, lost = run.witness_model(robust)
        if rm is not None and lost:
            # the margin was asked for near the first pair only: a placeable pair at the
            # margin may lie elsewhere (the whole condition, every play at the margin)
            wide = views.lit(("robust-wide", pb.name, p), run.robust(p, None))
            rw, lost_w = run.witness_model(wide)
            if rw is not None and len(lost_w) < len(lost):
                rm, lost = rw, lost_w
        boundary = rm is None
        if rm is None:
            rm, lost = run.witness_model(views.lit(("oriented", pb.name, p), run.oriented(p)))
        mm = m if rm is None else rm
        w1, w2 = views.witnesses(mm, boundary)
        # where the ball really is, when the model places it (Views.placeable): the
        # set-up puts the ball there, each robot's estimate near it
        truth = (views.truth_of(mm) if rm is not None and "placeable" not in lost
                 else None)
        share, ncells = run.share(p, field)
        over = share is not None and share > st.warn_share
        first = p.a if p.a is not None else p.b
        assert first is not None
        span = res.plays[first].span
        if p.when is None:
            what = f"one robot can select {_vote(p.a)} while another selects {_vote(p.b)}"
        else:
            what = (f"while the team runs `{p.when}`, one robot keeps it (its invariant "
                    f"holds) while another's fails and it votes for {_vote(p.b)}")
        where = ("" if share is None else
                 f"; it can happen with the ball in at most {num(share * 100)} % of the field")
        notes = [f"witness pair: {describe_pair(w1, w2)}",
                 f"robot 1 votes for {_vote(p.orient[0])}, robot 2 for {_vote(p.orient[1])}",
                 f"assumed: {how}"]
        if share is not None:
            notes.append(f"share: an upper bound over {ncells} cell{'s' if ncells != 1 else ''} "
                         "of the field that z3 could not exclude (field area the denominator)")
        plays = tuple(n for n in (p.a, p.b) if n is not None)
        related = tuple(Related(res.plays[n].span, f"`{n}` is selected by one robot")
                        for n in plays[1:] if res.plays[n].span is not None)
        out.append(make(
            "consensus-fragility", span,
            f"two robots can disagree in `{pb.name}`: {what}, their views differing only by "
            f"sensing noise and clock skew{where}",
            plays=plays, witness=w1, pair=(w1, w2), notes=tuple(notes), related=related,
            severity=Severity.WARNING if over else None,
            data={"playbook": pb.name, "selection": pb.selection.value,
                  "when": "selecting" if p.when is None else f"running {p.when}",
                  "running": p.when, "pair": [p.a, p.b], "votes": list(p.orient),
                  "share": None if share is None else float(share),
                  "share_method": "bounded: an upper bound from cells z3 could not exclude",
                  "share_cells": ncells, "boundary_only": boundary,
                  "settings": st.to_json(),
                  **({} if truth is None else {"truth_ball": list(truth)})},
            key=f"{pb.name}:{'select' if p.when is None else 'run:' + p.when}:"
                f"{p.a or '-'}:{p.b or '-'}"))
    for way in capped:
        out.append(make(
            "consensus-fragility", pb.span,
            f"`{pb.name}` has more than {MAX_PAIRS} disagreeing pairs ({way}); only the first "
            f"{MAX_PAIRS} are reported", plays=(), data={"playbook": pb.name, "capped": way},
            key=f"{pb.name}:capped:{way}"))
    return out, run.unknown
