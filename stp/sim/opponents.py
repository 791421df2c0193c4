"""Scripted opponents: the defenders of the paper's Section 5 and an optional keeper.

The paper's defenders "defend in between the ball and home goal. They follow the
ball and try to block and intercept passes from the attackers." Here, every
control tick, on the opponents' own view of the world (mirrored so that *their*
goal is at ``y = -half_length``, which lets them reuse our skill code):

* a defender holding the ball clears it upfield;
* while a ball is rolling fast (a pass or shot in flight), the defender that can
  reach its path first goes for the interception, if it can get there before the
  ball stops or leaves the horizon;
* otherwise the *presser*, the defender nearest the ball (with hysteresis), closes
  the ball down from the goal side: it stands between the ball and its goal and,
  once within ``tackle_radius_m``, drives at the ball to tackle the carrier or take
  a loose ball;
* the other defenders stand in the passing lane from the ball to the most
  dangerous attacker (the one nearest their goal, not at the ball) or, with no
  such attacker, between the ball and the goal;
* the keeper (optional) keeps goal.

The parameters are physically sensible values, documented where they are
defined, and they are **not tuned to produce any expected experimental result**:
nobody has adjusted them to make attacks succeed or fail more often.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from stp.robot import Command
from stp.sim._fast import command as _command
from stp.sim.recording import Scalar
from stp.sim.skills._common import (
    SkillConfig,
    angle_to,
    ball_stop_time,
    drive_velocity,
    face_omega,
    wrap_angle,
)
from stp.sim.skills.ball import approach_ball, intercept_point
from stp.sim.skills.defence import block_point, keeper_point
from stp.world import GameState, Possession, RobotState, Vec, WorldState

__all__ = ["OpponentConfig", "ScriptedOpponents", "mirror_world", "mirror_command",
           "opponent_commands_in_world_frame", "DefendersPolicy", "make_policy"]


@dataclass(frozen=True, slots=True)
class OpponentConfig:
    """Scripted defender parameters (the robots' physical limits are the simulator's,
    the same as ours). None of these is tuned towards an experimental outcome."""

    skills: SkillConfig = field(default_factory=SkillConfig)
    """Motion, ball and kick parameters: the same controllers as our robots."""
    tackle_radius_m: float = 1.5
    """The presser drives at the ball once this close (about three robot widths:
    closer than that a carrier cannot turn away in time)."""
    cover_distance_m: float = 0.7
    """The presser's goal-side stand-off from the ball before it tackles."""
    press_hysteresis_m: float = 0.5
    """Another defender takes over pressing only when it is this much closer to the
    ball (stops two defenders swapping every tick)."""
    intercept_min_ball_speed_mps: float = 1.0
    """A ball rolling faster than this, not held by the defenders, is treated as a
    pass or shot in flight."""
    lane_fraction: float = 0.5
    """A lane blocker stands this fraction of the way from the ball to the attacker
    it blocks (mid-lane: reachable, and it cuts both short and long passes)."""
    clear_speed_mps: float = 6.0
    """A defender that wins the ball kicks it upfield at this speed."""
    clear_aim_tolerance_rad: float = 0.3
    """Clearing needs little precision: kick once facing upfield within this."""


_FLIP_GAME = {g: g for g in GameState}
for _g in GameState:
    if _g.name.endswith("_OURS"):
        _FLIP_GAME[_g] = GameState[_g.name[:-5] + "_THEIRS"]
        _FLIP_GAME[GameState[_g.name[:-5] + "_THEIRS"]] = _g
_FLIP_POSS = {Possession.OURS: Possession.THEIRS, Possession.THEIRS: Possession.OURS,
              Possession.NONE: Possession.NONE}


def _mirror_robot(r: RobotState) -> RobotState:
    return RobotState(id=r.id, pos=(-r.pos[0], -r.pos[1]),
                      heading=wrap_angle(r.heading + math.pi), vel=(-r.vel[0], -r.vel[1]),
                      omega=r.omega, active=r.active, has_ball=r.has_ball)


def mirror_world(world: WorldState) -> WorldState:
    """The same world seen by the other team: teams swapped, rotated by 180 degrees
    about the centre spot (so the viewer's goal is at ``-y``), possession and game
    states flipped. Its own inverse."""
    b = world.ball
    ball = replace(b, pos=(-b.pos[0], -b.pos[1]), vel=(-b.vel[0], -b.vel[1]))
    return WorldState(t_s=world.t_s, ball=ball,
                      own=tuple(_mirror_robot(r) for r in world.opponents),
                      opponents=tuple(_mirror_robot(r) for r in world.own),
                      possession=_FLIP_POSS[world.possession], game=_FLIP_GAME[world.game])


def mirror_command(cmd: Command) -> Command:
    """A command computed in the mirrored frame, in the original frame (velocities
    negated; turn rate and kick unchanged, as a half-turn keeps orientation)."""
    return Command(vel=(-cmd.vel[0], -cmd.vel[1]), omega=cmd.omega,
                   kick_speed_mps=cmd.kick_speed_mps, dribble=cmd.dribble)


class ScriptedOpponents:
    """The scripted defending team. ``robot_ids`` are the ids it controls (its own
    team's ids in its view); ``keeper_id``, if given, keeps goal.

    :meth:`commands` takes the team's view *in its own frame* (``own`` = these
    defenders, their goal at ``-y``; use :func:`mirror_world` on a world given in
    the other team's frame) and returns commands in the same frame
    (:func:`mirror_command` maps them back)."""

    def __init__(self, robot_ids: Iterable[int], cfg: OpponentConfig | None = None,
                 keeper_id: int | None = None) -> None:
        self.robot_ids = tuple(sorted(robot_ids))
        self._id_set = frozenset(self.robot_ids)
        self.cfg = cfg if cfg is not None else OpponentConfig()
        self.keeper_id = keeper_id
        self._presser: int | None = None
        self.last_plan: tuple[WorldState, dict[int, tuple[str, int]],
                              Mapping[int, WorldState]] | None = None
        """The last tick's shared view, plan and per-robot views (for annotations)."""
        self._ann: tuple[object, bool, dict[int, dict[str, Scalar]]] | None = None
        field_ids = [i for i in self.robot_ids if i != keeper_id]
        self._labels = {i: ("K", "Goalkeeper") if i == keeper_id
                        else (f"D{field_ids.index(i) + 1}", "Defender") for i in self.robot_ids}

    def assign(self, view: WorldState) -> dict[int, tuple[str, int]]:
        """The team's plan on ``view``: robot id -> (task, argument). Tasks: ``keep``,
        ``clear``, ``chase`` (a ball in flight), ``press``, ``cover`` (argument: the
        id of the attacker whose lane to block, -1 for the ball-goal line)."""
        ids = self._id_set
        mine = [r for r in view.own if r.id in ids and r.active]
        plan: dict[int, tuple[str, int]] = {}
        holder = None
        for r in mine:
            if r.has_ball:
                holder = r
                break
        if holder is not None:
            plan[holder.id] = ("clear", -1)
        keeper = None
        kid = self.keeper_id
        for r in mine:
            if r.id == kid:
                keeper = r
                break
        if keeper is not None and keeper is not holder:
            plan[keeper.id] = ("keep", -1)
        free = [r for r in mine if r.id not in plan] if plan else mine
        chaser = self._chaser(view, free)
        if chaser is not None:
            plan[chaser.id] = ("chase", -1)
            free = [r for r in free if r is not chaser]
        elif holder is None:
            presser = self._pick_presser(view, free)
            if presser is not None:
                plan[presser.id] = ("press", -1)
                free = [r for r in free if r is not presser]
        threats = self._threats(view)
        for k, r in enumerate(free):
            plan[r.id] = ("cover", threats[k] if k < len(threats) else -1)
        return plan

    def command(self, view: WorldState, robot_id: int, task: tuple[str, int]) -> Command:
        """The command for one robot doing ``task``, on its own ``view``."""
        sc = self.cfg.skills
        r = view.robot(robot_id)
        if r is None:
            return Command()
        kind, arg = task
        if kind == "clear":
            return self._clear(r)
        if kind == "chase":
            return approach_ball(view, r, sc)
        if kind == "press":
            return self._press(view, r)
        if kind == "keep":
            target = keeper_point(view, sc)
            return _command(drive_velocity(view, r, target, sc.motion, avoid=False),
                            face_omega(r, angle_to(r.pos, view.ball.pos), sc.motion), 0.0, False)
        target = self._cover_target(view, arg)
        return _command(drive_velocity(view, r, target, sc.motion),
                        face_omega(r, angle_to(r.pos, view.ball.pos), sc.motion), 0.0, False)

    def target(self, view: WorldState, robot_id: int, task: tuple[str, int]) -> Vec | None:
        """Where ``task`` takes the robot on its own ``view`` (its team's frame): the
        clearing aim, the interception point, the presser's goal-side spot (the ball's
        path once it tackles), the keeper's spot or the lane-blocking spot."""
        sc = self.cfg.skills
        r = view.robot(robot_id)
        if r is None:
            return None
        kind, arg = task
        if kind == "clear":
            return self._clear_target(r)
        if kind == "keep":
            return keeper_point(view, sc)
        if kind == "cover":
            return self._cover_target(view, arg)
        spot = self._press_target(view, r) if kind == "press" else None
        return spot if spot is not None else intercept_point(view, r, sc)

    def commands(self, view: WorldState, views: Mapping[int, WorldState] | None = None,
                 ) -> dict[int, Command]:
        """One control tick for every controlled robot active in ``view``: the plan is
        made on ``view``; each robot then acts on its own world model from ``views``
        (``view`` where none is given)."""
        plan = self.assign(view)
        own = views if views is not None else {}
        self.last_plan = (view, plan, own)
        return {rid: self.command(own.get(rid, view), rid, task) for rid, task in plan.items()}

    def annotations(self, mirror: bool = False) -> dict[int, dict[str, Scalar]]:
        """Per defender, as of the last :meth:`commands`: ``label`` (``D1``, ``D2``,
        ... in id order; ``K`` for the keeper), ``role`` (``Defender`` or
        ``Goalkeeper``), ``task`` (``press``, ``cover``, ``chase``, ``clear``,
        ``keep``) and ``target_x``/``target_y`` (:meth:`target`, in the team's frame,
        or the other team's frame with ``mirror``). Computed once per control tick
        and cached; the mappings returned must not be modified. Empty before the
        first tick."""
        last = self.last_plan
        if last is None:
            return {}
        cached = self._ann
        if cached is not None and cached[0] is last and cached[1] == mirror:
            return cached[2]
        view, plan, views = last
        out: dict[int, dict[str, Scalar]] = {}
        for rid, task in plan.items():
            label, role = self._labels[rid]
            ann: dict[str, Scalar] = {"label": label, "role": role, "task": task[0]}
            t = self.target(views.get(rid, view), rid, task)
            if t is not None and math.isfinite(t[0]) and math.isfinite(t[1]):
                x, y = (-t[0], -t[1]) if mirror else t
                ann["target_x"], ann["target_y"] = round(x, 3), round(y, 3)
            out[rid] = ann
        self._ann = (last, mirror, out)
        return out

    # ------------------------------------------------------------------ pieces

    def _clear_target(self, r: RobotState) -> Vec:
        return (r.pos[0] * 0.5, self.cfg.skills.pitch.half_length_m)

    def _clear(self, r: RobotState) -> Command:
        target = self._clear_target(r)
        heading = angle_to(r.pos, target)
        lim = self.cfg.skills.handling.dribble_omega_radps
        omega = max(-lim, min(lim, face_omega(r, heading, self.cfg.skills.motion)))
        if abs(wrap_angle(heading - r.heading)) <= self.cfg.clear_aim_tolerance_rad:
            return Command(kick_speed_mps=self.cfg.clear_speed_mps, dribble=True)
        return _command((0.0, 0.0), omega, 0.0, True)

    def _chaser(self, view: WorldState, free: list[RobotState]) -> RobotState | None:
        """The defender that reaches a fast ball's path first, if any can."""
        bv = view.ball.vel
        speed = math.hypot(bv[0], bv[1])
        if (speed < self.cfg.intercept_min_ball_speed_mps or not free
                or view.possession is Possession.OURS):
            return None
        sc = self.cfg.skills
        horizon = min(sc.handling.predict_horizon_s, ball_stop_time(speed, sc.ball.rolling_decel_mps2))
        best, best_t = None, math.inf
        for r in free:
            q = intercept_point(view, r, sc)
            t = (max(0.0, math.hypot(q[0] - r.pos[0], q[1] - r.pos[1]) - sc.motion.mouth_offset_m)
                 / sc.motion.max_speed_mps + sc.handling.reaction_s)
            if t < horizon and t < best_t:
                best, best_t = r, t
        return best

    def _pick_presser(self, view: WorldState, free: list[RobotState]) -> RobotState | None:
        if not free:
            return None
        bx, by = view.ball.pos
        hypot = math.hypot
        # min() by the key (distance to the ball, id): the first minimal one
        nearest, d_near = free[0], hypot(free[0].pos[0] - bx, free[0].pos[1] - by)
        current, d_cur = None, 0.0
        for r in free:
            d = hypot(r.pos[0] - bx, r.pos[1] - by)
            if r is not nearest and (d < d_near if d != d_near else r.id < nearest.id):
                nearest, d_near = r, d
            if current is None and r.id == self._presser:
                current, d_cur = r, d
        if current is not None and d_cur <= d_near + self.cfg.press_hysteresis_m:
            nearest = current
        self._presser = nearest.id
        return nearest

    def _press_target(self, view: WorldState, r: RobotState) -> Vec | None:
        """The presser's goal-side stand-off spot; None once it is close enough to tackle."""
        b = view.ball.pos
        if math.hypot(r.pos[0] - b[0], r.pos[1] - b[1]) <= self.cfg.tackle_radius_m:
            return None
        gx, gy = self.cfg.skills.pitch.our_goal
        dx, dy = gx - b[0], gy - b[1]
        n = math.hypot(dx, dy) or 1.0
        return (b[0] + dx / n * self.cfg.cover_distance_m, b[1] + dy / n * self.cfg.cover_distance_m)

    def _press(self, view: WorldState, r: RobotState) -> Command:
        sc = self.cfg.skills
        target = self._press_target(view, r)
        if target is None:
            return approach_ball(view, r, sc)
        return _command(drive_velocity(view, r, target, sc.motion),
                        face_omega(r, angle_to(r.pos, view.ball.pos), sc.motion), 0.0, False)

    def _cover_target(self, view: WorldState, arg: int) -> Vec:
        """A lane blocker's spot: part-way from the ball to the attacker ``arg``, or on
        the ball-goal line (``arg`` -1 or an attacker no longer active)."""
        b = view.ball.pos
        threat = None
        for o in view.opponents:  # the first active one with that id (a loop: every tick)
            if o.id == arg and o.active:
                threat = o
                break
        if threat is None:
            return block_point(b, self.cfg.skills)
        f = self.cfg.lane_fraction
        return (b[0] + (threat.pos[0] - b[0]) * f, b[1] + (threat.pos[1] - b[1]) * f)

    def _threats(self, view: WorldState) -> list[int]:
        """Attackers away from the ball, most dangerous (nearest our goal) first."""
        bx, by = view.ball.pos
        gy = self.cfg.skills.pitch.our_goal[1]
        hypot = math.hypot
        threats = [o for o in view.opponents
                   if o.active and hypot(o.pos[0] - bx, o.pos[1] - by) > 1.0]
        if len(threats) > 1:
            threats.sort(key=lambda o: (o.pos[1] - gy, o.id))
        return [o.id for o in threats]


def opponent_commands_in_world_frame(opponents: ScriptedOpponents,
                                     world: WorldState) -> Mapping[int, Command]:
    """Convenience: ``world`` in *our* frame (own = our team); returns the defenders'
    commands in our frame."""
    return {k: mirror_command(c) for k, c in opponents.commands(mirror_world(world)).items()}


class DefendersPolicy:
    """The scripted defenders as a :class:`stp.sim.policy.TeamPolicy` (the
    ``"defenders"`` policy). The plan is made on the world model of the team's
    lowest active id (the defenders' shared picture); each robot then acts on its
    own world model. With ``keeper`` true the team's first id keeps goal (the
    paper's experiment has no keeper: two defenders)."""

    def __init__(self, keeper: bool = False, cfg: OpponentConfig | None = None) -> None:
        self.keeper = keeper
        self.cfg = cfg
        self.team: ScriptedOpponents | None = None

    def reset(self, env: Any, team: Any, rng: Any) -> None:
        """Set up for a new run (deterministic: ``rng`` is not used)."""
        from stp.sim.robot_impl import skill_config_for

        ids = tuple(env.robot_ids(team))
        cfg = self.cfg if self.cfg is not None else OpponentConfig(skills=skill_config_for(env))
        self.team = ScriptedOpponents(ids, cfg, keeper_id=ids[0] if self.keeper and ids else None)

    def act(self, env: Any, team: Any) -> dict[int, Command]:
        """Plan on the shared picture, act on each robot's own world model."""
        assert self.team is not None, "reset() first"
        if not self.team.robot_ids:
            return {}
        views = {rid: env.observe(rid, team) for rid in self.team.robot_ids}
        return self.team.commands(views[self.team.robot_ids[0]], views)


    def annotations(self, env: Any, team: Any) -> dict[int, dict[str, Scalar]]:
        """Per defender, as of the last control tick (see
        :meth:`ScriptedOpponents.annotations`), targets in the field frame."""
        if self.team is None:
            return {}
        return self.team.annotations(mirror=str(getattr(team, "value", team)) == "theirs")


def make_policy(**options: Any) -> DefendersPolicy:
    """Factory used by :func:`stp.sim.policy.make_policy` (options: ``keeper``, ``cfg``)."""
    return DefendersPolicy(**options)
