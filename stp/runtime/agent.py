"""The agent: Algorithm 1 of the paper, one per robot.

Each control tick (:meth:`Agent.tick`) the agent

1. reads its robot's world model through the :class:`~stp.robot.Robot` interface
   and updates its hold timers (reset after a sensing gap: a world model older
   than ``stale_after_s`` is stale, and a stale robot abstains);
2. evaluates the playbook's conditions with the fast evaluator
   (:func:`stp.semantics.compile_expr`, compiled once): which plays apply, whether
   the running play's invariant holds, its DONE conditions and timeout;
3. hands the frames that arrived and that view to its
   :class:`~stp.runtime.node.AgreementNode`, which tallies a cycle when the
   decision clock leaves it and votes for the next (keep, select, abstain);
4. at each new decision of a non-default play, assigns roles (Hungarian on the
   distance or time to each filled role's target, agreed by lowest id or averaged
   cost, with hysteresis; ``FIXEDROLES`` plays fix their order at the start);
5. tracks the play's status in ``docs/semantics.md``'s tick order (invariant, DONE,
   timeout) and records each play's outcome;
6. broadcasts its beacon (vote, play, assignment proposal, cost matrix) and returns
   an :class:`Annotation` of what it decided and why.

The agent knows nothing of the simulator: it sees a world model, a clock and a
transport. Executing the role's tactics is :mod:`stp.runtime.tactics`' job.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from stp.errors import ConfigError
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.program import Program
from stp.lang.ir.resolve import Resolved
from stp.lang.typecheck._types import BOOL
from stp.robot import Robot, motion_limits_of
from stp.runtime._fast import checked
from stp.runtime.adaptation import AdaptationRule, PlayWeights
from stp.runtime.agreement import QuorumMode, Tally
from stp.runtime.assignment import (
    AgreementMode,
    Assignment,
    CostKind,
    Method,
    RoleSpec,
    agree,
    assign,
    cost_matrix,
)
from stp.runtime.clock import DecisionClock
from stp.runtime.events import TeamEvents
from stp.runtime.messages import Beacon, RoleProgress, playbook_hash
from stp.runtime.node import AgreementNode, NodeConfig
from stp.runtime.selection import PlayOption, SelectionSpec, VoteReason, make_view
from stp.runtime.tactics import RoleRunner, RoleState
from stp.runtime.transport import Transport
from stp.semantics import (
    STALE_AFTER_S,
    Context,
    EvalError,
    HoldTimers,
    filled_roles,
    held_predicates,
    make_context,
    outside_robots,
    play_robots,
)
from stp.semantics.fast import Compiled
from stp.semantics.fast import compile_expr_cached as _compiled
from stp.semantics.opponents import bind_opponent_roles
from stp.semantics.plays import tick_outcome, timed_out
from stp.semantics.selection import NO_DEFAULT_FALLBACK
from stp.world import GameState, WorldState

__all__ = ["AgentConfig", "PlayRecord", "Annotation", "Agent", "DEFAULT_SWITCH_COST",
           "decision_params"]

DEFAULT_SWITCH_COST = 300
"""Hysteresis, in the cost's unit (mm or ms): 0.3 m is fifteen times the simulator's
2 cm localisation noise, and the benchmark shows 100 mm already removes switches at
that noise (estimate; ``bench/bench_runtime.py``)."""


@dataclass(frozen=True, slots=True)
class AgentConfig:
    """What every agent of a team shares."""

    key: bytes
    team: int = 0
    team_seed: int = 0
    quorum: QuorumMode = QuorumMode.ROSTER
    clock: DecisionClock = field(default_factory=DecisionClock)
    cost: CostKind = CostKind.DISTANCE
    method: Method = Method.HUNGARIAN
    agreement: AgreementMode = AgreementMode.LOWEST_ID
    switch_cost: int = DEFAULT_SWITCH_COST
    stale_after_s: float = STALE_AFTER_S
    adaptation: AdaptationRule | None = None
    """Play-weight adaptation from outcomes (:mod:`stp.runtime.adaptation`); ``None``:
    the playbook's weights stay as written."""

    def __post_init__(self) -> None:
        if not isinstance(self.key, bytes) or len(self.key) < 8:
            raise ConfigError("the team key must be at least 8 bytes")
        if not (math.isfinite(self.stale_after_s) and self.stale_after_s > 0):
            raise ConfigError(f"stale_after_s must be positive, got {self.stale_after_s!r}")


@dataclass(frozen=True, slots=True)
class PlayRecord:
    """One play as this robot ran it: from ``start_s`` to ``end_s``, and how it ended."""

    play: str
    start_s: float
    end_s: float
    outcome: str
    """``succeeded``, ``failed``, ``completed`` or ``aborted``."""


@dataclass(frozen=True, slots=True)
class Annotation:
    """What one robot decided in one control tick, and why (for recordings)."""

    t_s: float
    cycle: int
    vote: str | None
    reason: str
    play: str | None
    """The play executed (the default play by its name; ``None``: no play runs, the
    fallback ``stop``)."""
    role: int | None
    """The role index this robot holds."""
    assignment: tuple[int, ...]
    tactic: str | None
    """The tactic this robot runs (its role's, or the vocabulary's for a robot kept
    outside plays), and its state."""
    state: str | None
    tally: Tally | None
    predicates: tuple[tuple[str, bool], ...]
    """The running play's precondition and invariant values, and each play's applicability."""
    stale: bool


class _AnnotationTwin:
    __slots__ = ("t_s", "cycle", "vote", "reason", "play", "role", "assignment", "tactic",
                 "state", "tally", "predicates", "stale")

    def __init__(self, t_s: float, cycle: int, vote: str | None, reason: str, play: str | None,
                 role: int | None, assignment: tuple[int, ...], tactic: str | None,
                 state: str | None, tally: Tally | None,
                 predicates: tuple[tuple[str, bool], ...], stale: bool) -> None:
        self.t_s = t_s
        self.cycle = cycle
        self.vote = vote
        self.reason = reason
        self.play = play
        self.role = role
        self.assignment = assignment
        self.tactic = tactic
        self.state = state
        self.tally = tally
        self.predicates = predicates
        self.stale = stale
        self.__class__ = Annotation  # type: ignore[assignment]


_annotation = checked(Annotation, _AnnotationTwin, (
    0.05, 1, "A", "keep", "A", 0, (3, 1), "t", "s", Tally(0, "A", (("A", 2),), 2, 2, ()),
    (("applicable:A", True),), False))
"""``Annotation`` with every field positional, built fast (:mod:`stp.runtime._fast`)."""


@dataclass(slots=True)
class _PlayState:
    name: str
    start_s: float
    ended: str | None = None
    ended_cycle: int | None = None
    assignment: Assignment | None = None
    default: bool = False
    opponents: dict[str, int | None] | None = None
    """cmd02 opponent roles, bound when the play starts here (``stp.semantics.opponents``)."""


class Agent:
    """One robot's agent for the playbook ``playbook`` of ``res``."""

    _own_costs: tuple[tuple[int, ...], tuple[tuple[int, ...], ...]] | None = None
    _progress_sent: RoleProgress | None = None
    """The role progress of the last beacon (reused while it is the same)."""
    _tick_ctx: tuple[Context, tuple[tuple[int, int], ...] | None] | None = None
    """This tick's condition context and the assignment's roles it was built on."""
    _role_memo: tuple[Assignment, int | None] | None = None
    """The last assignment :meth:`_my_role` read, and this robot's role in it."""
    _sent_assignment: tuple[Assignment, int, tuple[int, ...]] | None = None
    """The last beacon's assignment field and the (frozen) assignment and role count
    it was written from: the same tuple while the roles (robot ids, ints) and the
    count stay (the beacon encoder then reuses its text,
    :func:`stp.runtime.messages._parts`)."""

    def __init__(self, res: Resolved, playbook: r.Playbook, robot: Robot, transport: Transport,
                 config: AgentConfig, *, roster: tuple[int, ...] | None = None,
                 epoch: int = 1, decision_params: Mapping[str, tuple[str, ...]] | None = None,
                 weights: PlayWeights | None = None) -> None:
        self.res = res
        self.pb = playbook
        self.robot = robot
        self.transport = transport
        self.config = config
        self.robot_id = robot.robot_id
        self.decision_params = dict(decision_params or {})
        self.roster = roster if roster is not None else tuple(range(res.team.own))
        if self.robot_id not in self.roster:
            raise ConfigError(f"robot {self.robot_id} is not in the roster {list(self.roster)}")
        missing = [n for n, _ in playbook.plays if n not in res.plays]
        if missing:
            raise ConfigError(f"playbook `{playbook.name}` names unknown plays {missing}")
        self.weights = weights if weights is not None else PlayWeights.of(playbook.plays)
        """The play weights selection uses: the playbook's, or ``weights`` (carried over
        from earlier games), adapted when the config's ``adaptation`` is on."""
        if [n for n, _ in self.weights.plays] != [n for n, _ in playbook.plays]:
            raise ConfigError(f"the weights name {[n for n, _ in self.weights.plays]}, the "
                              f"playbook `{playbook.name}` {[n for n, _ in playbook.plays]}")
        self.spec = self._spec()
        self.node = AgreementNode(
            NodeConfig(self.roster, self.spec, config.key, _hash_playbook(res, playbook),
                       config.team, config.quorum, config.team_seed), self.robot_id, epoch)
        self.plays = {n: res.plays[n] for n, _ in playbook.plays}
        if playbook.default_play and playbook.default_play in res.plays:
            self.plays.setdefault(playbook.default_play, res.plays[playbook.default_play])
        self._pre = {n: _compiled(p.precondition) for n, p in self.plays.items()}
        self._pre_list = tuple((n, p.min_robots, p.max_robots, self._pre[n])
                               for n, p in self.plays.items() if n != playbook.default_play)
        """The plays that can be applicable, in playbook order, with their robot range
        and compiled precondition (evaluated in this order every tick)."""
        self._inv = {n: _compiled(p.invariant) for n, p in self.plays.items()}
        self._done = {n: tuple((o.value, _compiled(e)) for o, e in p.done)
                      for n, p in self.plays.items()}
        self._targets: dict[tuple[str, int], Compiled | None] = {
            (n, role.index): (_compiled(role.target) if role.target is not None else None)
            for n, p in self.plays.items() for role in p.roles}
        exprs: list[Any] = []
        for p in self.plays.values():
            exprs += [p.precondition, p.invariant] + [e for _, e in p.done]
        self._held = [(p, _compiled(p.body)) for p in _held_predicates(res, playbook, exprs)
                      if p.body is not None]
        self.holds = HoldTimers()
        self.events = TeamEvents(self.robot_id, epoch)
        self._progress: dict[int, tuple[int, RoleState]] = {}
        """The running play's roles as teammates last reported them: role -> (cycle,
        state)."""
        self._noted: dict[int, tuple[RoleProgress, RoleState]] = {}
        """Role -> the report :meth:`_note_progress` last took a state from, and that
        state."""
        self.runner: RoleRunner | None = None
        self._outside_play: r.Play | None = None
        for o in res.team.outside:
            if o.robot == self.robot_id:
                true = r.Const(True, BOOL)
                self._outside_play = r.Play(
                    f"<outside {o.tactic.tactic}>", true, true, 1, 1,
                    (r.Role(0, o.tactic.tactic, None, (o.tactic,), None, None, self.robot_id),),
                    None, Fraction(1), (), (), ())
        self.current: _PlayState | None = None
        self._ended_play: tuple[str, int | None] | None = None
        """The last non-default play that ended here, and the cycle it ended in."""
        self._carry: dict[int, Any] = {}
        """Robot -> the kind of role it held in the previous play (hysteresis across
        a play change, :meth:`_assign`)."""
        self._mats: dict[int, dict[int, tuple[str | None, tuple[int, ...], Any]]] = {}
        self.history: list[PlayRecord] = []
        self.last_world_t: float | None = None
        self._pred_labels = tuple(sorted((f"applicable:{p}", p) for p in self.plays
                                         if p != playbook.default_play))
        """The annotation's applicability entries, sorted by label (fixed per playbook)."""
        self._preds_seen: dict[tuple[frozenset[str], bool | None], tuple[tuple[str, bool], ...]] = {}

    # ------------------------------------------------------------------ helpers
    def _ctx(self, world: WorldState, now: float) -> Context:
        roles = {}
        if self.current is not None and self.current.assignment is not None:
            roles = dict(self.current.assignment.roles)
        return make_context(world, self.holds, self.robot_id, roles, now, self._decide)

    def _play_ctx(self, world: WorldState, now: float, roles: tuple[tuple[int, int], ...],
                  ) -> Context:
        """The context of the running play's filled ``roles``: this tick's condition
        context (:meth:`tick`) when it was built on the same assignment (an equal
        context: nothing between them changes the timers or the world model)."""
        made = self._tick_ctx
        if made is not None and made[1] is roles and made[0].world is world \
                and made[0].now_s == now:
            return made[0]
        return make_context(world, self.holds, self.robot_id, dict(roles), now, self._decide)

    def _decide(self, name: str, args: tuple[Any, ...]) -> Any:
        names = self.decision_params.get(name)
        if names is None or len(names) < len(args):
            raise EvalError(f"decision `{name}`: its parameter names are not known to the agent")
        return self.robot.decide(name, dict(zip(names, args, strict=False)))

    def _safe(self, f: Compiled, ctx: Context) -> bool:
        try:
            return bool(f(ctx))
        except (EvalError, ZeroDivisionError, TypeError, ValueError):
            return False  # a condition that cannot be evaluated does not hold

    def _end(self, outcome: str, now: float) -> None:
        cur = self.current
        if cur is not None and cur.ended is None:
            cur.ended = outcome
            cur.ended_cycle = self.node.cycle
            self.history.append(PlayRecord(cur.name, cur.start_s, now, outcome))
            rule = self.config.adaptation
            if rule is not None and not cur.default:
                self.weights = rule.update(self.weights, cur.name, outcome)
                self.spec = self._spec()
                self.node.config = replace(self.node.config, spec=self.spec)

    def _spec(self) -> SelectionSpec:
        """The selection spec with the current weights."""
        return SelectionSpec(tuple(PlayOption(n, w) for n, w in self.weights.plays),
                             self.pb.selection, self.pb.default_play)

    def prime_holds(self, now_s: float, run_out: Callable[[str], bool] | None = None) -> None:
        """Start as if the world model had looked as it does now for long enough: the
        timer of every held predicate whose body holds now (and, with ``run_out``,
        whose name it accepts) has already run out. For set-ups that begin in a
        settled state (``stp sim --setup``, ``hold_timers``); call before the first tick."""
        world = self.robot.world()
        base = Context(world, holds=self.holds, now_s=now_s, me=self.robot_id)
        for p, body in self._held:
            if (run_out is None or run_out(p.name)) and self._safe(body, base):
                self.holds.update(now_s - float(p.hold_s or 0) - 1.0, {p: True})

    def prime_play(self, name: str, now_s: float) -> None:
        """Start as a robot of a team that has been running play ``name`` (set-ups
        that say so, ``stp sim --setup``, ``running``): the robot executes it from
        the first tick and votes to keep it in its first cycle
        (:meth:`AgreementNode.prime`); roles are assigned at the first tally, as for
        a newly adopted play. Its invariant, DONE conditions and timeout are checked
        from the first tick, on the robot's own world model. Call before the first tick."""
        if name not in self.plays or name == self.pb.default_play:
            raise ConfigError(f"the set-up's running play `{name}` is not a play of playbook "
                              f"`{self.pb.name}` ({', '.join(n for n, _ in self.pb.plays)})")
        play = self.plays[name]
        opp = bind_opponent_roles(play, lambda f: self._decide(f, ())) \
            if play.opponent_roles else None
        self.current = _PlayState(name, now_s, opponents=opp)
        self.node.prime(name)

    # ------------------------------------------------------------------ the tick
    def tick(self, now_s: float | None = None) -> Annotation:
        """One control tick at clock reading ``now_s`` (default: the world model's time)."""
        world = self.robot.world()
        now = world.t_s if now_s is None else now_s
        stale = now - world.t_s > self.config.stale_after_s
        if stale:
            self.holds.reset()
        else:
            base = make_context(world, self.holds, self.robot_id, {}, now, None)
            safe = self._safe
            self.holds.update_items(now, [(p, safe(body, base)) for p, body in self._held])
        ctx = self._ctx(world, now)
        cur = self.current
        self._tick_ctx = (ctx, cur.assignment.roles if cur is not None and
                          cur.assignment is not None else None)
        robots = play_robots(self.res, world)
        n = len(robots)
        names = []
        for name, lo, hi, pre in self._pre_list:
            if lo <= n <= hi:
                try:
                    if pre(ctx):
                        names.append(name)
                except (EvalError, ZeroDivisionError, TypeError, ValueError):
                    pass  # a condition that cannot be evaluated does not hold (_safe)
        applic = frozenset(names)
        cur = self.current
        invariant: frozenset[str] = frozenset()
        if cur is not None and cur.ended is None and not cur.default:
            self._status(cur, ctx, world, now)
            if cur.ended is None:
                invariant = frozenset({cur.name})
        ended = (frozenset({cur.name}) if cur is not None and cur.ended is not None
                 and not cur.default else frozenset())
        if ended:
            self._leave_ended(world, now, robots)
        view = make_view(applic, invariant, ended, stale)
        beacons = self.node.receive(self.transport.receive())
        for b in beacons:
            if b.cost_robots:
                self._mats.setdefault(b.cycle, {})[b.sender] = (self._peer_play(b), b.cost_robots,
                                                                b.costs)
        cycle = self.config.clock.cycle(now)
        t = self.node.advance(cycle, view)
        if t is not None:
            self._adopt(t.adopted, now, t.cycle)
            if self._reassigns(applic, robots):
                self._assign(world, robots)
            else:
                self._own_costs = None
        cur = self.current
        if cur is not None and beacons:
            running, default = cur.name, self.pb.default_play
            for b in beacons:
                if (b.play if b.play is not None else default) == running:  # _peer_play
                    self.events.merge(b)
                    self._note_progress(b)
        tactic, state = self._execute(world, now, robots)
        extra: dict[str, Any] = {}
        cur = self.current
        if cur is not None and cur.assignment is not None:
            n_roles = len(self.plays[cur.name].roles)
            sent = self._sent_assignment
            if sent is None or sent[1] != n_roles or (sent[0] is not cur.assignment
                                                      and sent[0].roles != cur.assignment.roles):
                sent = self._sent_assignment = (cur.assignment, n_roles,
                                                cur.assignment.as_list(n_roles))
            extra["assignment"] = sent[2]
            if self._own_costs is not None:
                extra["cost_robots"], extra["costs"] = self._own_costs
        rn = self.runner
        if rn is not None and rn.play is not self._outside_play:
            pg = self._progress_sent
            st = rn.state or "start"
            ms = round(rn.entered_s * 1000)
            if (pg is None or pg.role != rn.role or pg.tactic != rn.tactic or pg.state != st
                    or pg.entered_ms != ms):
                pg = self._progress_sent = RoleProgress(rn.role, rn.tactic, st, ms)
            extra["progress"] = pg
        extra.update(self.events.beacon_fields(cycle))
        self.transport.send(self.node.frame(**extra))
        role = self._my_role(cur.assignment) if cur and cur.assignment else None
        return _annotation(now, cycle, self.node.vote, self.node.reason._value_,
                           cur.name if cur is not None and cur.ended is None else None,
                           role, extra.get("assignment", ()), tactic, state, t,
                           self._predicates(applic, None if cur is None else bool(invariant)),
                           stale)

    def _predicates(self, applic: frozenset[str], invariant: bool | None,
                    ) -> tuple[tuple[str, bool], ...]:
        """The annotation's predicates: each play's applicability, sorted by label,
        then the running play's invariant (none without a running play). Kept per
        (applicable plays, invariant): a tick rarely changes them."""
        key = (applic, invariant)
        hit = self._preds_seen.get(key)
        if hit is None:
            hit = tuple((label, p in applic) for label, p in self._pred_labels)
            if invariant is not None:
                hit += (("invariant", invariant),)
            if len(self._preds_seen) >= 256:
                self._preds_seen.clear()
            self._preds_seen[key] = hit
        return hit

    def _status(self, cur: _PlayState, ctx: Context, world: WorldState, now: float) -> None:
        """``docs/semantics.md``'s tick order (invariant, DONE, timeout), decided by
        the semantics' shared :func:`~stp.semantics.plays.tick_outcome`; "every
        role done" is checked after the tactics ran (:meth:`_execute`)."""
        play = self.plays[cur.name]
        inv = self._safe(self._inv[cur.name], ctx)
        done = None
        if inv:
            done = next((ir.Outcome(o) for o, cond in self._done[cur.name]
                         if self._safe(cond, ctx)), None)
        late = timed_out(play, now - cur.start_s, world.game is GameState.RUNNING)
        out = tick_outcome(inv, done, late, False)
        if out is not None:
            self._end(out.value, now)

    def _leave_ended(self, world: WorldState, now: float, robots: tuple[int, ...]) -> None:
        """The running play ended here (invariant, DONE, timeout, every role done):
        leave it at once and run the default play until a tally adopts a play
        (paper, Algorithm 1, lines 9-17: a play not in progress and no play
        selected means the default play; ``docs/semantics.md``, "Selection and
        keeping"). Without a default play the robot runs the fallback."""
        cur = self.current
        if cur is None or cur.ended is None or cur.default:
            return
        self._ended_play = (cur.name, cur.ended_cycle)
        default = self.pb.default_play
        if default is None or default not in self.plays:
            return  # the fallback `stop` (_execute)
        self._carry = self._kinds(cur)
        self.current = _PlayState(default, now, default=True)
        self.events.clear()
        self._assign(world, robots)

    def _kinds(self, state: _PlayState | None) -> dict[int, Any]:
        """Robot -> the kind (role type, else tactic sequence) of the role it holds."""
        if state is None or state.assignment is None:
            return {}
        roles = self.plays[state.name].roles
        return {rob: _kind(roles[i]) for i, rob in state.assignment.roles if i < len(roles)}

    def _adopt(self, adopted: str | None, now: float, tallied: int) -> None:
        cur = self.current
        ep = self._ended_play
        if (ep is not None and adopted == ep[0] and ep[1] is not None and tallied <= ep[1]
                and (cur is None or cur.ended is not None or cur.default)):
            return  # votes cast before the play ended here: it is not restarted
        run = adopted if adopted is not None else self.pb.default_play
        if cur is not None and (run != cur.name or cur.ended is not None):
            if not cur.default:
                self._end("aborted", now)  # the team left it (or it ended: recorded then)
            self._carry = self._kinds(cur)
            self.current = None
            self.events.clear()
            self._progress.clear()
        if run is not None and run in self.plays and self.current is None:
            play = self.plays[run]
            opp = bind_opponent_roles(play, lambda f: self._decide(f, ())) \
                if play.opponent_roles else None
            self.current = _PlayState(run, now, default=adopted is None, opponents=opp)

    def _reassigns(self, applic: frozenset[str], robots: tuple[int, ...]) -> bool:
        """Whether this decision cycle assigns roles: always for a new play, the
        default play, or a change of the play robots; for a running play only while
        its precondition holds (paper, Algorithm 1, lines 2-5: roles are assigned
        when the play is selected on its preconditions). A play kept by its
        invariant alone keeps its assignment (``docs/semantics.md``, "Selection and
        keeping")."""
        cur = self.current
        if cur is None or cur.default or cur.assignment is None or cur.name in applic:
            return True
        held = [rob for _, rob in cur.assignment.roles]
        n = min(len(robots), len(self.plays[cur.name].roles))
        return len(held) != n or not set(held) <= set(robots)

    def _assign(self, world: WorldState, robots: tuple[int, ...]) -> None:
        """Assign roles for the adopted play (every decision cycle, hysteresis
        against the previous assignment; ``FIXEDROLES`` plays only at the start)."""
        cur = self.current
        self._own_costs = None
        if cur is None:
            return
        play = self.plays[cur.name]
        if play.fixed_roles and cur.assignment is not None:
            return
        lowest_id = self.config.agreement is AgreementMode.LOWEST_ID
        won = self._lowest_proposal(cur.name, play, robots) if lowest_id else None
        if won is not None and _pure_targets(play):
            cur.assignment = won  # what agree() picks; the targets have no effects to keep
            return
        roles = list(filled_roles(play, len(robots)))
        ctx = self._ctx(world, world.t_s)
        specs = []
        for role in roles:
            f = self._targets.get((cur.name, role.index))
            target = None
            if f is not None:
                try:
                    v = f(ctx)
                    target = (float(v[0]), float(v[1]))
                except (EvalError, TypeError, ValueError, IndexError):
                    target = None
            specs.append(RoleSpec(role.index, target, role.pinned_robot))
        pos = {x.id: x.pos for x in world.own if x.id in robots}
        lim = ({self.robot_id: motion_limits_of(self.robot)} if self.config.cost is CostKind.TIME
               else None)  # distances need no limits (and the protocol check is slow)
        rs = list(robots)
        method = Method.FIXED if play.fixed_roles else self.config.method
        kw: dict[str, Any] = dict(method=method, previous=cur.assignment,
                                  switch_cost=self.config.switch_cost, fixed_roles=play.fixed_roles)
        if cur.assignment is None and self._carry:
            # a new play: hysteresis carries over to the roles of the kind each
            # robot held in the previous play (docs/runtime.md, "Role assignment");
            # it shapes this robot's own proposal only, so a lower-id teammate's
            # winning proposal (built with its own carry) is adopted as before
            kw["held"] = tuple((role.index, rob) for role in roles
                               for rob, kind in sorted(self._carry.items())
                               if rob in robots and _kind(role) == kind)
        if lowest_id:
            if won is not None:  # the targets were evaluated for their decisions' effects
                cur.assignment = won
                return
            own = assign(rs, specs, cost_matrix(rs, pos, specs, self.config.cost, lim), **kw)
            cur.assignment = agree(AgreementMode.LOWEST_ID, self.robot_id, own, {})
        else:
            cost = cost_matrix(rs, pos, specs, self.config.cost, lim)
            own = assign(rs, specs, cost, **kw)
            # average the matrices every robot sent in the previous cycle (its own
            # included), so that robots that received the same ones agree exactly
            c = self.node.cycle if self.node.cycle is not None else 0
            prev = self._mats.get(c - 1, {})
            mats = [m for pl, r_, m in prev.values()
                    if pl == cur.name and r_ == tuple(rs) and len(m) == len(rs)
                    and all(len(x) == len(specs) for x in m)] or [cost]
            cur.assignment = agree(AgreementMode.AVERAGED_COST, self.robot_id, own, matrices=mats,
                                   robots=rs, roles=specs, **kw)
            self._own_costs = (tuple(rs), cost)
            self._mats.setdefault(c, {})[self.robot_id] = (cur.name, tuple(rs), cost)
            for old in [k for k in self._mats if k < c - 2]:
                del self._mats[old]

    def _lowest_proposal(self, name: str, play: r.Play, robots: tuple[int, ...],
                         ) -> Assignment | None:
        """The proposal ``lowest-id`` agreement executes when a teammate with a lower
        id than this robot proposes for play ``name`` (``None``: this robot is the
        lowest, and executes its own). ``agree()`` picks the lowest id among this
        robot and the proposers; only that proposal is built."""
        lowest: Beacon | None = None
        for sender, b in self.node.peers.items():
            if (sender < self.robot_id and (lowest is None or sender < lowest.sender)
                    and self._peer_play(b) == name and sender in robots
                    and len(b.assignment) == len(play.roles)):
                lowest = b
        if lowest is None:
            return None
        return Assignment(tuple((i, rob) for i, rob in enumerate(lowest.assignment) if rob >= 0), 0)

    def _peer_play(self, b: Beacon) -> str | None:
        """The play a teammate runs, by name (its beacon says ``None`` for the default)."""
        return b.play if b.play is not None else self.pb.default_play

    def _execute(self, world: WorldState, now: float, robots: tuple[int, ...],
                 ) -> tuple[str | None, str | None]:
        """Run this robot's tactic for one control tick; returns (tactic, state)."""
        if self._outside_play is not None and self.robot_id in outside_robots(self.res, world):
            play, role, roles = self._outside_play, 0, {0: self.robot_id}
        else:
            cur = self.current
            if cur is None or cur.ended is not None or cur.assignment is None:
                self.runner = None
                if cur is None or cur.ended is not None:
                    self.robot.run_skill(NO_DEFAULT_FALLBACK, {})
                return None, None
            play = self.plays[cur.name]
            mine = self._my_role(cur.assignment)
            if mine is None:  # beyond the last role: no role, stand still (semantics)
                if self.runner is not None:
                    self.robot.run_skill(NO_DEFAULT_FALLBACK, {})
                self.runner = None
                return None, None
            role, roles = mine, dict(cur.assignment.roles)
        ctx = (make_context(world, self.holds, self.robot_id, roles, now, self._decide)
               if play is self._outside_play
               else self._play_ctx(world, now, self.current.assignment.roles))  # type: ignore[union-attr]
        rn = self.runner
        if rn is None or rn.play is not play or rn.role != role:
            opp = self.current.opponents if self.current is not None and \
                play is not self._outside_play else None
            rn = self.runner = RoleRunner(self.res, play, role, self.robot, self.events,
                                          opponents=opp)
            rn.start(ctx, self._takeover(play, role))
        rn.tick(ctx)
        if self.current is not None and not self.current.default and self.current.ended is None \
                and play is not self._outside_play and self._roles_done(play, roles):
            self._end("completed", now)
        call = play.roles[role].tactics[rn.tactic].tactic if play.roles[role].tactics else None
        return call, rn.state or None

    def _my_role(self, assignment: Assignment) -> int | None:
        """``assignment.role_of(self.robot_id)``, kept for the last (frozen)
        assignment: the tick and the tactic ask for it every control tick."""
        memo = self._role_memo
        if memo is not None and memo[0] is assignment:
            return memo[1]
        role = assignment.role_of(self.robot_id)
        self._role_memo = (assignment, role)
        return role

    def _note_progress(self, b: Beacon) -> None:
        """Remember where a teammate's role of the running play stands (the newest
        report per role), so that the role's state outlives its holder's next beacon,
        which may already report another role (``docs/semantics.md``, "Events":
        tactic state belongs to the role)."""
        pr = b.progress
        if pr is None:
            return
        seen = self._progress.get(pr.role)
        noted = self._noted.get(pr.role)
        if seen is not None and noted is not None and noted[0] is pr and noted[1] is seen[1]:
            # the state was noted from this very report (immutable values): only
            # its cycle may be newer
            if b.cycle > seen[0]:
                self._progress[pr.role] = (b.cycle, seen[1])
            return
        if seen is None or b.cycle >= seen[0]:
            # the time the role entered the state (the team's clock): a takeover
            # continues the state, so its `after` timers count from then
            entered = pr.entered_ms / 1000
            st = seen[1] if seen is not None else None
            if (st is None or st.tactic != pr.tactic or st.state != pr.state
                    or st.entered_s != entered):
                st = RoleState(pr.tactic, pr.state, entered)  # else: the same value, kept
            self._progress[pr.role] = (b.cycle, st)
            self._noted[pr.role] = (pr, st)

    def _takeover(self, play: r.Play, role: int) -> RoleState | None:
        """The role's current state as its previous holder last reported it; none
        under the default play, whose roles are taken afresh (``docs/semantics.md``,
        "Events": the default play is regular game play, not a selected plan)."""
        cur = self.current
        if cur is None or cur.name != play.name or cur.default:
            return None
        seen = self._progress.get(role)
        return seen[1] if seen is not None else None

    def _roles_done(self, play: r.Play, roles: Mapping[int, int]) -> bool:
        """Every filled role finished its tactic sequence (own runner, or the
        holders' reported progress)."""
        for role, rob in roles.items():
            if rob == self.robot_id:
                if self.runner is None or not self.runner.done:
                    return False
                continue
            b = self.node.peers.get(rob)
            if b is None or b.progress is None or b.progress.role != role:
                return False
            calls = play.roles[role].tactics
            if b.progress.tactic != len(calls) - 1:
                return False
            tac = self.res.tactics[calls[-1].tactic]
            if not any(s.name == b.progress.state and s.terminal is not None for s in tac.states):
                return False
        return bool(roles)

    @property
    def vote_reason(self) -> VoteReason:
        """Why the robot voted as it did this cycle."""
        return self.node.reason


def decision_params(program: Program) -> dict[str, tuple[str, ...]]:
    """Each decision function's parameter names, from the vocabulary (the robot
    interface takes arguments by name; the resolved IR has them by position)."""
    return {d.name: tuple(p.name for p in d.params) for d in program.vocabulary.values()
            if isinstance(d, ir.DecisionDecl)}


def _kind(role: r.Role) -> Any:
    """What makes two roles of different plays alike for hysteresis: the role type,
    else the tactic sequence."""
    return role.role_type if role.role_type is not None else tuple(c.tactic for c in role.tactics)


_PURE: dict[int, tuple[r.Play, bool]] = {}


def _pure_targets(play: r.Play) -> bool:
    """No role target of ``play`` calls a decision function (a decision may cache
    its value in the robot, so evaluating it has an effect on later ticks)."""
    hit = _PURE.get(id(play))
    if hit is not None and hit[0] is play:
        return hit[1]
    pure = not any(_calls_decision(role.target) for role in play.roles)
    if len(_PURE) >= 1024:
        _PURE.clear()
    _PURE[id(play)] = (play, pure)
    return pure


def _calls_decision(node: Any) -> bool:
    if isinstance(node, r.Decision):
        return True
    if isinstance(node, tuple):
        return any(_calls_decision(x) for x in node)
    slots = getattr(type(node), "__slots__", None)
    if slots is None or isinstance(node, str | int | float | bool):
        return False
    return any(_calls_decision(getattr(node, s, None)) for s in slots if s != "span")
_HASHES: dict[tuple[int, int], tuple[Resolved, r.Playbook, str]] = {}


_HELD: dict[tuple[int, int], tuple[Resolved, r.Playbook, tuple[r.Pred, ...]]] = {}


def _held_predicates(res: Resolved, pb: r.Playbook, exprs: list[Any]) -> tuple[r.Pred, ...]:
    """:func:`held_predicates` of the playbook's conditions, once per (resolved
    program, playbook) and process."""
    hit = _HELD.get((id(res), id(pb)))
    if hit is not None and hit[0] is res and hit[1] is pb:
        return hit[2]
    if len(_HELD) >= 64:
        _HELD.clear()
    held = held_predicates(exprs)
    _HELD[(id(res), id(pb))] = (res, pb, held)
    return held


def _hash_playbook(res: Resolved, pb: r.Playbook) -> str:
    """:func:`_playbook_hash`, once per (resolved program, playbook) and process."""
    hit = _HASHES.get((id(res), id(pb)))
    if hit is not None and hit[0] is res and hit[1] is pb:
        return hit[2]
    if len(_HASHES) >= 64:
        _HASHES.clear()
    h = _playbook_hash(res, pb)
    _HASHES[(id(res), id(pb))] = (res, pb, h)
    return h


def _playbook_hash(res: Resolved, pb: r.Playbook) -> str:
    """A hash of what the team must share: the playbook's plays (names, weights,
    conditions, roles) and selection rule, from their resolved form."""
    parts = [pb.name, pb.selection.value, str(pb.default_play)]
    for name, w in pb.plays:
        parts.append(f"{name}:{w}:{_strip(res.plays[name])!r}")
    return playbook_hash("\n".join(parts))


def _strip(node: Any) -> Any:
    """A span-free rendering of a resolved node (spans differ between copies of
    the same text at other paths; meaning does not)."""
    if isinstance(node, tuple):
        return tuple(_strip(x) for x in node)
    slots = getattr(type(node), "__slots__", None)
    if slots is None or isinstance(node, str | int | float | bool):
        return node
    return (type(node).__name__,) + tuple(_strip(getattr(node, s)) for s in slots if s != "span")
