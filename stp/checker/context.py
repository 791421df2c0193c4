"""What every analysis of one compiled program shares: the resolved IR, the z3
encoding, one incremental solver, and the queries z3 could not decide."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import z3

from stp.diagnostics import Span
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved

from . import boxform
from .encode import Encoding
from .findings import Finding, make
from .solver import DEFAULT_TIMEOUT_MS, Solver, SolverUnknown
from .z3fast import And, Or

__all__ = ["Analysis", "conjuncts", "reads"]


@dataclass
class Analysis:
    """The shared state of one program's analyses."""

    res: Resolved
    timeout_ms: int = DEFAULT_TIMEOUT_MS
    enc: Encoding = field(init=False)
    solver: Solver = field(init=False)
    unknown: list[Finding] = field(default_factory=list)
    _terms: dict[Any, Any] = field(default_factory=dict)
    products: dict[Any, Any] = field(default_factory=dict)
    """Cross-role products by the shape of their model (``stp.checker.product``)."""

    def __post_init__(self) -> None:
        self.enc = Encoding(self.res)
        self.solver = Solver(self.enc, self.timeout_ms)

    def box_domain(self) -> boxform.Domain | None:
        """The domain in box form (``None``: it is not), computed once."""
        if "box_domain" not in self._terms:
            self._terms["box_domain"] = boxform.domain_form(self.res)
        out: boxform.Domain | None = self._terms["box_domain"]
        return out

    def form(self, play: r.Play) -> boxform.Form | None:
        """The play in box form over :meth:`box_domain` (``None``: it is not)."""
        key = ("form", play.name)
        if key not in self._terms:
            dom = self.box_domain()
            self._terms[key] = boxform.play_form(dom, play) if dom is not None else None
        out: boxform.Form | None = self._terms[key]
        return out

    def play_count(self, play: r.Play) -> z3.BoolRef:
        """The play's robot range, on the number of play robots."""
        key = ("count", play.min_robots, play.max_robots)
        if key not in self._terms:
            n = self.enc.n_play_robots()
            self._terms[key] = And(n >= play.min_robots, n <= play.max_robots)
        out: z3.BoolRef = self._terms[key]
        return out

    def applies(self, play: r.Play) -> z3.BoolRef:
        """The play applies (settled, exact)."""
        key = ("applies", play.name)
        if key not in self._terms:
            self._terms[key] = And(self.play_count(play), self.enc.expr(play.precondition))
        out: z3.BoolRef = self._terms[key]
        return out

    def applies_robust(self, play: r.Play, positive: bool = True) -> z3.BoolRef:
        """The play applies (or does not), every atom at the margin."""
        key = ("robust", play.name, positive)
        if key not in self._terms:
            if positive:
                t = And(self.play_count(play), self.enc.robust(play.precondition))
            else:
                t = Or(z3.Not(self.play_count(play)),
                          self.enc.robust(play.precondition, positive=False))
            self._terms[key] = t
        out: z3.BoolRef = self._terms[key]
        return out

    def guarded(self, what: str, span: Span | None, plays: tuple[str, ...],
                fn: Callable[[], Any]) -> Any:
        """Run ``fn``; a :class:`SolverUnknown` becomes a ``solver-unknown`` finding
        (never dropped) and ``None`` is returned."""
        try:
            return fn()
        except SolverUnknown as exc:
            self.unknown.append(make(
                "solver-unknown", span, f"the solver could not decide {what} within "
                f"{self.timeout_ms} ms ({exc.reason})", plays=plays, key=what))
            return None


def conjuncts(e: r.Expr) -> list[r.Expr]:
    """The top-level conjuncts of ``e`` (through ``&&``, not through predicates)."""
    if isinstance(e, r.BoolOp) and e.op.name == "AND":
        out: list[r.Expr] = []
        for o in e.operands:
            out += conjuncts(o)
        return out
    return [e]


def reads(e: Any) -> set[str]:
    """The names of the state variables (and free predicates) ``e`` reads."""
    out: set[str] = set()
    seen: set[int] = set()

    def walk(node: Any) -> None:
        if node is None or isinstance(node, str | int | float | bool) or id(node) in seen:
            return
        if isinstance(node, tuple):
            for x in node:
                walk(x)
            return
        seen.add(id(node))
        if isinstance(node, (r.StateVar, r.ActiveCount)):
            out.add(node.name)
        elif isinstance(node, r.Count):
            out.add(f"the {node.collection.value} robots")
        elif isinstance(node, r.Pred) and node.body is None:
            out.add(node.name)
        for name in getattr(node, "__slots__", ()):
            if name != "span":
                walk(getattr(node, name, None))

    walk(e)
    return out
