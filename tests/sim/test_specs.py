"""The specified physical numbers (ball, robots, default limits), holonomic
motion, and validation of the specs."""

from __future__ import annotations

import math

import pytest

from stp.errors import ConfigError
from stp.sim.env import SimConfig
from stp.sim.specs import BallSpec, HandlerSpec, PhysicsConfig, RobotLimits, RobotSpec
from stp.sim.teams import Team
from tests.sim._world import run, world

US = Team.OURS


def test_ball_is_fifa_size_5_in_the_world() -> None:
    assert BallSpec().radius_m * 2 == pytest.approx(0.22)
    assert BallSpec().mass_kg == pytest.approx(0.43)
    ph = world(ball=(1.0, 2.0))
    assert ph.ball.mass == pytest.approx(0.43)
    bb = [s for s in ph.ball.shapes][0].bb
    assert bb.right - bb.left == pytest.approx(0.22) and bb.top - bb.bottom == pytest.approx(0.22)


def test_robot_footprint_and_mass_in_the_world() -> None:
    spec = RobotSpec()
    assert spec.size_m <= 0.52 and 30.0 <= spec.mass_kg <= 40.0
    ph = world([(US, 1, (0.0, 0.0), 0.0)])
    body = ph.bodies[0]
    assert 30.0 <= body.mass <= 40.0
    (shape,) = body.shapes
    bb = shape.bb
    assert bb.right - bb.left <= 0.52 + 1e-9 and bb.top - bb.bottom <= 0.52 + 1e-9
    assert SimConfig().robot == spec  # the simulator's default robot is this one


def test_default_limits_are_the_documented_ones() -> None:
    lim = RobotLimits()  # the Falcons' VelocityControl.yaml, commit 2281a856, NORMAL/WITH_BALL
    assert (lim.max_speed_mps, lim.max_accel_mps2) == (1.8, 3.0)
    assert lim.max_turn_rate_radps == 2.0 and lim.max_turn_accel_radps2 == 2.0
    assert lim.holding_speed_mps == 1.2 and lim.max_kick_speed_mps == 10.0
    assert RobotSpec().limits == lim


@pytest.mark.parametrize("direction", [(0.0, 1.0), (1.0, 1.0), (-1.0, 0.5), (0.0, -1.0)])
def test_holonomic_motion_without_turning(direction: tuple[float, float]) -> None:
    """A robot facing +x drives along +y, diagonally, ... at the commanded velocity
    and keeps its heading (within 5 mrad: while the force-limited pivot accelerates
    the body, Chipmunk's solver lets it rotate by about 1 mrad, then it holds)."""
    n = math.hypot(*direction)
    v = (0.6 * direction[0] / n, 0.6 * direction[1] / n)  # within every direction's limit
    ph = world([(US, 1, (0.0, 0.0), 0.0)], ball=(5.0, 5.0))
    run(ph, 2.0, {0: (v[0], v[1], 0.0)})
    x, y, heading, vx, vy, omega = ph.robot_state(0)
    assert (vx, vy) == pytest.approx(v, abs=1e-3)
    assert abs(heading) < 5e-3 and abs(omega) < 1e-6
    # displacement along the commanded direction, accelerating first at the limit of
    # that direction (forward 3, backward 2, sideways 1 m/s^2, the box's edge)
    assert math.atan2(y, x) == pytest.approx(math.atan2(v[1], v[0]), abs=5e-3)
    uf, ul = direction[0] / n, direction[1] / n
    a = min((3.0 if uf > 0 else 2.0) / abs(uf) if uf else math.inf, 1.0 / abs(ul) if ul else math.inf)
    t_acc = 0.6 / a
    assert math.hypot(x, y) == pytest.approx(0.6 * (2.0 - t_acc) + 0.5 * a * t_acc**2, abs=0.05)


def test_commanded_speed_above_the_limit_is_capped_in_any_direction() -> None:
    ph = world([(US, 1, (0.0, 0.0), 0.0)], ball=(5.0, 5.0))
    run(ph, 3.0, {0: (3.0, 3.0, 0.0)})  # facing +x: 0.7 m/s sideways bounds the diagonal
    st = ph.robot_state(0)
    assert st[3:5] == pytest.approx((0.7, 0.7), abs=1e-6) and abs(st[2]) < 5e-3


@pytest.mark.parametrize("make, field", [
    (lambda: RobotSpec(mass_kg=100), "RobotSpec.mass_kg"),
    (lambda: RobotSpec(mass_kg=29.9), "RobotSpec.mass_kg"),
    (lambda: RobotSpec(size_m=-0.5), "RobotSpec.size_m"),
    (lambda: RobotSpec(size_m=0.6), "RobotSpec.size_m"),
    (lambda: RobotSpec(size_m=math.nan), "RobotSpec.size_m"),
    (lambda: RobotSpec(friction=-1), "RobotSpec.friction"),
    (lambda: RobotLimits(max_speed_mps=math.inf), "RobotLimits.max_speed_mps"),
    (lambda: RobotLimits(max_accel_mps2=0), "RobotLimits.max_accel_mps2"),
    (lambda: RobotLimits(holding_speed_mps=3.0), "RobotLimits.holding_speed_mps"),
    (lambda: BallSpec(radius_m=-0.11), "BallSpec.radius_m"),
    (lambda: BallSpec(mass_kg=math.nan), "BallSpec.mass_kg"),
    (lambda: BallSpec(rolling_decel_mps2=-0.1), "BallSpec.rolling_decel_mps2"),
    (lambda: BallSpec(elasticity=2.0), "BallSpec.elasticity"),
    (lambda: HandlerSpec(carry_limit_m=0), "HandlerSpec.carry_limit_m"),
    (lambda: PhysicsConfig(dt_s=0), "PhysicsConfig.dt_s"),
    (lambda: PhysicsConfig(iterations=0), "PhysicsConfig.iterations"),
    (lambda: PhysicsConfig(dt_s="0.01"), "PhysicsConfig.dt_s"),  # type: ignore[arg-type]
])
def test_bad_spec_values_are_config_errors(make: object, field: str) -> None:
    with pytest.raises(ConfigError) as e:
        make()  # type: ignore[operator]
    msg = str(e.value)
    assert msg.startswith(field) and "got" in msg


def test_spec_error_states_the_range() -> None:
    with pytest.raises(ConfigError, match=r"at least 30 and at most 40 kg .*got 100"):
        RobotSpec(mass_kg=100)
    with pytest.raises(ConfigError, match="finite"):
        BallSpec(radius_m=math.nan)


def test_edge_values_are_accepted() -> None:
    RobotSpec(mass_kg=30, size_m=0.52)
    RobotSpec(mass_kg=40, size_m=0.4)
    BallSpec(rolling_decel_mps2=0.0, elasticity=0.0)
