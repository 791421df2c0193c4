"""``stp diff OLD NEW [--dialect D] [--format text|json] [--timeout-ms N] [--png FILE|DIR]``:
the situations in which the selected play changes between two versions of a playbook.

Exit codes: 0 no change, 1 changes, 2 usage error or a version that does not
compile (its diagnostics on stderr), 3 the solver could not decide.
"""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp diff``."""
    from stp.lang.frontends.dialects import DIALECTS

    parser.add_argument("old", metavar="OLD")
    parser.add_argument("new", metavar="NEW")
    parser.add_argument("--dialect", default="auto", choices=("auto", *DIALECTS))
    parser.add_argument("--format", dest="output_format", default="text", choices=("text", "json"))
    parser.add_argument("--timeout-ms", type=int, default=2000)
    parser.add_argument("--png", default=None, metavar="FILE|DIR",
                        help="draw the changed regions on the field (a .png file, or "
                        "diff.png in a folder)")


def run(args: argparse.Namespace) -> int:
    """Compare the two versions; returns the exit code."""
    from stp.lang.loader import compile_file

    from .diff import diff_resolved
    from .solver import SolverUnknown

    if args.timeout_ms <= 0:
        print("stp diff: error: --timeout-ms must be positive", file=sys.stderr)
        return 2
    results = []
    vocab = {}
    for path in (args.old, args.new):
        cr = compile_file(path, dialect=args.dialect)
        if not cr.ok:
            sys.stderr.write(cr.render_diagnostics())
            return 2
        results.append(cr.resolved)
        vocab = cr.vocabulary
    try:
        changes, more = diff_resolved(results[0], results[1], args.timeout_ms)
    except SolverUnknown as exc:
        print(f"stp diff: the solver could not decide within {args.timeout_ms} ms ({exc})",
              file=sys.stderr)
        return 3
    if args.png:
        from .draw import diff_png_path, draw_diff, field_of

        try:
            out = draw_diff(changes, field_of(vocab), diff_png_path(args.png),
                            title=f"stp diff {args.old} {args.new}")
        except (OSError, ValueError) as exc:
            print(f"stp diff: error: cannot write the picture {args.png}: {exc}", file=sys.stderr)
            return 2
        print(f"stp diff: drew {len(changes)} change{'s' if len(changes) != 1 else ''} in {out}",
              file=sys.stderr)
    if args.output_format == "json":
        sys.stdout.write(json.dumps({"changes": [c.to_json() for c in changes], "more": more},
                                    indent=2) + "\n")
    else:
        if not changes:
            print("no change: the same play is selected in every settled state")
        for c in changes:
            print(f"was {c.was}, now {c.now}: {c.words()}")
            print(f"  witness: {c.to_json()['witness_words']}")
        if more:
            print("(more changes than listed)")
    return 1 if changes else 0
