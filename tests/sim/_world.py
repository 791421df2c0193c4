"""Helpers for the simulator's world tests: a bare Physics with chosen robots."""

from __future__ import annotations

import math

from stp.sim.field import FieldGeometry, MSL_22x14
from stp.sim.physics import Physics, PhysicsConfig, RobotSetup
from stp.sim.teams import Team
from stp.world import Vec


def world(robots: list[tuple[Team, int, Vec, float]] | None = None,
          ball: Vec = (0.0, 0.0), ball_vel: Vec = (0.0, 0.0),
          config: PhysicsConfig | None = None, field: FieldGeometry = MSL_22x14) -> Physics:
    """A physics world with ``robots`` as (team, id, pos, heading) and the ball."""
    setups = [RobotSetup(t, i, p, h) for t, i, p, h in (robots or [])]
    ph = Physics(field, setups, config)
    ph.place_ball(ball, ball_vel)
    return ph


def run(ph: Physics, seconds: float, command: dict[int, tuple[float, float, float]] | None = None,
        every: int = 5, dribble: bool = True) -> None:
    """Step ``ph`` for ``seconds``, re-sending ``command`` (vx, vy, omega by index, with
    the dribbler on unless ``dribble`` is False) every ``every`` steps and doing the
    control-rate checks."""
    n = int(round(seconds / ph.config.dt_s))
    for k in range(n):
        if k % every == 0:
            ph.control_tick()
            for i, (vx, vy, w) in (command or {}).items():
                ph.set_command(i, vx, vy, w, dribble=dribble)
        ph.step()


def speed(v: tuple[float, float]) -> float:
    return math.hypot(v[0], v[1])
