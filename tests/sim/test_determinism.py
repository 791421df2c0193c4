"""Same seed, same trajectory bit for bit; another seed, another trajectory — for
every scenario, with its policies and noisy, delayed sensing."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stp.sim.check import check_determinism
from stp.sim.env import SimEnv
from stp.sim.scenarios import Scenario, make_scenario
from tests.sim.test_scenarios import SETUP


def _scenario(name: str, tmp_path: Path) -> Scenario:
    if name.startswith("attack"):
        return make_scenario("attack", zone=int(name[-1]))
    if name == "file":
        f = tmp_path / "s.json"
        f.write_text(json.dumps({**SETUP, "jitter_m": 0.2}))
        return make_scenario("file", setup=str(f))
    return make_scenario(name)


@pytest.mark.parametrize("name", ["attack1", "attack2", "5v5", "11v11", "file"])
def test_every_scenario_is_deterministic(name: str, tmp_path: Path) -> None:
    rep = check_determinism(_scenario(name, tmp_path), steps=250 if name == "11v11" else 400,
                            seed=7, other_seed=8)
    assert rep.same_seed_identical, f"first mismatch at step {rep.first_mismatch_step}"
    assert rep.different_seeds_differ
    assert rep.ok


def test_reset_reuses_an_env_deterministically() -> None:
    env = SimEnv(make_scenario("attack", zone=1))
    runs = []
    for _ in range(2):
        env.reset(seed=3)
        for _ in range(200):
            env.step()
        runs.append((env.true_state(), [(e.t_s, e.kind) for e in env.events]))
    assert runs[0] == runs[1]


def test_placement_stream_is_shared_across_policies() -> None:
    """Paired runs: the same seed gives the same start whatever drives the teams."""
    a = SimEnv(make_scenario("attack", zone=2))
    b = SimEnv(make_scenario("attack", zone=2), own_policy="idle")
    assert a.reset(seed=9)[1]["placement"] == b.reset(seed=9)[1]["placement"]


def test_checker_detects_nondeterminism() -> None:
    """A policy using unseeded randomness is caught."""
    import random

    from stp.robot import Command

    class Jittery:
        def reset(self, env: SimEnv, team: object, rng: object) -> None:
            pass

        def act(self, env: SimEnv, team: object) -> dict[int, Command]:
            return {i: Command(vel=(random.uniform(-1, 1), 0.0)) for i in env.robot_ids(team)}  # type: ignore[arg-type]

    rep = check_determinism(make_scenario("attack", zone=1), steps=50, own_policy=Jittery())
    assert not rep.same_seed_identical and rep.first_mismatch_step is not None


@pytest.mark.slow
@pytest.mark.parametrize("name", ["attack1", "attack2", "5v5", "11v11", "file"])
def test_every_scenario_is_deterministic_over_a_long_run(name: str, tmp_path: Path) -> None:
    rep = check_determinism(_scenario(name, tmp_path), steps=1500 if name == "11v11" else 4000,
                            seed=21, other_seed=22)
    assert rep.ok, rep
    assert rep.events > 0
