"""Reading user files as data: bytes -> text, with diagnostics instead of exceptions.

Nothing read here is ever executed. A source is decoded as UTF-8 (a leading byte
order mark is dropped); invalid bytes give ``E001`` at the offending byte's
line and column. Missing files, directories and unreadable files give ``E002``;
files larger than :data:`MAX_SOURCE_BYTES` give ``E003``.

>>> text, diags = decode_source(b"play P {}\\n", "p.stp")
>>> text, diags
('play P {}\\n', [])
>>> decode_source(b"ok\\n\\xff", "bad.stp")[1][0].message
'the file is not valid UTF-8: byte 0xff at line 2, column 1 cannot be decoded'
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from stp.diagnostics import Diagnostic, Severity, Span

__all__ = ["Source", "MAX_SOURCE_BYTES", "decode_source", "read_source", "line_col_of_offset"]

MAX_SOURCE_BYTES = 64 * 1024 * 1024
"""Larger files are refused with ``E003`` rather than read into memory."""

_BOM = b"\xef\xbb\xbf"
_LONE_CR = re.compile(r"\r(?!\n)")


@dataclass(frozen=True, slots=True)
class Source:
    """A decoded source file: its path as the user wrote it and its text
    (``None`` when it could not be read or decoded)."""

    path: str
    text: str | None


def line_col_of_offset(data: bytes, offset: int) -> tuple[int, int]:
    """1-based line and column (in characters of the decodable prefix) of byte ``offset``."""
    prefix = data[:offset]
    line = prefix.count(b"\n") + 1
    start = prefix.rfind(b"\n") + 1
    column = len(prefix[start:].decode("utf-8", errors="replace")) + 1
    return line, column


def decode_source(data: bytes, path: str) -> tuple[str | None, list[Diagnostic]]:
    """Decode ``data`` as UTF-8 (BOM dropped, CRLF kept as is, a lone CR read as a
    line break, so that lines and columns are the ones an editor shows); ``None``
    and ``E001`` if invalid."""
    skip = len(_BOM) if data.startswith(_BOM) else 0
    try:
        text = data[skip:].decode("utf-8")
        if "\r" in text:
            text = _LONE_CR.sub("\n", text)
        return text, []
    except UnicodeDecodeError as exc:
        offset = skip + exc.start
        body = data[skip:]
        line, col = line_col_of_offset(body, exc.start)
        bad = data[offset : offset + 1].hex()
        return None, [
            Diagnostic(
                "E001",
                Severity.ERROR,
                Span.point(path, line, col),
                f"the file is not valid UTF-8: byte 0x{bad} at line {line}, column {col} "
                "cannot be decoded",
                check="source",
                notes=("help: playbooks are text files in UTF-8; re-save the file as UTF-8",),
            )
        ]


def _io_error(path: str, message: str) -> Diagnostic:
    return Diagnostic("E002", Severity.ERROR, Span.point(path, 1, 1), message, check="source")


def read_source(path: str) -> tuple[Source, list[Diagnostic]]:
    """Read and decode ``path``. Never raises for missing, unreadable, oversized or
    binary files: the problem is returned as a diagnostic and ``text`` is ``None``."""
    if os.path.isdir(path):
        return Source(path, None), [_io_error(path, f"`{path}` is a directory, not a playbook file")]
    try:
        size = os.path.getsize(path)
    except FileNotFoundError:
        return Source(path, None), [_io_error(path, f"no such file: `{path}`")]
    except OSError as exc:
        return Source(path, None), [_io_error(path, f"cannot read `{path}`: {exc.strerror or exc}")]
    if size > MAX_SOURCE_BYTES:
        return Source(path, None), [
            Diagnostic(
                "E003",
                Severity.ERROR,
                Span.point(path, 1, 1),
                f"`{path}` is {size} bytes; files larger than {MAX_SOURCE_BYTES} bytes are refused",
                check="source",
            )
        ]
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_SOURCE_BYTES + 1)
    except FileNotFoundError:
        return Source(path, None), [_io_error(path, f"no such file: `{path}`")]
    except OSError as exc:
        return Source(path, None), [_io_error(path, f"cannot read `{path}`: {exc.strerror or exc}")]
    text, diags = decode_source(data, path)
    return Source(path, text), diags
