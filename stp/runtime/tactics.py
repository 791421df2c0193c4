"""The tactic interpreter: one robot running its role's tactic sequence.

Per control tick (:meth:`RoleRunner.tick`), following ``docs/semantics.md``:

- entering a state evaluates its ``let`` bindings in order, then latches its
  ``emit`` s (:class:`stp.semantics.events.EventLatch`), then restarts its skill
  (:func:`stp.robot.restart_skill`); a self-transition re-enters;
- the state's skill runs with arguments evaluated this tick;
- then the first transition whose trigger holds fires: ``on succeeded`` /
  ``on failed`` on the skill's status this tick, ``when`` on a local condition,
  ``on e`` / ``on e to me`` on an event latched for this robot's role (consumed
  when the transition fires), ``after s`` on the time since the state was entered;
- a terminal state ends the tactic; the role moves to the next tactic of its
  sequence, and after the last one the role is done.

Values: a role-valued decision returns a robot id through the robot interface;
it becomes the role that robot holds, or none if it is the caller's own role or
no role (:func:`stp.semantics.events.role_decision`). A role passed to a skill
becomes the id of the robot holding it; a skill given none fails without being
called. Tactic arguments are evaluated when the tactic starts, except those the
resolved IR marks ``tick`` (cmd02 ``dynamic(...)``), evaluated every tick.

cmd02 opponent roles (:mod:`stp.semantics.opponents`): the play's ``OROLE`` s are
bound when the role starts, unless the agent passes the binding it made when the
play started (``opponents``); an ``opponent`` argument (``mark 0``) becomes what the
``mark`` skill takes, the index in the world model's opponents of the robot ``opp0``
names, and ``opp<n>`` in a condition is that opponent's current state.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.robot import Robot, SkillStatus, restart_skill
from stp.semantics import Context, EvalError
from stp.semantics.events import role_decision
from stp.semantics.fast import Compiled
from stp.semantics.fast import compile_expr_cached as _compiled
from stp.semantics.opponents import bind_opponent_roles, opponent_argument, opponent_locals

__all__ = ["RoleState", "RoleRunner"]

_OUTCOME = {ir.SkillOutcome.SUCCEEDED: SkillStatus.SUCCEEDED,
            ir.SkillOutcome.FAILED: SkillStatus.FAILED}


_CONTEXT_SLOTS = Context.__slots__
_new = object.__new__


def _with_locals_by_slot(ctx: Context, local: dict[str, Any]) -> Context:
    """``dataclasses.replace(ctx, locals=local)`` without its per-call field
    introspection (every control tick)."""
    c = _new(Context)
    for name in _CONTEXT_SLOTS:
        object.__setattr__(c, name, getattr(ctx, name))
    c.locals = local
    return c


def _with_locals_fields(ctx: Context, local: dict[str, Any]) -> Context:
    """:func:`_with_locals_by_slot` for the fields :class:`Context` has now, one
    assignment each (no loop)."""
    c = _new(Context)
    c.world = ctx.world
    c.holds = ctx.holds
    c.settled = ctx.settled
    c.locals = local
    c.facts = ctx.facts
    c.decide = ctx.decide
    c.me = ctx.me
    c.roles = ctx.roles
    c.now_s = ctx.now_s
    return c


_with_locals = (_with_locals_fields if _CONTEXT_SLOTS == (
    "world", "holds", "settled", "locals", "facts", "decide", "me", "roles", "now_s")
    else _with_locals_by_slot)
"""``dataclasses.replace(ctx, locals=local)``, built fast; if :class:`Context` gains
a field, the copy by slot."""


@dataclass(frozen=True, slots=True)
class RoleState:
    """Where a role stands (shared in messages, so a robot taking over continues)."""

    tactic: int
    state: str
    entered_s: float
    done: bool = False


@dataclass(slots=True)
class RoleRunner:
    """Runs role ``role`` of ``play`` on ``robot``."""

    res: Any
    play: r.Play
    role: int
    robot: Robot
    latch: Any
    """The play's latched events: :class:`stp.semantics.events.EventLatch` or the
    agent's networked :class:`stp.runtime.events.TeamEvents` (same methods)."""
    tactic: int = 0
    state: str = ""
    entered_s: float = 0.0
    done: bool = False
    failed: bool = False
    status: SkillStatus | None = None
    locals: dict[str, Any] = field(default_factory=dict)
    opponents: Mapping[str, int | None] | None = None
    """The play's opponent roles, ``opp<n>`` -> opponent id (bound at the start if None)."""
    _tick_args: dict[str, Compiled] = field(default_factory=dict)
    _cache: dict[int, Compiled] = field(default_factory=dict)
    _states: dict[tuple[int, str], r.State] = field(default_factory=dict)

    # ------------------------------------------------------------------ helpers
    def _f(self, e: Any) -> Compiled:
        f = self._cache.get(id(e))
        if f is None:
            f = self._cache[id(e)] = _compiled(e)
        return f

    def _calls(self) -> tuple[r.TacticCall, ...]:
        return self.play.roles[self.role].tactics

    def _tactic(self) -> r.Tactic:
        return self.res.tactics[self._calls()[self.tactic].tactic]

    def _ctx(self, ctx: Context) -> Context:
        if self.opponents:  # cmd02 opponent roles: opp<n> as its current state
            return _with_locals(ctx, {**ctx.locals,
                                      **opponent_locals(self.opponents, ctx.world),
                                      **self.locals})
        if not self.locals:
            return ctx  # nothing to add: the same bindings
        return _with_locals(ctx, {**ctx.locals, **self.locals})

    def _state(self) -> r.State:
        key = (self.tactic, self.state)
        st = self._states.get(key)
        if st is None:
            st = self._states[key] = self._tactic().state(self.state)
        return st

    def progress(self) -> RoleState:
        """The role's current position (for messages and annotations)."""
        return RoleState(self.tactic, self.state, self.entered_s, self.done)

    # ------------------------------------------------------------------ lifecycle
    def start(self, ctx: Context, at: RoleState | None = None) -> None:
        """Start the role's first tactic, or continue from ``at`` (a takeover)."""
        if not self._calls():
            self.done = True
            return
        if self.opponents is None:
            robot = self.robot
            self.opponents = bind_opponent_roles(self.play, lambda f: robot.decide(f, {}))
        if at is not None and 0 <= at.tactic < len(self._calls()):
            self.tactic = at.tactic
            self._bind_tactic(ctx)
            if any(s.name == at.state for s in self._tactic().states):
                # a takeover continues the state: no second entry, so its emits are
                # not sent again (docs/semantics.md, "Events")
                self._enter(at.state, ctx, entered_s=at.entered_s, emit=False)
                self.done = at.done
                return
        self.tactic = 0
        self._start_tactic(ctx)

    def _bind_tactic(self, ctx: Context) -> None:
        self.locals = {}
        self._tick_args = {}
        for a in self._calls()[self.tactic].args:
            if a.when is r.EvalTime.TICK:
                self._tick_args[a.param] = self._f(a.value)
            else:
                v = self._value(a.value, ctx)
                self.locals[a.param] = opponent_argument(self.play, a.param, v,
                                                         self.opponents or {}, ctx.world)

    def _start_tactic(self, ctx: Context) -> None:
        self._bind_tactic(ctx)
        self._enter(self._tactic().initial, ctx)

    def _value(self, e: Any, ctx: Context) -> Any:
        v = self._f(e)(self._ctx(ctx))
        return v

    def _enter(self, name: str, ctx: Context, *, entered_s: float | None = None,
               emit: bool = True) -> None:
        st = self._tactic().state(name)
        self.state = name
        self.entered_s = ctx.now if entered_s is None else entered_s
        self.status = None
        for b in st.bindings:
            try:
                v = self._value(b.value, ctx)
            except EvalError:
                v = None
            if b.value.ty.kind == "role":  # a robot id from the interface -> a role
                v = role_decision(v if isinstance(v, int) else None, dict(ctx.roles), self.role)
            self.locals[b.name] = v
        filled = tuple(ctx.roles)
        for em in st.emits if emit else ():
            if em.to is None:
                self.latch.emit(em.event, filled=filled, broadcast=True)
            else:
                to = self._value(em.to, ctx)
                if isinstance(em.to, r.Decision):  # a robot id from the interface -> a role
                    to = role_decision(to if isinstance(to, int) else None, dict(ctx.roles),
                                       self.role)
                self.latch.emit(em.event, to if isinstance(to, int) else None, filled=filled)
        restart_skill(self.robot)
        if st.terminal is not None:
            self._finish_tactic(st.terminal, ctx)

    def _finish_tactic(self, kind: ir.TerminalKind, ctx: Context) -> None:
        if kind is ir.TerminalKind.FAILURE:
            self.failed = True
        if self.tactic + 1 < len(self._calls()):
            self.tactic += 1
            self._start_tactic(ctx)
        else:
            self.done = True

    # ------------------------------------------------------------------ the tick
    def tick(self, ctx: Context) -> SkillStatus | None:
        """Run one control tick; returns the skill's status (``None``: no skill)."""
        if self.done:
            return None
        for k, f in self._tick_args.items():
            try:
                self.locals[k] = f(self._ctx(ctx))
            except EvalError:
                self.locals[k] = None
        st = self._state()
        status = None
        # the tactic's bindings do not change until a transition fires: one context
        # with them serves the skill's arguments and every condition of this tick
        c = self._ctx(ctx)
        if st.action is not None:
            status = self._run_skill(st.action, ctx, c)
        self.status = status
        for tr in st.transitions:
            if self._fires(tr, status, ctx, c):
                self._enter(tr.target, ctx)
                break
        return status

    def _run_skill(self, action: r.SkillAction, ctx: Context, c: Context) -> SkillStatus:
        """Run the state's skill: ``c`` is ``ctx`` with the tactic's bindings."""
        args: dict[str, Any] = {}
        for a in action.args:
            try:
                v = self._f(a.value)(c)
            except EvalError:
                return SkillStatus.FAILED
            if a.value.ty.kind == "role":
                v = ctx.roles.get(v) if isinstance(v, int) else None
            if v is None:
                return SkillStatus.FAILED  # a skill given none fails
            args[a.param] = v
        return self.robot.run_skill(action.skill, args)

    def _fires(self, tr: r.Transition, status: SkillStatus | None, ctx: Context,
               c: Context) -> bool:
        t = tr.trigger
        if isinstance(t, ir.OnSkill):
            return status is _OUTCOME[t.outcome]
        if isinstance(t, ir.WhenCond):
            if tr.condition is None:
                return False
            try:
                return bool(self._f(tr.condition)(c))
            except EvalError:
                return False
        if isinstance(t, ir.OnEvent):
            return self.latch.consume(t.event, self.role)
        return ctx.now - self.entered_s >= float(t.seconds)
