"""Reporters: findings as text, JSON, SARIF 2.1.0 and GitHub workflow annotations
(``docs/checker.md``, "Output formats"). Pure: each returns a string.

Compile diagnostics (``E101``, ``W102``...) are reported alongside, as findings of
the check ``lang`` with their own codes.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

from stp.diagnostics import Diagnostic, Severity
from stp.lang.render import render_all

from .findings import CHECKS, Finding

__all__ = ["render_text", "render_json", "render_sarif", "render_github", "FORMATS",
           "JSON_VERSION", "GITHUB_LIMIT", "Summary"]

JSON_VERSION = 1
"""The version of the JSON output (``docs/checker.schema.json``)."""

GITHUB_LIMIT = 10
"""GitHub shows at most 10 annotations of each level (error, warning, notice) per step
(GitHub Docs, "Workflow commands": annotation limits); the rest are summarised."""

Summary = Mapping[str, Any]

_TOOL_URI = "https://github.com/stp-toolkit/stp/blob/main/docs/checker.md"


def _lang(d: Diagnostic) -> Finding:
    return Finding(d, key=f"{d.code}:{d.message}")


def render_text(findings: Sequence[Finding], sources: Mapping[str, str]) -> str:
    """rustc-style text (the compiler's renderer), witness in notes."""
    return render_all([f.diagnostic for f in findings], dict(sources))


def _diag_json(f: Finding) -> dict[str, Any]:
    d = f.diagnostic
    sp = d.span
    return {
        "code": d.code,
        "check": d.check,
        "severity": str(d.severity),
        "message": d.message,
        "file": sp.file if sp else None,
        "line": sp.line if sp else None,
        "column": sp.column if sp else None,
        "end_line": sp.end_line if sp else None,
        "end_column": sp.end_column if sp else None,
        "plays": list(f.plays),
        "witness": f.witness.to_json() if f.witness is not None else None,
        "witness_pair": [w.to_json() for w in f.pair] if f.pair is not None else None,
        "trace": [dict(step) for step in f.trace],
        "related": [{"message": r.message, "file": r.span.file if r.span else None,
                     "line": r.span.line if r.span else None,
                     "column": r.span.column if r.span else None} for r in d.related],
        "notes": list(d.notes),
        "data": _plain(f.data),
        "fingerprint": f.fingerprint,
    }


def _plain(v: Any) -> Any:
    if callable(getattr(v, "to_json", None)):  # a Witness in data (a consensus pair's)
        return v.to_json()
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, float):
        return round(v, 6)
    return v


def render_json(findings: Sequence[Finding], summary: Summary) -> str:
    """The documented JSON object: ``version``, ``diagnostics``, ``summary``."""
    counts = Counter(f.check for f in findings)
    out = {
        "version": JSON_VERSION,
        "diagnostics": [_diag_json(f) for f in findings],
        "summary": {
            "counts": dict(sorted(counts.items())),
            "severities": {s: sum(1 for f in findings if str(f.severity) == s)
                           for s in ("error", "warning", "note")},
            **_plain(dict(summary)),
        },
    }
    return json.dumps(out, indent=2, sort_keys=False) + "\n"


_SARIF_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "note"}


def _sarif_loc(span: Any, message: str | None = None) -> dict[str, Any]:
    loc: dict[str, Any] = {"physicalLocation": {
        "artifactLocation": {"uri": span.file},
        "region": {"startLine": span.line, "startColumn": span.column,
                   "endLine": span.end_line, "endColumn": max(span.end_column, span.column + 1)
                   if span.end_line == span.line else span.end_column}}}
    if message is not None:
        loc["message"] = {"text": message}
    return loc


def render_sarif(findings: Sequence[Finding], version: str = "0") -> str:
    """SARIF 2.1.0 for GitHub code scanning: ``ruleId`` the code, rules with short and
    full descriptions and help, ``relatedLocations``, ``partialFingerprints`` from
    the plays and the check."""
    rules: dict[str, dict[str, Any]] = {}
    for f in findings:
        d = f.diagnostic
        if d.code in rules:
            continue
        info = CHECKS.get(d.check)
        short = info.short if info else f"compile diagnostic {d.code}"
        rules[d.code] = {
            "id": d.code,
            "name": d.check if info else f"lang-{d.code}",
            "shortDescription": {"text": short},
            "fullDescription": {"text": f"{d.check}: {short}"},
            "help": {"text": f"See docs/checker.md#{d.check}" if info else
                     f"See docs/diagnostics.md#{d.code.lower()}"},
            "helpUri": f"{_TOOL_URI}#{d.check}",
            "defaultConfiguration": {"level": _SARIF_LEVEL[info.severity if info
                                                           else d.severity]},
        }
    order = sorted(rules)
    results = []
    for f in findings:
        d = f.diagnostic
        res: dict[str, Any] = {
            "ruleId": d.code,
            "ruleIndex": order.index(d.code),
            "level": _SARIF_LEVEL[d.severity],
            "message": {"text": d.message + "".join(f"\n{n}" for n in d.notes)},
            "partialFingerprints": {"stpFingerprint/v1": f.fingerprint},
        }
        if f.pair is not None:
            res["properties"] = {"witnessPair": [w.to_json() for w in f.pair]}
        if d.span is not None:
            res["locations"] = [_sarif_loc(d.span)]
        related = [_sarif_loc(r.span, r.message) for r in d.related if r.span is not None]
        if related:
            for i, rl in enumerate(related):
                rl["id"] = i
            res["relatedLocations"] = related
        results.append(res)
    doc = {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "stp-lint", "version": version,
                                "informationUri": _TOOL_URI,
                                "rules": [rules[k] for k in order]}},
            "results": results,
        }],
    }
    return json.dumps(doc, indent=2) + "\n"


def _gh_escape(s: str, prop: bool = False) -> str:
    s = s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    if prop:
        s = s.replace(":", "%3A").replace(",", "%2C")
    return s


_GH_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "notice"}


def render_github(findings: Sequence[Finding]) -> str:
    """``::error file=...,line=...,col=...::message`` lines, at most
    :data:`GITHUB_LIMIT` per level, then a summary of the rest. A cross-role
    finding's trace follows its message, one step a line."""
    lines = []
    shown: Counter[str] = Counter()
    left: Counter[str] = Counter()
    for f in findings:
        d = f.diagnostic
        level = _GH_LEVEL[d.severity]
        if shown[level] >= GITHUB_LIMIT:
            left[level] += 1
            continue
        shown[level] += 1
        props = []
        if d.span is not None:
            props += [f"file={_gh_escape(d.span.file, True)}", f"line={d.span.line}",
                      f"col={d.span.column}", f"endLine={d.span.end_line}",
                      f"endColumn={d.span.end_column}"]
        props.append(f"title={_gh_escape(f'{d.code} {d.check}', True)}")
        msg = d.message
        if f.pair is not None and d.notes:
            msg += f" ({d.notes[0]})"  # the witness pair in words
        if f.trace:
            msg += "".join(f"\n{n}" for n in d.notes)  # a cross-role finding's trace
        lines.append(f"::{level} {','.join(props)}::{_gh_escape(msg)}")
    if left:
        rest = ", ".join(f"{n} more {lv}{'s' if n != 1 else ''}" for lv, n in sorted(left.items()))
        lines.append(f"::notice title=stp lint::{rest} not shown (GitHub's annotation limit); "
                     "run `stp lint --format text` for all")
    return "\n".join(lines) + ("\n" if lines else "")


FORMATS = ("text", "json", "sarif", "github")
