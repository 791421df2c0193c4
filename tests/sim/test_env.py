"""SimEnv's API: reset/step shape, results, commands, options, limits, errors."""

from __future__ import annotations

import math

import pytest

from stp.errors import ConfigError
from stp.robot import Command
from stp.sim.env import SimConfig, SimEnv
from stp.sim.scenarios import Attack, FreeSetup, Placement, RobotPlacement
from stp.sim.teams import Team
from stp.world import WorldState
from tests.sim._envs import setup_env, steps

ROBOTS = [(1, (0.0, -10.0), math.pi / 2), (2, (-2.0, -4.0), 0.0)]
OPP = [(1, (0.0, 4.0), -math.pi / 2)]


def test_reset_and_step_shapes() -> None:
    env = SimEnv(Attack(zone=2))
    state, info = env.reset(seed=4)
    assert isinstance(state, WorldState) and state.t_s == 0.0
    assert info["seed"] == 4 and isinstance(info["placement"], Placement)
    assert len(state.own) == 4 and len(state.opponents) == 2
    r = env.step()
    assert (r.t_s, r.step, r.events, r.state, r.observations) == (0.01, 1, (), None, None)
    assert not r.terminated and not r.truncated and r.outcome is None
    r = env.step(with_state=True, observe=True)
    assert r.state == env.true_state()
    assert r.observations is not None and set(r.observations) == set(env.robots)
    assert env.step_count == 2 and env.t_s == pytest.approx(0.02)


def test_reset_without_seed_records_a_fresh_one() -> None:
    env = SimEnv(Attack())
    _, a = env.reset()
    _, b = env.reset()
    assert isinstance(a["seed"], int) and a["seed"] != b["seed"]


def test_commands_persist_until_replaced() -> None:
    env = SimEnv(FreeSetup(name="t", own_ids=(2,), opp_ids=(), own_policy=None, opp_policy=None,
                           placement=Placement((0.0, 0.0), (
                               RobotPlacement(Team.OURS, 2, (-2.0, -4.0)),))))
    env.reset(seed=0)
    env.step({2: Command(vel=(1.0, 0.0))})
    steps(env, 2.0)
    assert env.true_state().robot(2).vel[0] == pytest.approx(1.0, abs=1e-6)  # type: ignore[union-attr]
    env.step({2: Command()})
    steps(env, 1.0)
    assert env.true_state().robot(2).vel == pytest.approx((0.0, 0.0), abs=1e-6)  # type: ignore[union-attr]


def test_placement_option_and_unknown_options() -> None:
    env = SimEnv(Attack(zone=1))
    pl = Placement((0.0, 0.0), tuple(
        [RobotPlacement(Team.OURS, i, (i - 2.5, -5.0)) for i in (1, 2, 3, 4)]
        + [RobotPlacement(Team.THEIRS, i, (i - 1.5, 5.0)) for i in (1, 2)]))
    s, info = env.reset(seed=1, options={"placement": pl})
    assert info["placement"] is pl and s.robot(3).pos == (0.5, -5.0)  # type: ignore[union-attr]
    with pytest.raises(ConfigError, match="unknown reset option"):
        env.reset(seed=1, options={"placment": pl})
    with pytest.raises(ConfigError, match="no position for robot"):
        env.reset(seed=1, options={"placement": Placement((0.0, 0.0), pl.robots[:3])})


def test_time_limit_truncates_and_outcome_terminates() -> None:
    sc = FreeSetup(name="t", own_ids=(2,), opp_ids=(), own_policy=None, opp_policy=None,
                   time_limit_s=0.5,
                   placement=Placement((0.0, 0.0), (RobotPlacement(Team.OURS, 2, (0.0, -3.0)),)))
    env = SimEnv(sc)
    env.reset(seed=0)
    rs = [env.step() for _ in range(60)]
    assert not rs[48].truncated and rs[49].truncated and rs[59].truncated
    a = SimEnv(Attack(zone=2), own_policy=None)
    a.reset(seed=0)
    for _ in range(3000):
        r = a.step()
        if r.terminated:
            break
    assert r.terminated and r.outcome == "lost", "idle attackers lose the ball"
    assert a.step().terminated, "stepping on after the outcome is allowed"


def test_non_finite_or_unknown_commands_are_refused() -> None:
    env = setup_env(ROBOTS, OPP)
    with pytest.raises(ConfigError, match="not finite"):
        env.step({2: Command(vel=(math.nan, 0.0))})
    with pytest.raises(ConfigError, match="no robot 9"):
        env.step({9: Command()})


def test_errors_before_reset_and_bad_config() -> None:
    env = SimEnv(Attack())
    with pytest.raises(RuntimeError, match="reset"):
        env.step()
    with pytest.raises(ConfigError, match="control_every"):
        SimConfig(control_every=0)
    with pytest.raises(ConfigError, match="unknown team policy"):
        SimEnv(Attack(), own_policy="chaotic")


def test_control_rate_option() -> None:
    calls = []

    class Count:
        def reset(self, env: SimEnv, team: Team, rng: object) -> None:
            pass

        def act(self, env: SimEnv, team: Team) -> dict[int, Command]:
            calls.append(env.step_count)
            return {}

    env = SimEnv(Attack(), SimConfig(control_every=10), own_policy=Count())
    env.reset(seed=0)
    for _ in range(35):
        env.step()
    assert calls == [0, 10, 20, 30]
