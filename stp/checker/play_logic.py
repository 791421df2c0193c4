"""Play-logic analyses of one playbook (``docs/checker.md``, "Play logic").

Every query is over settled world states (held predicates equal their bodies)
with the vocabulary's domain constraints; play applicability is the precondition
and the robot range on the number of play robots (``docs/semantics.md``).
"""

from __future__ import annotations

import functools
from dataclasses import replace
from fractions import Fraction
from typing import Any

import z3

from stp.diagnostics import Related, Severity
from stp.lang import ir
from stp.lang.ir import resolved as r

from . import boxes as _boxes
from . import boxform
from .context import Analysis, conjuncts, reads
from .encode import q
from .findings import Finding, make
from .regions import gap_regions
from .show import show
from .transient import transient_gaps
from .witness import Witness
from .z3fast import And

__all__ = ["check_plays", "check_playbook", "OVERLAP_CAP"]

OVERLAP_CAP = 8
"""How many overlapping plays one ``precondition-overlap`` finding lists by name."""


def _span(play: r.Play, e: Any = None) -> Any:
    sp = getattr(e, "span", None)
    if sp is not None and play.span is not None and sp.file == play.span.file:
        return sp
    return play.span


def _why(parts: list[r.Expr]) -> str:
    if len(parts) == 2:
        shared = reads(parts[0]) & reads(parts[1])
        if shared:
            names = ", ".join(f"`{n}`" for n in sorted(shared))
            return (f"`{show(parts[0])}` and `{show(parts[1])}` exclude each other: "
                    f"both read {names}")
        return f"`{show(parts[0])}` and `{show(parts[1])}` exclude each other"
    if len(parts) == 1:
        return f"`{show(parts[0])}` can never hold under the domain constraints"
    return "together, " + ", ".join(f"`{show(p)}`" for p in parts) + " can never hold"


def _unsat(an: Analysis, play: r.Play, which: str, e: r.Expr) -> list[Finding]:
    enc, s = an.enc, an.solver
    if s.sat(enc.expr(e)):
        return []
    parts = conjuncts(e)
    core_labels = s.core([enc.expr(p) for p in parts], [str(i) for i in range(len(parts))])
    core = [parts[int(i)] for i in core_labels]
    related = tuple(Related(_span(play, p), f"`{show(p)}`") for p in core
                    if getattr(p, "span", None) is not None)
    return [make(f"unsat-{which}", _span(play, e),
                 f"the {which} of `{play.name}` can never hold: {_why(core)}",
                 plays=(play.name,), related=related,
                 notes=tuple(f"conflicting conjunct: `{show(p)}`" for p in core),
                 data={"core": [show(p) for p in core]}, key=which)]


def check_plays(an: Analysis, plays: list[r.Play]) -> list[Finding]:
    """The per-play checks: unsatisfiable conditions, invariant-not-implied,
    unreachable-done, role-count."""
    out: list[Finding] = []
    for play in plays:
        out += an.guarded(f"the conditions of `{play.name}`", play.span, (play.name,),
                          functools.partial(_per_play, an, play)) or []
    return out


def _per_play(an: Analysis, play: r.Play) -> list[Finding]:
    enc, s = an.enc, an.solver
    out: list[Finding] = []
    boxed = _box_answers(an, play)
    m = None if boxed else s.model(an.applies(play))
    if m is not None:
        # one model of the play's applicability answers the satisfiable questions
        # below (precondition, range, invariant) exactly, without a search each
        n = enc.n_play_robots()
        s.holds_at(m, enc.expr(play.precondition))
        s.holds_at(m, enc.expr(play.precondition), n >= play.min_robots, n <= play.max_robots)
        if s.holds_at(m, enc.expr(play.invariant)):
            s.holds_at(m, an.applies(play), enc.expr(play.invariant))
    unsat_pre = _unsat(an, play, "precondition", play.precondition)
    out += unsat_pre
    unsat_inv = _unsat(an, play, "invariant", play.invariant)
    out += unsat_inv
    if unsat_pre:
        return out
    out += _role_count(an, play)
    app = an.applies(play)
    if not unsat_inv and s.sat(app):
        bad = And(app, z3.Not(enc.expr(play.invariant)))
        ans = s.find(bad, And(an.applies_robust(play),
                                 enc.robust(play.invariant, positive=False)))
        if ans.sat:
            assert ans.witness is not None
            always = not s.sat(app, enc.expr(play.invariant))
            failing = [c for c in conjuncts(play.invariant) if s.sat(app, z3.Not(enc.expr(c)))]
            names = ", ".join(f"`{show(c)}`" for c in failing)
            where = "in every state where it applies" if always else "in some states where it applies"
            out.append(make(
                "invariant-not-implied", _span(play, play.precondition),
                f"`{play.name}` aborts as soon as it is chosen {where}: its precondition holds "
                f"and its invariant fails ({names})",
                plays=(play.name,), witness=ans.witness,
                notes=(f"witness: {_words(ans.witness)}",),
                related=tuple(Related(_span(play, c), f"failing invariant conjunct `{show(c)}`")
                              for c in failing if getattr(c, "span", None) is not None),
                data={"failing": [show(c) for c in failing], "always": always},
                key="inv"))
    if not unsat_inv:
        inv = enc.expr(play.invariant)
        for i, (outcome, cond) in enumerate(play.done):
            if not s.sat(inv, enc.expr(cond)):
                out.append(make(
                    "unreachable-done", _span(play, cond),
                    f"the DONE condition `{show(cond)}` ({outcome.value}) of `{play.name}` can "
                    "never hold while its invariant holds",
                    plays=(play.name,), key=f"done{i}"))
    return out


def _box_answers(an: Analysis, play: r.Play) -> bool:
    """When the play, its invariant and the domain are in box form, the questions
    :func:`_per_play` asks are answered off the forms (exactly, as z3 would) and
    remembered by the solver; ``False`` when they are not (z3 answers)."""
    dom, form = an.box_domain(), an.form(play)
    if dom is None or form is None:
        return False
    pre_f = boxform.expr_form(dom, play.precondition)
    inv_f = boxform.expr_form(dom, play.invariant)
    if pre_f is None or inv_f is None or play.done:
        return False
    enc, s = an.enc, an.solver
    n = enc.n_play_robots()
    app, pre, inv = an.applies(play), enc.expr(play.precondition), enc.expr(play.invariant)
    s.remember((app,), boxform.applies_with(dom, form))
    s.remember((pre,), boxform.applies_with(dom, pre_f))
    s.remember((pre, n >= play.min_robots, n <= play.max_robots), boxform.applies_with(dom, form))
    s.remember((inv,), boxform.applies_with(dom, inv_f))
    s.remember((app, inv), boxform.overlap(dom, form, inv_f)[0])
    s.remember((app, z3.Not(inv)), not boxform.within(dom, form, inv_f))
    return True


def _role_count(an: Analysis, play: r.Play) -> list[Finding]:
    res, enc, s = an.res, an.enc, an.solver
    outside = {o.robot for o in res.team.outside}
    team_play = len([i for i in range(res.team.own) if i not in outside])
    pre = enc.expr(play.precondition)
    n = enc.n_play_robots()
    out: list[Finding] = []
    if s.sat(pre, n >= play.min_robots, n <= play.max_robots):
        feasible: list[int] = []  # the common case: one query, the range is fine
        in_range = [play.min_robots]
    else:
        feasible = [k for k in range(0, team_play + 1) if s.sat(pre, n == k)]
        in_range = []
    if not in_range:
        out.append(make(
            "role-count", play.span,
            f"`{play.name}` can never apply: its robot range {play.min_robots}..{play.max_robots}, "
            f"its precondition's robot counts (possible: {_ks(feasible)} play robots) and the team "
            f"({team_play} play robots) have nothing in common",
            plays=(play.name,), data={"feasible": feasible, "team": team_play}, key="none"))
        return out
    if play.max_robots > team_play:
        out.append(make(
            "role-count", play.span,
            f"`{play.name}` allows up to {play.max_robots} robots but the team has only "
            f"{team_play} play robots", plays=(play.name,), severity=Severity.WARNING,
            data={"team": team_play}, key="max"))
    return out


def _ks(ks: list[int]) -> str:
    if not ks:
        return "none"
    if ks == list(range(ks[0], ks[-1] + 1)) and len(ks) > 2:
        return f"{ks[0]}..{ks[-1]}"
    return ", ".join(map(str, ks))


def _words(w: Any) -> str:
    from .witness import describe_world

    return describe_world(w)


# ---------------------------------------------------------------------------------------
# Across the plays of a playbook


def check_playbook(an: Analysis, pb: r.Playbook) -> list[Finding]:
    """Overlaps, shadowed plays, coverage gaps of one playbook."""
    plays = [an.res.plays[name] for name, _w in pb.plays]
    weights = dict(pb.plays)
    live = [p for p in plays if an.guarded("applicability", p.span, (p.name,),
                                           functools.partial(_applies_at_all, an, p))]
    out: list[Finding] = []
    pairs: dict[str, list[str]] = {}
    out += _overlaps(an, pb, live, weights, pairs)
    if pb.selection == ir.SelectionMode.PRIORITY:
        # a play of weight 0 is never chosen, under priority too (docs/semantics.md)
        out += _shadowed(an, live, plays, pairs, weights)
    # a play of weight 0 is never selected (docs/semantics.md, "Selection and keeping"):
    # it covers no state, in either selection mode
    chosen = [p for p in plays if weights.get(p.name, Fraction(1)) > 0]
    out += an.guarded(f"the coverage of `{pb.name}`", pb.span, tuple(p.name for p in plays),
                      lambda: gap_regions(an, pb, chosen)) or []
    out += transient_gaps(an, pb, chosen)
    return out


def _applies_at_all(an: Analysis, play: r.Play) -> bool:
    """Whether the play applies somewhere (its model is kept for certificates)."""
    dom, form = an.box_domain(), an.form(play)
    if dom is not None and form is not None:
        return boxform.applies_with(dom, form)
    return an.solver.model(an.applies(play)) is not None


def _abstract(an: Analysis, play: r.Play) -> dict[str, frozenset[int]]:
    """For each enum state variable, the values under which the play can apply (a
    sound filter: plays with disjoint value sets cannot overlap)."""
    out: dict[str, frozenset[int]] = {}
    app = an.applies(play)
    for name, sv in an.res.state.items():
        if isinstance(sv, r.StateVar) and sv.ty.kind == "enum" and sv.name in reads(
                play.precondition):
            v = an.enc.state_var(sv)
            # one model per value, then a proof that no other value is possible
            # (as many queries as values, plus one; not one per member)
            found: set[int] = set()
            while True:
                m = an.solver.model(And(app, *[v != i for i in sorted(found)]))
                if m is None:
                    break
                val = m.eval(v, model_completion=True)
                found.add(val.as_long())
            out[name] = frozenset(found)
    return out


Box = _boxes.Box
_ball_box = _boxes.ball_box
_disjoint = _boxes.disjoint


def _overlaps(an: Analysis, pb: r.Playbook, plays: list[r.Play],
              weights: dict[str, Fraction], found: dict[str, list[str]]) -> list[Finding]:
    dom = boxform.domain_form(an.res)
    forms = {p.name: boxform.play_form(dom, p) if dom is not None else None for p in plays}
    abstract = {p.name: an.guarded("applicability", p.span, (p.name,),
                                   functools.partial(_abstract, an, p)) or {}
                for p in plays if forms[p.name] is None}
    boxes = {p.name: _ball_box(p.precondition) for p in plays}
    pairs: dict[str, list[tuple[r.Play, Any]]] = {}
    near = boxform.Near([forms[p.name] for p in plays])
    for j, b in enumerate(plays):
        for i, a in enumerate(plays[:j]):
            if a.max_robots < b.min_robots or b.max_robots < a.min_robots:
                continue
            fa, fb = forms[a.name], forms[b.name]
            if dom is not None and fa is not None and fb is not None:
                # both in box form: decided exactly by intersecting the factors
                if not near.near(i, j):
                    continue  # their boxes are clearly apart
                ex, rb = boxform.overlap(dom, fa, fb)
                if ex:
                    an.solver.remember((an.applies(a), an.applies(b)), True)
                    pairs.setdefault(b.name, []).append((a, "real" if rb else "edge"))
                    found.setdefault(b.name, []).append(a.name)
                continue
            aa, ab = abstract.get(a.name, {}), abstract.get(b.name, {})
            if any(k in ab and not (aa[k] & ab[k]) for k in aa):
                continue
            if _disjoint(boxes[a.name], boxes[b.name]):
                continue
            ans = an.guarded(f"the overlap of `{a.name}` and `{b.name}`", b.span,
                             (a.name, b.name), functools.partial(
                                 _overlap, an, a, b, bool(pairs.get(b.name)),
                                 _inside(boxes[a.name], boxes[b.name])))
            if ans is not None and ans[0]:
                pairs.setdefault(b.name, []).append((a, ans[1]))
                found.setdefault(b.name, []).append(a.name)
            elif ans is None:
                found.setdefault(b.name, []).append(a.name)
    out: list[Finding] = []
    byname = {p.name: p for p in plays}
    for bname, lst in pairs.items():
        b = byname[bname]
        real = [(a, w) for a, w in lst if w != "edge"]
        edge = [(a, w) for a, w in lst if w == "edge"]
        if real and not isinstance(real[0][1], Witness):
            a0 = real[0][0]
            ans = an.solver.find(And(an.applies(a0), an.applies(b)),
                                 And(an.applies_robust(a0), an.applies_robust(b)))
            real[0] = (a0, ans.witness)
        if edge:
            a0 = edge[0][0]
            ans = an.solver.find(And(an.applies(a0), an.applies(b)), None)
            assert ans.witness is not None
            edge[0] = (a0, replace(ans.witness, boundary_only=True))
        for group, check in ((real, "precondition-overlap"), (edge, "boundary-only")):
            if not group:
                continue
            a0, w0 = group[0]
            names = [a.name for a, _ in group]
            shown = ", ".join(f"`{n}`" for n in names[:OVERLAP_CAP])
            more = f" and {len(names) - OVERLAP_CAP} more" if len(names) > OVERLAP_CAP else ""
            sev = None
            if pb.selection == ir.SelectionMode.PRIORITY:
                win = [n for n in names if weights.get(n, Fraction(1)) > 0]
                if len(win) == len(names):
                    tail = f"; in priority order {shown} win{'s' if len(names) == 1 else ''} there"
                else:  # weight 0: never chosen, under priority too (docs/semantics.md)
                    never = ", ".join(f"`{n}`" for n in names if n not in win)
                    first = f"`{win[0]}`" if win else f"`{bname}`"
                    tail = (f"; {never} ha{'s' if len(names) - len(win) == 1 else 've'} weight 0 "
                            f"and {'is' if len(names) - len(win) == 1 else 'are'} never chosen: "
                            f"in priority order {first} wins there")
            else:
                zero = [n for n in [bname, *names] if weights.get(n, Fraction(1)) == 0]
                tail = "; the weighted choice picks among them (intended)"
                if zero and check == "precondition-overlap":
                    sev = Severity.WARNING
                    tail = (f"; {', '.join(f'`{z}`' for z in zero)} ha"
                            f"{'s' if len(zero) == 1 else 've'} weight 0 and is never chosen there")
            what = ("applies in the same states as" if check == "precondition-overlap"
                    else "touches, on a boundary only (zero area),")
            out.append(make(
                check, b.span, f"`{bname}` {what} {shown}{more}{tail}",
                plays=(bname, *names), witness=w0, severity=sev,
                notes=(f"witness: {_words(w0)} (both `{bname}` and `{a0.name}` apply)",),
                related=tuple(Related(a.span, f"`{a.name}` also applies") for a, _ in
                              group[:OVERLAP_CAP]),
                data={"overlaps": names, "count": len(names), "boundary_only": check != "precondition-overlap"},
                key="overlap"))
    return out


def _inside(a: Box, b: Box) -> tuple[Fraction, Fraction] | None:
    """The centre of the intersection of two bounded ball boxes (``None``: unbounded
    or empty): where to try a certificate of their overlap."""
    if any(v is None for v in (*a, *b)):
        return None
    lo_x, hi_x = max(a[0], b[0]), min(a[1], b[1])  # type: ignore[type-var]
    lo_y, hi_y = max(a[2], b[2]), min(a[3], b[3])  # type: ignore[type-var]
    if lo_x > hi_x or lo_y > hi_y:  # type: ignore[operator]
        return None
    return (lo_x + hi_x) / 2, (lo_y + hi_y) / 2  # type: ignore[operator]


def _moved(an: Analysis, model: Any, pt: tuple[Fraction, Fraction]) -> Any:
    """A copy of a z3 model with the ball at ``pt``."""
    from .regions import _ball_var

    ball = _ball_var(an.res)
    if ball is None:
        return None
    bx, by = an.enc.state_var(ball)
    return an.solver.moved(model, {bx: q(pt[0]), by: q(pt[1])})


def _overlap(an: Analysis, a: r.Play, b: r.Play, have: bool,
             pt: tuple[Fraction, Fraction] | None = None) -> tuple[bool, Any]:
    """Whether ``a`` and ``b`` overlap: ``(False, None)``, ``(True, "edge")`` (only on a
    boundary), ``(True, "real")``. The witness is found later, for the first
    overlapping play only.

    Before z3 is asked, a certificate is tried: the model of one play's
    applicability with the ball moved to ``pt`` (the centre of the two ball boxes'
    intersection). When z3 evaluates both plays' applicability (or, for "real",
    their margin versions) and the domain to true there, the answer is exact
    without a search; otherwise z3 decides."""
    s = an.solver
    exact = robust = False
    if pt is not None:
        for base in (s.model(an.applies(b)), s.model(an.applies(a))):
            m = _moved(an, base, pt) if base is not None else None
            if m is not None and s.holds_at(m, an.applies(a), an.applies(b)):
                exact = True
                robust = s.holds_at(m, an.applies_robust(a), an.applies_robust(b),
                                    *s._robust_domain())
                break
    if not exact and not s.sat(an.applies(a), an.applies(b)):
        return False, None
    real = robust or s.sat(an.applies_robust(a), an.applies_robust(b), *s._robust_domain())
    return True, ("real" if real else "edge")


def _free_box(an: Analysis, b: r.Play, higher: list[r.Play]) -> bool | None:
    """Whether ``b`` applies somewhere none of ``higher`` does, decided exactly off the
    box forms (:func:`stp.checker.boxform.covered`); ``None`` when a play or the domain
    is not in box form."""
    dom = an.box_domain()
    fb = an.form(b)
    fs = [an.form(a) for a in higher]
    if dom is None or fb is None or any(f is None for f in fs):
        return None
    cov = boxform.covered(dom, fb, [f for f in fs if f is not None])
    return None if cov is None else not cov


def _shadowed(an: Analysis, live: list[r.Play], plays: list[r.Play],
              overlapping: dict[str, list[str]],
              weights: dict[str, Fraction] | None = None) -> list[Finding]:
    out: list[Finding] = []
    live_names = {p.name for p in live}  # by name: comparing plays field by field is slow
    for j, b in enumerate(plays):
        if b.name not in live_names or j == 0:
            continue
        # only the earlier plays that overlap it can take it
        names = set(overlapping.get(b.name, ()))
        higher = [a for a in plays[:j] if a.name in live_names and a.name in names
                  and (weights is None or weights.get(a.name, Fraction(1)) > 0)]
        if not higher:
            continue
        ok = boxed = _free_box(an, b, higher)
        if ok is None:  # not all in box form: z3 decides
            free = And(an.applies(b), *[z3.Not(an.applies(a)) for a in higher])
            ok = an.guarded(f"whether `{b.name}` is shadowed", b.span, (b.name,),
                            functools.partial(an.solver.sat, free))
        if ok is None or ok:
            continue
        from stp.semantics.plays import applicable_plays  # noqa: F401  (documented link)

        # in box form, every earlier play listed as overlapping does (exactly, by
        # ``_overlaps``); otherwise the remembered answers say which
        takers = [a.name for a in higher if boxed is not None
                  or an.solver.sat(an.applies(a), an.applies(b))]
        # the witness shows the play applying and the first play that takes it (it
        # is taken everywhere, so some taker applies at any witness; the finding
        # names the first)
        t0 = an.res.plays[takers[0]]
        ans = an.solver.find(And(an.applies(b), an.applies(t0)),
                             And(an.applies_robust(b), an.applies_robust(t0)))
        assert ans.witness is not None
        out.append(make(
            "shadowed-play", b.span,
            f"`{b.name}` can never be selected: wherever it applies a higher-priority play "
            f"applies too ({', '.join(f'`{t}`' for t in takers)})",
            plays=(b.name, *takers), witness=ans.witness,
            notes=(f"witness of `{b.name}` applying: {_words(ans.witness)}",),
            related=tuple(Related(res_play.span, f"`{res_play.name}` takes it")
                          for res_play in higher if res_play.name in takers),
            data={"takers": takers}, key="shadowed"))
    return out
