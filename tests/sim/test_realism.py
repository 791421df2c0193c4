"""The MSL realism of the world, against the cited numbers: direction-dependent
robot limits, the sliding-then-rolling ball, a handler that catches only with its
dribbler on and facing the ball, and pass speeds."""

from __future__ import annotations

import math

import pytest

from stp.sim.field import MSL_22x14
from stp.sim.skills import SkillConfig
from stp.sim.skills.kicking import pass_speed
from stp.sim.specs import BallSpec, RobotLimits, kick_speed_for
from stp.sim.teams import Team
from tests.sim._world import run, speed, world

US, T = Team.OURS, Team.THEIRS


def _local(ph, i: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Robot ``i``'s velocity as (forward, sideways)."""
    _, _, h, vx, vy, _ = ph.robot_state(i)
    return (vx * math.cos(h) + vy * math.sin(h), -vx * math.sin(h) + vy * math.cos(h))


def test_limits_are_the_cited_falcons_numbers() -> None:
    lim = RobotLimits()
    # config/VelocityControl.yaml, commit 2281a856, NORMAL and WITH_BALL
    assert lim.speeds(False) == (1.8, 1.3, 0.7)
    assert lim.accels(False) == (3.0, 2.0, 1.0, 10.0, 20.0)
    assert lim.max_turn_rate_radps == 2.0 and lim.max_turn_accel_radps2 == 2.0
    assert lim.speeds(True) == (1.2, 0.5, 0.5)
    assert lim.accels(True)[:3] == (3.0, 1.5, 1.0) and lim.holding_turn_rate_radps == 3.0


@pytest.mark.parametrize("heading, want_fwd, want_side", [
    (math.pi / 2, 1.8, 0.0),     # command along +y, facing +y: forwards
    (-math.pi / 2, -1.3, 0.0),   # facing -y: backwards
    (0.0, 0.0, 0.7),             # facing +x: sideways
])
def test_top_speed_depends_on_the_direction(heading: float, want_fwd: float,
                                            want_side: float) -> None:
    ph = world([(US, 1, (0.0, -6.0), heading)])
    run(ph, 4.0, {0: (0.0, 3.0, 0.0)}, dribble=False)
    f, s = _local(ph, 0)
    assert f == pytest.approx(want_fwd, abs=1e-6) and s == pytest.approx(want_side, abs=1e-6)


def test_sideways_acceleration_is_lower_and_braking_is_harder() -> None:
    fwd = world([(US, 1, (0.0, -6.0), math.pi / 2)])
    side = world([(US, 1, (0.0, -6.0), 0.0)])
    for ph in (fwd, side):
        run(ph, 0.2, {0: (0.0, 3.0, 0.0)}, dribble=False)
    assert speed(fwd.robot_state(0)[3:5]) == pytest.approx(3.0 * 0.2, abs=0.02)
    assert speed(side.robot_state(0)[3:5]) == pytest.approx(1.0 * 0.2, abs=0.02)
    run(fwd, 2.0, {0: (0.0, 3.0, 0.0)}, dribble=False)  # at 1.8 m/s forwards
    run(fwd, 0.1, {0: (0.0, 0.0, 0.0)}, dribble=False)  # brake for 0.1 s at 10 m/s^2
    assert speed(fwd.robot_state(0)[3:5]) == pytest.approx(1.8 - 10.0 * 0.1, abs=0.03)


def test_a_kicked_ball_slides_then_rolls() -> None:
    b = BallSpec()
    ph = world([(US, 1, (0.0, -8.0), math.pi / 2)])
    ph.give_ball(0)
    ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=6.0, dribble=True)
    y0 = ph.ball_state()[1]
    assert ph.sliding
    run(ph, 0.1, dribble=False)
    v = speed(ph.ball_state()[2:])
    assert v == pytest.approx(6.0 - b.sliding_decel_mps2 * 0.1, abs=0.02), "sliding: mu g"
    t_slide = 6.0 * (1 - b.rolling_fraction) / b.sliding_decel_mps2
    run(ph, t_slide - 0.1 + 0.05, dribble=False)
    assert not ph.sliding
    v1 = speed(ph.ball_state()[2:])
    assert v1 == pytest.approx(6.0 * b.rolling_fraction - 0.6 * 0.05, abs=0.05), "rolls at 3/5"
    run(ph, 1.0, dribble=False)
    assert speed(ph.ball_state()[2:]) == pytest.approx(v1 - 0.6 * 1.0, abs=0.02), "then 0.6 m/s^2"
    run(ph, 8.0, dribble=False)
    assert speed(ph.ball_state()[2:]) < 1e-6
    assert ph.ball_state()[1] - y0 == pytest.approx(b.reach_m(6.0), abs=0.05)


def test_rolling_deceleration_is_within_the_cited_turf_range() -> None:
    assert 0.6 <= BallSpec().rolling_decel_mps2 <= 1.5


def test_a_ball_rolling_into_a_robot_that_is_not_receiving_bounces_off() -> None:
    ph = world([(US, 1, (0.0, 2.0), -math.pi / 2)], ball=(0.0, 0.0), ball_vel=(0.0, 2.0))
    run(ph, 1.6, {0: (0.0, 0.0, 0.0)}, dribble=False)  # facing the ball, dribbler off
    assert ph.holder == -1 and ph.ball_state()[3] < 0, "it bounced back"
    run(ph, 2.0, {0: (0.0, 0.0, 0.0)}, dribble=False)
    assert ph.holder == -1 and ph.ball_state()[1] < 1.5
    ph = world([(US, 1, (0.0, 2.0), -math.pi / 2)], ball=(0.0, 0.0), ball_vel=(0.0, 2.0))
    run(ph, 2.0, {0: (0.0, 0.0, 0.0)}, dribble=True)  # the same, receiving
    assert ph.holder == 0


def test_a_five_metre_pass_is_not_caught_by_an_idle_defender() -> None:
    cfg = SkillConfig()
    v0 = pass_speed(5.0, cfg)
    assert 4.0 < v0 < 8.0
    for heading in (math.pi / 2, -math.pi / 2):  # facing away, and facing it but idle
        ph = world([(US, 1, (0.0, -5.0), math.pi / 2), (T, 1, (0.0, 0.0), heading)])
        ph.give_ball(0)
        ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=v0, dribble=True)
        run(ph, 3.0, {0: (0.0, 0.0, 0.0), 1: (0.0, 0.0, 0.0)}, dribble=False)
        assert ph.holder == -1, "an idle defender does not take the pass"
        assert ph.ball_state()[1] < -0.2, "the ball bounced off it"


def test_the_pass_arrives_at_the_intended_speed() -> None:
    b = BallSpec()
    for d in (2.0, 5.0, 8.0):
        v0 = kick_speed_for(d, 3.0, b.sliding_decel_mps2, b.rolling_fraction, b.rolling_decel_mps2)
        ph = world([(US, 1, (0.0, -9.0), math.pi / 2)])
        ph.give_ball(0)
        ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=v0, dribble=True)
        y0 = ph.ball_state()[1]
        while ph.ball_state()[1] < y0 + d:
            ph.step()
        assert speed(ph.ball_state()[2:]) == pytest.approx(3.0, abs=0.05)


def test_field_goal_is_the_cited_width() -> None:
    assert MSL_22x14.goal_width_m == 2.4
