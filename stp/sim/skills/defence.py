"""Defending: block, keep_goal, mark. Positional skills: they keep RUNNING and only
fail when their argument names nobody."""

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
    drive_velocity,
    face_omega,
)
from stp.sim.skills.ball import approach_ball
from stp.world import RobotState, Vec, WorldState

__all__ = ["Block", "KeepGoal", "Mark", "block_point", "keeper_point", "mark_point"]


def _toward(a: Vec, b: Vec, d: float) -> Vec:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy)
    if n < 1e-9:
        return a
    return (a[0] + dx / n * d, a[1] + dy / n * d)


def block_point(ball: Vec, cfg: SkillConfig) -> Vec:
    """The point ``defence.block_distance_m`` from the ball on its line to our goal
    centre (halfway when the ball is closer to the goal than that)."""
    goal = cfg.pitch.our_goal
    dist = math.hypot(goal[0] - ball[0], goal[1] - ball[1])
    d = min(cfg.defence.block_distance_m, 0.5 * dist)
    return _toward(ball, goal, d)


def keeper_point(world: WorldState, cfg: SkillConfig) -> Vec:
    """Where the goalkeeper stands: on the shot line where a fast ball heads for the
    goal, otherwise on the arc of radius ``defence.keeper_depth_m`` round our goal
    centre towards the ball; always within the posts (less a margin) and in front
    of the goal line."""
    p, d = cfg.pitch, cfg.defence
    gx, gy = p.our_goal
    bx, by = world.ball.pos
    vx, vy = world.ball.vel
    x_lim = p.goal_half_width_m - d.keeper_post_margin_m
    y_min = gy + cfg.motion.robot_radius_m + 0.05
    y_line = gy + d.keeper_depth_m
    if vy < -d.keeper_shot_speed_mps and by > y_line:
        x_cross = bx + vx / vy * (y_line - by)
        if abs(x_cross) <= p.goal_half_width_m + 0.5:
            return (max(-x_lim, min(x_lim, x_cross)), max(y_min, y_line))
    x, y = _toward((gx, gy), (bx, max(by, gy)), d.keeper_depth_m)
    return (max(-x_lim, min(x_lim, x)), max(y_min, y))


def mark_point(opponent: Vec, ball: Vec, cfg: SkillConfig) -> Vec:
    """``defence.mark_distance_m`` from the opponent towards the ball (cutting the pass
    to it); towards our goal instead when the opponent is at the ball."""
    d = cfg.defence.mark_distance_m
    if math.hypot(ball[0] - opponent[0], ball[1] - opponent[1]) < 1.5 * d:
        return _toward(opponent, cfg.pitch.our_goal, d)
    return _toward(opponent, ball, d)


class Block(SkillController):
    """Stand between the ball and our goal (:func:`block_point`), facing the ball.
    Always RUNNING."""

    name = "block"
    params = ()

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        m = self.cfg.motion
        target = block_point(world.ball.pos, self.cfg)
        vel = drive_velocity(world, me, target, m)
        return _command(vel, face_omega(me, angle_to(me.pos, world.ball.pos), m), 0.0, False), \
            SkillStatus.RUNNING


def _loose_in_goal_area(world: WorldState, cfg: SkillConfig) -> bool:
    """A slow ball nobody holds, in our goal area (grown by 0.3 m): the keeper takes it."""
    for r in world.own:
        if r.has_ball:
            return False
    for r in world.opponents:
        if r.has_ball:
            return False
    (bx, by), (vx, vy) = world.ball.pos, world.ball.vel
    p = cfg.pitch
    return (math.hypot(vx, vy) < 1.0 and abs(bx) <= p.goal_area_half_width_m + 0.3
            and -p.half_length_m < by <= -p.half_length_m + p.goal_area_depth_m + 0.3)


class KeepGoal(SkillController):
    """Goalkeeper: stay between the ball and the goal centre, on the shot line when a
    shot comes (:func:`keeper_point`), facing the ball; a slow loose ball in the goal
    area is taken (as by intercept_ball). Always RUNNING."""

    name = "keep_goal"
    params = ()

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        m = self.cfg.motion
        if _loose_in_goal_area(world, self.cfg):
            return approach_ball(world, me, self.cfg), SkillStatus.RUNNING
        target = keeper_point(world, self.cfg)
        vel = drive_velocity(world, me, target, m, avoid=False)
        return _command(vel, face_omega(me, angle_to(me.pos, world.ball.pos), m), 0.0, False), \
            SkillStatus.RUNNING


class Mark(SkillController):
    """Mark opponent number ``opponent`` (an index into the world's opponents):
    stand :func:`mark_point`, facing the ball. RUNNING; FAILED when there is no such
    active opponent."""

    name = "mark"
    params = (("opponent", "real"),)

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        raw = args["opponent"]
        assert isinstance(raw, (int, float))
        i = int(round(raw))
        if not 0 <= i < len(world.opponents) or not world.opponents[i].active:
            return Command(), SkillStatus.FAILED
        m = self.cfg.motion
        target = mark_point(world.opponents[i].pos, world.ball.pos, self.cfg)
        vel = drive_velocity(world, me, target, m)
        return _command(vel, face_omega(me, angle_to(me.pos, world.ball.pos), m), 0.0, False), \
            SkillStatus.RUNNING
