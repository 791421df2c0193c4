"""Every example of docs/runtime.md runs (doctest), and its tables match the code."""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest

from stp.runtime.agreement import QuorumMode
from stp.runtime.exhaustive import check_agreement

DOC = Path(__file__).resolve().parents[2] / "docs" / "runtime.md"


def test_runtime_examples_run(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(DOC.parent.parent)
    result = doctest.testfile(str(DOC), module_relative=False,
                              optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 8
    assert result.failed == 0


def test_exhaustive_table_matches() -> None:
    text = DOC.read_text()
    for n in (1, 2, 3):
        h = check_agreement(n, QuorumMode.HEARD)
        row = f"| {n} | {h.vote_vectors:,} | {h.patterns:,} | {h.cases:,} | 0 | {h.violations:,} |"
        assert row in text
