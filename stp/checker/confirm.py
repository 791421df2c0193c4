"""Confirm a finding on its witness with the evaluators (``docs/checker.md``,
"Witnesses"): the rule above all is that every witness really shows its finding.

:func:`confirm` evaluates the witness with the reference evaluator (exact) and the
fast evaluator and returns the list of what does not hold (empty: confirmed).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from stp.lang.ir.resolve import Resolved
from stp.semantics.fast import compile_expr
from stp.semantics.plays import applicable, play_robots
from stp.semantics.reference import evaluate

from .findings import Finding
from .witness import Witness

__all__ = ["confirm", "claims", "nudged"]


def _applies(res: Resolved, w: Witness, name: str, exact: bool) -> bool:
    ctx = w.context()
    n = len(play_robots(res, ctx.world))
    return applicable(res.plays[name], n, ctx, exact=exact)


def claims(res: Resolved, f: Finding) -> list[tuple[str, bool]]:
    """What the finding says about its witness, as (statement, expected truth)."""
    c = f.check
    p = f.plays
    if f.pair is not None and c == "consensus-fragility":
        v1, v2 = f.data["votes"]
        return [(f"robot 1 votes {v1}", True), (f"robot 2 votes {v2}", True),
                ("one moment", True)]
    if f.pair is not None and c == "chattering":
        return [(f"applies {p[0]} (robot state 1)", True),
                (f"invariant {p[0]} (robot state 2)", False), ("one moment", True)]
    if c in ("precondition-overlap", "boundary-only") and "overlaps" in f.data:
        return [(f"applies {p[0]}", True), (f"applies {p[1]}", True)]
    if c in ("coverage-gap", "boundary-only"):
        out = [(f"applies {name}", False) for name in p]
        pb = res.playbooks.get(f.data.get("playbook", ""))
        if pb is not None and pb.coverage is not None:
            out.append(("coverage", True))
        out.append(("constraints", True))
        return out
    if c == "transient-gap":
        return ([(f"applies {name}", False) for name in p]
                + [("settled: " + " or ".join(f"applies {name}" for name in p), True)])
    if c == "invariant-not-implied":
        return [(f"applies {p[0]}", True), (f"invariant {p[0]}", False)]
    if c == "shadowed-play":
        return [(f"applies {p[0]}", True)] + [(f"applies {t}", True) for t in p[1:2]]
    if c == "starved-role":
        n = f.data["team_sizes"][0]
        return [(f"applies {p[0]}", True), (f"play robots {n}", True)]
    return []


def _holds(res: Resolved, f: Finding, w: Witness, stmt: str, exact: bool) -> bool:
    if stmt.startswith("settled: "):
        settled = replace(w, holds=None)
        return any(_holds(res, f, settled, part, exact)
                   for part in stmt.removeprefix("settled: ").split(" or "))
    kind, _, arg = stmt.partition(" ")
    ctx = w.context()
    if kind == "applies":
        return _applies(res, w, arg, exact)
    if kind == "invariant":
        e = res.plays[arg].invariant
        return bool(evaluate(e, ctx) if exact else compile_expr(e)(ctx))
    if kind == "coverage":
        pb = res.playbooks[f.data["playbook"]]
        assert pb.coverage is not None
        return bool(evaluate(pb.coverage, ctx) if exact else compile_expr(pb.coverage)(ctx))
    if kind == "constraints":
        return all(bool(evaluate(c.expr, ctx)) for c in res.constraints)
    if stmt.startswith("play robots"):
        return len(play_robots(res, ctx.world)) == int(stmt.rsplit(" ", 1)[1])
    raise ValueError(stmt)


def nudged(w: Witness, dx: float, dy: float) -> Witness:
    """The witness with its ball moved by ``(dx, dy)``."""
    b = w.world.ball
    return replace(w, world=replace(w.world, ball=replace(b, pos=(b.pos[0] + dx,
                                                                  b.pos[1] + dy))))


def confirm(res: Resolved, f: Finding, nudge_m: float = 0.0) -> list[str]:
    """What of the finding's claims its witness does not show (reference and fast
    evaluator); with ``nudge_m``, also with the ball moved that far each way (a
    witness away from boundaries keeps its claims)."""
    if f.pair is not None:
        from .confirm_pair import confirm_pair

        return confirm_pair(res, f, nudge_m)
    if f.witness is None:
        return ["no witness"]
    problems: list[str] = []
    worlds: list[tuple[str, Any]] = [("", f.witness)]
    if nudge_m and not f.witness.boundary_only:
        worlds += [(f" (ball nudged {dx:+g}, {dy:+g})", nudged(f.witness, dx, dy))
                   for dx, dy in ((nudge_m, 0), (-nudge_m, 0), (0, nudge_m), (0, -nudge_m))]
    for label, w in worlds:
        for stmt, want in claims(res, f):
            for exact in (True, False):
                if _holds(res, f, w, stmt, exact) != want:
                    ev = "reference" if exact else "fast"
                    problems.append(f"{stmt} is not {want} by the {ev} evaluator{label}")
    return problems
