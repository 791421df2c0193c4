"""``stp compile FILE [--dialect auto|stp|cmd|tu|cmd02] [--format json|stp]``.

Prints the IR as JSON (default) or the file translated into the native dialect;
diagnostics go to stderr, rendered rustc-style. Exit codes: 0 compiled (warnings
allowed), 1 errors in the input (including a missing or unreadable file), 2 usage
errors (bad flags, unknown dialect; argparse exits with 2 itself).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp compile``."""
    from stp.lang.dialects import DIALECTS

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
    if not result.ok:
        return 1
    if args.output_format == "json":
        from stp.lang.json_ir import dumps

        text = dumps(result)
    else:
        if result.root is None:
            print("stp compile: nothing to print", file=sys.stderr)
            return 1
        from stp.lang.printer import print_module

        text = print_module(result.root)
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
