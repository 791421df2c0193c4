"""Agreement statistics of a team run, from the agents' per-tick records.

A record (:func:`stp.runtime.procs.record_of`) says, per agent and control tick,
what the agent executes and, in the tick a decision cycle ended, its tally of that
cycle: ``[cycle, adopted, votes for plays, heard]``. Per decision cycle, over the
agents that tallied it:

- **agreed**: every one adopted the same play, or every one the default play;
- **split**: two adopted different non-default plays (never under ``roster``);
- **mixed**: a play beside the default play (allowed: some robots counted a
  majority, others did not);
- **fallback**: some agent's tally had votes for plays but no majority, so it ran
  the default play;
- **no play voted**: nobody voted for a play (the default play by choice).

:func:`reassignment` measures how soon the survivors of a killed robot run an
agreed assignment without it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["AgreementStats", "agreement_stats", "Reassignment", "reassignment",
           "reassignment_bound_cycles"]


@dataclass(frozen=True, slots=True)
class AgreementStats:
    """Counts over decision cycles (see the module docstring)."""

    cycles: int
    agreed: int
    split: int
    mixed: int
    fallback: int
    no_play: int
    adopted: tuple[tuple[str, int], ...]
    """Cycles in which every agent that tallied adopted this play, by play."""

    def as_dict(self) -> dict[str, Any]:
        """A JSON-able form."""
        return {"cycles": self.cycles, "agreed": self.agreed, "split": self.split,
                "mixed": self.mixed, "fallback": self.fallback, "no_play": self.no_play,
                "adopted": dict(self.adopted)}


def agreement_stats(records: Mapping[int, Sequence[Mapping[str, Any]]]) -> AgreementStats:
    """Statistics of the tallies in ``records`` (robot id -> its records)."""
    by_cycle: dict[int, list[tuple[str | None, int]]] = {}
    for recs in records.values():
        for r in recs:
            t = r.get("T")
            if t is not None:
                by_cycle.setdefault(int(t[0]), []).append((t[1], int(t[2])))
    agreed = split = mixed = fallback = no_play = 0
    adopted: Counter[str] = Counter()
    for tallies in by_cycle.values():
        plays = {a for a, _ in tallies}
        real = {a for a in plays if a is not None}
        if len(plays) == 1:
            agreed += 1
            if real:
                adopted[next(iter(real))] += 1
        elif len(real) > 1:
            split += 1
        else:
            mixed += 1
        if any(a is None and n > 0 for a, n in tallies):
            fallback += 1
        if all(n == 0 for _, n in tallies):
            no_play += 1
    return AgreementStats(len(by_cycle), agreed, split, mixed, fallback, no_play,
                          tuple(sorted(adopted.items())))


@dataclass(frozen=True, slots=True)
class Reassignment:
    """How the survivors of robot ``robot`` (its agent killed; its last command
    answered tick ``last_tick``) took its role over."""

    robot: int
    last_tick: int
    tick: int | None
    """The first tick after ``last_tick`` at which every survivor executes the same
    play and assignment and the dead robot holds no role (``None``: never)."""
    cycles: int | None
    """Decision cycles from the dead robot's last cycle to ``tick``'s."""
    relapses: int
    """Ticks after ``tick`` at which some survivor still gave it a role."""


def reassignment(records: Mapping[int, Sequence[Mapping[str, Any]]], robot: int, last_tick: int,
                 survivors: Iterable[int]) -> Reassignment:
    """Measure the takeover of ``robot``'s role (see :class:`Reassignment`)."""
    alive = sorted(survivors)
    at: dict[int, dict[int, Mapping[str, Any]]] = {}
    for rid in alive:
        for r in records.get(rid, ()):
            if r["n"] > last_tick:
                at.setdefault(int(r["n"]), {})[rid] = r
    first: int | None = None
    relapses = 0
    for n in sorted(at):
        row = at[n]
        if any(robot in r["a"] for r in row.values()):
            if first is not None:
                relapses += 1
            continue
        if first is None and len(row) == len(alive) and \
                len({(r["p"], tuple(r["a"])) for r in row.values()}) == 1:
            first = n
    if first is None:
        return Reassignment(robot, last_tick, None, None, relapses)
    c_first = next(iter(at[first].values()))["c"]
    c_last = last_tick // 2
    for recs in records.values():
        for r in recs:
            if r["n"] == last_tick:
                c_last = int(r["c"])
                break
    return Reassignment(robot, last_tick, first, int(c_first) - c_last, relapses)


def reassignment_bound_cycles(peer_timeout_s: float, decision_rate_hz: float) -> int:
    """The decision cycles within which the survivors of a dead robot run an agreed
    assignment without it, counted from the cycle of its last command:
    ``ceil(peer_timeout_s * rate)`` cycles of silence before it is inactive
    (:class:`~stp.runtime.liveness.PeerLiveness`), plus one because its last beacon is
    heard a control tick after it was sent (two if that frame arrives a tick late),
    one to reach the lowest-id survivor's next tally, where its own assignment
    leaves the dead robot out, and one for the other survivors to adopt that
    proposal (``lowest-id`` agreement) at their next tally: 9 with the defaults
    (0.5 s, 10 Hz)."""
    import math

    return math.ceil(peer_timeout_s * decision_rate_hz - 1e-9) + 4
