"""rustc-style text rendering of diagnostics.

::

    error[E101]: unknown name `ourbal`
     --> plays/attack.stp:3:9
      |
    3 |   pre ourbal && ballZone1
      |       ^^^^^^
      = help: did you mean `ourBall`?

Rendering is separate from finding: passes return :class:`~stp.diagnostics.Diagnostic`
values and only the tools call :func:`render`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

from stp.diagnostics import Diagnostic, Severity, Span

__all__ = ["render", "render_all", "summary_line"]

SourceLookup = Mapping[str, str] | Callable[[str], str | None] | None

_TAB = "    "
_MAX_SHOWN_LINE = 200


def _line_text(sources: SourceLookup, span: Span) -> str | None:
    if sources is None:
        return None
    text = sources(span.file) if callable(sources) else sources.get(span.file)
    if text is None:
        return None
    lines = text.splitlines()
    if 1 <= span.line <= len(lines):
        return lines[span.line - 1]
    if span.line == len(lines) + 1:
        return ""
    return None


def _snippet(span: Span, line: str) -> list[str]:
    col = max(span.column, 1)
    prefix = line[: col - 1].replace("\t", _TAB)
    if span.end_line == span.line:
        width = max(span.end_column - span.column, 1)
    else:
        width = max(len(line) - col + 1, 1)
    marked = line[col - 1 : col - 1 + width].replace("\t", _TAB)
    shown = line.replace("\t", _TAB)
    caret_start = len(prefix)
    caret_len = max(len(marked), 1)
    if len(shown) > _MAX_SHOWN_LINE:
        # Keep the marked part visible on very long lines (minified or generated input).
        lo = max(caret_start - 40, 0)
        shown = ("..." if lo else "") + shown[lo : lo + _MAX_SHOWN_LINE] + "..."
        caret_start = caret_start - lo + (3 if lo else 0)
        caret_len = min(caret_len, _MAX_SHOWN_LINE)
    gutter = str(span.line)
    pad = " " * len(gutter)
    return [
        f"{pad} |",
        f"{gutter} | {shown}",
        f"{pad} | {' ' * caret_start}{'^' * caret_len}",
    ]


def render(diagnostic: Diagnostic, sources: SourceLookup = None) -> str:
    """One diagnostic as text. ``sources`` maps a file name to its text (or is a
    function doing so); without it, only the header and location are shown."""
    d = diagnostic
    out = [f"{d.severity}[{d.code}]: {d.message}"]
    pad = " "
    line = None
    if d.span is not None:
        line = _line_text(sources, d.span)
        pad = " " * (len(str(d.span.line)) if line is not None else 1)
        out.append(f"{pad}--> {d.span}")
        if line is not None:
            out.extend(_snippet(d.span, line))
    for note in d.notes:
        text = note if note.startswith(("help:", "note:")) else f"note: {note}"
        out.append(f"{pad} = {text}")
    for rel in d.related:
        where = f" at {rel.span}" if rel.span is not None else ""
        out.append(f"{pad} = note: {rel.message}{where}")
    return "\n".join(out)


def summary_line(diagnostics: Iterable[Diagnostic]) -> str:
    """``2 errors, 1 warning, 1 note`` (empty string when there is nothing)."""
    diags = list(diagnostics)
    errors = sum(1 for d in diags if d.severity >= Severity.ERROR)
    warnings = sum(1 for d in diags if d.severity == Severity.WARNING)
    notes = sum(1 for d in diags if d.severity == Severity.NOTE)
    parts = []
    if errors:
        parts.append(f"{errors} error{'s' if errors != 1 else ''}")
    if warnings:
        parts.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    if notes:
        parts.append(f"{notes} note{'s' if notes != 1 else ''}")
    return ", ".join(parts)


def render_all(diagnostics: Iterable[Diagnostic], sources: SourceLookup = None) -> str:
    """Every diagnostic, separated by blank lines, then a summary line."""
    diags = list(diagnostics)
    if not diags:
        return ""
    blocks = [render(d, sources) for d in diags]
    summary = summary_line(diags)
    if summary:
        blocks.append(summary)
    return "\n\n".join(blocks) + "\n"
