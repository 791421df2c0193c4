"""``stp compile FILE [--dialect auto|stp|cmd|tu|cmd02] [--format json|stp] [--check] [--own]``.

Prints the IR as JSON (default) or the file translated into the native dialect;
diagnostics go to stderr, rendered rustc-style. ``--check`` prints only the
diagnostics and a one-line summary; ``--own`` leaves imported files and the
shipped vocabularies out of the JSON. Exit codes: 0 compiled (warnings
allowed), 1 errors in the input (including a missing or unreadable file), 2 usage
errors (bad flags, unknown dialect; argparse exits with 2 itself).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from stp.lang import ir

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp compile``."""
    from stp.lang.frontends.dialects import DIALECTS

    parser.add_argument("file", metavar="FILE",
                        help="the playbook file to compile (`-` reads standard input)")
    parser.add_argument("--dialect", default="auto", choices=("auto", *DIALECTS),
                        help="input dialect (default: by file extension, then by content)")
    parser.add_argument("--format", dest="output_format", default="json", choices=("json", "stp"),
                        help="json: the typed IR (default); stp: the file in the native dialect")
    parser.add_argument("-o", "--output", metavar="OUT", default=None,
                        help="write the output to OUT instead of stdout")
    parser.add_argument("--no-cache", action="store_true",
                        help="do not read or write the cache of compiled preludes")
    parser.add_argument("-W", "--no-warnings", action="store_true",
                        help="do not print warnings (errors are always printed)")
    parser.add_argument("--check", action="store_true",
                        help="print the diagnostics and a one-line summary, not the IR")
    parser.add_argument("--own", action="store_true",
                        help="JSON of the file's own items only (no imported files, no shipped "
                             "vocabulary); the full IR stays the default")


def _summary(path: str, result: Any) -> str:
    """``table2.tu: ok, 1 play, 0 tactics, 0 playbooks (1 note)``."""
    from stp.lang.render import summary_line

    def n(k: int, word: str) -> str:
        return f"{k} {word}{'s' if k != 1 else ''}"

    mod = result.modules[-1] if result.modules else None
    counts = ", ".join(n(len(mod.of_type(kind)) if mod is not None else 0, word)
                       for kind, word in ((ir.Play, "play"), (ir.Tactic, "tactic"),
                                          (ir.Playbook, "playbook")))
    found = summary_line(result.diagnostics)
    state = "ok" if result.ok else "failed"
    return f"{path}: {state}, {counts}" + (f" ({found})" if found else "")


def run(args: argparse.Namespace) -> int:
    """Compile ``args.file`` and print the result; returns the exit code."""
    from stp.diagnostics import Severity
    from stp.lang.loader import compile_file
    from stp.lang.render import render_all

    if args.file == "-":
        from stp.lang.loader import compile_text
        from stp.lang.source import decode_source

        text, problems = decode_source(sys.stdin.buffer.read(), "<stdin>")
        if text is None:
            sys.stderr.write(render_all(problems))
            return 1
        result = compile_text(text, "<stdin>", args.dialect, use_cache=not args.no_cache)
    else:
        result = compile_file(args.file, args.dialect, use_cache=not args.no_cache)
    shown = [d for d in result.diagnostics
             if not (args.no_warnings and d.severity < Severity.ERROR)]
    if shown:
        sys.stderr.write(render_all(shown, result.sources))
    if args.check:
        print(_summary(args.file, result))
        return 0 if result.ok else 1
    if not result.ok:
        return 1
    if args.output_format == "json":
        from stp.lang.ir.jsonform import dumps

        text = dumps(result, own=args.own)
    else:
        if result.root is None:
            print("stp compile: nothing to print", file=sys.stderr)
            return 1
        from stp.lang.ir.printer import PrintError, print_module

        try:
            text = print_module(result.root)
        except PrintError as exc:  # a legacy name that the native language reserves
            print(f"stp compile: {args.file} cannot be written in the native dialect: {exc}",
                  file=sys.stderr)
            return 1
    if args.output is None:
        sys.stdout.write(text)
        sys.stdout.flush()
        return 0
    try:
        with open(args.output, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        print(f"stp compile: cannot write `{args.output}`: {exc.strerror or exc}", file=sys.stderr)
        return 1
    return 0
