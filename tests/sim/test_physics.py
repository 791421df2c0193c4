"""The physical world: ball rolling and bounces, no tunnelling, robot limits, the
ball handler, the kicker and the 3 m carry tracking."""

from __future__ import annotations

import math

import pytest

from stp.sim.field import MSL_22x14
from stp.sim.physics import BallSpec, PhysicsConfig
from stp.sim.teams import Team
from tests.sim._world import run, speed, world

US, T = Team.OURS, Team.THEIRS
G = MSL_22x14


def test_ball_rolls_with_constant_deceleration_and_stops() -> None:
    ph = world(ball=(0.0, -8.0), ball_vel=(0.0, 3.0))  # placed, not kicked: it rolls
    run(ph, 2.0)
    x, y, vx, vy = ph.ball_state()
    assert vy == pytest.approx(3.0 - 0.6 * 2.0, abs=0.01)
    assert y == pytest.approx(-8.0 + 3.0 * 2.0 - 0.3 * 4.0, abs=0.02)
    run(ph, 6.0)
    x, y, vx, vy = ph.ball_state()
    assert speed((vx, vy)) < 1e-6
    assert y == pytest.approx(-8.0 + 3.0**2 / (2 * 0.6), abs=0.03)
    assert x == 0.0


def test_rolling_resistance_is_configurable() -> None:
    cfg = PhysicsConfig(ball=BallSpec(rolling_decel_mps2=1.0))
    ph = world(ball=(0.0, 0.0), ball_vel=(2.0, 0.0), config=cfg)
    run(ph, 1.0)
    assert ph.ball_state()[2] == pytest.approx(1.0, abs=0.01)


def test_ball_bounces_off_the_wall_and_stays_inside() -> None:
    wx, wy = G.wall_half_extents
    ph = world(ball=(wx - 1.0, 0.0), ball_vel=(5.0, 0.0))
    max_x = -math.inf
    for _ in range(100):
        ph.step()
        max_x = max(max_x, ph.ball_state()[0])
    x, y, vx, vy = ph.ball_state()
    assert vx < -1.0, "the ball came back"
    assert max_x < wx, "the ball never passed the wall"


def test_ball_bounces_off_a_post() -> None:
    px, py = G.post_centres(1)[1]
    ph = world(ball=(px, py - 2.0), ball_vel=(0.0, 4.0))
    run(ph, 1.0)
    x, y, vx, vy = ph.ball_state()
    assert vy < -0.5
    assert y < py


@pytest.mark.parametrize("offset", [-0.15, -0.08, 0.0, 0.05, 0.12])
def test_ten_mps_shot_at_a_post_does_not_tunnel(offset: float) -> None:
    """A 10 m/s ball aimed at a post never overlaps it by more than a few cm, and a
    head-on hit comes back."""
    px, py = G.post_centres(1)[0]
    ph = world(ball=(px + offset, py - 3.0), ball_vel=(0.0, 10.0))
    touch = G.post_radius_m + 0.11
    closest = math.inf
    for _ in range(80):
        ph.step()
        x, y, vx, vy = ph.ball_state()
        closest = min(closest, math.hypot(x - px, y - py))
        if abs(x - px) < touch * 0.5:
            assert y < py, "the ball centre got past the post's centre line"
    assert closest > touch - 0.06
    if offset == 0.0:
        assert ph.ball_state()[3] < 0


def test_ten_mps_shot_at_the_wall_and_at_a_robot_does_not_tunnel() -> None:
    wx, wy = G.wall_half_extents
    ph = world(ball=(0.0, wy - 2.0), ball_vel=(0.0, 10.0))
    for _ in range(100):
        ph.step()
        assert ph.ball_state()[1] < wy - 0.05
    ph = world([(US, 1, (0.0, 2.0), -math.pi / 2 + 1.0)], ball=(0.0, -2.0), ball_vel=(0.0, 10.0))
    for _ in range(100):
        ph.step()
        assert ph.ball_state()[1] < 2.0 - 0.26 + 0.05


def test_fast_ball_uses_sub_steps() -> None:
    ph = world(ball=(0.0, 0.0), ball_vel=(10.0, 0.0))
    assert ph.substeps >= 2
    ph.place_ball((0.0, 0.0), (0.0, 0.0))
    assert ph.substeps == 1


def test_ball_bounces_off_a_robot_side() -> None:
    ph = world([(US, 1, (0.0, 0.0), 0.0)], ball=(0.0, -2.0), ball_vel=(0.0, 3.0))
    run(ph, 1.0)
    assert ph.ball_state()[3] < 0, "bounced back off the robot's side"
    assert ph.holder == -1


def test_robot_speed_and_acceleration_limits() -> None:
    ph = world([(US, 1, (0.0, -5.0), math.pi / 2)])  # facing +y: driving forwards
    ph.set_command(0, 0.0, 5.0, 0.0)
    for _ in range(20):
        ph.step()
    assert ph.robot_state(0)[4] == pytest.approx(3.0 * 0.2, abs=0.02)
    run(ph, 2.0, {0: (0.0, 5.0, 0.0)})
    assert speed(ph.robot_state(0)[3:5]) == pytest.approx(1.8, abs=1e-6)


def test_robot_turn_rate_limit() -> None:
    ph = world([(US, 1, (0.0, 0.0), 0.0)])
    run(ph, 1.5, {0: (0.0, 0.0, 50.0)})
    assert ph.robot_state(0)[5] == pytest.approx(2.0, abs=1e-6)


def test_robot_stops_at_the_wall() -> None:
    wx, wy = G.wall_half_extents
    ph = world([(US, 1, (wx - 1.0, 0.0), 0.0)])
    run(ph, 3.0, {0: (2.0, 0.0, 0.0)})
    assert ph.robot_state(0)[0] < wx - 0.25


def _robot_drives_into_ball() -> tuple:
    ph = world([(US, 1, (0.0, -1.0), math.pi / 2)], ball=(0.0, 0.0))
    for k in range(200):
        if k % 5 == 0:
            ph.control_tick()
            if ph.holder < 0:
                ph.set_command(0, 0.0, 0.8, 0.0, dribble=True)
            else:
                ph.set_command(0, 0.0, 0.0, 0.0, dribble=True)
        ph.step()
    return ph


def test_ball_handler_takes_a_slow_ball_in_the_mouth() -> None:
    ph = _robot_drives_into_ball()
    assert ph.holder == 0
    assert [e.kind for e in ph.events] == ["capture"]


def test_held_ball_moves_with_the_robot_and_limits_its_speed() -> None:
    ph = _robot_drives_into_ball()
    run(ph, 2.0, {0: (0.0, 2.0, 0.0)})
    assert ph.holder == 0
    x, y, h, vx, vy, w = ph.robot_state(0)
    assert speed((vx, vy)) == pytest.approx(1.2, abs=1e-6), "holding caps the forward speed"
    bx, by = ph.ball_state()[:2]
    assert math.hypot(bx - x, by - (y + 0.37)) < 0.05, "ball stays in the mouth"
    run(ph, 1.0, {0: (0.0, 0.0, 2.0)})
    assert ph.holder == 0, "the ball turns with the robot"
    run(ph, 2.0, {0: (0.0, 0.0, 0.0)})
    run(ph, 3.0, {0: (2.0, 0.0, 0.0)})
    h = ph.robot_state(0)[2]
    vx, vy = ph.robot_state(0)[3:5]
    side = abs(-vx * math.sin(h) + vy * math.cos(h))
    assert ph.holder == 0 and side <= 0.5 + 1e-6, "sideways with the ball: at most 0.5 m/s"


def test_robot_catches_a_pass_but_not_a_hard_shot() -> None:
    ph = world([(US, 1, (0.0, 3.0), -math.pi / 2)], ball=(0.0, -2.0), ball_vel=(0.0, 4.0))
    run(ph, 2.0, {0: (0.0, 0.0, 0.0)})  # dribbler on: receiving
    assert ph.holder == 0
    ph = world([(US, 1, (0.0, 3.0), -math.pi / 2)], ball=(0.0, 1.0), ball_vel=(0.0, 9.5))
    run(ph, 1.0, {0: (0.0, 0.0, 0.0)})
    assert ph.holder == -1
    assert ph.ball_state()[3] < 0, "a 9.5 m/s ball bounces off the handler"


def test_dribbler_off_releases_the_ball() -> None:
    ph = _robot_drives_into_ball()
    ph.set_command(0, 0.0, 0.0, 0.0, dribble=False)
    assert ph.holder == -1
    assert ph.events[-1].kind == "release"
    assert ph.events[-1].reason == "dribbler off"


def test_kicker_sets_ball_speed_along_the_heading() -> None:
    ph = world([(US, 1, (0.0, 0.0), 0.3)])
    ph.give_ball(0)
    ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=6.0, dribble=True)
    x, y, vx, vy = ph.ball_state()
    assert ph.holder == -1
    assert vx == pytest.approx(6.0 * math.cos(0.3))
    assert vy == pytest.approx(6.0 * math.sin(0.3))
    assert [e.kind for e in ph.events][-2:] == ["release", "kick"]


def test_kick_speed_is_capped_and_needs_the_ball() -> None:
    ph = world([(US, 1, (0.0, 0.0), 0.0)], ball=(3.0, 3.0))
    ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=8.0)
    assert ph.ball_state()[2:] == (0.0, 0.0), "no ball in the mouth: nothing happens"
    ph.give_ball(0)
    ph.set_command(0, 0.0, 0.0, 0.0, kick_mps=25.0)
    assert speed(ph.ball_state()[2:]) == pytest.approx(10.0)


def test_carry_limit_is_tracked_and_reported() -> None:
    ph = world([(US, 1, (0.0, -5.0), math.pi / 2)])
    ph.give_ball(0)
    run(ph, 1.5, {0: (0.0, 1.2, 0.0)})
    assert ph.carry_distance_m() < 3.0
    assert not any(e.kind == "carry_limit" for e in ph.events)
    run(ph, 2.5, {0: (0.0, 1.2, 0.0)})
    lim = [e for e in ph.events if e.kind == "carry_limit"]
    assert len(lim) == 1 and lim[0].value > 3.0
    assert ph.carry_distance_m() > 3.0


def test_opponent_pushing_into_the_ball_takes_it() -> None:
    ph = world([(US, 1, (0.0, 0.0), math.pi / 2), (T, 1, (0.0, 0.76), -math.pi / 2)])
    ph.give_ball(0)
    run(ph, 1.5, {0: (0.0, 0.0, 0.0), 1: (0.0, -0.5, 0.0)})
    assert ph.holder == 1
    kinds = [(e.kind, e.robot) for e in ph.events]
    assert ("capture", 1) in kinds


def test_opponent_pressing_on_the_held_ball_tackles_after_a_while() -> None:
    ph = world([(US, 1, (0.0, 0.0), math.pi / 2), (T, 1, (0.0, 0.74), -math.pi / 2)])
    ph.give_ball(0)
    run(ph, 0.3, {0: (0.0, 0.0, 0.0), 1: (0.0, -0.05, 0.0)})
    assert ph.holder == 0, "not yet"
    run(ph, 0.6, {0: (0.0, 0.0, 0.0), 1: (0.0, -0.05, 0.0)})
    assert ph.holder == 1
    assert [e for e in ph.events if e.kind == "tackle"][0].robot == 1
    run(ph, 0.8, {0: (0.0, 0.0, 0.0), 1: (0.0, 0.0, 0.0)})
    assert ph.holder == 1, "the loser cannot tackle straight back"
