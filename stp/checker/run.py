"""Run every analysis on one compiled program (``docs/checker.md``).

The analyses run in a fixed order (:data:`PASSES`), each a function of the shared
:class:`~stp.checker.context.Analysis`; the result is sorted canonically so that
two runs give identical output.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.lang.loader import PRELUDE_DISPLAY, CompileResult, compile_file

from .context import Analysis
from .disagree import check_disagreement
from .findings import Finding
from .fsm import check_tactics
from .play_logic import check_playbook, check_plays
from .product import check_cross_roles
from .rare import play_shares
from .solver import DEFAULT_TIMEOUT_MS
from .views import ConsensusSettings

__all__ = ["CheckResult", "check_file", "check_resolved", "user_plays"]


@dataclass(frozen=True, slots=True)
class CheckResult:
    """The findings of one program and its summary figures."""

    findings: tuple[Finding, ...]
    shares: Mapping[str, float] = field(default_factory=dict)
    queries: int = 0
    solver_s: float = 0.0
    seconds: float = 0.0


def _own(span: Any) -> bool:
    return span is not None and not str(span.file).startswith(PRELUDE_DISPLAY)


def user_plays(res: Resolved) -> list[r.Play]:
    """The plays declared outside the shipped vocabularies."""
    return [p for p in res.plays.values() if _own(p.span)]


def check_resolved(res: Resolved, timeout_ms: int = DEFAULT_TIMEOUT_MS,
                   shares: bool = True, done: set[tuple[str, str]] | None = None,
                   consensus: ConsensusSettings | None = None) -> CheckResult:
    """Run every analysis on a resolved program. ``done`` (shared between the files
    of one ``stp lint`` run) names the playbooks already checked, by file and name:
    a playbook that several checked files import is checked once."""
    t0 = time.perf_counter()
    an = Analysis(res, timeout_ms)
    plays = user_plays(res)
    findings: list[Finding] = []
    findings += check_plays(an, plays)
    checked: list[r.Playbook] = []
    for pb in res.playbooks.values():
        if pb.implied or _own(pb.span):
            key = (str(pb.span.file) if pb.span else "", pb.name)
            if done is not None and pb.span is not None:
                if key in done:
                    continue
                done.add(key)
            findings += check_playbook(an, pb)
            checked.append(pb)
    findings += check_tactics(an, plays)
    for play in plays:
        findings += check_cross_roles(an, play)
    extra, n_views = check_disagreement(res, plays, checked, consensus or ConsensusSettings(),
                                        timeout_ms, an.enc)
    findings += extra
    findings += an.unknown
    share_map: dict[str, float] = {}
    if shares and plays:
        share_map = play_shares(res, plays)
        never = {f.plays[0] for f in findings if f.plays and (
            f.check == "unsat-precondition" or (f.check == "role-count"
                                               and f.data.get("feasible") is not None
                                               and f.key == "none"))}
        findings += _rare(res, [p for p in plays if p.name not in never], share_map)
    findings = sorted(_dedupe(findings), key=_order)
    return CheckResult(tuple(findings), share_map, an.solver.queries + n_views, an.solver.seconds,
                       time.perf_counter() - t0)


def _rare(res: Resolved, plays: list[r.Play], shares: Mapping[str, float]) -> list[Finding]:
    from .rare import rare_findings

    return rare_findings(res, plays, shares)


def _dedupe(fs: list[Finding]) -> list[Finding]:
    seen: set[tuple[str, str, str]] = set()
    out = []
    for f in fs:
        k = (f.diagnostic.code, str(f.diagnostic.span), f.diagnostic.message)
        if k not in seen:
            seen.add(k)
            out.append(f)
    return out


def _order(f: Finding) -> tuple[Any, ...]:
    sp = f.diagnostic.span
    return (str(sp.file) if sp else "", sp.line if sp else 0, sp.column if sp else 0,
            f.diagnostic.code, f.diagnostic.message)


def check_file(path: str, dialect: str = "auto",
               timeout_ms: int = DEFAULT_TIMEOUT_MS) -> tuple[CompileResult, CheckResult | None]:
    """Compile ``path`` and check it (``None`` when it does not compile)."""
    cr = compile_file(path, dialect=dialect)
    if not cr.ok:
        return cr, None
    return cr, check_resolved(cr.resolved, timeout_ms)
