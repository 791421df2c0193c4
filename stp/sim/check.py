"""Determinism checker (in the spirit of Gymnasium's ``check_env`` and PettingZoo's
``seed_test``): run a scenario twice with the same seed and compare the
trajectories bit for bit, and once with another seed, which must differ.

A trajectory is, per step, the raw IEEE-754 bytes of the ball's and every robot's
position, velocity, heading and turn rate, plus the event log.
"""

from __future__ import annotations

import hashlib
from array import array
from dataclasses import dataclass
from typing import Any

from stp.sim.env import SimConfig, SimEnv
from stp.sim.scenarios import Scenario

__all__ = ["DeterminismReport", "trajectory_digests", "check_determinism"]


@dataclass(frozen=True, slots=True)
class DeterminismReport:
    """Result of :func:`check_determinism`."""

    scenario: str
    steps: int
    same_seed_identical: bool
    first_mismatch_step: int | None
    different_seeds_differ: bool
    events: int
    """Events logged in the first run (a run with no events tests little)."""

    @property
    def ok(self) -> bool:
        """Same seed gave the same bits, and another seed gave other bits."""
        return self.same_seed_identical and self.different_seeds_differ


def trajectory_digests(scenario: Scenario, seed: int, steps: int,
                       config: SimConfig | None = None, **env_kwargs: Any,
                       ) -> tuple[list[bytes], list[str]]:
    """Per-step SHA-256 digests of the true state's raw bytes, and the event log
    rendered as text, for one run."""
    env = SimEnv(scenario, config, **env_kwargs)
    env.reset(seed=seed)
    ph = env.physics
    assert ph is not None
    digests: list[bytes] = []
    for _ in range(steps):
        env.step()
        vals = array("d", ph.ball_state())
        for i in range(len(env.robots)):
            vals.extend(ph.robot_state(i))
        vals.append(float(ph.holder))
        digests.append(hashlib.sha256(vals.tobytes()).digest())
    log = [f"{e.t_s!r} {e.kind.value} {e.team} {e.robots} {sorted(e.data.items())}"
           for e in env.events]
    return digests, log


def check_determinism(scenario: Scenario, steps: int = 500, seed: int = 0, other_seed: int = 1,
                      config: SimConfig | None = None, **env_kwargs: Any) -> DeterminismReport:
    """Run ``scenario`` twice with ``seed`` and once with ``other_seed`` for ``steps``
    physics steps each, in fresh environments."""
    a, log_a = trajectory_digests(scenario, seed, steps, config, **env_kwargs)
    b, log_b = trajectory_digests(scenario, seed, steps, config, **env_kwargs)
    c, _ = trajectory_digests(scenario, other_seed, steps, config, **env_kwargs)
    mismatch = next((k for k in range(steps) if a[k] != b[k]), None)
    same = mismatch is None and log_a == log_b
    if mismatch is None and log_a != log_b:
        mismatch = steps
    return DeterminismReport(scenario.name, steps, same, mismatch, a != c, len(log_a))
