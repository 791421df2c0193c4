"""Findings: the checker's diagnostics, with their witness, trace and plays
(``docs/checker.md`` lists every check).

A :class:`Finding` wraps a :class:`~stp.diagnostics.Diagnostic` (code, severity,
span, message, notes, related) with what a checker finding adds: the plays it is
about, a witness state, a trace (cross-role checks) and a fingerprint built from
the play names and the check, never from line numbers.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from stp.diagnostics import Diagnostic, Related, Severity, Span

from .witness import Witness

__all__ = ["Finding", "CHECKS", "CheckInfo", "make"]


@dataclass(frozen=True, slots=True)
class CheckInfo:
    """A check: its stable code, name, default severity and one-line description."""

    code: str
    name: str
    severity: Severity
    short: str


_E, _W, _N = Severity.ERROR, Severity.WARNING, Severity.NOTE

CHECKS: Mapping[str, CheckInfo] = {c.name: c for c in (
    CheckInfo("C101", "unsat-precondition", _E, "a play's precondition can never hold"),
    CheckInfo("C102", "unsat-invariant", _E, "a play's invariant can never hold"),
    CheckInfo("C103", "precondition-overlap", _N, "two plays apply in the same state"),
    CheckInfo("C104", "shadowed-play", _W,
              "wherever the play applies a higher-priority play applies too"),
    CheckInfo("C105", "coverage-gap", _W, "states where no play applies"),
    CheckInfo("C106", "invariant-not-implied", _E,
              "a state satisfies the precondition but not the invariant"),
    CheckInfo("C107", "unreachable-done", _W,
              "a DONE condition that can never hold while the invariant holds"),
    CheckInfo("C108", "role-count", _E,
              "robot range, precondition counts and team size contradict each other"),
    CheckInfo("C109", "rare-play", _N, "the share of the state space where a play applies"),
    CheckInfo("C110", "transient-gap", _N,
              "no play applies while a held predicate waits for its hold time"),
    CheckInfo("C111", "boundary-only", _N, "an overlap or gap of zero area (on a boundary)"),
    CheckInfo("C201", "dead-transition", _W, "a transition that can never fire"),
    CheckInfo("C202", "stuck-state", _E, "a state whose transitions are all dead"),
    CheckInfo("C203", "unreachable-state", _W, "a state the tactic cannot reach"),
    CheckInfo("C204", "no-exit", _W, "a reachable state from which no terminal state is reachable"),
    CheckInfo("C301", "starved-role", _W,
              "a filled role waits for an event no filled role sends it"),
    CheckInfo("C302", "play-deadlock", _E,
              "roles wait for events nothing will send, and the play cannot end"),
    CheckInfo("C303", "waits-for-end", _N,
              "a role can be left waiting for an event until the play ends"),
    CheckInfo("C401", "consensus-fragility", _N,
              "two robots' views, differing by sensing noise and clock skew, select different plays"),
    CheckInfo("C402", "chattering", _W,
              "a play's invariant fails within sensing error of where its precondition holds"),
    CheckInfo("C900", "solver-unknown", _W, "the solver could not decide within its time limit"),
    CheckInfo("C901", "unused-suppression", _N, "an inline suppression that matches no finding"),
)}


@dataclass(frozen=True, slots=True)
class Finding:
    """One checker finding."""

    diagnostic: Diagnostic
    plays: tuple[str, ...] = ()
    witness: Witness | None = None
    trace: tuple[Mapping[str, Any], ...] = ()
    data: Mapping[str, Any] = field(default_factory=dict)
    key: str = ""
    pair: tuple[Witness, Witness] | None = None
    """Two robots' world states at one moment (the consensus checks)."""

    @property
    def check(self) -> str:
        """The check's name."""
        return self.diagnostic.check

    @property
    def severity(self) -> Severity:
        """The severity."""
        return self.diagnostic.severity

    @property
    def fingerprint(self) -> str:
        """Stable across edits: the check, the plays and the finding's key."""
        text = "\x1f".join((self.check, *self.plays, self.key))
        return hashlib.sha256(text.encode()).hexdigest()[:32]


def make(check: str, span: Span | None, message: str, *, plays: tuple[str, ...] = (),
         witness: Witness | None = None, notes: tuple[str, ...] = (),
         related: tuple[Related, ...] = (), severity: Severity | None = None,
         trace: tuple[Mapping[str, Any], ...] = (), data: Mapping[str, Any] | None = None,
         key: str = "", pair: tuple[Witness, Witness] | None = None) -> Finding:
    """A finding of ``check`` (its code and default severity from :data:`CHECKS`)."""
    info = CHECKS[check]
    diag = Diagnostic(info.code, info.severity if severity is None else severity, span, message,
                      check=check, notes=notes, related=related)
    return Finding(diag, plays, witness, trace, dict(data or {}), key, pair)
