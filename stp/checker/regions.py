"""Coverage gaps as regions a person can picture (``docs/checker.md``, "coverage-gap").

A gap region is a set of boxes over the ball position together with the values of
the discrete atoms (possession, game state, number of play robots, free
predicates). It is found from a witness state:

1. z3 finds a settled state (at the margin where one exists) in which no play
   applies (and the playbook's ``coverage`` requirement holds, if it has one);
2. the field is cut into cells at every coordinate the conditions mention (zone
   corners, disc extents, compared constants); the cells in which no play applies,
   the witness's other values kept, are merged into boxes;
3. each discrete atom is widened to the values under which the same cells are in
   the gap;
4. each box is then checked by z3 *for every value of the other variables*: a box
   z3 proves is marked ``exact``, the others ``approximate``;
5. the region's discrete values are blocked and the search goes on, up to
   :data:`MAX_REGIONS` regions.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Any

import z3

from stp.diagnostics import Related, Severity
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.semantics.context import Context, EvalError
from stp.semantics.fast import compile_expr
from stp.semantics.plays import play_robots
from stp.world import BallState, GameState, Possession, RobotState, WorldState

from .boxes import BallFilter
from .context import Analysis
from .encode import q
from .findings import Finding, make
from .show import num
from .witness import Witness, describe_world
from .z3fast import And, Or

__all__ = ["gap_regions", "Region", "Box", "MAX_REGIONS", "MAX_CUTS"]

MAX_REGIONS = 6
"""How many gap regions one playbook reports (the finding says when there are more)."""

MAX_CUTS = 128
"""At most this many cuts per axis (evenly thinned beyond). Below it every cell is
atomic: no condition's boundary crosses it, so its centre speaks for all of it.
(It was 48; a 200-play playbook on a 0.5 m grid needs about 50 per axis, and
thinned cells made the search report one region again and again.)"""

MAX_COMBOS = 16
"""Widening an atom checks at most this many combinations of the values kept so far."""


@dataclass(frozen=True, slots=True)
class Box:
    """A box of ball positions; ``exact``: z3 proved every point of it in the gap."""

    x0: Fraction
    x1: Fraction
    y0: Fraction
    y1: Fraction
    exact: bool

    def words(self) -> str:
        """``x 2..7 m, y 0..11 m``."""
        return f"x {num(self.x0)}..{num(self.x1)} m, y {num(self.y0)}..{num(self.y1)} m"

    def to_json(self) -> dict[str, Any]:
        """As JSON."""
        return {"x": [float(self.x0), float(self.x1)], "y": [float(self.y0), float(self.y1)],
                "exact": self.exact}


@dataclass(frozen=True, slots=True)
class Region:
    """A gap region: boxes over the ball position and the values of the other atoms
    (``None``: any value)."""

    boxes: tuple[Box, ...]
    atoms: tuple[tuple[str, tuple[str, ...] | None], ...]

    def words(self) -> str:
        """The region in words."""
        parts = []
        if self.boxes:
            parts.append("ball in " + " or ".join(b.words() + ("" if b.exact else " (approx.)")
                                                  for b in self.boxes))
        for name, vals in self.atoms:
            parts.append(f"{name} any" if vals is None else f"{name} {' or '.join(vals)}")
        return ", ".join(parts)

    def to_json(self) -> dict[str, Any]:
        """As JSON."""
        return {"boxes": [b.to_json() for b in self.boxes],
                "atoms": {n: (None if v is None else list(v)) for n, v in self.atoms},
                "words": self.words()}


def _ball_var(res: Any) -> r.StateVar | None:
    for sv in res.state.values():
        if isinstance(sv, r.StateVar) and sv.binding == "ball.pos":
            return sv
    return None


def _walk(e: Any, seen: set[int]) -> Iterable[Any]:
    if e is None or isinstance(e, str | int | float | bool | Fraction) or id(e) in seen:
        return
    if isinstance(e, tuple):
        for x in e:
            yield from _walk(x, seen)
        return
    seen.add(id(e))
    yield e
    for name in getattr(e, "__slots__", ()):
        if name != "span":
            yield from _walk(getattr(e, name, None), seen)


def _cuts(exprs: list[Any], lo: tuple[Fraction, Fraction], hi: tuple[Fraction, Fraction]
          ) -> tuple[list[Fraction], list[Fraction], list[tuple[Fraction, ...]]]:
    xs: set[Fraction] = {lo[0], hi[0]}
    ys: set[Fraction] = {lo[1], hi[1]}
    curved: list[tuple[Fraction, ...]] = []  # bounding boxes of non-axis-aligned atoms
    seen: set[int] = set()
    for node in _walk(tuple(exprs), seen):
        if isinstance(node, r.Polygon) and node.constant:
            pts = [v.value for v in node.vertices if isinstance(v, r.Const)]
            for (x, y) in pts:  # type: ignore[misc]
                xs.add(x)
                ys.add(y)
            n = len(pts)
            if any(pts[i][0] != pts[(i + 1) % n][0] and pts[i][1] != pts[(i + 1) % n][1]  # type: ignore[index]
                   for i in range(n)):
                curved.append((min(p[0] for p in pts), max(p[0] for p in pts),  # type: ignore[index]
                               min(p[1] for p in pts), max(p[1] for p in pts)))  # type: ignore[index]
        elif isinstance(node, r.Disc) and node.constant:
            assert isinstance(node.center, r.Const) and isinstance(node.radius, r.Const)
            cval, rval = node.center.value, node.radius.value
            assert isinstance(cval, tuple) and isinstance(rval, Fraction)
            (cx, cy), rad = cval, rval
            xs.update((cx - rad, cx + rad, cx))
            ys.update((cy - rad, cy + rad, cy))
            curved.append((cx - rad, cx + rad, cy - rad, cy + rad))
        elif isinstance(node, r.Compare):
            for side in (node.left, node.right):
                if isinstance(side, r.Const) and isinstance(side.value, Fraction):
                    xs.add(side.value)
                    ys.add(side.value)
    xl = sorted(x for x in xs if lo[0] <= x <= hi[0])
    yl = sorted(y for y in ys if lo[1] <= y <= hi[1])
    return _thin(xl), _thin(yl), curved


def _thin(v: list[Fraction]) -> list[Fraction]:
    if len(v) <= MAX_CUTS:
        return v
    step = (len(v) - 1) / (MAX_CUTS - 1)
    return sorted({v[round(i * step)] for i in range(MAX_CUTS)})


def _field_bounds(an: Analysis) -> tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]]:
    """The ball's range from the domain constraints (z3: min and max of each axis)."""
    ball = _ball_var(an.res)
    assert ball is not None
    bx, by = an.enc.state_var(ball)
    out = []
    for v in (bx, by):
        for sense in ("min", "max"):
            opt = z3.Optimize()
            opt.set("timeout", an.timeout_ms)
            opt.add(an.enc.domain())
            h = opt.minimize(v) if sense == "min" else opt.maximize(v)
            if opt.check() == z3.sat:
                val = opt.lower(h) if sense == "min" else opt.upper(h)
                if z3.is_rational_value(val):
                    out.append(Fraction(val.numerator_as_long(), val.denominator_as_long()))
                    continue
            out.append(Fraction(-20) if sense == "min" else Fraction(20))
    return (out[0], out[2]), (out[1], out[3])


class _Gap:
    """``in_gap(world, facts)`` by the fast evaluator (the cell maps), for the witness's
    context."""

    def __init__(self, an: Analysis, plays: list[r.Play], coverage: r.Expr | None) -> None:
        self.an = an
        self.plays = [(p, compile_expr(p.precondition)) for p in plays]
        self.filter = BallFilter([p.precondition for p in plays])
        self.cov = compile_expr(coverage) if coverage is not None else None
        self.cons = [compile_expr(c.expr) for c in an.res.constraints]
        self._decide: tuple[Witness, Any] | None = None

    def __call__(self, w: Witness, world: WorldState) -> bool:
        last = self._decide
        if last is None or last[0] is not w:  # the witness's decisions, once per witness
            last = self._decide = (w, w.context().decide)
        ctx = Context(world, settled=True, facts=dict(w.facts), locals=dict(w.locals),
                      decide=last[1])
        try:
            if not all(c(ctx) for c in self.cons):
                return False
            if self.cov is not None and not self.cov(ctx):
                return False
            n = len(play_robots(self.an.res, world))
            plays = self.plays
            # the plays clearly away from the ball are false there: not evaluated
            return not any(plays[i][0].min_robots <= n <= plays[i][0].max_robots
                           and plays[i][1](ctx) for i in self.filter.candidates(world.ball.pos))
        except EvalError:
            return False


WORLD_FIELDS = ("t_s", "ball", "own", "opponents", "possession", "game")
BALL_FIELDS = ("pos", "vel", "age_s")
"""The fields of :class:`~stp.world.WorldState` and :class:`~stp.world.BallState`
that :func:`_ball_at` copies (a test checks they are all of them)."""


def _with_ball(world: WorldState, x: Fraction, y: Fraction) -> WorldState:
    return _ball_at(world, float(x), float(y))


def _ball_at(world: WorldState, x: float, y: float) -> WorldState:
    """``replace(world, ball=replace(world.ball, pos=(x, y)))`` by the constructors:
    ``dataclasses.replace`` took most of the cell maps' time (a map evaluates the gap
    at every cell's centre, for the witness and for each atom value tried)."""
    b = world.ball
    return WorldState(world.t_s, BallState((x, y), b.vel, b.age_s), world.own,
                      world.opponents, world.possession, world.game)


def _with_active(world: WorldState, n: int) -> WorldState:
    own = tuple(replace(rb, active=i < n) for i, rb in enumerate(world.own))
    return replace(world, own=own)


def _cell_map(gap: _Gap, w: Witness, world: WorldState, xs: list[Fraction],
              ys: list[Fraction]) -> frozenset[tuple[int, int]]:
    out = set()
    for j in range(len(ys) - 1):
        cy = float((ys[j] + ys[j + 1]) / 2)
        for i in range(len(xs) - 1):
            cx = float((xs[i] + xs[i + 1]) / 2)
            if gap(w, _ball_at(world, cx, cy)):
                out.add((i, j))
    return frozenset(out)


def _merge(cells: frozenset[tuple[int, int]], xs: list[Fraction], ys: list[Fraction]
           ) -> list[tuple[int, int, int, int]]:
    """Cells to boxes ``(i0, i1, j0, j1)`` (cell index ranges, inclusive): runs along
    x, then runs of equal runs along y."""
    runs: dict[int, list[tuple[int, int]]] = {}
    for j in range(len(ys) - 1):
        i = 0
        while i < len(xs) - 1:
            if (i, j) in cells:
                i0 = i
                while i + 1 < len(xs) - 1 and (i + 1, j) in cells:
                    i += 1
                runs.setdefault(j, []).append((i0, i))
            i += 1
    boxes: list[tuple[int, int, int, int]] = []
    open_: dict[tuple[int, int], int] = {}
    for j in range(len(ys) - 1):
        cur = set(runs.get(j, []))
        for run in list(open_):
            if run not in cur:
                boxes.append((run[0], run[1], open_.pop(run), j - 1))
        for run in sorted(cur):
            open_.setdefault(run, j)
    for run, j0 in open_.items():
        boxes.append((run[0], run[1], j0, len(ys) - 2))
    return sorted(boxes, key=lambda b: (b[2], b[0]))


def _atoms(an: Analysis, w: Witness) -> list[tuple[str, list[tuple[str, Any]], Any]]:
    """The discrete atoms: (name, [(label, world-or-facts change)], current label)."""
    res, world = an.res, w.world
    out: list[tuple[str, list[tuple[str, Any]], Any]] = []
    for sv in res.state.values():
        if isinstance(sv, r.StateVar) and sv.ty.kind == "enum":
            members = res.enums.get(sv.ty.enum or "", ())
            if sv.binding == "possession":
                out.append(("possession", [(m, ("possession", m)) for m in members],
                            world.possession.value))
            elif sv.binding == "game":
                out.append(("game", [(m, ("game", m)) for m in members], world.game.value))
    if res.team.own:
        out.append(("robots active", [(str(n), ("active", n)) for n in range(1, res.team.own + 1)],
                    str(world.n_own_active)))
    for k, v in sorted(w.facts.items()):
        out.append((k, [("true", ("fact", k, True)), ("false", ("fact", k, False))],
                    "true" if v else "false"))
    return out


def _apply(w: Witness, world: WorldState, change: Any) -> tuple[Witness, WorldState]:
    kind = change[0]
    if kind == "possession":
        return w, replace(world, possession=Possession(change[1]))
    if kind == "game":
        return w, replace(world, game=GameState(change[1]))
    if kind == "active":
        return w, _with_active(world, change[1])
    facts = dict(w.facts)
    facts[change[1]] = change[2]
    return replace(w, facts=facts), world


def _atom_cond(an: Analysis, name: str, labels: tuple[str, ...]) -> z3.BoolRef:
    res, enc = an.res, an.enc
    if name in ("possession", "game"):
        for sv in res.state.values():
            if isinstance(sv, r.StateVar) and sv.binding == name:
                v = enc.state_var(sv)
                idx = enc.enum_index[sv.ty.enum or ""]
                return Or([v == idx[m] for m in labels])
    if name == "robots active":
        n = enc.active_count(ir.Collection.OWN)
        return Or([n == int(k) for k in labels])
    for key, var in enc.free_items():
        if key[0] == "pred" and key[1].name == name:
            return Or([var if lab == "true" else z3.Not(var) for lab in labels])
    return z3.BoolVal(True)


def gap_regions(an: Analysis, pb: r.Playbook, plays: list[r.Play]) -> list[Finding]:
    """The ``coverage-gap`` (and ``boundary-only``) findings of a playbook."""
    enc, s = an.enc, an.solver
    cov = pb.coverage
    gap = And(*[z3.Not(an.applies(p)) for p in plays],
                 *([enc.expr(cov)] if cov is not None else []))
    robust = And(*[an.applies_robust(p, positive=False) for p in plays],
                    *([enc.robust(cov)] if cov is not None else []))
    if cov is not None:
        severity, why = Severity.ERROR, "the playbook's `coverage` requirement holds and "
    elif pb.default_play is not None:
        severity, why = Severity.NOTE, ""
    else:
        severity, why = Severity.WARNING, ""
    ball = _ball_var(an.res)
    bounds = _field_bounds(an) if ball is not None else None
    gapf = _Gap(an, plays, cov)
    exprs = [p.precondition for p in plays] + ([cov] if cov is not None else [])
    out: list[Finding] = []
    blocks: list[z3.BoolRef] = []
    regions: list[tuple[Region, Witness]] = []
    more = False
    while True:
        ans = s.find(And(gap, *blocks), And(robust, *blocks))
        if not ans.sat:
            break
        if len(regions) == MAX_REGIONS:
            more = True
            break
        w = ans.witness
        assert w is not None
        region, extra = _region(an, w, gapf, exprs, bounds, ball, cov)
        regions.append((region, w))
        if extra is not None:
            blocks.append(z3.Not(extra))
        atom_conds = [_atom_cond(an, n, v) for n, v in region.atoms if v is not None]
        exact = [b for b in region.boxes if b.exact]
        if exact and ball is not None:
            bx, by = an.enc.state_var(ball)
            atom_conds.append(Or([And(bx >= q(b.x0), bx <= q(b.x1), by >= q(b.y0),
                                            by <= q(b.y1)) for b in exact]))
        if not atom_conds:
            break
        blocks.append(z3.Not(And(atom_conds)))
    for k, (region, w) in enumerate(regions):
        check = "boundary-only" if w.boundary_only else "coverage-gap"
        sev = Severity.NOTE if w.boundary_only else severity
        if pb.default_play is not None and cov is None:
            tail = f"; the default play `{pb.default_play}` runs there"
        elif cov is not None:
            tail = " (a state the playbook's `coverage` requirement must cover)"
        else:
            tail = " and the playbook has no default play"
        msg = (f"no play of `{pb.name}` applies when {why}{region.words()}{tail}")
        span = pb.span or (plays[0].span if plays else None)
        out.append(make(
            check, span, msg, plays=tuple(p.name for p in plays), witness=w, severity=sev,
            notes=(f"witness: {describe_world(w)}",) + (
                (f"more gap regions exist than the {MAX_REGIONS} listed",) if more and
                k == len(regions) - 1 else ()),
            related=tuple(Related(p.span, f"`{p.name}` does not apply") for p in plays[:3]),
            data={"region": region.to_json(), "more": more, "playbook": pb.name},
            key=f"gap{k}"))
    return out


def _region(an: Analysis, w: Witness, gapf: _Gap, exprs: list[Any], bounds: Any,
            ball: r.StateVar | None, cov: r.Expr | None) -> tuple[Region, Any]:
    world = w.world
    xs = ys = [Fraction(0)]
    base_cells: frozenset[tuple[int, int]] = frozenset()
    if bounds is not None:
        xs, ys, _curved = _cuts(exprs, bounds[0], bounds[1])
        base_cells = _cell_map(gapf, w, world, xs, ys)

    centres = [((i, j), (xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2)
               for j in range(len(ys) - 1) for i in range(len(xs) - 1)]
    # cells on the base map's edges first: a change shows there soonest
    centres.sort(key=lambda c: (c[0] in base_cells) == ((c[0][0] + 1, c[0][1]) in base_cells))

    fcentres = [(cell in base_cells, float(cx), float(cy)) for cell, cx, cy in centres]

    def same(w2: Witness, world2: WorldState) -> bool:
        if bounds is None:
            return gapf(w2, world2)
        return all(gapf(w2, _ball_at(world2, cx, cy)) == in_base for in_base, cx, cy in fcentres)

    merged = _merge(base_cells, xs, ys) if bounds is not None and ball is not None else []
    raw = merged[:8]
    some_play = Or(*[an.applies(p) for p, _f in gapf.plays],
                      *([] if cov is None else [z3.Not(an.enc.expr(cov))]))
    atom_list = _atoms(an, w)
    fixed = [_atom_cond(an, n, (cur,)) for n, _o, cur in atom_list]
    boxes: list[Box] = []
    interiors: list[Any] = []
    if raw:
        assert ball is not None
        bx, by = an.enc.state_var(ball)
        for i0, i1, j0, j1 in raw:
            box = (xs[i0], xs[i1 + 1], ys[j0], ys[j1 + 1])
            inside = And(bx > q(box[0]), bx < q(box[1]), by > q(box[2]), by < q(box[3]))
            exact = _proved(an, inside, *fixed, some_play)
            boxes.append(Box(*box, exact=exact))
            if exact:
                interiors.append(inside)
    atoms: list[tuple[str, tuple[str, ...] | None]] = []
    if interiors or bounds is None:
        # widen one atom at a time with z3: a value is kept when, for it, every
        # value already kept of the earlier atoms and the witness's values of the
        # later ones, no play applies anywhere in the exact boxes (for any value of
        # the other variables)
        where = Or(interiors) if interiors else z3.BoolVal(True)
        kept_conds: list[Any] = []
        for k, (name, options, current) in enumerate(atom_list):
            keep = [current]
            for lab, _ch in options:
                if lab == current:
                    continue
                if _proved(an, where, *kept_conds, _atom_cond(an, name, (lab,)),
                           *fixed[k + 1:], some_play):
                    keep.append(lab)
            order = [lab for lab, _ch in options]
            keep_t = tuple(sorted(keep, key=order.index))
            kept_conds.append(_atom_cond(an, name, keep_t))
            atoms.append((name, None if len(keep_t) == len(options) else keep_t))
        boxes = [b for b in boxes if b.exact] or boxes
    else:
        atoms = _widen_by_cells(an, w, world, atom_list, same)
    # the gap boxes beyond the listed ones: when z3 proves them all in the gap (for
    # the witness's values of the discrete atoms), the search blocks them too, so
    # that a later witness does not land in them and repeat this region
    extra = None
    if len(merged) > len(raw) and interiors:
        assert ball is not None
        bx, by = an.enc.state_var(ball)
        rest = [(xs[i0], xs[i1 + 1], ys[j0], ys[j1 + 1]) for i0, i1, j0, j1 in merged[len(raw):]]
        inside_rest = Or([And(bx > q(b[0]), bx < q(b[1]), by > q(b[2]), by < q(b[3]))
                             for b in rest])
        closed = Or([And(bx >= q(b[0]), bx <= q(b[1]), by >= q(b[2]), by <= q(b[3]))
                        for b in rest])
        wide = [_atom_cond(an, n, v) for n, v in atoms if v is not None]
        if _proved(an, inside_rest, *wide, some_play):  # for the region's values
            extra = And(*wide, closed)
        elif _proved(an, inside_rest, *fixed, some_play):  # for the witness's values
            extra = And(*fixed, closed)
    return Region(tuple(boxes), tuple(atoms)), extra


def _proved(an: Analysis, *conds: Any) -> bool:
    """Whether ``conds`` together are unsatisfiable (``False`` when undecided)."""
    try:
        return not an.solver.sat(*conds)
    except Exception:  # noqa: BLE001 - an undecided query proves nothing
        return False


def _widen_by_cells(an: Analysis, w: Witness, world: WorldState, atom_list: Any,
                    same: Any) -> list[tuple[str, tuple[str, ...] | None]]:
    """Widen the atoms by the cell maps (when z3 proved no box exact): a value is kept
    when the cells are the same for it and every combination of the values already
    kept (beyond MAX_COMBOS combinations a value is not widened)."""
    atoms: list[tuple[str, tuple[str, ...] | None]] = []
    kept: list[list[Any]] = []
    for name, options, current in atom_list:
        cur_change = next(ch for lab, ch in options if lab == current)
        keep = [current]
        changes = [cur_change]
        for lab, ch in options:
            if lab == current:
                continue
            combos = list(itertools.islice(itertools.product(*kept), MAX_COMBOS + 1))
            if len(combos) > MAX_COMBOS:
                continue
            ok = True
            for combo in combos:
                w2, world2 = w, world
                for c in (*combo, ch):
                    w2, world2 = _apply(w2, world2, c)
                if not same(w2, world2):
                    ok = False
                    break
            if ok:
                keep.append(lab)
                changes.append(ch)
        kept.append(changes)
        order = [lab for lab, _ch in options]
        keep_t = tuple(sorted(keep, key=order.index))
        atoms.append((name, None if len(keep_t) == len(options) else keep_t))
    return atoms


_ = RobotState
