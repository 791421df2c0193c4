"""``stp lint`` tunes the garbage collector while it runs and gives the caller's
settings back: a test or a notebook that lints in-process keeps its own."""

from __future__ import annotations

import gc

import pytest

from stp.checker.cli_lint import LINT_GC_THRESHOLD
from stp.cli import main
from stp.gctune import lean_gc


def test_an_in_process_lint_restores_the_collector(capsys: pytest.CaptureFixture[str]) -> None:
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    assert main(["lint", "playbooks/paper/table2.tu"]) == 0
    capsys.readouterr()
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen


def test_lean_gc_sets_and_restores() -> None:
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    with lean_gc(LINT_GC_THRESHOLD):
        assert gc.get_threshold() == LINT_GC_THRESHOLD
        assert gc.get_freeze_count() >= frozen
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen
