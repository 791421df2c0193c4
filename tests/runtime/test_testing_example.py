"""The example of docs/runtime.md "For your own CI", as a team would write it."""

from __future__ import annotations

from hypothesis import settings

from stp.runtime.agreement import QuorumMode
from stp.runtime.selection import PlayOption, SelectionSpec
from stp.testing import agreement_machine

my_spec = SelectionSpec((PlayOption("AttackWithThree"), PlayOption("AttackZone2")))
TestMyPlaybook = agreement_machine(my_spec, QuorumMode.ROSTER).TestCase
TestMyPlaybook.settings = settings(max_examples=30, deadline=None)
