"""Is an observed run a path of the product? (``docs/checker.md``, "Conformance").

The runtime's recordings say, per control tick, which tactic state each filled role
is in; they do not say which events are latched. :func:`follow` keeps every product
state (positions and latched flags, :mod:`stp.checker.product`) consistent with the
observations so far: per tick, each role whose position changed takes one of its
transitions into the new position (in some order between the roles, an event
transition only while its flag is latched), and any role may re-enter its state
by a self-transition unseen. A tick no product state explains is a
:class:`Mismatch`.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from .product import Model, _norm

__all__ = ["Mismatch", "follow", "position_of"]

State = tuple[tuple[int, ...], int]


@dataclass(frozen=True, slots=True)
class Mismatch:
    """The first observation no path of the product explains."""

    tick: int
    before: tuple[str, ...]
    after: tuple[str, ...]

    def __str__(self) -> str:
        return (f"tick {self.tick}: no path of the product goes from "
                f"{', '.join(self.before)} to {', '.join(self.after)}")


def position_of(model: Model, role: int, tactic: str, state: str) -> int | None:
    """The position of ``tactic.state`` among role ``role``'s (``None``: unknown)."""
    rm = model.roles[role]
    for p, (k, name) in enumerate(rm.positions):
        if rm.tactics[k] == tactic and name == state:
            return p
    return None


def _selfloops(model: Model, states: set[State]) -> set[State]:
    todo = list(states)
    out = set(states)
    while todo:
        pos, fl = todo.pop()
        for ri, rm in enumerate(model.roles):
            for m in rm.moves[pos[ri]]:
                if m.target != pos[ri] or (m.need and not fl & m.need):
                    continue
                for em in m.emits:
                    s = (pos, _norm(model, pos, (fl & ~m.need) | em))
                    if s not in out:
                        out.add(s)
                        todo.append(s)
    return out


def _step(model: Model, s: State, order: Sequence[int], new: tuple[int, ...]) -> set[State]:
    cur = {s}
    for ri in order:
        nxt = set()
        for pos, fl in cur:
            for m in model.roles[ri].moves[pos[ri]]:
                if m.target != new[ri] or (m.need and not fl & m.need):
                    continue
                p2 = (*pos[:ri], m.target, *pos[ri + 1:])
                for em in m.emits:
                    nxt.add((p2, _norm(model, p2, (fl & ~m.need) | em)))
        cur = nxt
    return cur


def follow(model: Model, ticks: Iterable[Sequence[int | None]]) -> Mismatch | None:
    """Follow observed positions, one sequence per tick (per role of
    :attr:`Model.roles`, ``None`` where the tick does not show the role)."""
    start = tuple(rm.start for rm in model.roles)
    cands: set[State] = set()
    for combo in itertools.product(*(rm.start_emits for rm in model.roles)):
        fl = 0
        for em in combo:
            fl |= em
        cands.add((start, _norm(model, start, fl)))
    cands = _selfloops(model, cands)
    pos = start
    for t, obs in enumerate(ticks):
        new = tuple(p if o is None else o for p, o in zip(pos, obs, strict=True))
        changed = [i for i in range(len(new)) if new[i] != pos[i]]
        if changed:
            nxt: set[State] = set()
            for s in cands:
                for order in itertools.permutations(changed):
                    nxt |= _step(model, s, order, new)
            if not nxt:
                return Mismatch(t, _names(model, pos), _names(model, new))
            cands = _selfloops(model, nxt)
            pos = new
    return None


def _names(model: Model, pos: tuple[int, ...]) -> tuple[str, ...]:
    return tuple(f"{rm.name} in {rm.where(p)}" for rm, p in zip(model.roles, pos, strict=True))
