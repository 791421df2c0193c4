"""Kicking: pass_to (a teammate, leading a moving one), pass_to_point, shoot_at_target.

All three turn on the spot with the ball until the heading is within the aim
tolerance, then fire the kicker once. The kick leaves along the robot's heading,
so the aim is the line from the robot's centre through the target (the mouth lies
on that line). SUCCEEDED on the tick that fires the kicker, and on every later tick
of the same activation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from stp.robot import Command, SkillStatus, Value
from stp.sim.skills._common import (
    RobotMemory,
    SkillConfig,
    SkillController,
    angle_to,
    face_omega,
    wrap_angle,
)
from stp.sim.skills.ball import approach_ball
from stp.sim.specs import kick_speed_for
from stp.world import RobotState, Vec, WorldState

__all__ = ["PassTo", "PassToPoint", "ShootAtTarget", "pass_speed", "lead_point", "kick_travel_time"]


def pass_speed(distance_m: float, cfg: SkillConfig) -> float:
    """Kick speed for a pass over ``distance_m``: the ball should still move at
    ``kick.pass_arrival_speed_mps`` there under the ball model (sliding, then
    rolling: :func:`stp.sim.specs.kick_speed_for`), clamped to the pass speed range."""
    k, b = cfg.kick, cfg.ball
    v0 = kick_speed_for(distance_m, k.pass_arrival_speed_mps, b.sliding_decel_mps2,
                        b.rolling_fraction, b.rolling_decel_mps2)
    return max(k.min_pass_speed_mps, min(k.max_pass_speed_mps, v0))


def _travel_time(d: float, v0: float, a: float) -> float:
    disc = v0 * v0 - 2.0 * a * d
    if a <= 0.0:
        return d / v0
    if disc < 0.0:
        return v0 / a
    return (v0 - math.sqrt(disc)) / a


def kick_travel_time(d: float, v0: float, cfg: SkillConfig) -> float:
    """Time a ball kicked at ``v0`` needs to travel ``d`` under the ball model: sliding
    down to ``rolling_fraction * v0``, then rolling."""
    b = cfg.ball
    a_s, f = b.sliding_decel_mps2, b.rolling_fraction
    if a_s <= 0.0 or f >= 1.0:
        return _travel_time(d, v0, b.rolling_decel_mps2)
    vr = f * v0
    d_s = (v0 * v0 - vr * vr) / (2.0 * a_s)
    if d <= d_s:
        return _travel_time(d, v0, a_s)
    return (v0 - vr) / a_s + _travel_time(d - d_s, vr, b.rolling_decel_mps2)


def lead_point(me: RobotState, receiver: RobotState, cfg: SkillConfig) -> tuple[Vec, float]:
    """Aim point and kick speed for a pass to a (possibly moving) receiver: where the
    receiver will be when the ball gets there, by fixed-point iteration on the
    ball's travel time. Only the receiver's motion across the pass line and away
    from the passer is led: a receiver running towards the passer meets the ball
    anyway, and leading that motion would aim at the passer's own feet. The lead
    is capped at ``kick.max_lead_m``."""
    rx, ry = receiver.pos
    dx, dy = rx - me.pos[0], ry - me.pos[1]
    d0 = math.hypot(dx, dy)
    speed = pass_speed(d0, cfg)
    vx, vy = receiver.vel
    if math.hypot(vx, vy) < 0.2 or d0 < 1e-6:
        return (rx, ry), speed
    ux, uy = dx / d0, dy / d0
    radial = vx * ux + vy * uy
    if radial < 0.0:
        vx, vy = vx - radial * ux, vy - radial * uy
    aim = (rx, ry)
    for _ in range(cfg.kick.lead_iterations):
        d = math.hypot(aim[0] - me.pos[0], aim[1] - me.pos[1])
        speed = pass_speed(d, cfg)
        t = kick_travel_time(d, speed, cfg)
        lx, ly = vx * t, vy * t
        n = math.hypot(lx, ly)
        if n > cfg.kick.max_lead_m:
            lx, ly = lx / n * cfg.kick.max_lead_m, ly / n * cfg.kick.max_lead_m
        aim = (rx + lx, ry + ly)
    return aim, speed


class _Kick(SkillController):
    def __init__(self, cfg: SkillConfig, robot_id: int) -> None:
        super().__init__(cfg, robot_id)
        self._kicked = False

    def aim(self, world: WorldState, me: RobotState,
            args: Mapping[str, Value]) -> tuple[Vec, float, float] | None:
        """(aim point, kick speed, heading tolerance), or None when the kick is
        impossible (the skill then FAILS)."""
        raise NotImplementedError

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        if self._kicked:
            return Command(), SkillStatus.SUCCEEDED
        if not me.has_ball:
            bp = world.ball.pos
            if math.hypot(bp[0] - me.pos[0], bp[1] - me.pos[1]) <= self.cfg.kick.regain_radius_m:
                return approach_ball(world, me, self.cfg), SkillStatus.RUNNING
            return Command(), SkillStatus.FAILED
        aimed = self.aim(world, me, args)
        if aimed is None:
            return Command(), SkillStatus.FAILED
        target, speed, tol = aimed
        heading = angle_to(me.pos, target)
        omega = face_omega(me, heading, self.cfg.motion)
        lim = self.cfg.handling.dribble_omega_radps
        omega = max(-lim, min(lim, omega))
        if abs(wrap_angle(heading - me.heading)) <= tol:
            self._kicked = True
            return Command(kick_speed_mps=min(speed, self.cfg.kick.max_kick_speed_mps), dribble=True), \
                SkillStatus.SUCCEEDED
        return Command(omega=omega, dribble=True), SkillStatus.RUNNING


class PassTo(_Kick):
    """Pass to the teammate ``receiver`` (a robot id), aiming where a moving receiver
    will be when the ball arrives; speed from :func:`pass_speed`. FAILS if the
    receiver is not an active teammate other than this robot."""

    name = "pass_to"
    params = (("receiver", "role"),)

    def aim(self, world: WorldState, me: RobotState,
            args: Mapping[str, Value]) -> tuple[Vec, float, float] | None:
        rid = args["receiver"]
        assert isinstance(rid, int)
        r = world.robot(rid)
        if r is None or not r.active or r.id == me.id:
            return None
        aim, speed = lead_point(me, r, self.cfg)
        return aim, speed, self.cfg.kick.pass_aim_tolerance_rad


class PassToPoint(_Kick):
    """Pass to the point ``target`` at pass speed (:func:`pass_speed`)."""

    name = "pass_to_point"
    params = (("target", "point"),)

    def aim(self, world: WorldState, me: RobotState,
            args: Mapping[str, Value]) -> tuple[Vec, float, float] | None:
        t = args["target"]
        assert isinstance(t, tuple)
        d = math.hypot(t[0] - me.pos[0], t[1] - me.pos[1])
        return t, pass_speed(d, self.cfg), self.cfg.kick.pass_aim_tolerance_rad


class ShootAtTarget(_Kick):
    """Turn and kick at ``target`` at shooting speed (``kick.shoot_speed_mps``)."""

    name = "shoot_at_target"
    params = (("target", "point"),)

    def aim(self, world: WorldState, me: RobotState,
            args: Mapping[str, Value]) -> tuple[Vec, float, float] | None:
        t = args["target"]
        assert isinstance(t, tuple)
        return t, self.cfg.kick.shoot_speed_mps, self.cfg.kick.shoot_aim_tolerance_rad
