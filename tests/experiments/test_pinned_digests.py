"""Pinned trajectories: a few seeded attacks of the paper's experiment (seed 0,
the default configuration) end exactly as recorded, trajectory digest included.
Performance work must leave every run bit-identical; the pins were first taken
before the speed-up of issues 9 and 10 and still held after it. A change that
alters behaviour on purpose (physics, skills, sensing, agent semantics) updates the
pins and says why in its commit.

Updated at the merge of the speed-up with the play-change fixes of issue 10
(commits b25056c, 48588f7: an ended play is left for the default play at once,
hysteresis carries across a play change, a play kept by its invariant alone keeps
its assignment). Those fixes changed z2-a40 on purpose (was: lost, 0 passes,
2.29 s, ed71f07a8cede3dd); the other four are as first recorded. The speed-up left
the fixed runtime's trajectories equal: all 240 attacks of seed 0's 60 x 2 x 2 run
have the same attacks.csv, digests included, before and after the merge.

Updated again at the merge with the cross-role work of issue 8 (its conformance
test found that a robot taking over a role restarted it and sent the state's emits
again, ``docs/semantics.md``, "Events"; fixed in the runtime). That fix changed
z1-a55-stp (was: 4.1 s, 496f0c0c6220a941), z2-a40-stp (was: e3aa27221c409160) and
z2-a1-stp (was: 4fc15594ced47330) on purpose; outcomes other than z1-a55's
duration are unchanged. The default arm's pins did not move. Then the rule that
the default play is regular game play, whose roles are taken afresh (no takeover;
``docs/semantics.md``, "Events"), moved z1-a55-stp once more (was: 3.63 s,
07f4e42952ac5d08): that attack runs the default play before its zone play.

Updated again when a takeover began to continue the state's `after` timers from
the role's entry into the state (``docs/semantics.md``, "Events"; the beacons did
not carry the entry time, so the new holder measured the timers from 0 s and they
fired at once): z2-a40-stp moved on purpose (was: 09a814eedbfdfa5d; outcome,
passes and duration unchanged). In seed 0's 120 STP attacks that change
moved 49 trajectories and no outcome."""

from __future__ import annotations

import pytest

from stp.experiments.config import AttackConfig
from stp.experiments.runner import simulate

PINS = [
    # zone, attack, arm, outcome, passes, duration_s, plays, digest
    (1, 23, "stp", "lost", 0, 2.86, "MSLDefault+AttackWithThree", "5eb7ae14e64ed1ec"),
    (1, 55, "stp", "lost", 1, 3.32, "MSLDefault+AttackWithThree", "4e4e239b55d731fa"),
    (1, 55, "default", "lost", 1, 2.89, "MSLDefault", "992cdecd759bca20"),
    (2, 40, "stp", "possession", 0, 5.24, "MSLDefault+AttackFromZone2", "2bbf12a17480423b"),
    (2, 1, "stp", "goal", 1, 5.26, "MSLDefault+AttackFromZone2", "b888f318ea7e8834"),
]


@pytest.mark.parametrize("pin", PINS, ids=lambda p: f"z{p[0]}-a{p[1]}-{p[2]}")
def test_seeded_attack_is_bit_identical(pin: tuple) -> None:
    zone, attack, arm, outcome, passes, duration, plays, digest = pin
    res, _env, _team = simulate(AttackConfig(), zone, attack, arm)
    assert (res.outcome, res.passes, res.duration_s, res.plays, res.digest) == (
        outcome, passes, duration, plays, digest)
