"""Across the roles of a play: the product of the filled roles' tactic state machines
(``docs/checker.md``, "Across the roles of a play").

For each team size N the play allows, the first N roles are filled
(``docs/semantics.md``, "Play robots and applicability"). Each filled role runs its
tactic sequence; the roles interact only through latched events
(``docs/semantics.md``, "Events"):

- entering a state sets its ``emit`` s' flags, one per (event, addressed role): an
  ``emit e`` without argument addresses every filled role, ``emit e(r)`` role ``r``
  if filled, and a role-valued decision any filled role other than the sender, or
  none (then the event is dropped);
- ``on e`` and ``on e to me`` take a flag addressed to the waiting role and consume
  it; a flag stays set until then (eventual delivery).

Everything else is abstracted soundly: a ``when`` guard, an ``after`` timeout and a
skill outcome can fire whenever the tactic analysis (:func:`stp.checker.fsm.
dead_transitions`, under the play's invariant) does not prove the transition dead.
First-match order between a state's transitions is ignored (any live one may fire).

The product is searched explicitly (breadth first, so traces are shortest). Exact
reductions: only live transitions and the flags some role can still consume are kept
(a flag no role will ever read is dropped). When the product exceeds
:data:`FULL_LIMIT` states it is searched reduced instead (:func:`quotient`): each
role's positions that reach each other by *quiet* moves (reading and setting no kept
flag) become one class, and at a product state only one role's moves are explored
when they commute with everything the other roles can still do (they consume no flag
another role may set and set none another role may still consume), unless one of
them leads back to a state already seen (the cycle proviso). Every fault of the full
product has a representative in the reduced one (the argument is in
``docs/checker.md``); traces are then shortest within the reduced product, with the
silent moves inside a class written out.

A role *waits* in a non-terminal state whose live transitions to other states are
all event transitions. It is *left waiting* at a reachable product state when no
continuation (of any role) sets a flag it awaits there; the roles left waiting form
the set W. The finding for it:

- ``play-deadlock`` (error) when the play cannot end otherwise: no timeout, no DONE
  condition satisfiable with the invariant, and an invariant valid under the domain
  constraints (decided by z3);
- otherwise ``starved-role`` (warning) when no run at that team size ever sends the
  awaited event to the role, and ``waits-for-end`` (note) when some runs do (the role
  waits until the play ends by its invariant, a DONE condition or its timeout).

One fault is reported once: per (check, role, state) for the last two, per set W
for ``play-deadlock``.
"""

from __future__ import annotations

import functools
import itertools
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import z3

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.semantics import filled_roles

from .context import Analysis
from .digraph import DiGraph, strongly_connected_components
from .findings import Finding, make
from .fsm import Dead, dead_transitions, emitted_events, size_witness, team_sizes, trigger_text

__all__ = ["Move", "RoleModel", "Model", "Product", "Fault", "FULL_LIMIT", "build_model",
           "explore", "explore_within", "quotient", "trace", "faults", "play_ends", "check_cross_roles"]

FULL_LIMIT = 2_000
"""Product states explored without partial-order reduction (then with it)."""

Pos = tuple[int, str]
"""A role's position: (index in its tactic sequence, state name). After its last
tactic the role rests in that tactic's terminal state."""


@dataclass(frozen=True, slots=True)
class Move:
    """One live transition of a role, from a position."""

    target: int
    """The position index entered (after terminal states pass to the next tactic)."""
    need: int
    """The flag bit the transition consumes (0: not an event transition)."""
    emits: tuple[int, ...]
    """The alternative sets of flag bits entering the target sets (one per choice of
    the role-valued targets)."""
    label: str
    """The trigger, as written (``on pass to me``, ``after 2``)."""
    sent: tuple[tuple[tuple[str, int], ...], ...] = ()
    """Per alternative of :attr:`emits`, every (event, role) it addresses, kept or not."""
    src: int = -1
    dst: int = -1
    """In a quotient (:func:`quotient`): the transition's own positions in the
    unreduced role."""

    @property
    def quiet(self) -> bool:
        """Neither reads nor sets a kept flag."""
        return self.need == 0 and all(m == 0 for m in self.emits)


@dataclass(frozen=True, slots=True)
class RoleModel:
    """One filled role's local automaton over its reachable positions."""

    index: int
    name: str
    positions: tuple[Pos, ...]
    tactics: tuple[str, ...]
    moves: tuple[tuple[Move, ...], ...]
    start: int
    start_emits: tuple[int, ...]
    start_sent: tuple[tuple[tuple[str, int], ...], ...]
    waiting: Mapping[int, int]
    """Waiting positions -> the flag bits that let the role leave them."""
    keep: tuple[int, ...]
    """Per position: the role's own flag bits it may still consume from there."""
    members: tuple[tuple[int, ...], ...] = ()
    """In a quotient: per class, the unreduced positions it stands for."""

    def where(self, p: int) -> str:
        """``Tactic.state`` of position ``p``."""
        k, s = self.positions[p]
        return f"{self.tactics[k]}.{s}"


@dataclass(frozen=True, slots=True)
class Model:
    """The filled roles of one play at one team size, and the kept flags."""

    play: str
    n: int
    roles: tuple[RoleModel, ...]
    flags: tuple[tuple[str, int], ...]
    """Bit k -> (event, role index)."""
    base: Model | None = None
    """For a quotient: the unreduced model."""

    def flag_names(self, mask: int) -> list[str]:
        """The flags of ``mask`` as ``event -> role``."""
        names = {rm.index: rm.name for rm in self.roles}
        return [f"{e} -> {names.get(i, i)}" for k, (e, i) in enumerate(self.flags)
                if mask >> k & 1]


# ---------------------------------------------------------------------------------------
# the model


def _target(em: r.Emit, st: r.State, call: r.TacticCall) -> Any:
    """The emit's target expression, through ``let`` bindings and tactic arguments."""
    to = em.to
    for _ in range(4):
        if not isinstance(to, r.Local):
            break
        if to.kind == r.LocalKind.BINDING:
            nxt = next((b.value for b in st.bindings if b.name == to.name), None)
        elif to.kind == r.LocalKind.PARAM:
            nxt = next((a.value for a in call.args if a.param == to.name), None)
        else:
            nxt = None
        if nxt is None:
            break
        to = nxt
    return to


def _options(to: Any, sender: int, filled: Sequence[int]) -> tuple[int | None, ...]:
    """The roles an emit to ``to`` may address (``None``: dropped)."""
    if isinstance(to, r.RoleValue):
        return (to.index if to.index in filled else None,)
    if isinstance(to, r.Decision):
        return (*[i for i in filled if i != sender], None)
    return (*filled, None)


def _entry_sends(st: r.State, call: r.TacticCall, sender: int, filled: Sequence[int]
                 ) -> list[tuple[tuple[str, int], ...]]:
    """The alternative sets of (event, role) flags entering ``st`` sets. Emits whose
    target is the same value (one ``let``) address the same role."""
    groups: dict[int, list[str]] = {}
    exprs: dict[int, Any] = {}
    fixed: list[tuple[str, int]] = []
    for em in st.emits:
        if em.to is None:
            fixed += [(em.event, i) for i in filled]
            continue
        to = _target(em, st, call)
        groups.setdefault(id(to), []).append(em.event)
        exprs[id(to)] = to
    keys = list(groups)
    out: list[tuple[tuple[str, int], ...]] = []
    for choice in itertools.product(*(_options(exprs[k], sender, filled) for k in keys)):
        flags = list(fixed)
        for k, to in zip(keys, choice, strict=True):
            if to is not None:
                flags += [(e, to) for e in groups[k]]
        out.append(tuple(sorted(set(flags))))
    return list(dict.fromkeys(out))


@dataclass(slots=True)
class _RoleBuild:
    role: r.Role
    tactics: list[r.Tactic]
    dead: list[dict[tuple[str, int], Dead]]
    pos: dict[Pos, int] = field(default_factory=dict)
    order: list[Pos] = field(default_factory=list)
    # position -> [(trigger, target pos, sends alternatives)]
    raw: dict[int, list[tuple[ir.Trigger, int, list[tuple[tuple[str, int], ...]]]]] = field(
        default_factory=dict)


def _enter(b: _RoleBuild, k: int, name: str, filled: Sequence[int]
           ) -> tuple[Pos, list[tuple[tuple[str, int], ...]]]:
    """Entering state ``name`` of tactic ``k``: the position reached (terminal states
    pass on to the next tactic's initial state) and the flags set on the way."""
    sends: list[tuple[tuple[str, int], ...]] = [()]
    while True:
        t = b.tactics[k]
        st = t.state(name)
        here = _entry_sends(st, b.role.tactics[k], b.role.index, filled)
        sends = list(dict.fromkeys(tuple(sorted(set(a) | set(c))) for a in sends for c in here))
        if st.terminal is None or k + 1 >= len(b.tactics):
            return (k, name), sends
        k, name = k + 1, b.tactics[k + 1].initial


def _index(b: _RoleBuild, p: Pos, todo: deque[int]) -> int:
    if p not in b.pos:
        b.pos[p] = len(b.order)
        b.order.append(p)
        todo.append(b.pos[p])
    return b.pos[p]


def build_model(an: Analysis, play: r.Play, n: int,
                dead_cache: dict[str, dict[tuple[str, int], Dead]] | None = None) -> Model:
    """The product's components for ``play`` with ``n`` play robots."""
    emitted = emitted_events(an.res)
    cache = {} if dead_cache is None else dead_cache
    roles = list(filled_roles(play, n))
    filled = [ro.index for ro in roles]
    builds: list[_RoleBuild] = []
    starts: list[tuple[int, list[tuple[tuple[str, int], ...]]]] = []
    for ro in roles:
        tactics = [an.res.tactics[c.tactic] for c in ro.tactics]
        dead = []
        for t in tactics:
            if t.name not in cache:
                cache[t.name] = dead_transitions(an, t, play.invariant, emitted)
            dead.append(cache[t.name])
        b = _RoleBuild(ro, tactics, dead)
        todo: deque[int] = deque()
        if not tactics:
            builds.append(b)
            starts.append((-1, [()]))
            continue
        p0, s0 = _enter(b, 0, tactics[0].initial, filled)
        starts.append((_index(b, p0, todo), s0))
        while todo:
            pi = todo.popleft()
            k, name = b.order[pi]
            st = tactics[k].state(name)
            out = []
            if st.terminal is None:
                for i, tr in enumerate(st.transitions):
                    if (name, i) in dead[k]:
                        continue
                    p, sends = _enter(b, k, tr.target, filled)
                    out.append((tr.trigger, _index(b, p, todo), sends))
            b.raw[pi] = out
        builds.append(b)
    # the flags some role may consume: (event, role) for its live event transitions
    flag_list = sorted({(tr.event, b.role.index) for b in builds for moves in b.raw.values()
                        for tr, _p, _s in moves if isinstance(tr, ir.OnEvent)},
                       key=lambda f: (f[1], f[0]))
    bit = {f: 1 << k for k, f in enumerate(flag_list)}

    def mask(sends: tuple[tuple[str, int], ...]) -> int:
        return functools.reduce(lambda a, f: a | bit.get(f, 0), sends, 0)

    models = []
    for b, (start, s0) in zip(builds, starts, strict=True):
        me = b.role.index
        moves: list[tuple[Move, ...]] = []
        waiting: dict[int, int] = {}
        for pi in range(len(b.order)):
            mv = []
            for trig, target, sends in b.raw[pi]:
                need = bit[(trig.event, me)] if isinstance(trig, ir.OnEvent) else 0
                masks = tuple(mask(s) for s in sends)
                mv.append(Move(target, need, masks, trigger_text(trig), tuple(sends)))
            moves.append(tuple(mv))
            k, name = b.order[pi]
            st = b.tactics[k].state(name)
            leave = [m for m in mv if m.target != pi]
            if st.terminal is None and leave and all(m.need for m in leave):
                waiting[pi] = functools.reduce(lambda a, m: a | m.need, leave, 0)
        keep = _keep(moves)
        if start < 0:  # a role without tactics is done at once
            positions: tuple[Pos, ...] = ((0, ""),)
            moves, keep, start = [()], (0,), 0
            tnames: tuple[str, ...] = ("",)
        else:
            positions = tuple(b.order)
            tnames = tuple(t.name for t in b.tactics)
        models.append(RoleModel(me, b.role.name, positions, tnames, tuple(moves), start,
                                tuple(mask(s) for s in s0), tuple(s0), waiting, keep))
    return Model(play.name, n, tuple(models), tuple(flag_list))


def _keep(moves: list[tuple[Move, ...]]) -> tuple[int, ...]:
    """Per position, the flag bits consumable from it or any position after it."""
    n = len(moves)
    keep = [functools.reduce(lambda a, m: a | m.need, moves[p], 0) for p in range(n)]
    changed = True
    while changed:
        changed = False
        for p in range(n):
            acc = keep[p]
            for m in moves[p]:
                acc |= keep[m.target]
            if acc != keep[p]:
                keep[p] = acc
                changed = True
    return tuple(keep)


# ---------------------------------------------------------------------------------------
# the search

State = tuple[tuple[int, ...], int]


@dataclass(slots=True)
class Product:
    """The explored product: states in breadth-first order, with their edges."""

    model: Model
    states: list[State]
    parent: list[tuple[int, int, Move | None, int]]
    """Per state: (parent state or -1, role moved, move, which of the move's
    alternative sends)."""
    succ: list[list[int]]
    sent: int
    """Every kept flag bit some explored step sets (an initial state included)."""
    sent_pairs: frozenset[tuple[str, int]]
    """Every (event, role) some explored step addresses."""
    reduced: bool
    starts: dict[int, tuple[int, ...]]
    """Initial states -> the choice of each role's initial sends."""


def _norm(model: Model, pos: tuple[int, ...], flags: int) -> int:
    keep = 0
    for rm, p in zip(model.roles, pos, strict=True):
        keep |= rm.keep[p]
    return flags & keep


def quotient(model: Model) -> Model:
    """Each role's positions up to silent cycles: positions that reach each other by
    quiet moves (no kept flag read or set) form one class (they can do the same
    things next, silently), and quiet moves inside a class are dropped. A waiting
    position is always a class of its own (it leaves only on events)."""
    roles = []
    for rm in model.roles:
        g: DiGraph[int] = DiGraph()
        g.add_nodes_from(range(len(rm.positions)))
        g.add_edges_from((p, m.target) for p, ms in enumerate(rm.moves) for m in ms
                         if m.quiet and m.target != p)
        comps = sorted((sorted(c) for c in strongly_connected_components(g)),
                       key=lambda c: c[0])
        cls = {p: k for k, c in enumerate(comps) for p in c}
        moves: list[tuple[Move, ...]] = []
        for c in comps:
            out: dict[tuple[Any, ...], Move] = {}
            for p in c:
                for m in rm.moves[p]:
                    t = cls[m.target]
                    if m.quiet and t == cls[p]:
                        continue
                    key = (t, m.need, m.emits, m.label)
                    out.setdefault(key, Move(t, m.need, m.emits, m.label, m.sent, p, m.target))
            moves.append(tuple(out.values()))
        waiting = {cls[p]: w for p, w in rm.waiting.items()}
        roles.append(RoleModel(rm.index, rm.name, tuple(rm.positions[c[0]] for c in comps),
                               rm.tactics, tuple(moves), cls[rm.start], rm.start_emits,
                               rm.start_sent, waiting, tuple(rm.keep[c[0]] for c in comps),
                               tuple(tuple(c) for c in comps)))
    return Model(model.play, model.n, tuple(roles), model.flags, model)


def explore(model: Model, reduce: bool | None = None, limit: int = FULL_LIMIT) -> Product:
    """Breadth-first search of the product. ``reduce``: ``None`` tries the full product
    up to ``limit`` states first, then the reduced one (:func:`quotient` and the
    partial-order reduction); ``True``/``False`` force it."""
    if reduce is None:
        full = _search(model, False, limit)
        return full if full is not None else _must(_search(quotient(model), True, None))
    return _must(_search(quotient(model) if reduce else model, reduce, None))


def explore_within(model: Model, budget: int) -> Product | None:
    """The reduced product, or ``None`` when it has more than ``budget`` states."""
    return _search(quotient(model), True, budget)


def _must(p: Product | None) -> Product:
    assert p is not None
    return p


def _may_emit(moves: tuple[tuple[Move, ...], ...]) -> tuple[int, ...]:
    """Per position, the kept flag bits the role may set from there on."""
    n = len(moves)
    out = [functools.reduce(lambda a, m: a | functools.reduce(int.__or__, m.emits, 0),
                            moves[p], 0) for p in range(n)]
    changed = True
    while changed:
        changed = False
        for p in range(n):
            acc = out[p]
            for m in moves[p]:
                acc |= out[m.target]
            if acc != out[p]:
                out[p] = acc
                changed = True
    return tuple(out)


def _others(keeps: list[int]) -> list[int]:
    """Per role, the OR of the other roles' entries of ``keeps``."""
    n = len(keeps)
    before = [0] * (n + 1)
    for i in range(n):
        before[i + 1] = before[i] | keeps[i]
    after = 0
    out = [0] * n
    for i in range(n - 1, -1, -1):
        out[i] = before[i] | after
        after |= keeps[i]
    return out


def _ample(model: Model, emit_future: list[tuple[int, ...]], pos: tuple[int, ...], fl: int,
           index: dict[State, int], keep_other: list[int]) -> list[tuple[int, Move, int, State]] | None:
    """The moves of one role that commute with everything the other roles can still
    do (it consumes no flag another role may set, and sets no flag another role may
    still consume), if they all lead to new states (the cycle proviso).
    ``keep_other``: per role, the other roles' kept flags at ``pos``."""
    roles = model.roles
    emit_other = _others([emit_future[rj][pos[rj]] for rj in range(len(roles))])
    for ri, rm in enumerate(roles):
        moves = rm.moves[pos[ri]]
        if not moves:
            continue
        keep = keep_other[ri]
        emit = emit_other[ri]
        if any(m.need & emit or any(e & keep for e in m.emits) for m in moves):
            continue
        out = []
        rkeep = rm.keep
        for m in moves:
            if m.need and not fl & m.need:
                continue
            base = fl & ~m.need
            p2 = (*pos[:ri], m.target, *pos[ri + 1:])
            mask = keep | rkeep[m.target]  # _norm(model, p2, .)
            for k, em in enumerate(m.emits):
                out.append((ri, m, k, (p2, (base | em) & mask)))
        if out and all(x[3] not in index for x in out):
            return out
    return None


def _search(model: Model, reduce: bool, limit: int | None) -> Product | None:
    """Breadth first from the initial states: states are numbered in the order they
    are met (each state's successors role by role, move by move, send by send).
    ``None`` when more than ``limit`` states are met. The same states, edges and
    numbering as the plain search (:func:`_search_plain`, kept for the tests that
    compare the two), faster: a state is looked up by one integer (its flags in the
    low bits, each role's position in a field above them), its tuple built only
    when it is new; each role's moves are tabled per position, the other roles'
    kept (and may-set) flags computed once per joint position, and what the
    explored moves send unioned once per move instead of once per step."""
    roles = model.roles
    nroles = range(len(roles))
    keeps = [rm.keep for rm in roles]
    allkeep = functools.reduce(int.__or__, (k for ks in keeps for k in ks), 0)
    shifts: list[int] = []
    at = allkeep.bit_length()  # the flags a state keeps lie below this bit
    for rm in roles:
        shifts.append(at)
        at += max(1, (len(rm.moves) - 1).bit_length())
    index: dict[int, int] = {}
    states: list[State] = []
    pcs: list[int] = []  # per state, its positions' code (flags excluded)
    parent: list[tuple[int, int, Move | None, int]] = []
    succ: list[list[int]] = []
    sent = 0
    pairs: set[tuple[str, int]] = set()
    starts: dict[int, tuple[int, ...]] = {}
    start_pos = tuple(rm.start for rm in roles)
    pc0 = functools.reduce(int.__or__, (p << sh for p, sh in zip(start_pos, shifts, strict=True)), 0)
    for combo in itertools.product(*(range(len(rm.start_emits)) for rm in roles)):
        fl = 0
        for rm, c in zip(roles, combo, strict=True):
            fl |= rm.start_emits[c]
        sent |= fl
        st = (start_pos, _norm(model, start_pos, fl))
        if pc0 | st[1] not in index:
            index[pc0 | st[1]] = len(states)
            starts[len(states)] = combo
            states.append(st)
            pcs.append(pc0)
            parent.append((-1, -1, None, fl))
            succ.append([])
    for rm in roles:
        for s in rm.start_sent:
            pairs.update(s)
    emit_future = [_may_emit(rm.moves) for rm in roles]
    # per role and position: its moves as (need, target's code, target, target's keep,
    # sends, move), and the OR of their needs and of their sends (for the ample set)
    tables = [[tuple((m.need, m.target << sh, m.target, rm.keep[m.target], m.emits, m)
                     for m in ms) for ms in rm.moves] for rm, sh in zip(roles, shifts, strict=True)]
    ors = [[(functools.reduce(int.__or__, (m.need for m in ms), 0),
             functools.reduce(int.__or__, (e for m in ms for e in m.emits), 0))
            for ms in rm.moves] for rm in roles]
    others: dict[tuple[int, ...], tuple[list[int], list[int]]] = {}
    used: dict[int, Move] = {}  # every move some explored step takes, by identity
    i = 0
    while i < len(states):
        if limit is not None and len(states) > limit:
            return None
        pos, fl = states[i]
        pc = pcs[i]
        oth = others.get(pos)
        if oth is None:
            oth = others[pos] = (_others([keeps[ri][pos[ri]] for ri in nroles]),
                                 _others([emit_future[ri][pos[ri]] for ri in nroles]))
        keep_other = oth[0]
        out = succ[i]
        if reduce:
            # the ample set (:func:`_ample`)
            cand: list[tuple[int, int, Move, int, int, int]] | None = None
            emit_other = oth[1]
            for ri in nroles:
                p = pos[ri]
                ms = tables[ri][p]
                if not ms:
                    continue
                keep = keep_other[ri]
                need_or, emit_or = ors[ri][p]
                if need_or & emit_other[ri] or emit_or & keep:
                    continue
                amp: list[tuple[int, int, Move, int, int, int]] = []
                rest = pc - (p << shifts[ri])
                for need, tcode, target, tkeep, emits, m in ms:
                    if need and not fl & need:
                        continue
                    base = fl & ~need
                    mask = keep | tkeep
                    for k, em in enumerate(emits):
                        amp.append((ri, target, m, k, rest | tcode, (base | em) & mask))
                if amp and all(x[4] | x[5] not in index for x in amp):
                    cand = amp
                    break
            if cand is not None:
                for ri, target, m, k, npc, f2 in cand:
                    used[id(m)] = m
                    j = index.get(npc | f2)
                    if j is None:
                        j = index[npc | f2] = len(states)
                        states.append(((*pos[:ri], target, *pos[ri + 1:]), f2))
                        pcs.append(npc)
                        parent.append((i, ri, m, k))
                        succ.append([])
                    out.append(j)
                i += 1
                continue
        for ri in nroles:
            p = pos[ri]
            ms = tables[ri][p]
            if not ms:
                continue
            keep = keep_other[ri]
            rest = pc - (p << shifts[ri])
            for need, tcode, target, tkeep, emits, m in ms:
                if need and not fl & need:
                    continue
                used[id(m)] = m
                base = fl & ~need
                npc = rest | tcode
                mask = keep | tkeep  # _norm(model, the new positions, .)
                for k, em in enumerate(emits):
                    f2 = (base | em) & mask
                    j = index.get(npc | f2)
                    if j is None:
                        j = index[npc | f2] = len(states)
                        states.append(((*pos[:ri], target, *pos[ri + 1:]), f2))
                        pcs.append(npc)
                        parent.append((i, ri, m, k))
                        succ.append([])
                    out.append(j)
        i += 1
    for m in used.values():
        for k, em in enumerate(m.emits):
            sent |= em
            pairs.update(m.sent[k])
    return Product(model, states, parent, succ, sent, frozenset(pairs), reduce, starts)


def _search_plain(model: Model, reduce: bool, limit: int | None) -> Product | None:
    """The search as first written (every step's sends unioned as it is taken): the
    reference :func:`_search` is tested against."""
    roles = model.roles
    index: dict[State, int] = {}
    states: list[State] = []
    parent: list[tuple[int, int, Move | None, int]] = []
    succ: list[list[int]] = []
    sent = 0
    pairs: set[tuple[str, int]] = set()
    starts: dict[int, tuple[int, ...]] = {}
    start_pos = tuple(rm.start for rm in roles)
    for combo in itertools.product(*(range(len(rm.start_emits)) for rm in roles)):
        fl = 0
        for rm, c in zip(roles, combo, strict=True):
            fl |= rm.start_emits[c]
        sent |= fl
        st = (start_pos, _norm(model, start_pos, fl))
        if st not in index:
            index[st] = len(states)
            starts[index[st]] = combo
            states.append(st)
            parent.append((-1, -1, None, fl))
            succ.append([])
    for rm in roles:
        for s in rm.start_sent:
            pairs.update(s)
    emit_future = [_may_emit(rm.moves) for rm in roles]
    i = 0
    while i < len(states):
        if limit is not None and len(states) > limit:
            return None
        pos, fl = states[i]
        keep_other = _others([rm.keep[p] for rm, p in zip(roles, pos, strict=True)])
        cand: list[tuple[int, Move, int, State]] | None = None
        if reduce:
            cand = _ample(model, emit_future, pos, fl, index, keep_other)
            if cand is not None:
                for _ri, m, k, _s in cand:
                    pairs.update(m.sent[k])
        if cand is None:
            cand = []
            for ri, rm in enumerate(roles):
                keep, rkeep = keep_other[ri], rm.keep
                for m in rm.moves[pos[ri]]:
                    if m.need and not fl & m.need:
                        continue
                    base = fl & ~m.need
                    p2 = (*pos[:ri], m.target, *pos[ri + 1:])
                    mask = keep | rkeep[m.target]  # _norm(model, p2, .)
                    for k, em in enumerate(m.emits):
                        cand.append((ri, m, k, (p2, (base | em) & mask)))
                        pairs.update(m.sent[k])
        out = succ[i]
        for ri, m, k, nxt in cand:
            sent |= m.emits[k]
            j = index.get(nxt)
            if j is None:
                j = index[nxt] = len(states)
                states.append(nxt)
                parent.append((i, ri, m, k))
                succ.append([])
            out.append(j)
        i += 1
    return Product(model, states, parent, succ, sent, frozenset(pairs), reduce, starts)


# ---------------------------------------------------------------------------------------
# faults


@dataclass(frozen=True, slots=True)
class Fault:
    """A role left waiting: the first (shortest) product state where it is."""

    role: int
    """The role's position in :attr:`Model.roles`."""
    position: int
    state: int
    """The product state (index into :attr:`Product.states`)."""
    stuck: tuple[tuple[int, int], ...]
    """Every role left waiting at that state: (role, position) = the set W."""
    never_sent: bool
    """No explored step ever sends the role an event it awaits there."""


def _stuck(prod: Product) -> list[dict[int, bool]]:
    """Per role: product state -> left waiting there (only states where it waits)."""
    model, states = prod.model, prod.states
    pred: list[list[int]] = [[] for _ in states]
    for a, outs in enumerate(prod.succ):
        for b in outs:
            pred[b].append(a)
    out: list[dict[int, bool]] = []
    for ri, rm in enumerate(model.roles):
        if not rm.waiting:
            out.append({})  # a role that never waits (most of a big team)
            continue
        good: set[int] = set()
        todo: deque[int] = deque()
        waits: dict[int, bool] = {}
        for s, (pos, fl) in enumerate(states):
            w = rm.waiting.get(pos[ri])
            if w is not None:
                waits[s] = True
                if fl & w:
                    good.add(s)
                    todo.append(s)
        while todo:
            s = todo.popleft()
            here = states[s][0][ri]
            for p in pred[s]:
                if p not in good and states[p][0][ri] == here:
                    good.add(p)
                    todo.append(p)
        out.append({s: s not in good for s in waits})
    return out


def faults(prod: Product) -> list[Fault]:
    """Per (role, waiting position): the first product state where it is left waiting."""
    stuck = _stuck(prod)
    model = prod.model
    first: dict[tuple[int, int], int] = {}
    for ri, m in enumerate(stuck):
        for s in sorted(m):
            if m[s]:
                key = (ri, prod.states[s][0][ri])
                first.setdefault(key, s)
    out = []
    for (ri, p), s in sorted(first.items()):
        w = tuple((rj, prod.states[s][0][rj]) for rj in range(len(model.roles))
                  if stuck[rj].get(s))
        out.append(Fault(ri, p, s, w, not model.roles[ri].waiting[p] & prod.sent))
    return out


def trace(prod: Product, s: int) -> tuple[dict[str, Any], ...]:
    """The steps from an initial state to product state ``s``: first every filled
    role's initial state, then one step per transition (role, state, event). In a
    reduced product, the silent moves inside a class are written out."""
    model = prod.model
    base = model.base or model
    chain = []
    while s >= 0:
        chain.append(s)
        s = prod.parent[s][0]
    chain.reverse()
    steps: list[dict[str, Any]] = []
    s0 = chain[0]
    combo = prod.starts[s0]
    at = [rm.start for rm in base.roles]
    for rm, p, c in zip(base.roles, at, combo, strict=True):
        k, name = rm.positions[p]
        steps.append({"role": rm.name, "tactic": rm.tactics[k], "state": name, "event": None,
                      "sent": _names(base, rm.start_sent[c])})
    for s in chain[1:]:
        _par, ri, mv, alt = prod.parent[s]
        assert mv is not None
        rm = base.roles[ri]
        moves = []
        if model.base is not None:
            moves = _silent_path(rm, model.roles[ri], at[ri], mv.src)
            moves.append((mv, alt))
        else:
            moves = [(mv, alt)]
        for m, a in moves:
            at[ri] = m.dst if m.dst >= 0 else m.target
            k, name = rm.positions[at[ri]]
            steps.append({"role": rm.name, "tactic": rm.tactics[k], "state": name,
                          "event": m.label, "sent": _names(base, m.sent[a])})
    return tuple(steps)


def _silent_path(rm: RoleModel, q: RoleModel, a: int, b: int) -> list[tuple[Move, int]]:
    """Quiet moves of ``rm`` from position ``a`` to ``b`` inside one class of ``q``."""
    if a == b:
        return []
    cls = next(c for c in q.members if a in c)
    prev: dict[int, tuple[int, Move]] = {}
    todo = deque([a])
    seen = {a}
    while todo:
        p = todo.popleft()
        for m in rm.moves[p]:
            if m.quiet and m.target in cls and m.target not in seen:
                seen.add(m.target)
                prev[m.target] = (p, m)
                todo.append(m.target)
    out: list[tuple[Move, int]] = []
    while b != a:
        p, m = prev[b]
        out.append((m, 0))
        b = p
    return out[::-1]


def _names(model: Model, sends: Sequence[tuple[str, int]]) -> list[str]:
    names = {rm.index: rm.name for rm in model.roles}
    return [f"{e} -> {names.get(i, i)}" for e, i in sends]


# ---------------------------------------------------------------------------------------
# how the play can end


def play_ends(an: Analysis, play: r.Play) -> tuple[str, ...] | None:
    """How the play can end while roles wait (``()``: it cannot; ``None``: z3 could
    not decide): its timeout, a DONE condition that can hold with the invariant, or an
    invariant that can fail under the domain constraints."""
    ways: list[str] = []
    if play.timeout_s is not None:
        ways.append(f"its timeout ({float(play.timeout_s):g} s)")
    inv = an.enc.expr(play.invariant)
    for outcome, cond in play.done:
        ok = an.guarded(f"whether a DONE condition of {play.name} can hold", play.span,
                        (play.name,), functools.partial(an.solver.sat, an.enc.expr(cond), inv))
        if ok is None:
            return None
        if ok:
            ways.append(f"a DONE condition ({outcome.value})")
    fails = an.guarded(f"whether the invariant of {play.name} can fail", play.span,
                       (play.name,), functools.partial(an.solver.sat, z3.Not(inv)))
    if fails is None:
        return None
    if fails:
        ways.append("its invariant failing")
    return tuple(ways)


# ---------------------------------------------------------------------------------------
# findings


def _waits_for(rm: RoleModel, p: int) -> list[str]:
    return sorted({m.label for m in rm.moves[p] if m.target != p})


def _steps(tr: Sequence[Mapping[str, Any]]) -> tuple[str, ...]:
    out = []
    k = 0
    for st in tr:
        if st["event"]:
            k += 1
            line = f"step {k}: {st['role']} to {st['tactic']}.{st['state']} ({st['event']})"
        else:
            line = f"start: {st['role']} in {st['tactic']}.{st['state']}"
        if st.get("sent"):
            line += f", sends {', '.join(st['sent'])}"
        out.append(line)
    return tuple(out)


def _sizes(ns: Sequence[int]) -> str:
    return ", ".join(map(str, ns)) if len(ns) < 3 else f"{ns[0]}..{ns[-1]}"


def check_cross_roles(an: Analysis, play: r.Play, reduce: bool | None = None) -> list[Finding]:
    """``play-deadlock``, ``starved-role`` and ``waits-for-end`` for one play."""
    sizes = team_sizes(an.res, play)
    if not sizes:
        return []
    cache: dict[str, dict[tuple[str, int], Dead]] = {}
    found: dict[tuple[str, str], dict[str, Any]] = {}
    ends: tuple[str, ...] | None = None
    for n in sizes:
        model = build_model(an, play, n, cache)
        if not any(rm.waiting for rm in model.roles):
            continue
        prod, fs = _explored(an, model, reduce)
        if not fs:
            continue
        if ends is None:
            ends = play_ends(an, play)
            if ends is None:
                return []  # reported as solver-unknown
        pm = prod.model
        for f in fs:
            rm = pm.roles[f.role]
            where = rm.where(f.position)
            if not ends:
                w = tuple(sorted(f"{pm.roles[a].name}@{pm.roles[a].where(p)}"
                                 for a, p in f.stuck))
                key = ("play-deadlock", "|".join(w))
            elif f.never_sent:
                key = ("starved-role", f"{rm.name}.{where}")
            else:
                key = ("waits-for-end", f"{rm.name}.{where}")
            entry = found.setdefault(key, {"sizes": [], "fault": f, "prod": prod,
                                           "n": n})
            if entry["n"] == n and f.state < entry["fault"].state:
                # one name, two positions (a role's sequence that repeats a tactic has
                # `T.s` once per occurrence): the trace is to the shallowest of them
                # (states are numbered breadth first)
                entry["fault"] = f
            if n not in entry["sizes"]:
                entry["sizes"].append(n)
    out = []
    for (check, name), e in sorted(found.items()):
        out.append(_finding(an, play, check, name, e, ends or ()))
    return out


def _shape(model: Model) -> tuple[Any, ...]:
    """Everything of a model the search and its faults depend on: all but the play's
    name (plays of one shape, such as a generated playbook's, share one product)."""
    return (model.n, model.flags, tuple(
        (rm.index, rm.name, rm.positions, rm.tactics, rm.moves, rm.start, rm.start_emits,
         rm.start_sent, tuple(sorted(rm.waiting.items())), rm.keep, rm.members)
        for rm in model.roles))


def _explored(an: Analysis, model: Model, reduce: bool | None
              ) -> tuple[Product, list[Fault]]:
    """The product of ``model`` and its faults, searched once per shape and kept in
    ``an`` (the search is a pure function of the shape; the product's ``model.play``
    then names the first play of that shape, which no finding reads)."""
    key = (_shape(model), reduce)
    hit = an.products.get(key)
    if hit is None:
        prod = explore(model, reduce)
        hit = an.products[key] = (prod, faults(prod))
    return hit


def _finding(an: Analysis, play: r.Play, check: str, key: str, e: Mapping[str, Any],
             ends: tuple[str, ...]) -> Finding:
    f: Fault = e["fault"]
    prod: Product = e["prod"]
    model = prod.model
    rm = model.roles[f.role]
    role = play.roles[rm.index]
    tr = trace(prod, f.state)
    ns = e["sizes"]
    waits = ", ".join(f"`{w}`" for w in _waits_for(rm, f.position))
    where = rm.where(f.position)
    stuck = [{"role": model.roles[a].name, "state": model.roles[a].where(p),
              "waits_for": _waits_for(model.roles[a], p)} for a, p in f.stuck]
    data = {"team_sizes": ns, "role": rm.name, "state": where, "waiting": stuck,
            "trace_team_size": e["n"], "ends_by": list(ends), "reduced": prod.reduced,
            "product_states": len(prod.states)}
    if check == "play-deadlock":
        who = ", ".join(f"`{s['role']}` in `{s['state']}`" for s in stuck)
        msg = (f"`{play.name}` can deadlock with {_sizes(ns)} play robots: {who} "
               f"{'waits' if len(stuck) == 1 else 'wait'} for events no continuation of "
               "the other roles sends, and the play cannot end (no timeout, no DONE "
               "condition can hold, the invariant cannot fail)")
    elif check == "starved-role":
        msg = (f"in `{play.name}` with {_sizes(ns)} play robots, role `{rm.name}` can "
               f"reach `{where}`, which waits only for {waits}, and no filled role sends "
               "it that event")
    else:
        msg = (f"in `{play.name}` with {_sizes(ns)} play robots, role `{rm.name}` can be "
               f"left in `{where}` waiting for {waits}, which no continuation of the "
               f"other roles sends; it waits until the play ends by {' or '.join(ends)}")
    return make(check, role.span or play.span, msg, plays=(play.name,), trace=tr,
                witness=size_witness(an, play, e["n"]),
                notes=(f"trace with {e['n']} play robots:", *_steps(tr)), data=data,
                key=key)
