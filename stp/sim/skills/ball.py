"""Getting and carrying the ball: intercept_ball, receive_pass, dribble_to."""

from __future__ import annotations

import math
from collections.abc import Mapping

from stp.robot import Command, SkillStatus, Value
from stp.sim._fast import command as _command
from stp.sim.skills._common import (
    RobotMemory,
    SkillConfig,
    SkillController,
    angle_to,
    ball_stop_time,
    drive_velocity,
    face_omega,
    wrap_angle,
)
from stp.world import Possession, RobotState, Vec, WorldState

__all__ = ["InterceptBall", "ReceivePass", "DribbleTo",
           "intercept_point", "approach_ball"]


_IP_CACHE: dict[int, tuple[WorldState, dict[tuple[int, int], tuple[RobotState, SkillConfig, Vec]]]] = {}
"""intercept_point results by world identity (a world model is immutable, so the
result for the same world, robot and configuration objects is the same): the
skill, the opponents' planning and the annotations ask for it on the same world
in the same control tick."""


def intercept_point(world: WorldState, me: RobotState, cfg: SkillConfig) -> Vec:
    """The first point of the predicted ball path that ``me`` can reach in time (the
    ball's rest point if none): a scan in steps of ``handling.predict_step_s``, then
    a few bisection steps between the last miss and the first hit.

    Results are memoised by the identity of ``world``, ``me`` and ``cfg`` (all
    immutable)."""
    entry = _IP_CACHE.get(id(world))
    if entry is None or entry[0] is not world:
        if len(_IP_CACHE) >= 64:
            _IP_CACHE.clear()
        entry = (world, {})
        _IP_CACHE[id(world)] = entry
    per = entry[1]
    key = (id(me), id(cfg))
    hit = per.get(key)
    if hit is not None and hit[0] is me and hit[1] is cfg:
        return hit[2]
    q = _intercept_point(world, me, cfg)
    per[key] = (me, cfg, q)
    return q


def _intercept_point(world: WorldState, me: RobotState, cfg: SkillConfig) -> Vec:
    bh = cfg.handling
    (bx, by), (vx, vy) = world.ball.pos, world.ball.vel
    s = math.hypot(vx, vy)
    if s < 0.2:
        return (bx, by)
    a = cfg.ball.rolling_decel_mps2
    ux, uy = vx / s, vy / s
    t_stop = ball_stop_time(s, a)
    horizon = min(bh.predict_horizon_s, t_stop)
    inv_v = 1.0 / cfg.motion.max_speed_mps
    mo = cfg.motion.mouth_offset_m
    react = bh.reaction_s
    px, py = me.pos
    ha = 0.5 * a
    d_rest = 0.5 * s * t_stop
    # the path ends where it leaves the field (the ball is out there, and no robot
    # goes for a point beyond the lines): a ray-box exit along (ux, uy)
    pitch = cfg.pitch
    hw, hl = pitch.half_width_m, pitch.half_length_m
    d_exit = math.inf
    if ux > 1e-12:
        d_exit = (hw - bx) / ux
    elif ux < -1e-12:
        d_exit = (-hw - bx) / ux
    if uy > 1e-12:
        d_exit = min(d_exit, (hl - by) / uy)
    elif uy < -1e-12:
        d_exit = min(d_exit, (-hl - by) / uy)
    if d_exit < d_rest:
        d_rest = d_exit if d_exit > 0.0 else 0.0
    hypot = math.hypot
    # The slack g(t) = max(0, |ball(t) - me| - mouth) / v_max + reaction - t falls at
    # most at ``rate`` (the ball moves at most at speed s): after a miss by g, every
    # scan point less than g / rate later is a miss too and need not be evaluated
    # (a tiny margin covers rounding). The scan points, and so the result, are
    # exactly those of the plain scan.
    rate = s * inv_v + 1.0
    step = bh.predict_step_s
    lo, t = 0.0, 0.0
    skip = -1.0
    while t < horizon:
        t += step
        if t > horizon:
            t = horizon
        if t < skip:
            lo = t
            continue
        d = s * t - ha * t * t if t < t_stop else d_rest
        if d > d_rest:
            d = d_rest
        qx, qy = bx + ux * d, by + uy * d
        r = hypot(qx - px, qy - py) - mo
        gap = (r if r > 0.0 else 0.0) * inv_v + react - t
        if gap <= 0.0:
            hi = t
            for _ in range(4):
                mid = 0.5 * (lo + hi)
                d = s * mid - ha * mid * mid if mid < t_stop else d_rest
                if d > d_rest:
                    d = d_rest
                mx, my = bx + ux * d, by + uy * d
                r = hypot(mx - px, my - py) - mo
                if (r if r > 0.0 else 0.0) * inv_v + react - mid <= 0.0:
                    hi, qx, qy = mid, mx, my
                else:
                    lo = mid
            return (qx, qy)
        lo = t
        skip = t + gap / rate * 0.999999 - 1e-9
    d = s * horizon - ha * horizon * horizon if horizon < t_stop else d_rest
    if d > d_rest:
        d = d_rest
    return (bx + ux * d, by + uy * d)


def approach_ball(world: WorldState, me: RobotState, cfg: SkillConfig) -> Command:
    """Drive to intercept the (possibly moving) ball and take it in the mouth: the
    robot turns to face the ball and slows to a small relative speed at the end."""
    m, bh = cfg.motion, cfg.handling
    bp, bv = world.ball.pos, world.ball.vel
    q = intercept_point(world, me, cfg)
    dx, dy = q[0] - me.pos[0], q[1] - me.pos[1]
    dq = math.hypot(dx, dy)
    face = angle_to(me.pos, bp)
    if dq > 1e-6:
        ux, uy = dx / dq, dy / dq
    else:
        ux, uy = math.cos(face), math.sin(face)
    # Aim the centre so that the mouth (slightly into the ball) meets the ball.
    reach = m.mouth_offset_m - 0.05
    goal = (q[0] - ux * reach, q[1] - uy * reach)
    d_ball = math.hypot(bp[0] - me.pos[0], bp[1] - me.pos[1])
    near = d_ball < bh.slow_radius_m + m.mouth_offset_m
    cap = None
    if near:
        away = max(0.0, bv[0] * ux + bv[1] * uy)
        cap = away + bh.approach_speed_mps
        if abs(wrap_angle(face - me.heading)) > bh.facing_tolerance_rad:
            cap = away + 0.2
    vel = drive_velocity(world, me, goal, m, speed_cap_mps=cap, avoid=not near)
    if near and math.hypot(goal[0] - me.pos[0], goal[1] - me.pos[1]) < 0.08:
        # Braking to zero just short of the ball would never take it: keep a creep.
        vel = (vel[0] + ux * 0.2, vel[1] + uy * 0.2)
    return _command(vel, face_omega(me, face, m), 0.0, True)


class InterceptBall(SkillController):
    """Get to the (moving) ball and take it. Predicts the ball's rolling path,
    drives to the first point of it reachable in time, faces the ball and closes in
    slowly. SUCCEEDED when the robot holds the ball; never fails (a ball held by an
    opponent is approached, i.e. tackled; while a teammate holds it the robot waits,
    facing it)."""

    name = "intercept_ball"
    params = ()

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        if me.has_ball:
            return Command(omega=0.0, dribble=True), SkillStatus.SUCCEEDED
        if any(r.has_ball and r.id != me.id for r in world.own):
            # A teammate has it: do not tackle our own robot; wait facing the ball.
            return _command((0.0, 0.0), face_omega(me, angle_to(me.pos, world.ball.pos), self.cfg.motion),
                            0.0, True), \
                SkillStatus.RUNNING
        return approach_ball(world, me, self.cfg), SkillStatus.RUNNING


class ReceivePass(SkillController):
    """Receive a pass: while a teammate still holds the ball, wait facing it; then
    face the ball, move sideways onto its line, and back off a little as it arrives. A slow ball, one that will stop short or one already past
    the robot is fetched as by intercept_ball. SUCCEEDED when the robot holds the
    ball; FAILED when the opponents have it."""

    name = "receive_pass"
    params = ()

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        if me.has_ball:
            return Command(omega=0.0, dribble=True), SkillStatus.SUCCEEDED
        if world.possession is Possession.THEIRS:
            return Command(), SkillStatus.FAILED
        bh, m = self.cfg.handling, self.cfg.motion
        bp, bv = world.ball.pos, world.ball.vel
        face_ball = face_omega(me, angle_to(me.pos, bp), m)
        if any(r.has_ball and r.id != me.id for r in world.own):
            # The pass has not been kicked yet: wait where we are, facing the ball.
            return _command((0.0, 0.0), face_ball, 0.0, True), SkillStatus.RUNNING
        s = math.hypot(bv[0], bv[1])
        if s < bh.receive_min_speed_mps:
            return approach_ball(world, me, self.cfg), SkillStatus.RUNNING
        dx, dy = bv[0] / s, bv[1] / s
        along = (me.pos[0] - bp[0]) * dx + (me.pos[1] - bp[1]) * dy
        travel = s * s / (2.0 * self.cfg.ball.rolling_decel_mps2)
        if along < m.mouth_offset_m or travel < along - m.mouth_offset_m:
            return approach_ball(world, me, self.cfg), SkillStatus.RUNNING
        foot = (bp[0] + dx * along, bp[1] + dy * along)
        vel = drive_velocity(world, me, foot, m, avoid=False)
        if along - m.mouth_offset_m < bh.cushion_radius_m:
            k = bh.cushion_fraction * s
            vel = (vel[0] + dx * k, vel[1] + dy * k)
        face = math.atan2(-dy, -dx)
        return _command(vel, face_omega(me, face, m), 0.0, True), SkillStatus.RUNNING


def _point(args: Mapping[str, Value], name: str) -> Vec:
    v = args[name]
    assert isinstance(v, tuple)
    return v


class DribbleTo(SkillController):
    """Carry the ball to ``target``: turn towards it, drive at the dribbling speed
    (slower while not yet facing it) and stop with the ball on the target.
    SUCCEEDED when the ball is within ``dribble_tolerance_m`` of the target. The
    3 m carrying rule: the robot never carries the ball more than
    ``carry_limit_m`` (2.7 m) from where it took it; there it stops and FAILS, so
    the tactic passes or shoots. Without the ball it fetches a ball within
    ``kick.regain_radius_m`` and FAILS otherwise."""

    name = "dribble_to"
    params = (("target", "point"),)

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        bh, m = self.cfg.handling, self.cfg.motion
        target = _point(args, "target")
        bp = world.ball.pos
        if math.hypot(bp[0] - target[0], bp[1] - target[1]) <= bh.dribble_tolerance_m and (
                me.has_ball or math.hypot(bp[0] - me.pos[0], bp[1] - me.pos[1]) < m.mouth_offset_m + 0.1):
            return Command(dribble=True), SkillStatus.SUCCEEDED
        if not me.has_ball:
            if math.hypot(bp[0] - me.pos[0], bp[1] - me.pos[1]) <= self.cfg.kick.regain_radius_m:
                return approach_ball(world, me, self.cfg), SkillStatus.RUNNING
            return Command(), SkillStatus.FAILED
        start = mem.carry_start if mem.carry_start is not None else me.pos
        carried = math.hypot(me.pos[0] - start[0], me.pos[1] - start[1])
        if carried >= self.cfg.carry_limit_m:
            return Command(dribble=True), SkillStatus.FAILED  # still holding it
        dx, dy = target[0] - me.pos[0], target[1] - me.pos[1]
        dist = math.hypot(dx, dy)
        heading = math.atan2(dy, dx) if dist > m.mouth_offset_m else me.heading
        ux, uy = math.cos(heading), math.sin(heading)
        goal = (target[0] - ux * m.mouth_offset_m, target[1] - uy * m.mouth_offset_m)
        err = abs(wrap_angle(heading - me.heading))
        cap = bh.dribble_speed_mps * max(0.0, math.cos(min(err * 2.0, math.pi / 2)))
        vel = drive_velocity(world, me, goal, m, speed_cap_mps=cap)
        omega = face_omega(me, heading, m)
        omega = max(-bh.dribble_omega_radps, min(bh.dribble_omega_radps, omega))
        return _command(vel, omega, 0.0, True), SkillStatus.RUNNING
