"""``stp diff OLD NEW``: the situations in which the team now selects another play
(``docs/checker.md``, "stp diff").

Both versions are resolved separately; their state variables have the same names
(the same vocabulary), so one z3 encoding speaks about both. The selected play of
a priority playbook is the first applicable one (``None``: none applies, the
default play runs); of a weighted playbook, the set of applicable plays (the
weighted choice draws from it). A change is a settled state in which the two
selections differ; for each change the checker reports ``was``, ``now``, a witness
(at the margin where one exists) and the region of ball positions (the other
values as in the witness) in which the same change holds, as boxes over the
field's cells. Changes are blocked one (was, now) pair at a time, at most
:data:`MAX_CHANGES`.

Each witness is searched at the margin first (every atom of both versions' play
conditions at least the default margin from its boundary), else it lies on a
boundary (``boundary_only``); it is confirmed by the reference and the fast
evaluator (:func:`confirm_change`). The region's cells are tested by the fast
evaluator at their centres, the witness's other values (possession, game state,
robots, free predicates) kept; they are listed in the region's ``kept``.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Any

import z3

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.semantics.context import Context
from stp.semantics.plays import applicable, play_robots

from . import boxform
from .boxes import BallFilter
from .context import Analysis
from .regions import _ball_var, _cuts, _field_bounds, _merge, _with_ball
from .show import num
from .witness import Witness, describe_world
from .z3fast import And, Or

__all__ = ["Change", "diff_resolved", "MAX_CHANGES", "selected", "confirm_change",
           "kept_values"]

MAX_CHANGES = 12
"""At most this many changes are reported (the JSON says when there are more)."""


@dataclass(frozen=True, slots=True)
class Change:
    """One change: what was selected, what is now, where, and a witness."""

    was: str
    now: str
    boxes: tuple[tuple[Fraction, Fraction, Fraction, Fraction], ...]
    witness: Witness
    kept: tuple[tuple[str, Any], ...] = ()
    """The witness's values the boxes keep (possession, game, play robots, facts)."""

    def words(self) -> str:
        """The region in words."""
        b = " or ".join(f"x {num(x0)}..{num(x1)} m, y {num(y0)}..{num(y1)} m"
                        for x0, x1, y0, y1 in self.boxes)
        where = f"ball in {b}" if b else "(no ball region)"
        if self.kept:
            where += ", with " + ", ".join(f"{k} {_word(v)}" for k, v in self.kept)
        return where

    def to_json(self) -> dict[str, Any]:
        """As JSON (``docs/checker.schema.json``, ``$defs/diff``)."""
        return {"was": self.was, "now": self.now, "region": {
            "words": self.words(),
            "boxes": [{"x": [float(a), float(b)], "y": [float(c), float(d)]}
                      for a, b, c, d in self.boxes],
            "kept": dict(self.kept)},
            "witness": self.witness.to_json(), "witness_words": describe_world(self.witness)}


def _word(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def kept_values(res: Resolved, w: Witness) -> tuple[tuple[str, Any], ...]:
    """The values of a witness that a change's ball region keeps."""
    world = w.world
    out: list[tuple[str, Any]] = [("possession", world.possession.value),
                                  ("game", world.game.value),
                                  ("play robots", len(play_robots(res, world)))]
    out += [(k, v) for k, v in sorted(w.facts.items())]
    return tuple(out)


def _playbook(res: Resolved) -> r.Playbook:
    own = [pb for pb in res.playbooks.values() if pb.implied or (
        pb.span is not None and not str(pb.span.file).startswith("<stp>"))]
    return own[-1] if own else res.playbook()


def selected(res: Resolved, pb: r.Playbook, ctx: Context, flt: BallFilter | None = None,
             forms: list[boxform.Form | None] | None = None, exact: bool = True) -> str:
    """The selection on a state, by the reference evaluator (``exact``) or the fast
    one: the first applicable play (priority) or the applicable set (weights);
    ``default`` when none applies.
    ``flt`` (a :class:`~stp.checker.boxes.BallFilter` over the playbook's plays'
    preconditions, in order) skips the plays that are false at this ball position
    (clearly outside their ball box), which gives the same selection; ``forms``
    (their box forms, ``stp.checker.boxform``) reads a box-form play's
    applicability exactly off its factors, on a settled state."""
    n = len(play_robots(res, ctx.world))
    order = range(len(pb.plays)) if flt is None else flt.candidates(ctx.world.ball.pos)
    first = pb.selection == ir.SelectionMode.PRIORITY
    names = []
    for i in order:
        name = pb.plays[i][0]
        hit = None
        if forms is not None and forms[i] is not None and ctx.settled:
            hit = boxform.applies_at(forms[i], ctx.world, n)  # type: ignore[arg-type]
        if hit is None:
            hit = applicable(res.plays[name], n, ctx, exact=exact)
        if hit:
            if first:  # priority: the first applicable play; the rest are not read
                return name
            names.append(name)
    return _label(pb, names)


def _label(pb: r.Playbook, names: list[str]) -> str:
    """The selection label of the applicable plays ``names`` (in playbook order)."""
    if not names:
        return f"default ({pb.default_play})" if pb.default_play else "none"
    if pb.selection == ir.SelectionMode.PRIORITY:
        return names[0]
    return " | ".join(names)


def _painted(res: Resolved, pb: r.Playbook, forms: list[boxform.Form | None], ctx: Context,
             xs: list[Fraction], ys: list[Fraction]) -> list[list[str]] | None:
    """The selection at the centre of every cell (``[j][i]``: between ``ys[j]``,
    ``ys[j + 1]`` and ``xs[i]``, ``xs[i + 1]``) with the ball moved there and the rest
    of ``ctx`` kept, as :func:`selected` with the box forms gives it, when every play
    is in box form: the factors other than the ball are read once
    (:func:`boxform.applies_at` of the form without its box), and each applying play
    paints the cells whose centre (the float the moved ball holds, read exactly) lies
    in its closed box. ``None`` when a play is not in box form, a factor needs an
    evaluator, or the state is not settled."""
    if not ctx.settled or any(f is None for f in forms):
        return None
    n = len(play_robots(res, ctx.world))
    on: list[tuple[str, tuple[Fraction, Fraction, Fraction, Fraction] | None]] = []
    for (name, _w), f in zip(pb.plays, forms, strict=True):
        assert f is not None
        hit = boxform.applies_at(replace(f, box=None), ctx.world, n)
        if hit is None:
            return None
        if hit:
            on.append((name, f.box))
    cx = [Fraction(float((xs[i] + xs[i + 1]) / 2)) for i in range(len(xs) - 1)]
    cy = [Fraction(float((ys[j] + ys[j + 1]) / 2)) for j in range(len(ys) - 1)]
    names: list[list[list[str]]] = [[[] for _ in cx] for _ in cy]
    for name, box in on:  # in playbook order: each cell lists its plays in that order
        i0, i1 = (0, len(cx)) if box is None else (bisect_left(cx, box[0]), bisect_right(cx, box[1]))
        j0, j1 = (0, len(cy)) if box is None else (bisect_left(cy, box[2]), bisect_right(cy, box[3]))
        for j in range(j0, j1):
            row = names[j]
            for i in range(i0, i1):
                row[i].append(name)
    return [[_label(pb, c) for c in row] for row in names]


def _and(terms: list[Any]) -> Any:
    """``And(*terms)`` of z3 Boolean terms, made by one call of z3's C interface:
    the same term, without z3's Python coercion of every argument (a priority
    playbook's selection terms have a quadratic number of them)."""
    if not terms:
        return And(*terms)
    ctx = terms[0].ctx
    arr = (z3.Ast * len(terms))(*[t.as_ast() for t in terms])
    return z3.BoolRef(z3.Z3_mk_and(ctx.ref(), len(terms), arr), ctx)


def _sel_terms(an: Analysis, res: Resolved, pb: r.Playbook) -> dict[str, Any]:
    """z3 conditions: selection label -> condition (priority: first applicable)."""
    out: dict[str, Any] = {}
    none_before: list[Any] = []
    for name, _w in pb.plays:
        p = res.plays[name]
        app = And(an.play_count(p), an.enc.expr(p.precondition))
        if pb.selection == ir.SelectionMode.PRIORITY:
            out[name] = _and([app, *none_before])
        else:
            out[name] = app
        none_before.append(z3.Not(app))
    out["__none__"] = _and(none_before) if none_before else z3.BoolVal(True)
    return out


def confirm_change(old: Resolved, new: Resolved, c: Change) -> list[str]:
    """What of the change its witness does not show, by the reference and the fast
    evaluator (empty: confirmed)."""
    problems = []
    ctx = c.witness.context()
    for exact, ev in ((True, "reference"), (False, "fast")):
        was = selected(old, _playbook(old), ctx, exact=exact)
        now = selected(new, _playbook(new), ctx, exact=exact)
        if (was, now) != (c.was, c.now):
            problems.append(f"the {ev} evaluator gives was {was}, now {now}")
    return problems


def diff_resolved(old: Resolved, new: Resolved, timeout_ms: int = 2000) -> tuple[list[Change], bool]:
    """The changes from ``old`` to ``new`` and whether there were more than listed."""
    pa, pb = _playbook(old), _playbook(new)
    an = Analysis(new, timeout_ms)
    an_old = Analysis(old, timeout_ms)
    # an_old's encoding names its variables as an's does (by binding and slot), so
    # the two versions' conditions speak about the same world state
    sel_old, sel_new = _sel_terms(an_old, old, pa), _sel_terms(an, new, pb)
    an.solver.assert_domain(an_old.enc.domain())
    blocks: list[Any] = []
    changes: list[Change] = []
    ball = _ball_var(new)
    bounds = _field_bounds(an) if ball is not None else None
    exprs = [new.plays[n].precondition for n, _ in pb.plays] + [
        old.plays[n].precondition for n, _ in pa.plays]
    differ = _differ(pa, pb, sel_old, sel_new)
    flt_old = BallFilter([old.plays[n].precondition for n, _ in pa.plays])
    flt_new = BallFilter([new.plays[n].precondition for n, _ in pb.plays])
    dom_old, dom_new = boxform.domain_form(old), boxform.domain_form(new)
    fm_old = [boxform.play_form(dom_old, old.plays[n]) if dom_old else None for n, _ in pa.plays]
    fm_new = [boxform.play_form(dom_new, new.plays[n]) if dom_new else None for n, _ in pb.plays]
    # the field's cells: the same for every change
    cuts = _cuts(exprs, bounds[0], bounds[1]) if bounds is not None else None
    more = False
    while True:
        ans = an.solver.find(And(differ, *blocks), None)
        if not ans.sat or ans.witness is None:
            break
        if len(changes) == MAX_CHANGES:
            more = True
            break
        # by the reference evaluator; the ball filters skip only plays it finds false
        ctx = ans.witness.context()
        was, now = selected(old, pa, ctx, flt_old), selected(new, pb, ctx, flt_new)
        if was == now:  # cannot happen when z3 and the reference agree
            raise AssertionError(f"diff witness shows no change: {was}")
        pair = And(_label_term(pa, sel_old, was), _label_term(pb, sel_new, now))
        robust = And(_label_robust(an_old, old, pa, was), _label_robust(an, new, pb, now))
        again = an.solver.find(And(pair, *blocks), And(robust, pair, *blocks))
        w = again.witness if again.sat and again.witness is not None else ans.witness
        wctx = w.context()
        if (selected(old, pa, wctx, flt_old), selected(new, pb, wctx, flt_new)) != (was, now):
            raise AssertionError("diff witness at the margin shows another change")
        boxes: list[tuple[Fraction, Fraction, Fraction, Fraction]] = []
        if cuts is not None:
            xs, ys, _c = cuts
            grid_old = _painted(old, pa, fm_old, wctx, xs, ys)
            grid_new = _painted(new, pb, fm_new, wctx, xs, ys) if grid_old else None
            cells = set()
            for j in range(len(ys) - 1):
                for i in range(len(xs) - 1):
                    if grid_old and grid_new:
                        if grid_old[j][i] == was and grid_new[j][i] == now:
                            cells.add((i, j))
                        continue
                    wc = replace(w, world=_with_ball(w.world, (xs[i] + xs[i + 1]) / 2,
                                                     (ys[j] + ys[j + 1]) / 2))
                    c2 = wc.context()
                    if selected(old, pa, c2, flt_old, fm_old, exact=False) == was and \
                            selected(new, pb, c2, flt_new, fm_new, exact=False) == now:
                        cells.add((i, j))
            boxes = [(xs[i0], xs[i1 + 1], ys[j0], ys[j1 + 1])
                     for i0, i1, j0, j1 in _merge(frozenset(cells), xs, ys)[:8]]
        changes.append(Change(was, now, tuple(boxes), w, kept_values(new, w)))
        blocks.append(z3.Not(pair))
    # listed in a canonical order (not in the order z3's witnesses found them)
    changes.sort(key=lambda c: (c.was, c.now))
    return changes, more


def _label_robust(an: Analysis, res: Resolved, pb: r.Playbook, label: str) -> Any:
    """The selection ``label`` with every atom of the conditions it reads at the margin."""
    plays = [res.plays[n] for n, _w in pb.plays]
    if label.startswith("default") or label == "none":
        return _and([an.applies_robust(p, positive=False) for p in plays])
    if pb.selection == ir.SelectionMode.PRIORITY:
        out = []
        for p in plays:
            out.append(an.applies_robust(p, positive=p.name == label))
            if p.name == label:
                break
        return _and(out)
    names = set(label.split(" | "))
    return _and([an.applies_robust(p, positive=p.name in names) for p in plays])


def _label_term(pb: r.Playbook, sel: dict[str, Any], label: str) -> Any:
    if label.startswith("default") or label == "none":
        return sel["__none__"]
    if pb.selection == ir.SelectionMode.PRIORITY:
        return sel[label]
    names = set(label.split(" | "))
    return And(*[sel[n] if n in names else z3.Not(sel[n]) for n, _w in pb.plays])


def _differ(pa: r.Playbook, pb: r.Playbook, so: dict[str, Any], sn: dict[str, Any]) -> Any:
    """Some selection differs: for every label of the old version, the new one is not
    the same label."""
    if pa.selection == pb.selection == ir.SelectionMode.PRIORITY:
        labels = sorted(set(so) | set(sn))  # sorted: the term, and so the witness, is canonical
        same = [And(so[k], sn[k]) for k in labels if k in so and k in sn]
        return z3.Not(Or(same)) if same else z3.BoolVal(True)
    names = sorted({n for n, _ in pa.plays} | {n for n, _ in pb.plays})
    diffs = [so[n] != sn[n] for n in names if n in so and n in sn]
    diffs += [so[n] for n in names if n in so and n not in sn]
    diffs += [sn[n] for n in names if n in sn and n not in so]
    return Or(diffs) if diffs else z3.BoolVal(False)
