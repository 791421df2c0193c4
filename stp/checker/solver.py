"""One incremental z3 solver per program: fixed seeds, a time limit per query, and
witness search away from boundaries (``docs/checker.md``, "Witnesses").

:meth:`Solver.find` answers whether a condition can hold; when it can, it returns a
witness chosen at :data:`~stp.checker.encode.DEFAULT_MARGIN_M` inside every atom's
boundary when such a state exists (else marked ``boundary_only``), with its ball
and robot coordinates snapped to a 5 cm grid where that keeps the margin, so that
the same input gives the same witness.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from .encode import Encoding, q
from .witness import Witness, from_model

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
    """An incremental solver over one :class:`Encoding` with its domain asserted."""

    def __init__(self, enc: Encoding, timeout_ms: int = DEFAULT_TIMEOUT_MS) -> None:
        self.enc = enc
        self.timeout_ms = timeout_ms
        self.s = z3.SolverFor("QF_NRA") if False else z3.Solver()
        self.s.set("timeout", timeout_ms)
        self.s.set("random_seed", 0)
        self.s.add(enc.domain())
        self._sides = len(enc.side)
        self.queries = 0
        self.seconds = 0.0

    def _sync(self) -> None:
        side = self.enc.side
        if len(side) > self._sides:
            self.s.add(*side[self._sides:])
            self._sides = len(side)

    def check(self, *conds: Any) -> z3.CheckSatResult:
        """Check the domain with ``conds``; raises :class:`SolverUnknown`."""
        self._sync()
        t0 = time.perf_counter()
        self.s.push()
        try:
            self.s.add(*conds)
            self._sync_inside()
            out = self.s.check()
        finally:
            self.s.pop()
            self.queries += 1
            self.seconds += time.perf_counter() - t0
        if out == z3.unknown:
            raise SolverUnknown(self.s.reason_unknown())
        return out

    def _sync_inside(self) -> None:
        side = self.enc.side
        if len(side) > self._sides:
            self.s.add(*side[self._sides:])

    def sat(self, *conds: Any) -> bool:
        """Whether the domain with ``conds`` is satisfiable."""
        return self.check(*conds) == z3.sat

    def core(self, conds: list[Any], labels: list[str]) -> list[str]:
        """The labels of an unsat core of ``conds`` (all labels when sat or unknown)."""
        self._sync()
        self.s.push()
        try:
            lits = [z3.Bool(f"__core_{i}") for i in range(len(conds))]
            for lit, c in zip(lits, conds, strict=True):
                self.s.add(z3.Implies(lit, c))
            self._sync_inside()
            if self.s.check(*lits) != z3.unsat:
                return labels
            core = {str(x) for x in self.s.unsat_core()}
            return [lab for i, lab in enumerate(labels) if f"__core_{i}" in core]
        finally:
            self.s.pop()

    def find(self, exact: Any, robust: Any = None, snap: bool = True) -> Answer:
        """Whether ``exact`` can hold; a witness that satisfies ``robust`` when one
        exists (``robust`` implies ``exact``), else a boundary witness."""
        self._sync()
        t0 = time.perf_counter()
        try:
            if robust is not None:
                # most queries are unsat: ask the exact question first (one query)
                self.s.push()
                try:
                    self.s.add(exact)
                    self._sync_inside()
                    res0 = self.s.check()
                    self.queries += 1
                    if res0 == z3.unknown:
                        raise SolverUnknown(self.s.reason_unknown())
                    if res0 == z3.unsat:
                        return Answer(False)
                finally:
                    self.s.pop()
            self.s.push()
            try:
                if robust is not None:
                    self.s.add(robust, *self._robust_domain())
                    self._sync_inside()
                    res = self.s.check()
                    self.queries += 1
                    if res == z3.sat:
                        model = self._snap(self.s.model()) if snap else self.s.model()
                        return Answer(True, from_model(self.enc, model))
                    if res == z3.unknown:
                        raise SolverUnknown(self.s.reason_unknown())
            finally:
                self.s.pop()
            self.s.push()
            try:
                self.s.add(exact)
                self._sync_inside()
                res = self.s.check()
                self.queries += 1
                if res == z3.unknown:
                    raise SolverUnknown(self.s.reason_unknown())
                if res == z3.unsat:
                    return Answer(False)
                return Answer(True, from_model(self.enc, self.s.model(),
                                               boundary_only=robust is not None))
            finally:
                self.s.pop()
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
        as long as the (robust) query stays satisfiable."""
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
            self.s.push()
            self.s.add(var == q(g))
            res = self.s.check()
            self.queries += 1
            if res == z3.sat:
                model = self.s.model()
                self.s.pop()
                self.s.add(var == q(g))  # inside the caller's push: kept until its pop
            else:
                self.s.pop()
        return model
