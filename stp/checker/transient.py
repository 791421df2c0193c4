"""``transient-gap``: states in which no play applies only because a held predicate
is waiting for its hold time (its body is true, its timer has not run out), while
some play applies once the state has settled (``docs/semantics.md``,
"Hysteresis"). Kept apart from ``coverage-gap``, which reasons about settled
states only. Always a note: the default play (or the running play, while its
invariant holds) covers these fractions of a second.
"""

from __future__ import annotations

import z3

from stp.lang.ir import resolved as r
from stp.semantics.context import held_predicates

from .context import Analysis
from .encode import Encoding
from .findings import Finding, make
from .solver import Solver
from .witness import describe_world
from .z3fast import And, Or

__all__ = ["transient_gaps"]


def transient_gaps(an: Analysis, pb: r.Playbook, plays: list[r.Play]) -> list[Finding]:
    """The ``transient-gap`` note of a playbook (at most one, with a witness)."""
    held = held_predicates([p.precondition for p in plays])
    if not held or not plays:
        return []
    enc = Encoding(an.res, transient=True)
    s = Solver(enc, an.timeout_ms)
    n = enc.n_play_robots()

    def count(p: r.Play) -> z3.BoolRef:
        return And(n >= p.min_robots, n <= p.max_robots)

    none_t = [z3.Not(And(count(p), enc.expr(p.precondition))) for p in plays]
    some_s = Or([an.applies(p) for p in plays])
    cov = [an.enc.expr(pb.coverage)] if pb.coverage is not None else []
    robust = And(*[Or(z3.Not(count(p)), enc.robust(p.precondition, positive=False))
                      for p in plays],
                    Or([an.applies_robust(p) for p in plays]),
                    *([an.enc.robust(pb.coverage)] if pb.coverage is not None else []))
    ans = an.guarded(f"the transient states of `{pb.name}`", pb.span, (pb.name,),
                     lambda: s.find(And(*none_t, some_s, *cov), robust))
    an.solver.queries += s.queries
    an.solver.seconds += s.seconds
    if ans is None or not ans.sat or ans.witness is None:
        return []
    w = ans.witness
    waiting = sorted({p.name for p, v in (w.holds or {}).items() if not v})
    hold = max((float(p.hold_s or 0) for p in held), default=0.0)
    span = pb.span or plays[0].span
    return [make(
        "transient-gap", span,
        f"for up to {hold:g} s while {', '.join(f'`{x}`' for x in waiting) or 'a held predicate'}"
        f" wait{'s' if len(waiting) == 1 else ''} for its hold time, no play of `{pb.name}` "
        "applies, though one does once the state has settled"
        + (f"; the default play `{pb.default_play}` runs meanwhile" if pb.default_play else ""),
        plays=tuple(p.name for p in plays), witness=w,
        notes=(f"witness: {describe_world(w)}",),
        data={"playbook": pb.name, "waiting": waiting}, key="transient")]
