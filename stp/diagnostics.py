"""Source spans and diagnostics, shared by the language, the checker and the tools.

Diagnostics are values: passes return them, reporters render them. Nothing here
prints. The text renderer lives in :mod:`stp.lang.render` (rustc-style carets).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

__all__ = ["Span", "Severity", "Diagnostic", "Related", "has_errors"]


@dataclass(frozen=True, slots=True)
class Span:
    """A region of a source file. Lines and columns are 1-based; ``end_*`` is inclusive
    of the last character's line and exclusive of its column (as lark reports them)."""

    file: str
    line: int
    column: int
    end_line: int
    end_column: int

    @staticmethod
    def point(file: str, line: int, column: int) -> Span:
        """A one-character span at ``line:column``."""
        return Span(file, line, column, line, column + 1)

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class Severity(enum.IntEnum):
    """How bad a diagnostic is; ordered so that ``>=`` compares with a fail level."""

    NOTE = 0
    """Information only."""
    WARNING = 1
    """Probably a mistake; compilation still succeeds."""
    ERROR = 2
    """The input is invalid; compilation fails (exit code 1)."""

    def __str__(self) -> str:
        return self.name.lower()


@dataclass(frozen=True, slots=True)
class Related:
    """A secondary location that explains a diagnostic (``defined here``)."""

    span: Span | None
    message: str


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding: a stable ``code`` (``E101``, ``W201``...), the pass that made it
    (``check``), a severity, where, and what. ``notes`` are extra lines (``help: did
    you mean ...``), ``related`` points at other places."""

    code: str
    severity: Severity
    span: Span | None
    message: str
    check: str = "lang"
    notes: tuple[str, ...] = ()
    related: tuple[Related, ...] = field(default=())


def has_errors(diagnostics: list[Diagnostic] | tuple[Diagnostic, ...]) -> bool:
    """True if any diagnostic is an error."""
    return any(d.severity >= Severity.ERROR for d in diagnostics)
