"""The simulator's speed-ups compute exactly what the plain code does: each fast path
is compared bit for bit with a straightforward reference implementation."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from stp.sim import _fast
from stp.sim.skills import SkillConfig
from stp.sim.skills.ball import intercept_point
from stp.world import BallState, GameState, Possession, RobotState, Vec, WorldState

coord = st.floats(-12.0, 12.0, allow_nan=False)
speed = st.floats(-11.0, 11.0, allow_nan=False)


def test_fast_constructors_build_the_real_classes() -> None:
    assert _fast.FAST
    r = _fast.robot_state(3, (1.0, 2.0), 0.5, (0.1, -0.2), 0.3, True, True)
    assert type(r) is RobotState
    assert r == RobotState(3, (1.0, 2.0), 0.5, (0.1, -0.2), 0.3, True, True)
    b = _fast.ball_state((1.0, 2.0), (3.0, 4.0))
    assert type(b) is BallState and b == BallState((1.0, 2.0), (3.0, 4.0))
    w = _fast.world_state(1.5, b, (r,), (), Possession.THEIRS, GameState.STOPPED)
    assert type(w) is WorldState
    assert w == WorldState(1.5, b, (r,), (), Possession.THEIRS, GameState.STOPPED)
    assert hash(w) == hash(WorldState(1.5, b, (r,), (), Possession.THEIRS, GameState.STOPPED))
    try:
        r.id = 4  # type: ignore[misc]
    except AttributeError:
        pass
    else:  # pragma: no cover
        raise AssertionError("a fast-built RobotState must stay frozen")


def test_fast_snapshot_and_aged_ball_build_the_real_classes() -> None:
    from stp.sim.sensing import Snapshot, snapshot
    from stp.sim.teams import Team

    b = _fast.ball_state((1.0, 2.0), (3.0, 4.0), 0.25)
    assert type(b) is BallState and b == BallState((1.0, 2.0), (3.0, 4.0), 0.25)
    args = (0.5, (1.0, 2.0, 0.1, 0.2), ((0.0, 1.0, 0.5, 0.0, 0.0, 0.0),), -1, Team.THEIRS,
            GameState.STOPPED)
    assert snapshot is not Snapshot  # the fast constructor is in use
    s = snapshot(*args)
    assert type(s) is Snapshot and s == Snapshot(*args) and hash(s) == hash(Snapshot(*args))
    try:
        s.holder = 1  # type: ignore[misc]
    except AttributeError:
        pass
    else:  # pragma: no cover
        raise AssertionError("a fast-built Snapshot must stay frozen")


def _reference_intercept(world: WorldState, me: RobotState, cfg: SkillConfig) -> Vec:
    """The plain scan (every scan point evaluated), with the path ending where it
    leaves the field (found here by stepping the path, not by a ray-box formula)."""
    bh = cfg.handling
    (bx, by), (vx, vy) = world.ball.pos, world.ball.vel
    s = math.hypot(vx, vy)
    if s < 0.2:
        return (bx, by)
    a = cfg.ball.rolling_decel_mps2
    ux, uy = vx / s, vy / s
    t_stop = s / a
    horizon = min(bh.predict_horizon_s, t_stop)
    inv_v = 1.0 / cfg.motion.max_speed_mps
    mo = cfg.motion.mouth_offset_m
    react = bh.reaction_s
    px, py = me.pos

    hw, hl = cfg.pitch.half_width_m, cfg.pitch.half_length_m
    exits = [e for e in ((hw - bx) / ux if ux > 1e-12 else None,
                         (-hw - bx) / ux if ux < -1e-12 else None,
                         (hl - by) / uy if uy > 1e-12 else None,
                         (-hl - by) / uy if uy < -1e-12 else None) if e is not None]
    d_max = max(0.0, min(exits)) if exits else math.inf

    def slack(t: float) -> tuple[float, float, float]:
        d = s * t - 0.5 * a * t * t if t < t_stop else 0.5 * s * t_stop
        d = min(d, d_max)
        qx, qy = bx + ux * d, by + uy * d
        return (max(0.0, math.hypot(qx - px, qy - py) - mo) * inv_v + react - t, qx, qy)

    step = bh.predict_step_s
    lo, t = 0.0, 0.0
    while t < horizon:
        t = min(t + step, horizon)
        gap, qx, qy = slack(t)
        if gap <= 0.0:
            hi = t
            for _ in range(4):
                mid = 0.5 * (lo + hi)
                g, mx, my = slack(mid)
                if g <= 0.0:
                    hi, qx, qy = mid, mx, my
                else:
                    lo = mid
            return (qx, qy)
        lo = t
    _, qx, qy = slack(horizon)
    return (qx, qy)


@settings(max_examples=400, deadline=None)
@given(coord, coord, speed, speed, coord, coord)
def test_intercept_point_is_the_plain_scan(bx: float, by: float, vx: float, vy: float,
                                           px: float, py: float) -> None:
    cfg = SkillConfig()
    me = RobotState(2, (px, py), 0.0)
    world = WorldState(0.0, BallState((bx, by), (vx, vy)), (me,), ())
    got = intercept_point(world, me, cfg)
    want = _reference_intercept(world, me, cfg)
    assert got == want
    assert intercept_point(world, me, cfg) is got  # memoised for the same objects
    other = WorldState(0.0, BallState((bx, by), (vx, vy)), (me,), ())
    assert intercept_point(other, me, cfg) == want
