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

For recordings and pictures, :meth:`ScriptedPolicy.annotations` reports each
robot's role in these terms (``Goalkeeper``; ``AttackerMain`` for the robot at or
receiving the ball; ``AttackerAssist`` / ``DefenderMain`` for a supporter in a zone
on the opponents' / our half), its skill, its target and its support zone, and
:meth:`ScriptedPolicy.zones` the named support zones.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from stp.geometry import Disc, Polygon, Zone, rect
from stp.robot import Command, SkillStatus, Value
from stp.sim.recording import Scalar
from stp.sim.robot_impl import SimRobot, skill_config_for
from stp.sim.skills import SkillConfig
from stp.sim.skills.ball import intercept_point
from stp.sim.skills.decisions import lane_clearance
from stp.sim.skills.defence import keeper_point
from stp.sim.skills.kicking import lead_point
from stp.world import RobotState, Vec, WorldState

__all__ = ["ScriptedConfig", "ScriptedTeam", "ScriptedPolicy", "make_policy",
           "DEFAULT_SUPPORT_ZONES", "DEFAULT_SUPPORT_ZONE_NAMES", "GOALKEEPER", "ATTACKER_MAIN",
           "ATTACKER_ASSIST", "DEFENDER_MAIN"]

GOALKEEPER = "Goalkeeper"
ATTACKER_MAIN = "AttackerMain"
ATTACKER_ASSIST = "AttackerAssist"
DEFENDER_MAIN = "DefenderMain"

DEFAULT_SUPPORT_ZONES: tuple[Zone, ...] = (
    rect(-6.0, 2.0, -1.0, 8.0),
    rect(1.0, 2.0, 6.0, 8.0),
    rect(-4.0, -7.0, 4.0, -3.0),
)
"""Support zones for field players who are not at the ball, in id order (the
fourth and later players reuse them cyclically)."""

DEFAULT_SUPPORT_ZONE_NAMES: tuple[str, ...] = ("supportLeft", "supportRight", "supportBack")
"""The names of :data:`DEFAULT_SUPPORT_ZONES` in annotations and recording headers."""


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
                 support_zones: Sequence[Zone] = DEFAULT_SUPPORT_ZONES,
                 support_zone_names: Sequence[str] | None = None) -> None:
        self.robots = tuple(sorted(robots, key=lambda r: r.robot_id))
        self.keeper_id = keeper_id
        self.cfg = cfg if cfg is not None else ScriptedConfig()
        self.support_zones = tuple(support_zones)
        self._support_args: tuple[dict[str, Value], ...] = tuple(
            {"zone": z, "target": z.centroid()} for z in self.support_zones)
        names = (support_zone_names if support_zone_names is not None
                 else DEFAULT_SUPPORT_ZONE_NAMES if self.support_zones == DEFAULT_SUPPORT_ZONES
                 else tuple(f"support{k + 1}" for k in range(len(self.support_zones))))
        if len(names) != len(self.support_zones):
            raise ValueError(f"{len(self.support_zones)} support zones but {len(names)} names")
        self.support_zone_names = tuple(names)
        self._support_roles = tuple(ATTACKER_ASSIST if z.centroid()[1] > 0 else DEFENDER_MAIN
                                    for z in self.support_zones)
        self._shot_goal: dict[int, Vec] = {}
        self._pass_target: dict[int, int] = {}
        # what each robot did at its last control tick: (role, skill, args, zone index)
        self._doing: dict[int, tuple[str | None, str, Mapping[str, Value], int]] = {}
        self._ann: tuple[bool, dict[int, dict[str, Scalar]]] | None = None
        """The annotations of the last control tick (and their ``mirror``), once asked for."""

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
        rid = robot.robot_id
        me = None
        for r in world.own:  # world.robot(rid), inlined (every robot, every tick)
            if r.id == rid:
                me = r
                break
        if me is None or not me.active:
            return self._run(robot, None, "stop", {})
        if rid == self.keeper_id:
            if me.has_ball:
                mate = robot.decide("choose_pass_receiver", {})
                assert isinstance(mate, int)
                if mate != rid:
                    return self._run(robot, GOALKEEPER, "pass_to", {"receiver": mate})
                return self._run(robot, GOALKEEPER, "shoot_at_target", {"target": (0.0, 11.0)})
            return self._run(robot, GOALKEEPER, "keep_goal", {})
        receiver = self._pass_receiver(world)
        if receiver is not None:
            if receiver == rid:
                return self._run(robot, ATTACKER_MAIN, "receive_pass", {})
            return self._support(robot, world, me)
        if self._attacker(world) == rid:
            return self._attack(robot, world, me)
        return self._support(robot, world, me)

    def _run(self, robot: SimRobot, role: str | None, skill: str, args: Mapping[str, Value],
             zone: int = -1) -> SkillStatus:
        """Run ``skill`` and remember what the robot is doing (for :meth:`annotations`)."""
        self._doing[robot.robot_id] = (role, skill, args, zone)
        self._ann = None
        return robot.run_skill(skill, args)

    # ------------------------------------------------------------ annotations

    def annotations(self, mirror: bool = False) -> dict[int, dict[str, Scalar]]:
        """What each robot did at its last control tick, for the recordings and
        pictures: ``role`` (the scripted role it plays: ``Goalkeeper``,
        ``AttackerMain`` for the robot at or receiving the ball, ``AttackerAssist`` in
        a support zone on the opponents' half, ``DefenderMain`` in one on ours),
        ``skill``, ``target_x``/``target_y`` (where the skill is taking it, in the
        team's frame, or the field frame with ``mirror``: the other team's view,
        rotated by a half-turn) and ``zone`` (the support zone's name, see
        :attr:`support_zone_names`). Computed from the robot's own world model once
        per control tick and cached; the mappings returned must not be modified."""
        cached = self._ann
        if cached is not None and cached[0] == mirror:
            return cached[1]
        out: dict[int, dict[str, Scalar]] = {}
        for robot in self.robots:
            rid = robot.robot_id
            doing = self._doing.get(rid)
            if doing is None or doing[0] is None:
                continue
            world = robot.world()
            role, skill, args, k = doing
            ann: dict[str, Scalar] = {"role": role, "skill": skill}
            me = world.robot(rid)
            target = None if me is None else _skill_target(robot, world, me, skill, args)
            if target is not None and math.isfinite(target[0]) and math.isfinite(target[1]):
                x, y = (-target[0], -target[1]) if mirror else target
                ann["target_x"], ann["target_y"] = round(x, 3), round(y, 3)
            if k >= 0:
                name = self.support_zone_names[k]
                ann["zone"] = _their_name(name) if mirror else name
            out[rid] = ann
        self._ann = (mirror, out)
        return out

    def zones(self, mirror: bool = False) -> dict[str, Zone]:
        """The support zones by name (in the field frame with ``mirror``, their names
        then prefixed with ``their``, as in :meth:`annotations`)."""
        if not mirror:
            return dict(zip(self.support_zone_names, self.support_zones, strict=True))
        return {_their_name(n): _mirror_zone(z)
                for n, z in zip(self.support_zone_names, self.support_zones, strict=True)}

    # ------------------------------------------------------------------ roles

    def _field_players(self, world: WorldState) -> list[RobotState]:
        keeper = self.keeper_id
        return [r for r in world.own if r.active and r.id != keeper]

    def _attacker(self, world: WorldState) -> int | None:
        """The field player holding the ball, else the one nearest it (ties: lower id)."""
        bx, by = world.ball.pos
        keeper = self.keeper_id
        hypot = math.hypot
        best: RobotState | None = None
        best_d = 0.0
        for r in world.own:
            if not r.active or r.id == keeper:
                continue
            if r.has_ball:
                return r.id
            px, py = r.pos
            d = hypot(px - bx, py - by)
            # min() by the key (distance, id): the first minimal one
            if best is None or (d < best_d if d != best_d else r.id < best.id):
                best, best_d = r, d
        return None if best is None else best.id

    def _pass_receiver(self, world: WorldState) -> int | None:
        """The teammate a fast rolling ball is heading for, if any."""
        ball = world.ball
        vx, vy = ball.vel
        s = math.hypot(vx, vy)
        cfg = self.cfg
        if s < cfg.receive_min_speed_mps:
            return None
        own = world.own
        for r in own:
            if r.has_ball:
                return None
        bx, by = ball.pos
        ux, uy = vx / s, vy / s
        lateral = cfg.receive_lateral_m
        best, best_along = None, math.inf
        for r in own:
            if not r.active:
                continue
            px, py = r.pos
            rx, ry = px - bx, py - by
            along = rx * ux + ry * uy
            if along > 0.4 and abs(ux * ry - uy * rx) < lateral and along < best_along:
                best, best_along = r.id, along
        return best

    def _attack(self, robot: SimRobot, world: WorldState, me: RobotState) -> SkillStatus:
        if not me.has_ball:
            self._shot_goal.pop(me.id, None)
            return self._run(robot, ATTACKER_MAIN, "intercept_ball", {})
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
            return self._run(robot, ATTACKER_MAIN, "shoot_at_target", {"target": aim})
        # Keep an aimed pass going unless its lane closes; otherwise pass when a lane
        # is open (less open will do under pressure), else dribble.
        cur = self._pass_target.get(me.id) if robot.skill == "pass_to" else None
        if cur is not None:
            mate = world.robot(cur)
            if mate is not None and lane_clearance(ball, mate.pos, world.opponents, 2.0) >= 0.3:
                return self._run(robot, ATTACKER_MAIN, "pass_to", {"receiver": cur})
        rid = robot.decide("choose_pass_receiver", {})
        assert isinstance(rid, int)
        mate = world.robot(rid)
        pressed = any(math.hypot(o.pos[0] - me.pos[0], o.pos[1] - me.pos[1])
                      < self.cfg.pressure_radius_m for o in world.opponents if o.active)
        need = (self.cfg.pressed_lane_clearance_m if pressed else self.cfg.pass_lane_clearance_m)
        if mate is not None and rid != me.id and lane_clearance(
                ball, mate.pos, world.opponents, 2.0) >= need:
            self._pass_target[me.id] = rid
            return self._run(robot, ATTACKER_MAIN, "pass_to", {"receiver": rid})
        dx, dy = 0.0 - me.pos[0], gy - me.pos[1]
        n = math.hypot(dx, dy) or 1.0
        step = min(self.cfg.dribble_step_m, n)
        lim_x = pitch.half_width_m - 0.6
        target = (max(-lim_x, min(lim_x, me.pos[0] + dx / n * step)), me.pos[1] + dy / n * step)
        status = self._run(robot, ATTACKER_MAIN, "dribble_to", {"target": target})
        if status is SkillStatus.FAILED and rid != me.id:
            # Carrying limit reached: release the ball to the best teammate anyway.
            return self._run(robot, ATTACKER_MAIN, "pass_to", {"receiver": rid})
        if status is SkillStatus.SUCCEEDED:
            robot.reset_skill()
        return status

    def _support(self, robot: SimRobot, world: WorldState, me: RobotState) -> SkillStatus:
        keeper = self.keeper_id
        players = sorted([r.id for r in world.own if r.active and r.id != keeper])
        k = players.index(me.id) if me.id in players else 0
        k %= len(self._support_args)
        return self._run(robot, self._support_roles[k], "position_in_zone", self._support_args[k], k)


def _their_name(name: str) -> str:
    return "their" + name[:1].upper() + name[1:]


def _mirror_zone(z: Zone) -> Zone:
    if isinstance(z, Disc):
        return Disc((-z.center[0], -z.center[1]), z.radius)
    return Polygon(tuple((-x, -y) for x, y in z.vertices))


def _skill_target(robot: SimRobot, world: WorldState, me: RobotState, skill: str,
                  args: Mapping[str, Value]) -> Vec | None:
    """Where ``skill`` with ``args`` is taking ``me`` on ``world`` (its team's frame):
    the point it drives, dribbles or kicks to; None for ``stop``."""
    cfg = robot.cfg
    if skill == "position_in_zone":
        # the open spot the controller chose (searched every refresh), else the requested one
        spot = getattr(robot.controller, "spot", None)
        t = spot if isinstance(spot, tuple) else args.get("target")
    elif skill == "intercept_ball":
        return intercept_point(world, me, cfg)
    elif skill == "receive_pass":
        (bx, by), (vx, vy) = world.ball.pos, world.ball.vel
        s = math.hypot(vx, vy)
        along = 0.0 if s < 1e-9 else ((me.pos[0] - bx) * vx + (me.pos[1] - by) * vy) / s
        if along <= 0.0:
            return intercept_point(world, me, cfg)
        return (bx + vx / s * along, by + vy / s * along)  # on the ball's line
    elif skill == "pass_to":
        rid = args.get("receiver")
        mate = world.robot(rid) if isinstance(rid, int) else None
        return None if mate is None else lead_point(me, mate, cfg)[0]
    elif skill == "keep_goal":
        return keeper_point(world, cfg)
    else:  # dribble_to, shoot_at_target, go_to_target, pass_to_point
        t = args.get("target")
    if isinstance(t, tuple) and len(t) == 2:
        return (float(t[0]), float(t[1]))
    return None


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


    def annotations(self, env: Any, team: Any) -> dict[int, dict[str, Scalar]]:
        """Per robot: its scripted role, skill, target (field frame) and support zone
        (see :meth:`ScriptedTeam.annotations`); empty before the first control tick."""
        if self.team is None:
            return {}
        return self.team.annotations(mirror=_mirrored(team))

    def zones(self, env: Any, team: Any) -> dict[str, Zone]:
        """The support zones, by the names the ``zone`` annotations use, in the field
        frame (recordings store them in their header, and the pictures shade them)."""
        if self.team is None:
            return {}
        return self.team.zones(mirror=_mirrored(team))


def _mirrored(team: Any) -> bool:
    """True for the team whose world models are in the mirrored frame (theirs)."""
    return str(getattr(team, "value", team)) == "theirs"


def make_policy(**options: Any) -> ScriptedPolicy:
    """Factory used by :func:`stp.sim.policy.make_policy` (options: ``keeper``,
    ``cfg``, ``skills``)."""
    return ScriptedPolicy(**options)
