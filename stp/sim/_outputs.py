"""Output files of the simulator's commands: one wording for every write error,
a check that a path can be written before a long run starts, and byte-for-byte
reproducible writing (a gzip stream without a file name or a time stamp).

Every write error reads ``PATH: cannot write the WHAT: REASON`` (``WHAT`` is
``recording``, ``snapshot`` or ``replay page``), whether it is found before the
run (:func:`check_writable`) or while writing (:func:`write_error`).
"""

from __future__ import annotations

import contextlib
import gzip
import os
from pathlib import Path
from typing import IO

from stp.errors import RecordingError

__all__ = ["write_error", "check_extension", "check_writable", "open_gzip_for_writing"]


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def write_error(path: str | os.PathLike[str], what: str, exc: OSError | str) -> RecordingError:
    """The error for a failed write of the ``what`` at ``path``, worded like every other."""
    reason = exc if isinstance(exc, str) else _reason(exc)
    return RecordingError(f"{path}: cannot write the {what}: {reason}")


def check_extension(path: str | os.PathLike[str], what: str, suffix: str,
                    fmt: str) -> RecordingError | None:
    """``None`` if ``path`` ends in ``suffix`` (any case), else the error: the file
    would hold ``fmt`` data under a name that promises another format."""
    name = Path(path).name
    if name.lower().endswith(suffix):
        return None
    got = Path(path).suffix
    found = f"it ends in `{got}`" if got else "it has no extension"
    return write_error(path, what, f"the {what} is {fmt} and its name must end in `{suffix}` "
                                   f"({found})")


def check_writable(path: str | os.PathLike[str], what: str) -> RecordingError | None:
    """Whether ``path`` can be written, found out before any work is done: ``None``
    if it can, else the error (worded as :func:`write_error`). The check really
    opens the file for appending (which truncates nothing) and removes it again if
    it did not exist, so it also catches read-only file systems and permissions
    that ``os.access`` misjudges (for example when running as root)."""
    p = Path(path)
    if p.is_dir():
        return write_error(path, what, "it is a folder")
    parent = p.parent
    if not parent.exists():
        return write_error(path, what, f"the folder {parent} does not exist")
    if not parent.is_dir():
        return write_error(path, what, f"{parent} is not a folder")
    existed = p.exists()
    try:
        with open(p, "ab"):
            pass
    except OSError as exc:
        return write_error(path, what, exc)
    if not existed:
        with contextlib.suppress(OSError):  # created a moment ago; the run overwrites it
            p.unlink()
    return None


def open_gzip_for_writing(path: str | os.PathLike[str], what: str,
                          compresslevel: int = 1) -> tuple[gzip.GzipFile, IO[bytes]]:
    """A gzip stream writing ``path`` whose bytes depend on the data alone: the
    header carries no file name and a modification time of 0 (RFC 1952 allows
    both), so two runs of one seed write identical files under any names and at
    any times. Returns the gzip stream and the raw file; close both (gzip first)."""
    try:
        raw = open(path, "wb")  # noqa: SIM115 -- closed by the caller after the gzip stream
    except OSError as exc:
        raise write_error(path, what, exc) from None
    return gzip.GzipFile(filename="", mode="wb", fileobj=raw, compresslevel=compresslevel,
                         mtime=0), raw
