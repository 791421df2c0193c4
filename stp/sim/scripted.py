"""The built-in scripted own-team behaviour, used when no playbook is given (the
simulator's own tests and benchmarks). Not the experiment's "without STP" arm:
that runs the default play through the runtime.

Every robot decides on its *own* world model, through the robot interface (skills
and decision functions of :class:`~stp.sim.robot_impl.SimRobot`):

* the goalkeeper keeps goal; holding the ball, it passes to the most open teammate;
* a teammate the ball is rolling towards receives it (``receive_pass``);
* otherwise the field player nearest the ball (by its own belief; ties to the
  lower id) is the *attacker*: it intercepts the ball, then shoots when near the
  goal with an open shooting lane, else passes when a lane is open (a less open one
  will do when an opponent is close), else dribbles towards the goal (and passes
  anyway when the 3 m carrying limit stops it);
* the other field players position in support zones (left-front, right-front,
  then a defensive zone), by fixed id order so that zones do not swap.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from stp.geometry import Zone, rect
from stp.robot import Command, SkillStatus, Value
from stp.sim.robot_impl import SimRobot, skill_config_for
from stp.sim.skills import SkillConfig
from stp.sim.skills.decisions import lane_clearance
from stp.world import RobotState, Vec, WorldState

__all__ = ["ScriptedConfig", "ScriptedTeam", "ScriptedPolicy", "make_policy",
           "DEFAULT_SUPPORT_ZONES"]

DEFAULT_SUPPORT_ZONES: tuple[Zone, ...] = (
    rect(-6.0, 2.0, -1.0, 8.0),
    rect(1.0, 2.0, 6.0, 8.0),
    rect(-4.0, -7.0, 4.0, -3.0),
)
"""Support zones for field players who are not at the ball, in id order (the
fourth and later players reuse them cyclically)."""


@dataclass(frozen=True, slots=True)
class ScriptedConfig:
    """Parameters of the scripted team."""

    shoot_range_m: float = 6.0
    """Shoot when this close to the goal we attack (a 10 m/s shot is there in < 1 s)."""
    shot_lane_clearance_m: float = 0.4
    """...and no opponent is this close to the shot's path."""
    pass_lane_clearance_m: float = 0.7
    """Pass only when no opponent is this close to the pass path..."""
    pressed_lane_clearance_m: float = 0.5
    """...or this close (a robot half-width plus a ball and a margin), when an opponent
    is within ``pressure_radius_m``."""
    pressure_radius_m: float = 1.2
    dribble_step_m: float = 2.0
    """Dribble towards the goal in steps of this length."""
    receive_lateral_m: float = 1.0
    """A robot within this distance of a rolling ball's line, ahead of the ball,
    receives it."""
    receive_min_speed_mps: float = 1.0
    """Only a ball faster than this is taken as a pass to receive."""


class ScriptedTeam:
    """Drives ``robots`` (SimRobots that have observed their world models) one
    control tick at a time. ``keeper_id`` keeps goal (None: no keeper)."""

    def __init__(self, robots: Sequence[SimRobot], keeper_id: int | None = None,
                 cfg: ScriptedConfig | None = None,
                 support_zones: Sequence[Zone] = DEFAULT_SUPPORT_ZONES) -> None:
        self.robots = tuple(sorted(robots, key=lambda r: r.robot_id))
        self.keeper_id = keeper_id
        self.cfg = cfg if cfg is not None else ScriptedConfig()
        self.support_zones = tuple(support_zones)
        self._support_args: tuple[dict[str, Value], ...] = tuple(
            {"zone": z, "target": z.centroid()} for z in self.support_zones)
        self._shot_goal: dict[int, Vec] = {}
        self._pass_target: dict[int, int] = {}

    def commands(self) -> dict[int, Command]:
        """Run one control tick for every robot and return their commands."""
        out: dict[int, Command] = {}
        for robot in self.robots:
            self.tick_robot(robot)
            out[robot.robot_id] = robot.command
        return out

    def tick_robot(self, robot: SimRobot) -> SkillStatus:
        """One control tick of one robot, on its own world model."""
        world = robot.world()
        me = world.robot(robot.robot_id)
        if me is None or not me.active:
            return robot.run_skill("stop", {})
        if me.id == self.keeper_id:
            if me.has_ball:
                rid = robot.decide("choose_pass_receiver", {})
                assert isinstance(rid, int)
                if rid != me.id:
                    return robot.run_skill("pass_to", {"receiver": rid})
                return robot.run_skill("shoot_at_target", {"target": (0.0, 11.0)})
            return robot.run_skill("keep_goal", {})
        receiver = self._pass_receiver(world)
        if receiver is not None:
            if receiver == me.id:
                return robot.run_skill("receive_pass", {})
            return self._support(robot, world, me)
        if self._attacker(world) == me.id:
            return self._attack(robot, world, me)
        return self._support(robot, world, me)

    # ------------------------------------------------------------------ roles

    def _field_players(self, world: WorldState) -> list[RobotState]:
        return [r for r in world.own if r.active and r.id != self.keeper_id]

    def _attacker(self, world: WorldState) -> int | None:
        b = world.ball.pos
        players = self._field_players(world)
        if not players:
            return None
        holder = next((r for r in players if r.has_ball), None)
        if holder is not None:
            return holder.id
        return min(players, key=lambda r: (math.hypot(r.pos[0] - b[0], r.pos[1] - b[1]), r.id)).id

    def _pass_receiver(self, world: WorldState) -> int | None:
        """The teammate a fast rolling ball is heading for, if any."""
        bx, by = world.ball.pos
        vx, vy = world.ball.vel
        s = math.hypot(vx, vy)
        if s < self.cfg.receive_min_speed_mps or any(r.has_ball for r in world.own):
            return None
        ux, uy = vx / s, vy / s
        best, best_along = None, math.inf
        for r in world.own:
            if not r.active:
                continue
            rx, ry = r.pos[0] - bx, r.pos[1] - by
            along = rx * ux + ry * uy
            if along > 0.4 and abs(ux * ry - uy * rx) < self.cfg.receive_lateral_m and along < best_along:
                best, best_along = r.id, along
        return best

    def _attack(self, robot: SimRobot, world: WorldState, me: RobotState) -> SkillStatus:
        if not me.has_ball:
            self._shot_goal.pop(me.id, None)
            return robot.run_skill("intercept_ball", {})
        pitch = robot.cfg.pitch
        gy = pitch.half_length_m
        ball = world.ball.pos
        # Once a shot has been decided, keep the same target until it is kicked.
        aim = self._shot_goal.get(me.id)
        if aim is None and math.hypot(ball[0], ball[1] - gy) <= self.cfg.shoot_range_m:
            inset = pitch.goal_half_width_m - 0.3
            aims = [(-inset, gy), (0.0, gy), (inset, gy)]
            clear = [(lane_clearance(ball, a, world.opponents, 2.0), -abs(a[0]), a) for a in aims]
            best = max(clear)
            if best[0] >= self.cfg.shot_lane_clearance_m:
                aim = best[2]
                self._shot_goal[me.id] = aim
        if aim is not None:
            return robot.run_skill("shoot_at_target", {"target": aim})
        # Keep an aimed pass going unless its lane closes; otherwise pass when a lane
        # is open (less open will do under pressure), else dribble.
        cur = self._pass_target.get(me.id) if robot.skill == "pass_to" else None
        if cur is not None:
            mate = world.robot(cur)
            if mate is not None and lane_clearance(ball, mate.pos, world.opponents, 2.0) >= 0.3:
                return robot.run_skill("pass_to", {"receiver": cur})
        rid = robot.decide("choose_pass_receiver", {})
        assert isinstance(rid, int)
        mate = world.robot(rid)
        pressed = any(math.hypot(o.pos[0] - me.pos[0], o.pos[1] - me.pos[1])
                      < self.cfg.pressure_radius_m for o in world.opponents if o.active)
        need = (self.cfg.pressed_lane_clearance_m if pressed else self.cfg.pass_lane_clearance_m)
        if mate is not None and rid != me.id and lane_clearance(
                ball, mate.pos, world.opponents, 2.0) >= need:
            self._pass_target[me.id] = rid
            return robot.run_skill("pass_to", {"receiver": rid})
        dx, dy = 0.0 - me.pos[0], gy - me.pos[1]
        n = math.hypot(dx, dy) or 1.0
        step = min(self.cfg.dribble_step_m, n)
        lim_x = pitch.half_width_m - 0.6
        target = (max(-lim_x, min(lim_x, me.pos[0] + dx / n * step)), me.pos[1] + dy / n * step)
        status = robot.run_skill("dribble_to", {"target": target})
        if status is SkillStatus.FAILED and rid != me.id:
            # Carrying limit reached: release the ball to the best teammate anyway.
            return robot.run_skill("pass_to", {"receiver": rid})
        if status is SkillStatus.SUCCEEDED:
            robot.reset_skill()
        return status

    def _support(self, robot: SimRobot, world: WorldState, me: RobotState) -> SkillStatus:
        players = sorted(r.id for r in self._field_players(world))
        k = players.index(me.id) if me.id in players else 0
        return robot.run_skill("position_in_zone", self._support_args[k % len(self._support_args)])


class ScriptedPolicy:
    """The scripted team as a :class:`stp.sim.policy.TeamPolicy` (the ``"scripted"``
    policy of :mod:`stp.sim.policy`): one :class:`SimRobot` per robot of the team,
    each observing its own world model. The team's first id keeps goal when
    ``keeper`` is true (the scenarios put the goalkeeper first)."""

    def __init__(self, keeper: bool = True, cfg: ScriptedConfig | None = None,
                 skills: SkillConfig | None = None) -> None:
        self.keeper = keeper
        self.cfg = cfg
        self.skills = skills
        self.team: ScriptedTeam | None = None

    def reset(self, env: Any, team: Any, rng: Any) -> None:
        """Make the robots for a new run (the behaviour is deterministic: ``rng`` is
        not used)."""
        ids = tuple(env.robot_ids(team))
        skills = self.skills if self.skills is not None else skill_config_for(env)
        robots = [SimRobot(i, skills) for i in ids]
        self.team = ScriptedTeam(robots, keeper_id=ids[0] if self.keeper and ids else None,
                                 cfg=self.cfg)

    def act(self, env: Any, team: Any) -> dict[int, Command]:
        """Observe and run one control tick."""
        assert self.team is not None, "reset() first"
        for r in self.team.robots:
            r.observe(env.observe(r.robot_id, team))
        return self.team.commands()


def make_policy(**options: Any) -> ScriptedPolicy:
    """Factory used by :func:`stp.sim.policy.make_policy` (options: ``keeper``,
    ``cfg``, ``skills``)."""
    return ScriptedPolicy(**options)
