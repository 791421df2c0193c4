"""Findings inside a shipped vocabulary point at the user's line that brings them in
(``docs/checker.md``, "Locations").

A finding whose span lies in a shipped vocabulary (a file ``stp-prelude:...``, such
as a transition of a prelude tactic that is dead under the user's play) is moved to
the user's line:

1. the use: the role of the finding's play whose tactic sequence calls the prelude
   tactic the span lies in (the tactic call, else the role);
2. else the import: the line of the user's file that imports the vocabulary,
   directly or through other shipped vocabularies (``import "tu"`` brings in
   ``msl_tactics``);
3. else, for a legacy dialect whose vocabulary comes with the dialect (no import
   line), the finding's play, else the first line of the user's file.

The vocabulary's own location becomes the first related location ("in the shipped
vocabulary"), so text, JSON, SARIF and GitHub output all show both. Pure: returns new
findings.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import replace
from typing import Any

from stp.diagnostics import Related, Span
from stp.lang import ir
from stp.lang.loader import PRELUDE_DISPLAY

from .findings import Finding

__all__ = ["in_prelude", "user_span", "to_user_lines"]


def in_prelude(span: Span | None) -> bool:
    """Whether ``span`` lies in a shipped vocabulary."""
    return span is not None and str(span.file).startswith(PRELUDE_DISPLAY)


def _prelude_name(path: str) -> str:
    base = os.path.basename(path)
    return PRELUDE_DISPLAY + (base if os.path.splitext(base)[1] else base + ".stp")


def _closure(modules: Sequence[ir.Module]) -> dict[str, set[str]]:
    """Each shipped vocabulary -> the shipped vocabularies it brings in (itself too)."""
    direct: dict[str, set[str]] = {}
    for m in modules:
        if m.path.startswith(PRELUDE_DISPLAY):
            direct[m.path] = {_prelude_name(i.path) for i in m.of_type(ir.Import)}
    out: dict[str, set[str]] = {}
    for start in direct:
        seen = {start}
        todo = [start]
        while todo:
            for nxt in direct.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        out[start] = seen
    return out


def _within(span: Span, outer: Span | None) -> bool:
    return (outer is not None and outer.file == span.file
            and outer.line <= span.line <= max(outer.end_line, outer.line))


def _use_site(span: Span, f: Finding, res: Any) -> Span | None:
    for name in f.plays:
        play = res.plays.get(name)
        if play is None or in_prelude(play.span):
            continue
        for role in play.roles:
            for call in role.tactics:
                t = res.tactics.get(call.tactic)
                if t is not None and _within(span, t.span):
                    return call.span if call.span is not None and not in_prelude(call.span) \
                        else role.span
    return None


def _import_site(span: Span, f: Finding, modules: Sequence[ir.Module], res: Any) -> Span | None:
    closure = _closure(modules)
    user = [m for m in modules if not m.path.startswith(PRELUDE_DISPLAY)]
    # prefer the file of the finding's play, then the root (the last module)
    files = [p.span.file for n in f.plays if (p := res.plays.get(n)) is not None
             and p.span is not None and not in_prelude(p.span)]
    order = sorted(user, key=lambda m: (m.path not in files, -user.index(m)))
    legacy: Span | None = None
    for m in order:
        for imp in m.of_type(ir.Import):
            if span.file in closure.get(_prelude_name(imp.path), ()):
                if imp.span is not None:
                    return imp.span
                if legacy is None:  # the dialect's own vocabulary: no line of its own
                    legacy = Span.point(m.path, 1, 1)
    if legacy is not None:
        for n in f.plays:
            p = res.plays.get(n)
            if p is not None and p.span is not None and not in_prelude(p.span):
                return p.span
    return legacy


def user_span(span: Span, f: Finding, modules: Sequence[ir.Module], res: Any) -> Span | None:
    """The user's line that brings ``span`` (in a shipped vocabulary) into the check."""
    return _use_site(span, f, res) or _import_site(span, f, modules, res)


def to_user_lines(findings: Iterable[Finding], modules: Sequence[ir.Module], res: Any
                  ) -> list[Finding]:
    """``findings`` with those inside a shipped vocabulary moved to the user's line,
    the vocabulary's location kept as the first related location."""
    out = []
    for f in findings:
        d = f.diagnostic
        if not in_prelude(d.span):
            out.append(f)
            continue
        assert d.span is not None
        where = user_span(d.span, f, modules, res)
        if where is None:
            out.append(f)
            continue
        rel = Related(d.span, f"in the shipped vocabulary `{d.span.file.removeprefix(PRELUDE_DISPLAY)}`")
        out.append(replace(f, diagnostic=replace(d, span=where, related=(rel, *d.related))))
    return out
