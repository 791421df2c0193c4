"""Property-based tests of play agreement under generated faults (Hypothesis
``RuleBasedStateMachine``): safety and convergence under ``roster``, and the split
that ``heard`` allows, found and shrunk."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, Phase, settings
from hypothesis.stateful import run_state_machine_as_test

from stp.runtime.agreement import QuorumMode
from stp.runtime.selection import PlayOption, SelectionMode, SelectionSpec
from stp.testing import SplitFound, agreement_machine

SPEC = SelectionSpec((PlayOption("A"), PlayOption("B"), PlayOption("C")), default_play="Default")
WEIGHTED = SelectionSpec(SPEC.plays, SelectionMode.WEIGHTS, "Default")
CI = settings(max_examples=500, stateful_step_count=30, deadline=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

TestRosterPriority = agreement_machine(SPEC, QuorumMode.ROSTER).TestCase
TestRosterPriority.settings = CI
TestRosterWeighted = agreement_machine(WEIGHTED, QuorumMode.ROSTER).TestCase
TestRosterWeighted.settings = settings(CI, max_examples=200)


HEARD = agreement_machine(SPEC, QuorumMode.HEARD, sizes=(2, 4))


def test_heard_splits_and_hypothesis_finds_it() -> None:
    """Under ``heard`` the same machine fails: two robots adopt different plays in one
    cycle. The search is guided (``target``) towards cycles with several adopted
    plays and stops at the first split: measured at 3 to 50 s (500 examples missed
    it in about one run in three, so the budget is 3,000). The slow test below
    shrinks it. The exhaustive check finds the same split deterministically."""
    with pytest.raises(SplitFound) as info:
        run_state_machine_as_test(HEARD, settings=settings(
            CI, max_examples=3000, database=None, print_blob=False,
            phases=[Phase.generate, Phase.target]))
    assert "adopted" in str(info.value)


@pytest.mark.slow
def test_heard_split_shrinks_to_a_small_counterexample() -> None:
    """The shrunk counterexample (shown in docs/runtime.md) is a handful of steps."""
    with pytest.raises(SplitFound) as info:
        run_state_machine_as_test(HEARD, settings=settings(
            CI, max_examples=3000, database=None, print_blob=False,
            phases=[Phase.generate, Phase.target, Phase.shrink]))
    lines = "\n".join(getattr(info.value, "__notes__", [])).splitlines()
    shown = [ln for ln in lines if ln.startswith("state.")
             and not ln.startswith(("state.no_split", "state.adopters", "state.teardown"))]
    assert 2 <= len(shown) <= 10, "\n".join(lines)
