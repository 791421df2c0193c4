"""Running the ``stp`` command in-process from a test (shared by the CLI tests)."""

from __future__ import annotations

import pytest

from stp.cli import main

__all__ = ["run_stp"]


def run_stp(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """``stp ARGV...`` in this process: (exit code, stdout, stderr)."""
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err
