"""The sensing errors the vocabularies declare (`sensed` clauses, docs/semantics.md
"What each robot senses") are the simulator's default sensing model."""

from __future__ import annotations

from fractions import Fraction

import pytest

from stp.lang.loader import compile_file, prelude_path
from stp.sim.sensing import SensingConfig


@pytest.mark.parametrize("vocab", ["msl", "msl18", "msl11", "tu", "cmd", "cmd02"])
def test_declared_sensing_errors_equal_the_simulator_defaults(vocab: str) -> None:
    res = compile_file(prelude_path(vocab)).resolved
    cfg = SensingConfig()
    assert res.state["ball_pos"].sensed_error == Fraction(str(cfg.ball_pos_noise_m))
    assert res.state["ball_vel"].sensed_error == Fraction(str(cfg.ball_vel_noise_mps))
    # the opponents' position error next to the observer (the simulator's error
    # also grows with distance: SensingConfig.robot_noise_per_m, not declared here)
    assert res.team.opponent_error == Fraction(str(cfg.robot_pos_noise_m))
    # shared exactly by the team
    for name in ("possession", "game", "n_own_active", "n_opponents_active"):
        assert getattr(res.state[name], "sensed_error", None) is None
