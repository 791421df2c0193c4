"""Pinned trajectories: a few seeded attacks of the paper's experiment (seed 0,
the default configuration) end exactly as recorded, trajectory digest included.
Performance work must leave every run bit-identical; the pins were taken before
the speed-up of issues 9 and 10 and still hold after it. A change that alters
behaviour on purpose (physics, skills, sensing, agent semantics) updates the pins
and says why in its commit."""

from __future__ import annotations

import pytest

from stp.experiments.config import AttackConfig
from stp.experiments.runner import simulate

PINS = [
    # zone, attack, arm, outcome, passes, duration_s, plays, digest
    (1, 23, "stp", "lost", 0, 2.86, "MSLDefault+AttackWithThree", "5eb7ae14e64ed1ec"),
    (1, 55, "stp", "lost", 1, 4.1, "MSLDefault+AttackWithThree", "496f0c0c6220a941"),
    (1, 55, "default", "lost", 1, 2.89, "MSLDefault", "992cdecd759bca20"),
    (2, 40, "stp", "lost", 0, 2.29, "MSLDefault+AttackFromZone2", "ed71f07a8cede3dd"),
    (2, 1, "stp", "goal", 1, 5.26, "MSLDefault+AttackFromZone2", "4fc15594ced47330"),
]


@pytest.mark.parametrize("pin", PINS, ids=lambda p: f"z{p[0]}-a{p[1]}-{p[2]}")
def test_seeded_attack_is_bit_identical(pin: tuple) -> None:
    zone, attack, arm, outcome, passes, duration, plays, digest = pin
    res, _env, _team = simulate(AttackConfig(), zone, attack, arm)
    assert (res.outcome, res.passes, res.duration_s, res.plays, res.digest) == (
        outcome, passes, duration, plays, digest)
