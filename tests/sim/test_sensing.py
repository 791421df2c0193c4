"""Per-robot world models: seeded noise that differs per robot, latency, frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stp.robot import Command
from stp.sim.env import SimConfig
from stp.sim.sensing import Sensing, SensingConfig
from stp.sim.teams import Team
from stp.world import Possession
from tests.sim._envs import setup_env, steps

US, T = Team.OURS, Team.THEIRS
ROBOTS = [(1, (0.0, -10.0), math.pi / 2), (2, (-2.0, -4.0), 0.0), (3, (2.0, -4.0), 0.0)]
OPP = [(1, (0.0, 4.0), -math.pi / 2)]
NOISY = SimConfig(sensing=SensingConfig(latency_s=0.0))


def test_exact_sensing_gives_the_true_state() -> None:
    env = setup_env(ROBOTS, OPP, ball=(1.0, 2.0))
    steps(env, 0.5)
    env.step()  # the state a tick sees is the one at the tick
    assert env.step_count % env.control_every == 1
    truth = env.true_state()
    w = env.observe(2)
    assert w.ball.pos == (1.0, 2.0)
    assert [r.id for r in w.own] == [1, 2, 3] and [r.id for r in w.opponents] == [1]
    assert w.own[1].pos == pytest.approx(truth.own[1].pos, abs=1e-12)


def test_noisy_models_differ_per_robot_and_repeat_per_seed() -> None:
    a = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), config=NOISY, seed=5)
    b = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), config=NOISY, seed=5)
    c = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), config=NOISY, seed=6)
    for e in (a, b, c):
        e.step()
    assert a.observe(2) == b.observe(2)
    assert a.observe(2) != a.observe(3)
    assert a.observe(2) != c.observe(2)
    assert a.observe(2).ball != a.observe(3).ball
    assert a.observe(2).opponents != a.observe(3).opponents
    assert a.observe(2).own == a.observe(3).own, "teammates share their self-estimates"
    w = a.observe(2)
    assert w.ball.pos != (1.0, 2.0)
    assert w.own[1].pos != (-2.0, -4.0) and math.dist(w.own[1].pos, (-2.0, -4.0)) < 0.1
    assert math.dist(w.ball.pos, (1.0, 2.0)) < 0.2
    assert abs(w.own[0].pos[1] + 10.0) < 0.1


def test_noise_is_drawn_every_tick_whoever_looks() -> None:
    a = setup_env(ROBOTS, OPP, config=NOISY, seed=5)
    b = setup_env(ROBOTS, OPP, config=NOISY, seed=5)
    for k in range(11):
        a.step()
        b.step()
        if k % 5 == 0:
            a.observe(1)  # only a looks at robot 1
    assert a.observe(2) == b.observe(2)


def test_noise_scales_with_its_configuration() -> None:
    robots = [(US, 1), (US, 2), (T, 1)]
    cfg = SensingConfig(pos_noise_m=0.1, heading_noise_rad=0.0, vel_noise_mps=0.0,
                        ball_pos_noise_m=0.0, ball_vel_noise_mps=0.0, latency_s=0.0,
                        ball_noise_per_m=0.0, ball_vel_noise_per_m=0.0, occlusion=False,
                        ball_miss_prob=0.0, ball_miss_per_m=0.0)
    env = setup_env(ROBOTS[:2], OPP, config=SimConfig(sensing=cfg))
    s = Sensing(cfg, robots, 0.01, [np.random.default_rng(k) for k in range(3)])
    s.reset(0, env._snapshot())
    errs = []
    for k in range(200):
        s.tick(k)
        w = s.view(0)
        errs.append(w.own[1].pos[0] - (-2.0))
        assert s.view(1).own == w.own
        assert w.ball.pos == (0.0, 0.0)
        assert w.own[1].heading == 0.0
    assert np.std(errs) == pytest.approx(0.1, rel=0.2)


def test_latency_delays_the_world_model() -> None:
    cfg = SimConfig(sensing=SensingConfig(0, 0, 0, 0, 0, latency_s=0.1))
    env = setup_env([(2, (0.0, -4.0), math.pi / 2)], config=cfg)
    history = {}
    for _ in range(200):
        history[env.step_count] = env.true_state().own[0].pos
        env.step({2: Command(vel=(0.0, 1.0))})
    # the last tick was at step 200 - 5 = 195: it saw the state of step 185
    w = env.observe(2)
    assert env.sensing is not None and env.sensing.latency_steps == 10
    assert w.t_s == pytest.approx(1.85)
    assert w.own[0].pos == pytest.approx(history[185], abs=1e-12)
    assert w.own[0].pos != pytest.approx(history[195], abs=1e-3)


def test_opponents_see_a_mirrored_world() -> None:
    env = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), holder=None)
    env.step()
    w = env.observe(1, T)
    assert w.ball.pos == pytest.approx((-1.0, -2.0))
    me = w.own[0]
    assert me.pos == pytest.approx((0.0, -4.0)) and me.heading == pytest.approx(math.pi / 2)
    assert [r.id for r in w.opponents] == [1, 2, 3]
    assert w.possession is Possession.NONE
    ov = env.opponents_view()
    assert ov.ball.pos == pytest.approx((-1.0, -2.0))


def test_opponent_commands_are_in_their_frame() -> None:
    env = setup_env(ROBOTS, OPP)
    steps(env, 1.0, opp={1: Command(vel=(0.0, 1.0))})  # forwards for them: towards -y
    assert env.true_state().opponents[0].pos[1] < 3.5


def test_bad_sensing_config_is_a_clear_error() -> None:
    from stp.errors import ConfigError
    with pytest.raises(ConfigError, match="pos_noise_m"):
        Sensing(SensingConfig(pos_noise_m=-1.0), [(US, 1)], 0.01, [np.random.default_rng(0)])



def test_observations_are_valid_right_after_reset() -> None:
    from stp.sim import Attack, SimEnv

    env = SimEnv(Attack(zone=1))
    env.reset(seed=3)
    w = env.observe(2)  # before the first step (docs/simulator-skills.md does this)
    assert w.robot(2) is not None and w.ball.age_s == 0.0
    env2 = SimEnv(Attack(zone=1))
    env2.reset(seed=3)
    env.step()
    env2.step()
    assert env.observe(2) == env2.observe(2), "looking early draws nothing extra"


def _ball_errors(dist: float, n: int = 400) -> float:
    cfg = SensingConfig(latency_s=0.0, occlusion=False, ball_miss_prob=0.0, ball_miss_per_m=0.0)
    robots = [(US, 1)]
    env = setup_env([(1, (0.0, -9.0), math.pi / 2)], ball=(0.0, -9.0 + dist),
                    config=SimConfig(sensing=cfg))
    s = Sensing(cfg, robots, 0.01, [np.random.default_rng(1)])
    s.reset(0, env._snapshot())
    errs = []
    for k in range(1, n):
        s.tick(k)
        errs.append(s.view(0).ball.pos[0])
    return float(np.std(errs))


def test_ball_error_grows_with_distance() -> None:
    d = SensingConfig()
    near, far = _ball_errors(1.0), _ball_errors(10.0)
    assert near == pytest.approx(d.ball_pos_noise_m + d.ball_noise_per_m * 1.0, rel=0.2)
    assert far == pytest.approx(d.ball_pos_noise_m + d.ball_noise_per_m * 10.0, rel=0.2)
    assert far > 3 * near


def test_a_robot_between_hides_the_ball_and_the_estimate_ages() -> None:
    cfg = SimConfig(sensing=SensingConfig(latency_s=0.0, ball_miss_prob=0.0, ball_miss_per_m=0.0))
    env = setup_env([(1, (0.0, -6.0), math.pi / 2), (2, (3.0, -3.0), math.pi / 2)],
                    [(1, (0.0, -3.0), -math.pi / 2)], ball=(0.0, 0.0), config=cfg)
    first = env.observe(1).ball
    assert first.age_s == 0.0, "at reset every robot knows where the ball is"
    steps(env, 1.0)
    env.step()
    hidden, seen = env.observe(1).ball, env.observe(2).ball
    assert hidden.age_s == pytest.approx(env.observe(1).t_s, abs=1e-9), "never seen since reset"
    assert hidden.pos == first.pos, "it keeps its last estimate"
    assert seen.age_s == 0.0 and not env.sensing.sees_ball(0) and env.sensing.sees_ball(1)
    shared = setup_env([(1, (0.0, -6.0), math.pi / 2), (2, (3.0, -3.0), math.pi / 2)],
                       [(1, (0.0, -3.0), -math.pi / 2)], ball=(0.0, 0.0),
                       config=SimConfig(sensing=SensingConfig(latency_s=0.0, share_ball=True,
                                                              ball_miss_prob=0.0,
                                                              ball_miss_per_m=0.0)))
    steps(shared, 1.0)
    shared.step()
    assert shared.observe(1).ball == shared.observe(2).ball, "shared: the teammate's estimate"


def test_missed_detections_follow_their_probability() -> None:
    cfg = SensingConfig(latency_s=0.0, occlusion=False, ball_miss_prob=0.3, ball_miss_per_m=0.0)
    env = setup_env([(1, (0.0, -6.0), math.pi / 2)], ball=(0.0, 0.0),
                    config=SimConfig(sensing=cfg), seed=4)
    missed = 0
    for _tick in range(400):
        for _ in range(env.control_every):
            env.step()
        missed += env.observe(1).ball.age_s > 0
    assert missed / 400 == pytest.approx(0.3, abs=0.07)


def test_switching_an_effect_off_moves_no_other_stream() -> None:
    on = SimConfig(sensing=SensingConfig(latency_s=0.0, occlusion=False))
    off = SimConfig(sensing=SensingConfig(latency_s=0.0, occlusion=False, ball_miss_prob=0.0,
                                          ball_miss_per_m=0.0))
    a = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), config=on, seed=9)
    b = setup_env(ROBOTS, OPP, ball=(1.0, 2.0), config=off, seed=9)
    for _ in range(30):
        a.step()
        b.step()
    assert a.observe(2).own == b.observe(2).own and a.observe(2).opponents == b.observe(2).opponents
    if a.observe(2).ball.age_s == 0.0:
        assert a.observe(2).ball == b.observe(2).ball


def test_sensing_defaults_are_one_named_constant() -> None:
    from stp.sim.sensing import SENSING_DEFAULTS

    assert SensingConfig() == SENSING_DEFAULTS
    assert SensingConfig.ideal() == SensingConfig.exact() and not SensingConfig.ideal().noisy
    with pytest.raises(Exception, match="ball_miss_prob"):
        SensingConfig(ball_miss_prob=2.0)
