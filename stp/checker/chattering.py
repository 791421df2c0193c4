"""``chattering``: noise alone starts and stops a play (``docs/checker.md``, "chattering").

One robot at two moments, the ball standing still (:class:`~stp.checker.views.Views`,
``noise`` ties: each sensed value within ``k`` standard errors of the truth): in the
first its precondition holds (the play starts), in the second its invariant fails
(the play aborts), and the next moment it may start again. A play whose invariant
already fails where its precondition holds is ``invariant-not-implied`` and is not
reported again here.

The finding gives the margin the play would need: how far apart, in standard
errors of each sensed value, the closest such pair of views is (found by bisection
over the ``scaled`` ties, :data:`BISECTIONS` steps), and the start/keep hysteresis
margin that would remove it: the invariant must keep holding ``2 k`` standard errors
beyond where the precondition starts the play.
"""

from __future__ import annotations

from fractions import Fraction

import z3

from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved

from .consensus import describe_pair
from .findings import Finding, make
from .show import num
from .views import Views
from .z3fast import And

__all__ = ["chattering", "BISECTIONS"]

BISECTIONS = 8
"""Bisection steps of the separation (precision ``2k / 2**8`` standard errors)."""


def _applies(views: Views, v: int, play: r.Play, robust: bool, positive: bool = True
             ) -> z3.BoolRef:
    enc = views.e[v]
    n = enc.n_play_robots()
    count = And(n >= play.min_robots, n <= play.max_robots)
    if not robust:
        return And(count, enc.expr(play.precondition))
    return And(count, enc.robust(play.precondition, positive=positive))


def chattering(views: Views, res: Resolved, plays: list[r.Play]) -> tuple[
        list[Finding], list[str]]:
    """The ``chattering`` findings of the plays, and the reasons of undecided queries."""
    out: list[Finding] = []
    unknown: list[str] = []
    st = views.settings
    two_k = 2 * st.k
    sensed = views.sensed()
    if not sensed:
        return out, unknown
    for play in plays:
        if not views.reads_sensed(play.invariant):
            continue  # the same in both states: it fails in both or in neither
        views.touch(play.precondition)
        views.touch(play.invariant)
        start = _applies(views, 0, play, False)
        stop = z3.Not(views.e[1].expr(play.invariant))
        # already at zero distance: invariant-not-implied, reported on its own
        same = views.check(views.scaled(Fraction(0)), start, stop)
        if same != z3.unsat:
            if same == z3.unknown:
                unknown.append(f"chattering of `{play.name}`")
            continue
        res_n = views.check(views.noise, start, stop)
        if res_n == z3.unknown:
            unknown.append(f"chattering of `{play.name}`")
            continue
        if res_n == z3.unsat:
            continue
        lo, hi = Fraction(0), two_k  # unsat at lo, sat (or unknown) at hi
        for _ in range(BISECTIONS):
            mid = (lo + hi) / 2
            if views.check(views.scaled(mid), start, stop) == z3.unsat:
                lo = mid
            else:
                hi = mid
        robust = And(views.noise, _applies(views, 0, play, True),
                        views.e[1].robust(play.invariant, positive=False),
                        *views.robust_domain())
        m = views.model(robust, views.calm()) or views.model(robust)
        boundary = m is None
        if m is None:
            m = views.model(views.noise, start, stop)
        if m is None:  # the solver gave up on the witness
            unknown.append(f"the chattering witness of `{play.name}`")
            continue
        w1, w2 = views.witnesses(m, boundary)
        need = two_k - lo
        margins = {name: float(need * err) for name, err in sensed}
        words = ", ".join(f"{n} {num(v)}" for n, v in margins.items())
        out.append(make(
            "chattering", play.span,
            f"`{play.name}` can start and stop on sensing noise alone: its invariant fails "
            f"within {num(two_k)} standard errors of states where its precondition holds "
            f"(the closest are about {num(lo)} apart); it needs a start/keep hysteresis "
            f"margin of {num(need)} standard errors more ({words}, in the units of each "
            "declaration)",
            plays=(play.name,), witness=w1, pair=(w1, w2),
            notes=(f"witness pair: {describe_pair(w1, w2)}"
                   + (" (on a boundary)" if boundary else ""),
                   f"robot state 1: `{play.name}` applies; robot state 2: its invariant fails",
                   f"assumed: each sensed value within {num(st.k)} standard errors of the "
                   "truth, the ball standing still"),
            data={"separation_se": float(lo), "needed_se": float(two_k),
                  "margin_se": float(need), "margin": margins, "boundary_only": boundary,
                  "settings": st.to_json()},
            key="chattering"))
    return out, unknown
