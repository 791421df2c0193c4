"""``stp fmt FILE... [--check]``: rewrite native ``stp`` files in the canonical layout.

A folder stands for every ``.stp`` file under it; ``-`` formats standard input
to standard output. A symbolic link is written through (its target is
formatted, the link stays). A byte order mark and CRLF line endings are kept;
mixed endings and lone CRs become LF, and ``stp fmt`` says so.

The layout is the printer's (:mod:`stp.lang.ir.printer`). Comments are kept: the
file's header comment, comments before and inside each item (printed before the
item) and comments at the end. A file is only rewritten if its IR is unchanged
by the rewrite, which is checked by parsing the result again.

Exit codes: 0 every file is (now) canonical; 1 a file has syntax errors, cannot
be read, or (with ``--check``) would change; 2 usage errors.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import enum
import os
import shutil
import sys
from typing import Any

from stp.diagnostics import Diagnostic, Severity, Span

__all__ = ["add_arguments", "run", "format_text"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp fmt``."""
    parser.add_argument("files", metavar="FILE", nargs="+",
                        help="native .stp files to format; a folder: every .stp file under it; "
                             "`-`: standard input to standard output")
    parser.add_argument("--check", action="store_true",
                        help="do not write; list the files that would change (exit 1 if any)")


def format_text(text: str, path: str) -> tuple[str | None, list[Diagnostic]]:
    """The canonical text of native source ``text``, or ``None`` and the
    diagnostics when it does not parse."""
    from stp.lang import ir
    from stp.lang.frontends.native import file_comments, parse
    from stp.lang.ir.printer import PrintError, print_module

    module, diags = parse(text, path)
    if any(d.severity >= Severity.ERROR for d in diags):
        return None, diags
    huge = _first_huge_number(module)
    if huge is not None:
        return None, [Diagnostic(
            "E015", Severity.ERROR, huge if isinstance(huge, Span) else Span.point(path, 1, 1),
            "cannot format this file: a number here has no exact form short enough to compile "
            "(error E124); the file was left unchanged", check="fmt",
            notes=("help: round the number, for example to 12 decimal places",))]
    header, trailing = file_comments(text, module)
    items = list(module.items)
    if header and items:
        first = items[0]
        items[0] = dataclasses.replace(first, comments=first.comments[len(header):])
    try:
        out = print_module(ir.Module(tuple(items)), trailing_comments=trailing,
                           header_comments=header)
        again, diags2 = parse(out, path)
        same = not diags2 and again == module
    except (PrintError, RecursionError):
        same = False
    if not same:
        return None, [Diagnostic("E015", Severity.ERROR, Span.point(path, 1, 1),
                                 "internal error: the canonical layout of this file does not "
                                 "parse back to the same program; the file was left unchanged",
                                 check="fmt")]
    return out, diags


def _first_huge_number(module: Any) -> Span | None | bool:
    """The span of the first number ``stp compile`` refuses as too large (``E124``),
    ``True`` if it has no span, ``None`` if there is none: its canonical decimal
    would not compile again, so the file must not be rewritten."""
    from fractions import Fraction

    from stp.lang.typecheck.check import MAX_NUMBER_BITS

    stack: list[tuple[Any, Span | None]] = [(module.items, None)]
    while stack:
        node, ctx = stack.pop()
        if isinstance(node, tuple):
            stack.extend((x, ctx) for x in reversed(node))
        elif isinstance(node, bool | str | enum.Enum) or node is None:
            continue
        elif isinstance(node, int | Fraction):
            v = Fraction(node)
            if max(v.numerator.bit_length(), v.denominator.bit_length()) > MAX_NUMBER_BITS:
                return ctx or True
        elif dataclasses.is_dataclass(node):
            here = getattr(node, "span", None) or ctx
            for f in reversed(dataclasses.fields(node)):
                if f.name not in ("span", "comments"):
                    stack.append((getattr(node, f.name), here))
    return None


_SKIP_DIRS = frozenset({".git", ".venv", "venv", "node_modules", "__pycache__", ".mypy_cache",
                        ".ruff_cache", ".pytest_cache", "build", "dist"})


def _expand(paths: list[str]) -> list[str]:
    """The files to format: files as given, folders searched for ``*.stp`` files
    (recursively, in sorted order, skipping hidden and tool folders)."""
    out: list[str] = []
    for path in paths:
        if path == "-" or not os.path.isdir(path):
            out.append(path)
            continue
        found: list[str] = []
        for root, dirs, files in os.walk(path):
            dirs[:] = sorted(d for d in dirs if d not in _SKIP_DIRS and not d.startswith("."))
            found.extend(os.path.join(root, f) for f in sorted(files) if f.endswith(".stp"))
        out.extend(found)
    return out


def _layout(raw: bytes) -> tuple[bool, str, str | None]:
    """``(bom, newline, note)`` of a file's bytes: whether it starts with a byte
    order mark, the line ending to write (CRLF when every line ends so), and a
    note when the endings are mixed or lone CRs (then LF is written)."""
    bom = raw.startswith(b"\xef\xbb\xbf")
    crlf = raw.count(b"\r\n")
    lf = raw.count(b"\n") - crlf
    cr = raw.count(b"\r") - crlf
    if cr:
        return bom, "\n", "lone carriage returns (CR line endings) were changed to LF"
    if crlf and lf:
        return bom, "\n", "mixed line endings (CRLF and LF) were changed to LF"
    return bom, "\r\n" if crlf else "\n", None


def _encode(text: str, bom: bool, newline: str) -> str:
    if newline != "\n":
        text = text.replace("\n", newline)
    return ("\ufeff" if bom else "") + text


def _format_stdin(check: bool) -> int:
    from stp.lang.render import render_all
    from stp.lang.source import decode_source

    raw = sys.stdin.buffer.read()
    text, diags = decode_source(raw, "<stdin>")
    if text is None:
        sys.stderr.write(render_all(diags))
        return 1
    out, diags = format_text(text, "<stdin>")
    if out is None:
        sys.stderr.write(render_all(diags, {"<stdin>": text}))
        return 1
    bom, newline, note = _layout(raw)
    result = _encode(out, bom, newline)
    if note:
        print(f"stp fmt: <stdin>: {note}", file=sys.stderr)
    if check:
        return 0 if result.encode("utf-8") == raw else 1
    sys.stdout.buffer.write(result.encode("utf-8"))
    sys.stdout.flush()
    return 0


def run(args: argparse.Namespace) -> int:
    """Format (or check) every file; returns the exit code."""
    from stp.lang.frontends.dialects import detect
    from stp.lang.render import render_all
    from stp.lang.source import read_source

    if "-" in args.files:
        if len(args.files) > 1:
            print("stp fmt: `-` (standard input to standard output) cannot be combined with "
                  "files", file=sys.stderr)
            return 2
        return _format_stdin(args.check)
    failed = False
    changed: list[str] = []
    files = _expand(args.files)
    if not files:
        print(f"stp fmt: no .stp files under {' '.join(args.files)}", file=sys.stderr)
        return 1
    for path in files:
        src, diags = read_source(path)
        if src.text is None:
            sys.stderr.write(render_all(diags))
            failed = True
            continue
        dialect = detect(path, src.text)
        if dialect != "stp":
            print(f"stp fmt: {path} is in the `{dialect}` dialect; stp fmt formats native files "
                  f"(convert it with `stp compile {path} --format stp`)", file=sys.stderr)
            failed = True
            continue
        out, diags = format_text(src.text, path)
        if out is None:
            sys.stderr.write(render_all(diags, {path: src.text}))
            failed = True
            continue
        # Write through a symbolic link to its target; keep a BOM and CRLF endings.
        target = os.path.realpath(path)
        try:
            with open(target, "rb") as fh:
                raw = fh.read()
        except OSError as exc:
            print(f"stp fmt: cannot read {path}: {exc.strerror or exc}", file=sys.stderr)
            failed = True
            continue
        bom, newline, note = _layout(raw)
        result = _encode(out, bom, newline)
        if result.encode("utf-8") == raw:
            continue
        changed.append(path)
        if args.check:
            print(f"would reformat {path}" + (f" ({note})" if note else ""))
            continue
        tmp = f"{target}.stp-fmt.tmp"
        try:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                fh.write(result)
            shutil.copymode(target, tmp)
            os.replace(tmp, target)
        except OSError as exc:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            print(f"stp fmt: cannot write {path}: {exc.strerror or exc}", file=sys.stderr)
            failed = True
            continue
        print(f"reformatted {path}" + (f" ({note})" if note else ""))
    if args.check and changed:
        n = len(changed)
        print(f"{n} file{'s' if n != 1 else ''} would be reformatted", file=sys.stderr)
        return 1
    return 1 if failed else 0
