"""What an expression is evaluated on: one robot's world state, its hold timers and
the play context (``docs/semantics.md``, "Evaluation").

>>> from stp.world import BallState, WorldState
>>> w = WorldState(0.0, BallState((0.0, -5.0)), (), ())
>>> ctx = Context(w)
>>> ctx.now
0.0
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from stp.lang.ir import resolved as r
from stp.world import WorldState

__all__ = ["Context", "HoldTimers", "EvalError", "Decide", "STALE_AFTER_S", "held_predicates",
           "make_context"]

Decide = Callable[[str, tuple[Any, ...]], Any]
"""A decision function: ``decide(name, args) -> value`` (the robot interface's)."""

STALE_AFTER_S = 0.5
"""A world model older than this (no fresh observation) is stale: its robot abstains
from voting and its hold timers restart (``docs/semantics.md``, "Hysteresis").
Estimate: ten control ticks at 20 Hz, longer than any latency of the sensing model
(tens of milliseconds) and shorter than the 0.2 s hysteresis plus a pass's flight."""


class EvalError(Exception):
    """An expression cannot be evaluated in this context (a free predicate or a local
    the context does not supply, a decision without a ``decide`` function, a binding
    the world model does not have). A fault of the caller, reported with the node."""


class HoldTimers:
    """One robot's hysteresis timers, on its own clock.

    For each held predicate (keyed by its resolved node, so that ``p(1)`` and
    ``p(2)`` have their own timers) the timer holds the time since which the
    predicate's body has been true at every tick. :meth:`update` is called once
    per tick with the body values, before conditions are evaluated; :meth:`reset`
    after a sensing gap (and at start-up, timers are empty). A held predicate is
    true when its body is true and ``now - since >= hold``.

    >>> from fractions import Fraction as F
    >>> from stp.lang.ir import resolved as r
    >>> p = r.Pred("p", r.Const(True, r.BOOL), F(1, 5))
    >>> h = HoldTimers()
    >>> h.update(0.0, {p: True}); h.held(p, 0.1)
    False
    >>> h.update(0.25, {p: True}); h.held(p, 0.25)
    True
    """

    __slots__ = ("_since", "_ids", "_canon", "_alive")

    def __init__(self) -> None:
        # A frozen dataclass recomputes its deep hash at every dict lookup, so timers
        # are keyed by the identity of one canonical node per equal class of nodes,
        # found once per node (nodes seen are kept alive so that ids stay unique).
        self._since: dict[int, float] = {}
        self._ids: dict[int, int] = {}
        self._canon: dict[int, r.Pred] = {}
        self._alive: list[r.Pred] = []

    def _key(self, pred: r.Pred) -> int:
        k = self._ids.get(id(pred))
        if k is not None:
            return k
        for cid, node in self._canon.items():
            if node == pred:
                k = cid
                break
        else:
            k = id(pred)
            self._canon[k] = pred
        self._ids[id(pred)] = k
        self._alive.append(pred)
        return k

    def update(self, now: float, bodies: Mapping[r.Pred, bool]) -> None:
        """Record this tick's body values: a true body starts (or keeps) its timer,
        a false one clears it."""
        self.update_items(now, bodies.items())

    def update_items(self, now: float, bodies: Iterable[tuple[r.Pred, bool]]) -> None:
        """:meth:`update` from ``(predicate, body value)`` pairs, each predicate once
        (no mapping to build: a dict keyed by nodes hashes every node deeply)."""
        since = self._since
        for pred, value in bodies:
            key = self._key(pred)
            if value:
                if key not in since:
                    since[key] = now
            else:
                since.pop(key, None)

    def since(self, pred: r.Pred) -> float | None:
        """Since when the body of ``pred`` has been true (``None``: it is not)."""
        return self._since.get(self._key(pred))

    def held(self, pred: r.Pred, now: float) -> bool:
        """Whether the timer of ``pred`` has run for its hold time at ``now``."""
        s = self.since(pred)
        return s is not None and pred.hold_s is not None and now - s >= float(pred.hold_s)

    def reset(self) -> None:
        """Forget every timer (a sensing gap: evidence from before it does not count)."""
        self._since.clear()

    def timers(self) -> dict[r.Pred, float]:
        """The running timers (predicate node -> since), for messages and tests."""
        return {self._canon[k]: t for k, t in self._since.items()}

    def snapshot(self) -> dict[str, float]:
        """The running timers by predicate name (for annotations and messages)."""
        return {_key(self._canon[k]): t for k, t in self._since.items()}


def _key(p: r.Pred) -> str:
    return p.name if not p.args else f"{p.name}/{len(p.args)}#{hash(p.args) & 0xffff:04x}"


@dataclass(slots=True)
class Context:
    """One evaluation's inputs.

    - ``world``: the robot's world model (``now`` defaults to its ``t_s``);
    - ``holds``: its hold timers; with ``settled`` set, held predicates equal their
      bodies (the settled states of the static analyses) and timers are not read;
    - ``locals``: tactic parameters, ``let`` bindings and cmd02 opponent roles, by name;
    - ``facts``: the values of free predicates (declared without a body);
    - ``decide``: the robot's decision functions;
    - ``me``: the evaluating robot's id; ``roles``: role index -> robot id of the
      filled roles of the running play.
    """

    world: WorldState
    holds: HoldTimers | None = None
    settled: bool = False
    locals: Mapping[str, Any] = field(default_factory=dict)
    facts: Mapping[str, bool] = field(default_factory=dict)
    decide: Decide | None = None
    me: int | None = None
    roles: Mapping[int, int] = field(default_factory=dict)
    now_s: float | None = None

    @property
    def now(self) -> float:
        """The robot's clock: ``now_s``, else the world model's time."""
        return self.world.t_s if self.now_s is None else self.now_s


_FIELDS = ("world", "holds", "settled", "locals", "facts", "decide", "me", "roles", "now_s")
_new = object.__new__


def _make_context(world: WorldState, holds: HoldTimers | None, me: int | None,
                  roles: Mapping[int, int], now_s: float | None, decide: Decide | None) -> Context:
    c = _new(Context)
    c.world = world
    c.holds = holds
    c.settled = False
    c.locals = {}
    c.facts = {}
    c.decide = decide
    c.me = me
    c.roles = roles
    c.now_s = now_s
    return c


def _slow_context(world: WorldState, holds: HoldTimers | None, me: int | None,
                  roles: Mapping[int, int], now_s: float | None, decide: Decide | None) -> Context:
    return Context(world, holds=holds, me=me, roles=roles, now_s=now_s, decide=decide)


make_context = (_make_context if tuple(f.name for f in fields(Context)) == _FIELDS
                and Context.__slots__ == _FIELDS else _slow_context)
"""``make_context(world, holds, me, roles, now_s, decide)``: the same as
``Context(world, holds=holds, me=me, roles=roles, now_s=now_s, decide=decide)``
(fresh empty ``locals`` and ``facts``), without the generated ``__init__``'s keyword
handling: the runtime builds a few per control tick. If :class:`Context` gains a
field it is the class's own constructor."""


def held_predicates(exprs: Iterable[r.Expr | r.Zone | None]) -> tuple[r.Pred, ...]:
    """Every predicate with a positive hold reachable from ``exprs`` (bodies
    included), in first-seen order: the timers a robot must keep."""
    out: dict[r.Pred, None] = {}
    seen: set[int] = set()

    def walk(node: Any) -> None:
        if node is None or isinstance(node, str | int | float | bool) or id(node) in seen:
            return
        if isinstance(node, tuple):
            for x in node:
                walk(x)
            return
        seen.add(id(node))
        if isinstance(node, r.Pred) and node.hold_s is not None and node.hold_s > 0:
            out.setdefault(node, None)
        for name in getattr(node, "__slots__", ()):
            if name != "span":
                walk(getattr(node, name, None))

    for e in exprs:
        walk(e)
    return tuple(out)
