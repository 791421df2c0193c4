"""``stp lint PATH... [--dialect D] [--format text|json|sarif|github]
[--fail-level error|warning|note] [--timeout-ms N] [--config FILE] [--baseline FILE]
[--witnesses DIR] [-o OUT]``.

``--witnesses DIR`` writes one simulator set-up file per reported finding that has
a witness (:mod:`stp.checker.witness_files`), runnable with ``stp sim --setup F``
and checked with ``stp sim --setup F --confirm``, and ``DIR/index.json`` listing
each finding with its file, or why none was written.

Exit codes (``docs/checker.md``, "Exit codes"): 0 nothing at or above the fail
level; 1 findings at or above it; 2 usage, configuration or internal error; 3 the
solver could not decide some query within its time limit (reported as
``solver-unknown``; 3 wins over 1).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_arguments", "run", "lint_paths", "PLAYBOOK_SUFFIXES"]

PLAYBOOK_SUFFIXES = (".stp", ".tu", ".cmd", ".plb", ".ply")
LINT_GC_THRESHOLD = (50_000, 20, 100)
"""``gc.set_threshold`` while ``stp lint`` runs (:func:`stp.gctune.lean_gc`)."""
"""The files a folder argument contributes."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp lint``."""
    from stp.lang.frontends.dialects import DIALECTS

    from .report import FORMATS

    parser.add_argument("paths", metavar="PATH", nargs="+",
                        help="playbook files, or folders (every playbook file in them)")
    parser.add_argument("--dialect", default="auto", choices=("auto", *DIALECTS))
    parser.add_argument("--format", dest="output_format", default="text", choices=FORMATS)
    parser.add_argument("--fail-level", default=None, choices=("error", "warning", "note"),
                        help="exit 1 when a finding is at or above this level (default: error)")
    parser.add_argument("--timeout-ms", type=int, default=None,
                        help="z3 time limit per query (default 2000)")
    parser.add_argument("--config", default=None, help="configuration file (default: stp.toml, "
                        "else [tool.stp] of pyproject.toml)")
    parser.add_argument("--baseline", default=None,
                        help="report only findings whose fingerprint is not in this file")
    parser.add_argument("--timing", action="store_true",
                        help="add solver and wall times to the JSON summary (not reproducible)")
    parser.add_argument("--witnesses", metavar="DIR", default=None,
                        help="write one simulator set-up file per finding with a witness into "
                             "DIR (run one with `stp sim --setup F --confirm`)")
    parser.add_argument("-o", "--output", default=None, help="write the report to this file")
    parser.add_argument("--png", default=None, metavar="DIR",
                        help="draw each finding's witness or region into DIR, one PNG per "
                        "finding (docs/checker.md, \"Pictures\")")


def _files(paths: list[str]) -> tuple[list[str], list[str]]:
    files: list[str] = []
    missing: list[str] = []
    for p in paths:
        if os.path.isdir(p):
            for root, dirs, names in os.walk(p):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for n in sorted(names):
                    if n.endswith(PLAYBOOK_SUFFIXES):
                        files.append(os.path.join(root, n))
        elif os.path.exists(p):
            files.append(p)
        else:
            missing.append(p)
    return files, missing


def lint_paths(paths: list[str], dialect: str = "auto", timeout_ms: int | None = None,
               consensus: Any = None, origins: list[tuple[Any, str, Any]] | None = None,
               programs: list[Any] | None = None,
               ) -> tuple[list[Any], dict[str, str], dict[str, Any], dict[str, Any]]:
    """Compile and check every file; returns (findings, sources, summary, the spans of
    the plays by name). With ``origins``, appends ``(finding, file, compile result)``
    for each checker finding: the file checked and its compiled program. ``programs``,
    if given, receives each checked program as ``(resolved, vocabulary)`` (for ``--png``)."""
    from stp.lang.loader import ModuleStore, compile_file

    from .findings import Finding
    from .locate import to_user_lines
    from .run import check_resolved
    from .solver import DEFAULT_TIMEOUT_MS

    files, missing = _files(paths)
    # importers first (a .plb names its .ply files; a .stp imports .tu and .stp files),
    # so that a file some earlier file imports is not compiled on its own
    rank = {".plb": 0, ".stp": 1, ".cmd": 2, ".tu": 3, ".ply": 4}
    files = sorted(dict.fromkeys(files), key=lambda f: (rank.get(os.path.splitext(f)[1], 5), f))
    results = {}
    imported: set[str] = set()
    store: ModuleStore = {}  # the files share what they parse (the vocabularies, imports)
    for f in files:
        if os.path.normpath(f) in imported and len(files) > 1:
            continue
        cr = compile_file(f, dialect=dialect, store=store)
        results[f] = cr
        root = os.path.normpath(f)
        for src in cr.sources:
            if os.path.normpath(src) != root:
                imported.add(os.path.normpath(src))
    roots = [f for f in results if os.path.normpath(f) not in imported or len(files) == 1]
    findings: list[Finding] = []
    sources: dict[str, str] = {}
    shares: dict[str, float] = {}
    queries = 0
    solver_s = 0.0
    spans: dict[str, Any] = {}
    done: set[tuple[str, str]] = set()
    for f in roots:
        cr = results[f]
        sources.update(cr.sources)
        findings += [Finding(d, key=f"{d.code}:{d.message}") for d in cr.diagnostics
                     if d.code not in _REPLACED]
        if not cr.ok:
            continue
        res = check_resolved(cr.resolved, timeout_ms or DEFAULT_TIMEOUT_MS, done=done,
                             consensus=consensus)
        if programs is not None:
            programs.append((cr.resolved, cr.vocabulary))
        spans.update({p.name: p.span for p in cr.resolved.plays.values()})
        found = to_user_lines(res.findings, cr.modules, cr.resolved)
        findings += found
        if origins is not None:
            origins += [(x, f, cr) for x in found]
        shares.update(res.shares)
        queries += res.queries
        solver_s += res.solver_s
    for m in missing:
        from stp.diagnostics import Diagnostic, Severity, Span

        findings.append(Finding(Diagnostic("E002", Severity.ERROR, Span.point(m, 1, 1),
                                           f"no such file or folder `{m}`", check="loader")))
    summary = {"files": [os.path.normpath(f) for f in roots],
               "shares": dict(sorted(shares.items())), "solver_queries": queries,
               "solver_time_s": solver_s}
    return findings, sources, summary, spans


# The compiler's W101 (event awaited but never emitted) is what the checker's
# dead-transition says, with the reason; lint reports the checker's finding only.
_REPLACED = frozenset({"W101"})


def run(args: argparse.Namespace) -> int:
    """Lint the paths; returns the exit code."""
    from stp.gctune import lean_gc

    # the cyclic collector found little to free but cost about 6 % of a run (761
    # collections over the objects of z3 terms, models and findings); the reports of
    # playbooks/, the fixtures and the generated playbooks stayed byte-identical
    with lean_gc(LINT_GC_THRESHOLD):
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    import time

    from stp.diagnostics import Severity

    from .config import SEVERITIES, ConfigError, apply_config, load_baseline, load_config, suppress
    from .report import render_github, render_json, render_sarif, render_text
    from .run import _dedupe, _order

    t0 = time.perf_counter()
    try:
        cfg = load_config(args.config)
        baseline = load_baseline(args.baseline) if args.baseline else frozenset()
    except ConfigError as exc:
        print(f"stp lint: error: {exc}", file=sys.stderr)
        return 2
    if args.timeout_ms is not None and args.timeout_ms <= 0:
        print("stp lint: error: --timeout-ms must be positive", file=sys.stderr)
        return 2
    origins: list[tuple[Any, str, Any]] = []
    programs: list[Any] = []
    try:
        findings, sources, summary, spans = lint_paths(
            args.paths, args.dialect, args.timeout_ms or cfg.timeout_ms, cfg.consensus,
            origins, programs=programs)
        findings = suppress(findings, spans, sources)
        findings = apply_config(findings, cfg)
        findings = sorted(_dedupe(findings), key=_order)
        if baseline:
            findings = [f for f in findings if f.fingerprint not in baseline]
        if not args.timing:
            summary.pop("solver_time_s", None)
        else:
            summary["wall_time_s"] = time.perf_counter() - t0
        fmt = args.output_format
        if fmt == "text":
            text = render_text(findings, sources) or "no findings\n"
        elif fmt == "json":
            text = render_json(findings, summary)
        elif fmt == "sarif":
            from stp import __version__ as version

            text = render_sarif(findings, str(version))
        else:
            text = render_github(findings)
    except Exception as exc:  # noqa: BLE001 - an internal error is exit 2, with its cause
        import traceback

        traceback.print_exc(file=sys.stderr)
        print(f"stp lint: internal error: {exc}", file=sys.stderr)
        return 2
    if args.witnesses is not None:
        from .witness_out import write_witnesses

        try:
            lines = write_witnesses(findings, origins, args.witnesses)
        except OSError as exc:
            print(f"stp lint: error: cannot write the witnesses to {args.witnesses}: "
                  f"{exc.strerror or exc}", file=sys.stderr)
            return 2
        for line in lines:
            print(f"stp lint: {line}", file=sys.stderr)
    if args.png:
        from .draw import draw_findings

        try:
            written, blank = draw_findings(findings, programs, Path(args.png))
        except (OSError, ValueError) as exc:
            print(f"stp lint: error: cannot write pictures to {args.png}: {exc}", file=sys.stderr)
            return 2
        print(f"stp lint: {len(written)} picture{'s' if len(written) != 1 else ''} in "
              f"{args.png} ({blank} finding{'s' if blank != 1 else ''} without a witness or "
              "region)", file=sys.stderr)
    if args.output:
        try:
            Path(args.output).write_text(text, encoding="utf-8")
        except OSError as exc:
            print(f"stp lint: error: cannot write {args.output}: {exc}", file=sys.stderr)
            return 2
    else:
        sys.stdout.write(text)
    level = SEVERITIES[args.fail_level] if args.fail_level else (cfg.fail_level or Severity.ERROR)
    if any(f.check == "solver-unknown" for f in findings):
        return 3
    return 1 if any(f.severity >= level for f in findings) else 0
