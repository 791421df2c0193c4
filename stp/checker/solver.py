"""One incremental z3 solver per program: fixed seeds, a time limit per query, and
witness search away from boundaries (``docs/checker.md``, "Witnesses").

:meth:`Solver.find` answers whether a condition can hold; when it can, it returns a
witness chosen at :data:`~stp.checker.encode.DEFAULT_MARGIN_M` inside every atom's
boundary when such a state exists (else marked ``boundary_only``), with its ball
and robot coordinates snapped to a 5 cm grid where that keeps the margin, so that
the same input gives the same witness.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from .encode import Encoding, q
from .witness import Witness, from_model
from .z3fast import And

__all__ = ["Solver", "Answer", "DEFAULT_TIMEOUT_MS", "SolverUnknown"]

DEFAULT_TIMEOUT_MS = 2000
"""The time limit of one query. Estimate: the shipped playbooks' queries take
milliseconds; two seconds leaves room for nonlinear (disc) queries on a loaded
machine while keeping a stuck query from stalling CI."""

_GRID = Fraction(1, 20)


class SolverUnknown(Exception):
    """z3 returned ``unknown`` (time limit or incomplete fragment)."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@dataclass(frozen=True, slots=True)
class Answer:
    """A query's answer: ``sat`` with a witness, or not."""

    sat: bool
    witness: Witness | None = None


class Solver:
    """An incremental solver over one :class:`Encoding` with its domain asserted.

    Two z3 solvers share the domain. The *decision* solver answers satisfiability
    with assumption literals: each condition is asserted once, as ``lit -> cond``,
    and a query is one ``check(lits)``, remembered by the conditions' identities
    (the same question gets the same exact answer without asking z3 again). The
    *witness* solver sees only :meth:`find` and :meth:`core`: its models and cores
    depend on the findings asked for, never on how many decision queries came
    before, so that pruning decision queries never changes a witness."""

    def __init__(self, enc: Encoding, timeout_ms: int = DEFAULT_TIMEOUT_MS) -> None:
        self.enc = enc
        self.timeout_ms = timeout_ms
        self.s = self._new()
        self.w = self._new()
        dom = enc.domain()
        self._dom = [dom]
        self.s.add(dom)
        self.w.add(dom)
        self._models: dict[int, z3.ModelRef | None] = {}
        self._moved: dict[int, tuple[z3.ModelRef, z3.ModelRef]] = {}
        self._domt: tuple[int, Any] | None = None
        self._sides = len(enc.side)
        self._qlits: dict[int, tuple[Any, z3.BoolRef]] = {}
        self._memo: dict[frozenset[int], bool] = {}
        self._keep: dict[int, Any] = {}
        self.queries = 0
        self.seconds = 0.0

    def _new(self) -> z3.Solver:
        s = z3.Solver()
        s.set("timeout", self.timeout_ms)
        s.set("random_seed", 0)
        return s

    def assert_domain(self, term: Any) -> None:
        """Add ``term`` to the domain of both solvers (``stp diff``: the other
        version's domain); remembered answers are forgotten."""
        self.s.add(term)
        self.w.add(term)
        self._dom.append(term)
        self._domt = None
        self._memo.clear()
        self._models.clear()

    def _sync(self) -> None:
        side = self.enc.side
        if len(side) > self._sides:
            # the encoding's side constraints range over fresh variables only: they
            # never change the answer of a query that does not mention them
            self.s.add(*side[self._sides:])
            self.w.add(*side[self._sides:])
            self._sides = len(side)

    def _key(self, terms: list[Any]) -> frozenset[int]:
        """The memo key of a query: the identities of its conditions (each term is
        kept alive in ``_keep``, so that its id is never reused)."""
        for t in terms:
            self._keep.setdefault(t.get_id(), t)
        return frozenset(t.get_id() for t in terms)

    def _qlit(self, cond: Any) -> z3.BoolRef:
        key = cond.get_id()
        hit = self._qlits.get(key)
        if hit is None:
            lit = z3.Bool(f"__q{len(self._qlits)}_{self.enc.prefix}")
            self._sync()
            self.s.add(z3.Implies(lit, cond))
            self._sync()
            hit = (cond, lit)  # the term is kept: its id is never reused
            self._qlits[key] = hit
        return hit[1]

    def check(self, *conds: Any) -> z3.CheckSatResult:
        """Check the domain with ``conds``; raises :class:`SolverUnknown`."""
        return z3.sat if self._decide(conds) else z3.unsat

    def _decide(self, conds: tuple[Any, ...]) -> bool:
        terms = [z3.BoolVal(c) if isinstance(c, bool) else c for c in conds]
        key = self._key(terms)
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        lits = [self._qlit(c) for c in terms]
        t0 = time.perf_counter()
        try:
            out = self.s.check(*lits)
        finally:
            self.queries += 1
            self.seconds += time.perf_counter() - t0
        if out == z3.unknown:
            raise SolverUnknown(self.s.reason_unknown())
        ans = out == z3.sat
        self._memo[key] = ans
        return ans

    def sat(self, *conds: Any) -> bool:
        """Whether the domain with ``conds`` is satisfiable."""
        return bool(self.check(*conds) == z3.sat)

    def moved(self, model: z3.ModelRef, values: dict[Any, Any]) -> z3.ModelRef:
        """``model`` with some variables set to other values (one working copy per
        model, overwritten by the next call)."""
        key = id(model)
        hit = self._moved.get(key)
        if hit is None or hit[0] is not model:
            hit = (model, copy.deepcopy(model))
            self._moved[key] = hit
        m = hit[1]
        for var, val in values.items():
            m.update_value(var, val)
        return m

    def remember(self, conds: tuple[Any, ...], answer: bool) -> None:
        """Record the answer of a query decided exactly without a search (box-form
        plays, ``stp.checker.boxform``), so that asking it again costs nothing."""
        self._memo[self._key(list(conds))] = answer

    def model(self, cond: Any) -> z3.ModelRef | None:
        """Some model of the domain with ``cond`` (``None``: unsat), for
        :meth:`holds_at` to start from. Any model will do: it only certifies
        satisfiability, it is never shown (witnesses come from :meth:`find`)."""
        key = cond.get_id()
        if key in self._models:
            return self._models[key]
        mkey = self._key([cond])
        if self._memo.get(mkey) is False:
            return None
        lit = self._qlit(cond)
        t0 = time.perf_counter()
        try:
            out = self.s.check(lit)
            m = self.s.model() if out == z3.sat else None
        finally:
            self.queries += 1
            self.seconds += time.perf_counter() - t0
        if out == z3.unknown:
            raise SolverUnknown(self.s.reason_unknown())
        self._memo[mkey] = m is not None
        self._models[key] = m
        return m

    def holds_at(self, model: z3.ModelRef, *conds: Any) -> bool:
        """Whether the domain and ``conds`` all hold in ``model`` (every variable it
        leaves open taking z3's default value). True is an exact certificate that
        they are satisfiable together (remembered for :meth:`sat`); False proves
        nothing."""
        self._sync()
        if self._domt is None or self._domt[0] != len(self.enc.side):
            self._domt = (len(self.enc.side), And(*self._dom, *self.enc.side))
        t = And(self._domt[1], *conds)
        if not z3.is_true(model.eval(t, model_completion=True)):
            return False
        self._memo[self._key(list(conds))] = True
        return True

    def core(self, conds: list[Any], labels: list[str]) -> list[str]:
        """The labels of an unsat core of ``conds`` (all labels when sat or unknown)."""
        self._sync()
        self.w.push()
        try:
            lits = [z3.Bool(f"__core_{i}") for i in range(len(conds))]
            for lit, c in zip(lits, conds, strict=True):
                self.w.add(z3.Implies(lit, c))
            if self.w.check(*lits) != z3.unsat:
                return labels
            core = {str(x) for x in self.w.unsat_core()}
            return [lab for i, lab in enumerate(labels) if f"__core_{i}" in core]
        finally:
            self.w.pop()

    def find(self, exact: Any, robust: Any = None, snap: bool = True) -> Answer:
        """Whether ``exact`` can hold; a witness that satisfies ``robust`` when one
        exists (``robust`` implies ``exact``), else a boundary witness. The question
        is decided by the decision solver; the witness comes from the witness solver."""
        # a small conjunction is asked as its conjuncts: an overlap's witness then
        # reuses the overlap's answer
        parts = tuple(exact.children()) if z3.is_and(exact) and exact.num_args() <= 4 \
            else (exact,)
        if not self._decide(parts):
            return Answer(False)
        rdom = self._robust_domain() if robust is not None else []
        self._sync()  # every term is built: side constraints go in outside the push
        w = self.w
        t0 = time.perf_counter()
        try:
            if robust is not None:
                w.push()
                try:
                    w.add(robust, *rdom)
                    res = w.check()
                    self.queries += 1
                    if res == z3.sat:
                        model = self._snap(w.model()) if snap else w.model()
                        return Answer(True, from_model(self.enc, model))
                    if res == z3.unknown:
                        raise SolverUnknown(w.reason_unknown())
                finally:
                    w.pop()
            w.push()
            try:
                w.add(exact)
                res = w.check()
                self.queries += 1
                if res == z3.unknown:
                    raise SolverUnknown(w.reason_unknown())
                if res == z3.unsat:  # cannot happen: the decision solver said sat
                    raise SolverUnknown("the witness solver disagrees with the decision solver")
                return Answer(True, from_model(self.enc, w.model(),
                                               boundary_only=robust is not None))
            finally:
                w.pop()
        finally:
            self.seconds += time.perf_counter() - t0

    def lit(self, key: Any, term: Any) -> z3.BoolRef:
        """An assumption literal that implies ``term`` (asserted once per key): queries
        over many combinations of the same terms then cost one ``check`` each."""
        if not hasattr(self, "_lits"):
            self._lits: dict[Any, z3.BoolRef] = {}
        hit = self._lits.get(key)
        if hit is None:
            hit = z3.Bool(f"__lit_{len(self._lits)}_{self.enc.prefix}")
            self._sync()
            self.s.add(z3.Implies(hit, term))
            self._sync()
            self._lits[key] = hit
        return hit

    def sat_lits(self, *lits: z3.BoolRef) -> bool:
        """Whether the domain with these literals' terms is satisfiable."""
        t0 = time.perf_counter()
        try:
            out = self.s.check(*lits)
        finally:
            self.queries += 1
            self.seconds += time.perf_counter() - t0
        if out == z3.unknown:
            raise SolverUnknown(self.s.reason_unknown())
        return out == z3.sat

    def _robust_domain(self) -> list[Any]:
        """The domain constraints at the margin (a witness clear of the field's edge)."""
        if not hasattr(self, "_rdom"):
            self._rdom = [self.enc.robust(c.expr) for c in self.enc.res.constraints]
        return self._rdom

    def _snap(self, model: z3.ModelRef) -> z3.ModelRef:
        """Pin the ball's and the robots' coordinates to a 5 cm grid, one at a time,
        as long as the (robust) query stays satisfiable (on the witness solver)."""
        w = self.w
        names = {d.name(): d for d in model.decls()}
        wanted = sorted(n for n in names if n.endswith((".x", ".y")) and
                        (n.startswith(self.enc.prefix + "state:ball.pos") or "own" in n
                         or "opp" in n))
        for name in wanted:
            d = names[name]
            v = model[d]
            if not z3.is_rational_value(v):
                continue
            f = Fraction(v.numerator_as_long(), v.denominator_as_long())
            g = round(f / _GRID) * _GRID
            if g == f:
                continue
            var = z3.Real(name)
            w.push()
            w.add(var == q(g))
            res = w.check()
            self.queries += 1
            if res == z3.sat:
                model = w.model()
                w.pop()
                w.add(var == q(g))  # inside the caller's push: kept until its pop
            else:
                w.pop()
        return model
