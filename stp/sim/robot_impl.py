"""``SimRobot``: the :class:`stp.robot.Robot` interface implemented on the simulator.

A SimRobot holds one robot id and that robot's current world model (its belief,
from the simulator's sensing), dispatches :meth:`SimRobot.run_skill` to the skill
controllers of :mod:`stp.sim.skills` and keeps the resulting
:class:`~stp.robot.Command`, which the environment applies from its next physics
step on (until the next control tick replaces it).

Typical loop (what :mod:`stp.sim.scripted` and the runtime do)::

    robot.observe(world_model_of(robot.robot_id))
    status = robot.run_skill("go_to_target", {"target": (1.0, 2.0)})
    env.step({robot.robot_id: robot.command, ...})
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from stp.errors import RobotInterfaceError
from stp.geometry import Disc, Polygon
from stp.robot import Command, SkillStatus, Value
from stp.sim.skills import DECISIONS, SKILLS, RobotMemory, SkillConfig, SkillController
from stp.world import RobotState, WorldState

__all__ = ["SimRobot", "SkillPolicy", "SkillPlan", "check_args", "catalogue", "skill_config_for"]

_KIND_DESCRIPTIONS = {
    "point": "a point (x, y) in metres",
    "zone": "a zone (Polygon or Disc)",
    "role": "a robot id (int)",
    "real": "a number",
    "symbol": "a symbol (str)",
}


def catalogue() -> dict[str, tuple[str, tuple[tuple[str, str], ...]]]:
    """Every implemented skill and decision function: name -> (``"skill"`` or
    ``"decision"``, parameters as (name, kind))."""
    out: dict[str, tuple[str, tuple[tuple[str, str], ...]]] = {}
    for name, cls in SKILLS.items():
        out[name] = ("skill", cls.params)
    for name, spec in DECISIONS.items():
        out[name] = ("decision", spec.params)
    return out


def _real(c: object) -> bool:
    return isinstance(c, numbers.Real) and not isinstance(c, bool)


def _coerce(what: str, pname: str, kind: str, v: object) -> Value:
    ok: Value | None = None
    if kind == "point":
        if isinstance(v, (tuple, list)) and len(v) == 2 and _real(v[0]) and _real(v[1]):
            p = (float(v[0]), float(v[1]))
            if math.isfinite(p[0]) and math.isfinite(p[1]):
                ok = p
    elif kind == "zone":
        if isinstance(v, (Polygon, Disc)):
            ok = v
    elif kind == "role":
        if not isinstance(v, bool) and isinstance(v, numbers.Integral):
            ok = int(v)
    elif kind == "real":
        if _real(v) and math.isfinite(float(v)):  # type: ignore[arg-type]
            ok = float(v)  # type: ignore[arg-type]
    elif kind == "symbol" and isinstance(v, str):
        ok = v
    if ok is None:
        raise RobotInterfaceError(
            f"{what}: parameter `{pname}` expects {_KIND_DESCRIPTIONS.get(kind, kind)}, "
            f"got {v!r} ({type(v).__name__})")
    return ok


_MISSING = object()


def _fast_ok(kind: str, v: object) -> bool:
    t = type(v)
    if kind == "point":
        return (t is tuple and len(v) == 2  # type: ignore[arg-type]
                and type(v[0]) is float and type(v[1]) is float  # type: ignore[index]
                and math.isfinite(v[0]) and math.isfinite(v[1]))  # type: ignore[index]
    if kind == "zone":
        return t is Polygon or t is Disc
    return kind == "role" and t is int


def check_args(what: str, params: tuple[tuple[str, str], ...],
               args: Mapping[str, object]) -> dict[str, Value]:
    """Validate ``args`` against ``params`` (names and kinds) and return them
    normalised (points as float tuples, reals as floats). Raises
    :class:`RobotInterfaceError` naming the skill, the parameter, what was expected
    and what was given."""
    if len(args) == len(params):
        # Fast path (every control tick): names match and values already normalised.
        out: dict[str, Value] = {}
        if not params:
            return out
        for p, k in params:
            v = args.get(p, _MISSING)
            t = type(v)
            if k == "zone":
                if t is not Polygon and t is not Disc:
                    break
            elif not _fast_ok(k, v):
                break
            out[p] = v  # type: ignore[assignment]
        else:
            return out
    names = [p for p, _ in params]
    extra = [k for k in args if k not in names]
    missing = [p for p in names if p not in args]
    if extra or missing:
        sig = ", ".join(f"{p}: {k}" for p, k in params)
        parts = []
        if missing:
            parts.append("missing " + ", ".join(f"`{m}`" for m in missing))
        if extra:
            parts.append("unknown " + ", ".join(f"`{e}`" for e in extra))
        raise RobotInterfaceError(f"{what}({sig}): {'; '.join(parts)} argument(s)")
    return {p: _coerce(what, p, k, args[p]) for p, k in params}


def _suggest(name: str, known: list[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, known, n=1)
    return f"; did you mean `{close[0]}`?" if close else ""


class SimRobot:
    """One simulated robot behind the :class:`stp.robot.Robot` interface.

    ``source``, when given, is called to get the robot's current world model;
    otherwise the world model is the last one passed to :meth:`observe`.
    Decision results are cached for ``decision_refresh_s`` of world time per
    (decision, arguments), because open-position search is the costliest call and
    tactics ask for it every tick.
    """

    def __init__(self, robot_id: int, cfg: SkillConfig | None = None, *,
                 source: Callable[[], WorldState] | None = None,
                 decision_refresh_s: float = 0.25) -> None:
        self._id = robot_id
        self.cfg = cfg if cfg is not None else SkillConfig()
        self._source = source
        self._world: WorldState | None = None
        self._me: RobotState | None = None
        """``_world.robot(robot_id)``, looked up once per observation."""
        self._skill: str | None = None
        self._ctrl: SkillController | None = None
        self._command = Command(vel=(0.0, 0.0))
        self.memory = RobotMemory()
        self._had_ball = False
        self._decision_cache: dict[tuple[object, ...], tuple[float, Value]] = {}
        self.decision_refresh_s = decision_refresh_s
        self.last_status: SkillStatus | None = None

    @property
    def robot_id(self) -> int:
        """This robot's id."""
        return self._id

    @property
    def command(self) -> Command:
        """The command from the last control tick (what the environment applies)."""
        return self._command

    @property
    def skill(self) -> str | None:
        """The skill of the current activation, if any."""
        return self._skill

    @property
    def controller(self) -> SkillController | None:
        """The controller of the current activation, if any (read it, do not tick it)."""
        return self._ctrl

    def observe(self, world: WorldState) -> None:
        """Set this robot's current world model (its belief)."""
        self._world = world
        me = world.robot(self._id)
        self._me = me
        has = me is not None and me.has_ball
        if has and not self._had_ball and me is not None:
            self.memory.carry_start = me.pos
        elif not has:
            self.memory.carry_start = None
        self._had_ball = has

    def world(self) -> WorldState:
        """This robot's current belief about the world."""
        if self._source is not None:
            self.observe(self._source())
        if self._world is None:
            raise RobotInterfaceError(f"robot {self._id}: no world model observed yet")
        return self._world

    def run_skill(self, skill: str, args: Mapping[str, Value]) -> SkillStatus:
        """Run one control tick of ``skill``; the command is kept in :attr:`command`.
        A different skill name than last tick starts a new activation (fresh
        controller memory); :meth:`reset_skill` forces one."""
        cls = SKILLS.get(skill)
        if cls is None:
            if skill in DECISIONS:
                raise RobotInterfaceError(f"`{skill}` is a decision function, not a skill; "
                                          "call decide()")
            raise RobotInterfaceError(f"unknown skill `{skill}`{_suggest(skill, list(SKILLS))}")
        checked = check_args(skill, cls.params, args)
        world = self.world()
        if skill != self._skill or self._ctrl is None:
            if self._ctrl is not None:
                self._ctrl.terminate()
            self._ctrl = cls(self.cfg, self._id)
            self._skill = skill
        me = self._me if world is self._world else None
        cmd, status = self._ctrl.tick(world, checked, self.memory, me)
        self._command = cmd
        self.last_status = status
        return status

    def reset_skill(self) -> None:
        """End the current activation: the next run_skill starts afresh."""
        if self._ctrl is not None:
            self._ctrl.terminate()
        self._ctrl, self._skill = None, None

    def decide(self, decision: str, args: Mapping[str, Value]) -> Value:
        """Evaluate a decision function on this robot's world model."""
        spec = DECISIONS.get(decision)
        if spec is None:
            if decision in SKILLS:
                raise RobotInterfaceError(f"`{decision}` is a skill, not a decision function; "
                                          "call run_skill()")
            raise RobotInterfaceError(
                f"unknown decision function `{decision}`{_suggest(decision, list(DECISIONS))}")
        checked = check_args(decision, spec.params, args)
        world = self.world()
        key = (decision, *[checked[p] for p, _ in spec.params])
        hit = self._decision_cache.get(key)
        if hit is not None and 0.0 <= world.t_s - hit[0] < self.decision_refresh_s:
            return hit[1]
        value = spec.fn(world, self._id, checked, self.cfg)
        if len(self._decision_cache) >= 64:  # arguments that change every call
            self._decision_cache.clear()
        self._decision_cache[key] = (world.t_s, value)
        return value

    def set_command(self, command: Command) -> None:
        """Override the command directly (scripted behaviours may compose skills)."""
        self._command = command


def skill_config_for(env: Any) -> SkillConfig:
    """Skill parameters matching a :class:`~stp.sim.env.SimEnv`'s field, robots and
    ball (duck-typed on ``env.field`` and ``env.config``), so that the controllers'
    predictions (braking, rolling ball, mouth position) fit the physics."""
    from stp.sim.skills import BallModel, MotionConfig, Pitch

    base = SkillConfig()
    spec = env.config.robot
    lim = spec.limits
    ball = env.config.physics.ball
    motion = replace(base.motion, max_speed_mps=float(lim.max_speed_mps),
                     max_accel_mps2=float(lim.max_accel_mps2),
                     max_omega_radps=float(lim.max_turn_rate_radps),
                     robot_radius_m=float(spec.size_m) / 2,
                     mouth_offset_m=float(spec.size_m) / 2 + float(ball.radius_m))
    assert isinstance(motion, MotionConfig)
    handling = replace(base.handling, dribble_speed_mps=min(base.handling.dribble_speed_mps,
                                                            float(lim.holding_speed_mps)))
    kick = replace(base.kick, max_kick_speed_mps=float(lim.max_kick_speed_mps),
                   shoot_speed_mps=min(base.kick.shoot_speed_mps, float(lim.max_kick_speed_mps)))
    return replace(base, pitch=Pitch.from_field(env.field), motion=motion, handling=handling,
                   kick=kick, ball=BallModel(rolling_decel_mps2=float(ball.rolling_decel_mps2),
                                             radius_m=float(ball.radius_m),
                                             sliding_decel_mps2=float(ball.sliding_decel_mps2),
                                             rolling_fraction=float(ball.rolling_fraction)))


SkillPlan = Callable[[SimRobot, WorldState], tuple[str, Mapping[str, Value]]]
"""Chooses, per control tick, the skill and arguments one robot runs."""


class SkillPolicy:
    """A team policy (:class:`stp.sim.policy.TeamPolicy`) running skills through
    SimRobots: ``plan`` maps robot ids to a fixed ``(skill, args)`` or to a callable
    ``(robot, world) -> (skill, args)``. Robots without a plan stand still. The last
    status of each robot is kept in :attr:`status` (tests read it)."""

    def __init__(self, plan: Mapping[int, tuple[str, Mapping[str, Value]] | SkillPlan],
                 cfg: SkillConfig | None = None) -> None:
        self.plan = dict(plan)
        self.cfg = cfg
        self.robots: dict[int, SimRobot] = {}
        self.status: dict[int, SkillStatus] = {}

    def reset(self, env: Any, team: Any, rng: Any) -> None:
        """Make one SimRobot per planned robot of ``team``."""
        cfg = self.cfg if self.cfg is not None else skill_config_for(env)
        self.robots = {rid: SimRobot(rid, cfg) for rid in env.robot_ids(team) if rid in self.plan}
        self.status = {}

    def act(self, env: Any, team: Any) -> dict[int, Command]:
        """Observe, run each robot's skill, return the commands."""
        out: dict[int, Command] = {}
        for rid, robot in self.robots.items():
            robot.observe(env.observe(rid, team))
            p = self.plan[rid]
            skill, args = p(robot, robot.world()) if callable(p) else p
            self.status[rid] = robot.run_skill(skill, args)
            out[rid] = robot.command
        return out
