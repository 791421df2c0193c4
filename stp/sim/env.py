"""``SimEnv``: the simulator in the Gymnasium / PettingZoo shape.

``reset(*, seed=None, options=None)`` starts a run; ``step(commands)`` advances one
fixed physics step (``dt_s``, default 10 ms, split into sub-steps when the ball is
fast). Control runs at a lower rate: every ``control_every`` steps (default 5,
i.e. 20 Hz) the world models are refreshed and the team policies are asked for
commands. Commands passed to :meth:`SimEnv.step` are applied at once and stay in
force until replaced (a robot keeps its last command).

Randomness: one seed per run. ``numpy.random.SeedSequence(seed).spawn`` gives
independent streams for, in this order: placement, sensing noise (one child per
robot), our policy, the opponents' policy, a spare for the network, and ball
detection (one child per robot; appended after the others, so that they did not
shift when it was added). The same seed and
the same calls give the same trajectory bit for bit (:mod:`stp.sim.check`).

Frames: our commands and world models are in the field frame; the opponents' are
in their mirrored frame (see :mod:`stp.sim.sensing`), so both teams' controllers
can assume their own goal is at ``y = -L/2``.
"""

from __future__ import annotations

import math
import secrets
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, NamedTuple

import numpy as np

from stp.errors import ConfigError
from stp.robot import Command
from stp.sim.physics import Physics, PhysicsConfig, RobotSetup, RobotSpec
from stp.sim.policy import TeamPolicy, make_policy
from stp.sim.referee import Event, EventKind, Referee, RefereeConfig, restart_after
from stp.sim.scenarios import Attack, Placement, Scenario, StartState
from stp.sim.sensing import Sensing, SensingConfig, Snapshot, snapshot, world_from_snapshot
from stp.sim.teams import Team
from stp.world import BallState, GameState, WorldState

__all__ = ["SimConfig", "StepResult", "SimEnv"]

Vec2 = tuple[float, float]

_NO_EVENTS: tuple[Event, ...] = ()
_STOP = Command()
_new_tuple = tuple.__new__
_isfinite = math.isfinite


@dataclass(frozen=True, slots=True)
class SimConfig:
    """Everything configurable about a run except the scenario."""

    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    robot: RobotSpec = field(default_factory=RobotSpec)
    sensing: SensingConfig = field(default_factory=SensingConfig)
    referee: RefereeConfig = field(default_factory=RefereeConfig)
    control_every: int = 5
    """Control (world models, policies) runs every this many physics steps."""

    def __post_init__(self) -> None:
        if not isinstance(self.control_every, int) or self.control_every < 1:
            raise ConfigError(f"control_every must be a positive integer, got {self.control_every!r}")
        if not self.physics.dt_s > 0:
            raise ConfigError(f"dt_s must be positive, got {self.physics.dt_s!r}")


class StepResult(NamedTuple):
    """What one step produced (an immutable named tuple). ``state`` (the true
    state, our view) and ``observations`` (each robot's world model, by
    ``(team, id)``) are filled only when requested from :meth:`SimEnv.step`."""

    t_s: float
    step: int
    events: tuple[Event, ...]
    terminated: bool
    """The scenario reached its outcome (the run may still be stepped further)."""
    truncated: bool
    """The scenario's time limit has passed."""
    outcome: str | None
    state: WorldState | None = None
    observations: Mapping[tuple[Team, int], WorldState] | None = None


class SimEnv:
    """One simulated MSL game. ``own_policy`` / ``opp_policy`` override the
    scenario's policy names (``None``: nobody drives that team; the robots keep the
    commands given to :meth:`step`); a :class:`~stp.sim.policy.TeamPolicy` object
    may be passed instead of a name."""

    def __init__(self, scenario: Scenario | None = None, config: SimConfig | None = None, *,
                 own_policy: str | TeamPolicy | None | object = ...,
                 opp_policy: str | TeamPolicy | None | object = ...) -> None:
        self.scenario = scenario if scenario is not None else Attack()
        if config is None:
            ideal = getattr(self.scenario, "sensing_model", "default") == "ideal"
            config = SimConfig(sensing=SensingConfig.ideal()) if ideal else SimConfig()
        self.config = config
        self.field = self.scenario.field
        self.dt_s = self.config.physics.dt_s
        self.control_every = self.config.control_every
        own = self.scenario.own_policy if own_policy is ... else own_policy
        opp = self.scenario.opp_policy if opp_policy is ... else opp_policy
        self._policies: dict[Team, TeamPolicy] = {}
        for team, p in ((Team.OURS, own), (Team.THEIRS, opp)):
            if isinstance(p, str):
                self._policies[team] = make_policy(p)
            elif p is not None:
                self._policies[team] = p  # type: ignore[assignment]
        self.robots: tuple[tuple[Team, int], ...] = (
            tuple((Team.OURS, i) for i in sorted(self.scenario.own_ids))
            + tuple((Team.THEIRS, i) for i in sorted(self.scenario.opp_ids)))
        """Every robot as ``(team, id)``, by world index: ours then theirs, by id."""
        if len(set(self.robots)) != len(self.robots):
            raise ConfigError("robot ids must be unique within a team")
        self.index: dict[tuple[Team, int], int] = {k: i for i, k in enumerate(self.robots)}
        self._ids: dict[Team, tuple[int, ...]] = {Team.OURS: tuple(sorted(self.scenario.own_ids)),
                                                  Team.THEIRS: tuple(sorted(self.scenario.opp_ids))}
        self._mirror = [t is Team.THEIRS for t, _ in self.robots]
        self.physics: Physics | None = None
        self.referee = Referee(self.field, self.robots, self.config.physics.ball.radius_m,
                               self.config.physics.ball.rolling_decel_mps2, self.config.referee,
                               reach=self.config.physics.ball.reach_m)
        self.sensing: Sensing | None = None
        self.seed: int | None = None
        self.placement: Placement | None = None
        self._step = 0
        self._outcome: str | None = None
        self._terminated = False
        self._restart: tuple[int, tuple[float, float], GameState] | None = None
        self._off: frozenset[int] = frozenset()
        """World indices of inactive robots (a start state's)."""
        self._adjust: _Adjust | None = None
        r = self.config.physics.ball.radius_m
        self._ball_box = (self.field.half_width_m + r, self.field.half_length_m + r)
        """Beyond these |x|, |y| the ball is wholly over a line (the referee's check)."""
        limit = self.scenario.time_limit_s
        self._limit_steps = (int(round(limit / self.dt_s)) if limit is not None else 1 << 62)

    # ------------------------------------------------------------------ lifecycle

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None,
              ) -> tuple[WorldState, dict[str, Any]]:
        """Start a run. ``options`` may hold ``"placement"`` (a
        :class:`~stp.sim.scenarios.Placement` used instead of the scenario's draw).
        Returns our true state and an info dict (seed, placement)."""
        opts = dict(options or {})
        unknown = set(opts) - {"placement"}
        if unknown:
            raise ConfigError(f"unknown reset option(s): {', '.join(sorted(unknown))}")
        if seed is None:
            seed = secrets.randbits(63)  # a fresh seed, recorded in self.seed
        self.seed = int(seed)
        root = np.random.SeedSequence(self.seed)
        # the first five are today's streams, in today's order; new effects append
        s_place, s_sense, s_own, s_opp, _s_net, s_detect = root.spawn(6)
        self.rng_placement = np.random.default_rng(s_place)
        placement = opts.get("placement")
        if placement is None:
            placement = self.scenario.place(self.rng_placement)
        elif not isinstance(placement, Placement):
            raise ConfigError("reset option 'placement' must be a Placement")
        self.placement = placement
        by_key = {(r.team, r.id): r for r in placement.robots}
        missing = [k for k in self.robots if k not in by_key]
        if missing:
            raise ConfigError(f"placement has no position for robot(s) {missing}")
        setups = [RobotSetup(t, i, by_key[(t, i)].pos, by_key[(t, i)].heading, self.config.robot)
                  for t, i in self.robots]
        self.physics = ph = Physics(self.field, setups, self.config.physics)
        ph.place_ball(placement.ball_pos, placement.ball_vel)
        holder = -1
        if placement.holder is not None:
            if placement.holder not in self.index:
                raise ConfigError(f"ball holder {placement.holder} is not in the scenario")
            holder = self.index[placement.holder]
            ph.give_ball(holder)
        ph.events.clear()
        self._step = 0
        self._outcome = None
        self._terminated = False
        self._restart = None
        start: StartState | None = getattr(self.scenario, "start", None)
        self.referee.reset(holder, start.game if start is not None else GameState.RUNNING)
        self._off = frozenset()
        self._adjust = None
        if start is not None:
            self._start_state(start, placement)
        sense_rngs = [np.random.default_rng(s) for s in s_sense.spawn(len(self.robots))]
        detect_rngs = [np.random.default_rng(s) for s in s_detect.spawn(len(self.robots))]
        self.sensing = Sensing(self.config.sensing, self.robots, self.dt_s, sense_rngs, detect_rngs,
                               body_radius_m=self.config.robot.size_m / 2)
        self.sensing.reset(0, self._snapshot())
        self._snap_phase = (-self.sensing.latency_steps) % self.control_every
        self.policy_rngs = {Team.OURS: np.random.default_rng(s_own),
                            Team.THEIRS: np.random.default_rng(s_opp)}
        for team, pol in self._policies.items():
            pol.reset(self, team, self.policy_rngs[team])
        return self.true_state(), {"seed": self.seed, "placement": placement}

    def _start_state(self, start: StartState, placement: Placement) -> None:
        """Apply a scenario's :class:`~stp.sim.scenarios.StartState` after reset."""
        ref = self.referee
        if start.possession is not None:
            team = {"ours": Team.OURS, "theirs": Team.THEIRS, "none": None}[start.possession]
            ref.possession.reset(team)
        if start.game not in (GameState.RUNNING, GameState.STOPPED):
            ref.start_set_piece(0.0, placement.ball_pos)
        self._off = frozenset(self._key(t, i) for t, i in start.inactive)
        if self._off or start.beliefs:
            self._adjust = _Adjust(self, start, placement)

    def step(self, commands: Mapping[int, Command] | None = None,
             opponent_commands: Mapping[int, Command] | None = None, *,
             with_state: bool = False, observe: bool = False) -> StepResult:
        """Advance one physics step. ``commands`` (ours) and ``opponent_commands``
        (theirs, in their frame) are by robot id and override the policies'."""
        ph, sensing = self.physics, self.sensing
        if ph is None or sensing is None:
            raise RuntimeError("call reset() before step()")
        n = self._step
        log = self.referee.log
        n_log = len(log)
        if self._restart is not None and n >= self._restart[0]:
            _, pos, game = self._restart
            self._restart = None
            ph.place_ball(pos)
            ph.last_touch = -1
            self.referee.on_restart(n * self.dt_s, pos, game)
        phase = n % self.control_every
        if phase == self._snap_phase:
            sensing.push(n, self._snapshot())
        if phase == 0:
            self._control_tick(n, commands, opponent_commands)
        if commands:
            for rid, c in commands.items():
                self._apply(self._key(Team.OURS, rid), c)
        if opponent_commands:
            for rid, c in opponent_commands.items():
                self._apply(self._key(Team.THEIRS, rid), c)
        if ph.events:
            self._drain(n * self.dt_s)
        ph.step()
        self._step = n = n + 1
        t = n * self.dt_s
        if ph.events:
            self._drain(t)
        x, y = ph.ball_xy()
        bx, by = self._ball_box
        if not (-bx <= x <= bx and -by <= y <= by and self.referee.ball_in_play):
            self.referee.check_ball(t, x, y, ph.last_touch)
        if n == self._limit_steps and self._outcome is None:
            # the time limit, undecided: the scenario's outcome at the limit (if any)
            self._outcome = self.scenario.outcome_at_limit(log, t)
            self._terminated = self._outcome is not None
        if len(log) == n_log:
            if not with_state and not observe:
                # StepResult(...) without its Python-level __new__ (the same tuple)
                return _new_tuple(StepResult, (t, n, _NO_EVENTS, self._terminated,
                                               n >= self._limit_steps, self._outcome, None, None))
            events = _NO_EVENTS
        else:
            events = tuple(log[n_log:])
            for e in events:
                if e.kind is EventKind.GOAL or e.kind is EventKind.OUT:
                    r = self.scenario.restart(e)
                    if r is not None:
                        self._restart = (n + max(1, int(round(r[0] / self.dt_s))), r[1],
                                         restart_after(self.field, e)[0])
            if self._outcome is None:
                self._outcome = self.scenario.outcome(log)
                if self._outcome is not None:
                    self._terminated = True
        return StepResult(t, n, events, self._terminated, n >= self._limit_steps, self._outcome,
                          self.true_state() if with_state else None,
                          self.observations() if observe else None)

    # ------------------------------------------------------------------ internals

    def _key(self, team: Team, rid: int) -> int:
        i = self.index.get((team, rid))
        if i is None:
            raise ConfigError(f"no robot {rid} in team {team.value}")
        return i

    def _apply(self, i: int, c: Command) -> None:
        ph = self.physics
        assert ph is not None
        if self._off and i in self._off:
            c = _STOP  # an inactive robot takes no part: it stands still
        vx, vy = c.vel
        omega, kick = c.omega, c.kick_speed_mps
        if not _isfinite(vx + vy + omega + kick):
            team, rid = self.robots[i]
            raise ConfigError(f"command for {team.value} robot {rid} is not finite: {c}")
        if self._mirror[i]:
            vx, vy = -vx, -vy
        ph.set_command(i, vx, vy, omega, kick, c.dribble)

    def _control_tick(self, n: int, own: Mapping[int, Command] | None = None,
                      opp: Mapping[int, Command] | None = None) -> None:
        ph, sensing = self.physics, self.sensing
        assert ph is not None and sensing is not None
        t = n * self.dt_s
        ph.control_tick()
        if ph.events:
            self._drain(t)
        if self.referee.possession.in_flight:
            vx, vy = ph.ball.velocity
            self.referee.on_tick(t, math.hypot(vx, vy))
        if self.referee.in_set_piece:
            self.referee.set_piece_tick(t, ph.ball_xy(), ph.last_touch >= 0)
        sensing.tick(n)
        index, apply = self.index, self._apply
        for team, pol in self._policies.items():
            given = own if team is Team.OURS else opp
            for rid, c in pol.act(self, team).items():
                i = index.get((team, rid))
                if i is None:
                    raise ConfigError(f"no robot {rid} in team {team.value}")
                if given and rid in given:
                    continue  # the step's explicit command replaces the policy's
                apply(i, c)
        if ph.events:
            self._drain(t)

    def _drain(self, t: float) -> None:
        ph = self.physics
        assert ph is not None
        evs = list(ph.events)
        ph.events.clear()
        ball, robots = ph.read_all()
        for ev in evs:
            self.referee.on_physics(t, ev, ball, robots)

    def _snapshot(self) -> Snapshot:
        ph = self.physics
        assert ph is not None
        ball, robots = ph.read_all()
        ref = self.referee
        return snapshot(self._step * self.dt_s, ball, robots, ph.holder, ref.possession.team,
                        ref.game)

    # ------------------------------------------------------------------ views

    @property
    def t_s(self) -> float:
        """Simulated time since reset."""
        return self._step * self.dt_s

    @property
    def step_count(self) -> int:
        """Physics steps since reset."""
        return self._step

    @property
    def events(self) -> list[Event]:
        """The run's event log so far."""
        return self.referee.log

    @property
    def outcome(self) -> str | None:
        """The scenario's outcome, once reached."""
        return self._outcome

    def robot_ids(self, team: Team) -> tuple[int, ...]:
        """The ids of ``team``'s robots."""
        return self._ids[team]

    def true_state(self) -> WorldState:
        """The true state, our view (field frame); robots a start state makes
        inactive are marked so."""
        w = world_from_snapshot(self._snapshot(), Team.OURS, self.robots)
        if self._off:
            off = {self.robots[i] for i in self._off}
            w = replace(w, own=tuple(replace(x, active=False) if (Team.OURS, x.id) in off else x
                                     for x in w.own),
                        opponents=tuple(replace(x, active=False) if (Team.THEIRS, x.id) in off
                                        else x for x in w.opponents))
        return w

    def opponents_view(self) -> WorldState:
        """The true state, the opponents' view (their mirrored frame)."""
        return world_from_snapshot(self._snapshot(), Team.THEIRS, self.robots)

    def observe(self, robot_id: int, team: Team = Team.OURS) -> WorldState:
        """That robot's world model (noisy, delayed; in its team's frame), as of the
        last control tick."""
        sensing = self.sensing
        if sensing is None:
            raise RuntimeError("call reset() before observe()")
        i = self.index.get((team, robot_id))
        if i is None:
            raise ConfigError(f"no robot {robot_id} in team {team.value}")
        v = sensing._views[i]
        if v is None:
            v = sensing.view(i)
        return v if self._adjust is None else self._adjust.view(i, v, sensing._ticked)

    def observations(self) -> dict[tuple[Team, int], WorldState]:
        """Every robot's world model, by ``(team, id)``."""
        return {k: self.observe(k[1], k[0]) for k in self.robots}

    def holder(self) -> tuple[Team, int] | None:
        """The robot holding the ball, if any."""
        if self.physics is None or self.physics.holder < 0:
            return None
        return self.robots[self.physics.holder]

    def carry_distance_m(self) -> float:
        """How far the current holder has carried the ball (the rules allow 3 m)."""
        return 0.0 if self.physics is None else self.physics.carry_distance_m()


class _Adjust:
    """World models changed by a start state: inactive robots marked so in every
    view, and our believing robots' ball and opponent estimates offset by their
    belief minus the truth at the start (computed once, kept for the run)."""

    def __init__(self, env: SimEnv, start: StartState, placement: Placement) -> None:
        self.inactive = {(t, i) for t, i in start.inactive}
        self.robots = env.robots
        truth = {(r.team, r.id): r.pos for r in placement.robots}
        self.offsets: dict[int, tuple[Vec2 | None, Vec2 | None, dict[int, Vec2]]] = {}
        self.unseen: dict[int, tuple[Vec2, Vec2, float]] = {}
        """Robots that do not see the ball: their estimate at the start, and its age then."""
        for rid, b in start.beliefs.items():
            i = env._key(Team.OURS, rid)
            dp = None if b.ball_pos is None else (b.ball_pos[0] - placement.ball_pos[0],
                                                  b.ball_pos[1] - placement.ball_pos[1])
            dv = None if b.ball_vel is None else (b.ball_vel[0] - placement.ball_vel[0],
                                                  b.ball_vel[1] - placement.ball_vel[1])
            opp: dict[int, Vec2] = {}
            for oid, q in b.opponents.items():
                p0 = truth[(Team.THEIRS, oid)]
                opp[oid] = (q[0] - p0[0], q[1] - p0[1])
            self.offsets[i] = (dp, dv, opp)
            if b.ball_age_s is not None:
                bp = b.ball_pos if b.ball_pos is not None else placement.ball_pos
                bv = b.ball_vel if b.ball_vel is not None else placement.ball_vel
                self.unseen[i] = (bp, bv, b.ball_age_s)
        self._cache: dict[int, tuple[int, WorldState, WorldState]] = {}

    def view(self, i: int, v: WorldState, tick: int) -> WorldState:
        """The adjusted world model of the robot with world index ``i``."""
        hit = self._cache.get(i)
        if hit is not None and hit[0] == tick and hit[1] is v:
            return hit[2]
        team = self.robots[i][0]
        other = Team.THEIRS if team is Team.OURS else Team.OURS
        own, opp = v.own, v.opponents
        if self.inactive:
            own = tuple(replace(x, active=False) if (team, x.id) in self.inactive else x
                        for x in own)
            opp = tuple(replace(x, active=False) if (other, x.id) in self.inactive else x
                        for x in opp)
        ball = v.ball
        off = self.offsets.get(i)
        if off is not None:
            dp, dv, dopp = off
            if dp is not None:
                ball = replace(ball, pos=(ball.pos[0] + dp[0], ball.pos[1] + dp[1]))
            if dv is not None:
                ball = replace(ball, vel=(ball.vel[0] + dv[0], ball.vel[1] + dv[1]))
            if dopp:
                opp = tuple(replace(x, pos=(x.pos[0] + dopp[x.id][0], x.pos[1] + dopp[x.id][1]))
                            if x.id in dopp else x for x in opp)
        gone = self.unseen.get(i)
        if gone is not None:
            ball = BallState(gone[0], gone[1], gone[2] + v.t_s)
        out = replace(v, ball=ball, own=own, opponents=opp)
        self._cache[i] = (tick, v, out)
        return out
