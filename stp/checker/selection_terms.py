"""A playbook's selection in each of two views, as z3 terms (``docs/semantics.md``,
"Selection and keeping"; ``stp.semantics.selection.choose``).

Plays are numbered ``1..n`` in playbook order and ``0`` is "no play". Plays of
weight 0 are never chosen (under either mode).

- ``priority``: :meth:`SelectionTerms.sel` is the number of the first applicable
  play of positive weight (a term: the choice is a function of the view);
- ``weights``: the choice is pseudo-random per cycle; :meth:`SelectionTerms.sel` is
  a free number constrained to the candidate set (``0`` only when it is empty).
  Two robots with the same candidate set choose alike; with different sets there
  are cycles in which each picks any of its candidates, so two robots can disagree
  exactly when their sets differ (:meth:`SelectionTerms.sets_differ`).
"""

from __future__ import annotations

from typing import Any

import z3

from stp.lang import ir
from stp.lang.ir import resolved as r

from .views import Views
from .z3fast import And, Or

__all__ = ["SelectionTerms"]


class SelectionTerms:
    """Applicability and selection of one playbook in both views."""

    def __init__(self, views: Views, res: Any, pb: r.Playbook) -> None:
        self.views = views
        self.pb = pb
        self.names = [n for n, _w in pb.plays]
        self.plays = [res.plays[n] for n in self.names]
        self.live = [i for i, (_n, w) in enumerate(pb.plays) if w > 0]
        self.priority = pb.selection == ir.SelectionMode.PRIORITY
        self.app = [[self._app(v, p) for p in self.plays] for v in (0, 1)]
        self._sel: list[Any] = []
        self._rcache: dict[tuple[int, int, bool], z3.BoolRef] = {}
        for v in (0, 1):
            if self.priority:
                t: Any = z3.IntVal(0)
                for i in reversed(self.live):
                    t = z3.If(self.app[v][i], i + 1, t)
                # a variable defined once: pair conditions and blocking clauses stay small
                sv = z3.Int(f"__select{v}_{pb.name}")
                views.s.add(sv == t)
                self._sel.append(sv)
            else:
                c = z3.Int(f"__choice{v}_{pb.name}")
                allowed = [c == 0] + [c == i + 1 for i in self.live]
                views.s.add(Or(allowed))
                views.s.add(z3.Implies(c == 0, And([z3.Not(self.app[v][i])
                                                       for i in self.live])))
                for i in self.live:
                    views.s.add(z3.Implies(c == i + 1, self.app[v][i]))
                self._sel.append(c)

    def _app(self, v: int, p: r.Play) -> z3.BoolRef:
        enc = self.views.e[v]
        n = enc.n_play_robots()
        return And(n >= p.min_robots, n <= p.max_robots, enc.expr(p.precondition))

    def sel(self, v: int) -> Any:
        """The number of the play view ``v`` selects (fresh, not keeping)."""
        return self._sel[v]

    def sets_differ(self) -> z3.BoolRef:
        """The two views' candidate sets differ."""
        return Or([self.app[0][i] != self.app[1][i] for i in self.live]) if self.live \
            else z3.BoolVal(False)

    def differ(self) -> z3.BoolRef:
        """The two robots can vote differently when both select afresh."""
        d = self.sel(0) != self.sel(1)
        return d if self.priority else And(d, self.sets_differ())

    def name(self, i: int) -> str | None:
        """The play of number ``i`` (``None`` for 0)."""
        return self.names[i - 1] if i else None

    # -- at the margin ------------------------------------------------------------------
    def _rapp(self, v: int, i: int, positive: bool) -> z3.BoolRef:
        key = (v, i, positive)
        hit = self._rcache.get(key)
        if hit is None:
            hit = self._rcache[key] = self._rapp1(v, i, positive)
        return hit

    def _rapp1(self, v: int, i: int, positive: bool) -> z3.BoolRef:
        enc = self.views.e[v]
        p = self.plays[i]
        n = enc.n_play_robots()
        count = And(n >= p.min_robots, n <= p.max_robots)
        if positive:
            return And(count, enc.robust(p.precondition))
        return Or(z3.Not(count), enc.robust(p.precondition, positive=False))

    def robust_sel(self, v: int, num: int, near: frozenset[int] | None = None) -> z3.BoolRef:
        """View ``v`` selects play ``num`` (priority) or may select it (weights), with
        every atom of every play's precondition at the margin. ``near``: only these
        plays' preconditions (the others cannot apply where the caller looks, by at
        least the margin)."""
        if self.priority:
            before = [i for i in self.live if (num == 0 or i < num - 1)
                      and (near is None or i in near)]
            parts = [self._rapp(v, i, False) for i in before]
            if num:
                parts.append(self._rapp(v, num - 1, True))
            return And(parts) if parts else z3.BoolVal(True)
        if num == 0:
            live = [i for i in self.live if near is None or i in near]
            return And([self._rapp(v, i, False) for i in live]) if live \
                else z3.BoolVal(True)
        return self._rapp(v, num - 1, True)

    def robust_sets_differ(self, near: frozenset[int] | None = None) -> z3.BoolRef:
        """The candidate sets differ, each play clearly in or clearly out."""
        live = [i for i in self.live if near is None or i in near]
        if not live:
            return z3.BoolVal(False)
        return Or([Or(And(self._rapp(0, i, True), self._rapp(1, i, False)),
                            And(self._rapp(0, i, False), self._rapp(1, i, True)))
                      for i in live])
