"""``stp lint`` configuration, inline suppressions and baselines
(``docs/checker.md``, "Configuration").

Configuration comes from ``--config FILE``, else ``stp.toml``, else the
``[tool.stp]`` table of ``pyproject.toml`` in the current folder::

    [tool.stp]                   # in stp.toml: the same keys at top level (or [tool.stp])
    select = ["coverage-gap", "precondition-overlap"]   # only these checks
    ignore = ["rare-play"]                              # never these
    fail-level = "warning"
    timeout-ms = 5000
    [tool.stp.severity]
    coverage-gap = "error"
    [tool.stp.consensus]         # the consensus checks' assumptions (docs/checker.md)
    k = 2                        # standard errors each sensed value may be off
    clock-skew-s = 0.01          # between two robots' snapshots
    ball-speed-mps = 10          # the ball's travel during the skew
    robot-speed-mps = 1.8        # the opponents' travel during the skew
    warn-share = 0.1             # consensus-fragility is a warning above this share

Bad configuration is a :class:`ConfigError` with the file and the key (exit 2).
"""

from __future__ import annotations

import json
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from stp.diagnostics import Severity

from .findings import CHECKS, Finding, make
from .views import ConsensusSettings, parse_settings

__all__ = ["Config", "ConfigError", "load_config", "apply_config", "suppress", "load_baseline",
           "SEVERITIES"]

SEVERITIES = {"error": Severity.ERROR, "warning": Severity.WARNING, "note": Severity.NOTE}
_KEYS = {"select", "ignore", "fail-level", "timeout-ms", "severity", "consensus"}


class ConfigError(Exception):
    """Invalid configuration (a usage error)."""


@dataclass(frozen=True, slots=True)
class Config:
    """The effective configuration."""

    select: frozenset[str] | None = None
    ignore: frozenset[str] = frozenset()
    fail_level: Severity | None = None
    timeout_ms: int | None = None
    severity: Mapping[str, Severity] = field(default_factory=dict)
    source: str | None = None
    consensus: ConsensusSettings = field(default_factory=ConsensusSettings)


def _checks(v: Any, where: str) -> frozenset[str]:
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        raise ConfigError(f"{where}: expected a list of check names")
    for x in v:
        if x not in CHECKS and x != "lang":
            raise ConfigError(f"{where}: unknown check `{x}` (checks: {', '.join(CHECKS)})")
    return frozenset(v)


def _parse(table: Mapping[str, Any], where: str) -> Config:
    unknown = set(table) - _KEYS
    if unknown:
        raise ConfigError(f"{where}: unknown key `{sorted(unknown)[0]}` "
                          f"(keys: {', '.join(sorted(_KEYS))})")
    sel = _checks(table["select"], f"{where}: select") if "select" in table else None
    ign = _checks(table.get("ignore", []), f"{where}: ignore")
    fl = table.get("fail-level")
    if fl is not None and fl not in SEVERITIES:
        raise ConfigError(f"{where}: fail-level must be error, warning or note, not `{fl}`")
    tm = table.get("timeout-ms")
    if tm is not None and (not isinstance(tm, int) or isinstance(tm, bool) or tm <= 0):
        raise ConfigError(f"{where}: timeout-ms must be a positive integer")
    sev_t = table.get("severity", {})
    if not isinstance(sev_t, Mapping):
        raise ConfigError(f"{where}: severity must be a table of check = level")
    sev = {}
    for k, v in sev_t.items():
        if k not in CHECKS:
            raise ConfigError(f"{where}: severity: unknown check `{k}`")
        if v not in SEVERITIES:
            raise ConfigError(f"{where}: severity.{k} must be error, warning or note")
        sev[k] = SEVERITIES[v]
    try:
        cons = parse_settings(table.get("consensus", {}), "consensus")
    except ValueError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    return Config(sel, ign, SEVERITIES[fl] if fl else None, tm, sev, where, cons)


def load_config(path: str | None, cwd: Path | None = None) -> Config:
    """The configuration from ``path``, else ``stp.toml``, else ``pyproject.toml``."""
    base = cwd or Path.cwd()
    candidates = [Path(path)] if path else [base / "stp.toml", base / "pyproject.toml"]
    for p in candidates:
        if not p.is_file():
            if path:
                raise ConfigError(f"{path}: no such configuration file")
            continue
        try:
            data = tomllib.loads(p.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            raise ConfigError(f"{p}: {exc}") from None
        table = data.get("tool", {}).get("stp")
        if table is None and p.name != "pyproject.toml":
            table = {k: v for k, v in data.items() if k != "tool"}
        if table is None:
            continue
        return _parse(table, str(p))
    return Config()


def apply_config(findings: Sequence[Finding], cfg: Config) -> list[Finding]:
    """Select, ignore and re-grade findings."""
    out = []
    for f in findings:
        c = f.check
        if cfg.select is not None and c not in cfg.select:
            continue
        if c in cfg.ignore:
            continue
        sev = cfg.severity.get(c)
        if sev is not None and sev != f.severity:
            f = replace(f, diagnostic=replace(f.diagnostic, severity=sev))
        out.append(f)
    return out


_SUPPRESS = re.compile(r"#\s*stp:\s*ignore\[([a-z0-9, -]+)\]\s*(.*)")


def _leading_comments(text: str, line: int) -> list[tuple[int, str]]:
    lines = text.splitlines()
    out = []
    i = line - 2
    while 0 <= i < len(lines) and lines[i].lstrip().startswith("#"):
        out.append((i + 1, lines[i]))
        i -= 1
    if 0 <= line - 1 < len(lines):
        out.append((line, lines[line - 1]))
    return out


def suppress(findings: Sequence[Finding], play_spans: Mapping[str, Any],
             sources: Mapping[str, str]) -> list[Finding]:
    """Drop findings a play's leading comment suppresses (``# stp: ignore[check]
    reason``); add an ``unused-suppression`` note for each suppression that matched
    nothing."""
    marks: dict[tuple[str, int], tuple[str, frozenset[str], str, Any]] = {}
    for play, span in play_spans.items():
        if span is None or span.file not in sources:
            continue
        for ln, text in _leading_comments(sources[span.file], span.line):
            m = _SUPPRESS.search(text)
            if m:
                names = frozenset(x.strip() for x in m.group(1).split(",") if x.strip())
                marks[(span.file, ln)] = (play, names, m.group(2).strip(), span)
    used: set[tuple[str, int]] = set()
    out = []
    for f in findings:
        hit = None
        for k, (play, names, _reason, _sp) in marks.items():
            if f.plays and f.plays[0] == play and f.check in names:
                hit = k
        if hit is not None:
            used.add(hit)
            continue
        out.append(f)
    for k, (play, names, _reason, _sp) in sorted(marks.items()):
        if k not in used:
            from stp.diagnostics import Span

            out.append(make("unused-suppression", Span(k[0], k[1], 1, k[1], 2),
                            f"the suppression of {', '.join(sorted(names))} for `{play}` "
                            "matches no finding", plays=(play,), key=",".join(sorted(names))))
    return out


def load_baseline(path: str) -> frozenset[str]:
    """The fingerprints of a baseline: a JSON file as ``stp lint --format json``
    writes it, or a JSON list of fingerprints."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: not a readable JSON baseline ({exc})") from None
    if isinstance(data, list) and all(isinstance(x, str) for x in data):
        return frozenset(data)
    if isinstance(data, dict) and isinstance(data.get("diagnostics"), list):
        return frozenset(d["fingerprint"] for d in data["diagnostics"]
                         if isinstance(d, dict) and isinstance(d.get("fingerprint"), str))
    raise ConfigError(f"{path}: a baseline is `stp lint --format json` output or a list of "
                      "fingerprints")


_ = Path, json
