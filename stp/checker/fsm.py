"""Tactic state machines and the roles of a play (``docs/checker.md``, "Tactics").

Graphs are networkx ``DiGraph``s of one tactic's states over its *live*
transitions. A transition is dead when its guard is unsatisfiable under the domain
constraints (and, per play, under the play's invariant), when it waits for a skill
outcome the state's skill never reports, or when it waits for an event no tactic
emits. A non-terminal state with no transitions, or with self-loops only, is a
*hold* state: it runs its skill until the play ends (intended, never a finding).

The cross-role check ``starved-role`` reads ``docs/semantics.md``, "Events":
events are latched; an event without argument is addressed to every role; a
role-valued decision returns a filled role other than the caller (or none); an
emit to none or to an unfilled role is dropped. ``on e`` takes an ``e`` addressed
to the role or broadcast; ``on e to me`` one addressed to it (a broadcast addresses
every filled role, so both wait for the same sends).
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import networkx as nx
import z3

from stp.diagnostics import Related
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.loader import PRELUDE_DISPLAY

from .context import Analysis
from .findings import Finding, make

__all__ = ["check_tactics", "tactic_graph", "dead_transitions", "is_hold"]


def _own(span: Any) -> bool:
    return span is not None and not str(span.file).startswith(PRELUDE_DISPLAY)


def is_hold(st: r.State) -> bool:
    """A non-terminal state with no transitions or self-loops only."""
    return st.terminal is None and all(t.target == st.name for t in st.transitions)


def _emitted(res: Any) -> set[str]:
    return {em.event for t in res.tactics.values() for st in t.states for em in st.emits}


@dataclass(frozen=True, slots=True)
class Dead:
    """Why a transition is dead."""

    state: str
    index: int
    reason: str


def dead_transitions(an: Analysis, t: r.Tactic, invariant: r.Expr | None = None,
                     emitted: set[str] | None = None) -> dict[tuple[str, int], Dead]:
    """The dead transitions of ``t`` by ``(state, index)``."""
    emitted = _emitted(an.res) if emitted is None else emitted
    out: dict[tuple[str, int], Dead] = {}
    inv = [an.enc.expr(invariant)] if invariant is not None else []
    for st in t.states:
        for i, tr in enumerate(st.transitions):
            trig = tr.trigger
            reason = None
            if isinstance(trig, ir.OnSkill):
                if st.action is None:
                    reason = f"the state runs no skill, so `on {trig.outcome.value}` never fires"
                elif trig.outcome not in st.action.outcomes:
                    said = ", ".join(sorted(o.value for o in st.action.outcomes)) or "none"
                    reason = (f"`{st.action.skill}` never reports {trig.outcome.value} "
                              f"(its outcomes: {said})")
            elif isinstance(trig, ir.OnEvent):
                if trig.event not in emitted:
                    reason = f"no tactic emits `{trig.event}`"
            elif isinstance(trig, ir.WhenCond) and tr.condition is not None:
                cond = an.enc.expr(tr.condition)
                ok = an.guarded(f"the guard of {t.name}.{st.name}", tr.span, (),
                                functools.partial(an.solver.sat, cond, *inv))
                if ok is False:
                    reason = ("its guard can never hold" if not inv
                              else "its guard can never hold while the play's invariant holds")
            if reason is not None:
                out[(st.name, i)] = Dead(st.name, i, reason)
    return out


def tactic_graph(t: r.Tactic, dead: dict[tuple[str, int], Dead]) -> nx.DiGraph:
    """The tactic's states and live transitions (edge attribute ``trigger``)."""
    g = nx.DiGraph()
    for st in t.states:
        g.add_node(st.name)
    for st in t.states:
        for i, tr in enumerate(st.transitions):
            if (st.name, i) not in dead and not g.has_edge(st.name, tr.target):
                g.add_edge(st.name, tr.target, trigger=_trig(tr.trigger))
    return g


def _trig(tr: ir.Trigger) -> str:
    if isinstance(tr, ir.OnSkill):
        return f"on {tr.outcome.value}"
    if isinstance(tr, ir.OnEvent):
        return f"on {tr.event}{' to me' if tr.to_me else ''}"
    if isinstance(tr, ir.OnTimeout):
        return f"after {float(tr.seconds):g}"
    return "when ..."


def check_tactics(an: Analysis, plays: list[r.Play]) -> list[Finding]:
    """``dead-transition``, ``stuck-state``, ``unreachable-state``, ``no-exit`` for
    the user's tactics, and ``starved-role`` for the user's plays."""
    res = an.res
    emitted = _emitted(res)
    out: list[Finding] = []
    for t in res.tactics.values():
        if not _own(t.span):
            continue
        dead = dead_transitions(an, t, None, emitted)
        out += _tactic_findings(t, dead)
    for play in plays:
        out += _play_guards(an, play, emitted)
        out += _starved(an, play, emitted)
    return out


def _tactic_findings(t: r.Tactic, dead: dict[tuple[str, int], Dead],
                     play: str | None = None) -> list[Finding]:
    out: list[Finding] = []
    plays = (play,) if play else ()
    where = f" in `{play}`" if play else ""
    for (sname, i), d in sorted(dead.items()):
        tr = t.state(sname).transitions[i]
        out.append(make("dead-transition", tr.span or t.state(sname).span,
                        f"the transition `{_trig(tr.trigger)} -> {tr.target}` of "
                        f"`{t.name}.{sname}` can never fire{where}: {d.reason}",
                        plays=plays, key=f"{t.name}.{sname}.{i}"))
    g = tactic_graph(t, dead)
    stuck = set()
    for st in t.states:
        if st.terminal is None and any(tr.target != st.name for tr in st.transitions) and \
                all((st.name, i) in dead for i in range(len(st.transitions))):
            stuck.add(st.name)
            out.append(make("stuck-state", st.span,
                            f"`{t.name}.{st.name}` is stuck{where}: all its transitions are dead",
                            plays=plays, key=f"{t.name}.{st.name}"))
    reach = nx.descendants(g, t.initial) | {t.initial}
    for st in t.states:
        if st.name not in reach:
            out.append(make("unreachable-state", st.span,
                            f"`{t.name}.{st.name}` can never be reached from `{t.initial}`{where}",
                            plays=plays, key=f"{t.name}.{st.name}"))
    terminals = {st.name for st in t.states if st.terminal is not None}
    holds = {st.name for st in t.states if is_hold(st)}
    if terminals:
        ends = terminals | holds
        for st in t.states:
            if st.name not in reach or st.name in ends or st.name in stuck:
                continue
            if not (nx.descendants(g, st.name) & ends):
                path = nx.shortest_path(g, t.initial, st.name)
                out.append(make(
                    "no-exit", st.span,
                    f"from `{t.name}.{st.name}` no terminal state can be reached{where} "
                    "(a livelock)", plays=plays,
                    trace=tuple({"state": s} for s in path), key=f"{t.name}.{st.name}"))
    return out


def _play_guards(an: Analysis, play: r.Play, emitted: set[str]) -> list[Finding]:
    """Guards dead under this play's invariant only (dead everywhere is reported once,
    for the tactic)."""
    out: list[Finding] = []
    for t in _play_tactics(an, play):
        base = dead_transitions(an, t, None, emitted)
        extra = {k: v for k, v in dead_transitions(an, t, play.invariant, emitted).items()
                 if k not in base}
        for (sname, i), d in sorted(extra.items()):
            tr = t.state(sname).transitions[i]
            out.append(make("dead-transition", tr.span or play.span,
                            f"the transition `{_trig(tr.trigger)} -> {tr.target}` of "
                            f"`{t.name}.{sname}` can never fire in `{play.name}`: {d.reason}",
                            plays=(play.name,), key=f"{t.name}.{sname}.{i}",
                            related=(Related(play.span, f"`{play.name}` runs `{t.name}`"),)))
    return out


def _play_tactics(an: Analysis, play: r.Play) -> list[r.Tactic]:
    seen: dict[str, r.Tactic] = {}
    for role in play.roles:
        for call in role.tactics:
            t = an.res.tactics.get(call.tactic)
            if t is not None and any(isinstance(tr.trigger, ir.WhenCond)
                                     for st in t.states for tr in st.transitions):
                seen.setdefault(t.name, t)
    return list(seen.values())


# ---------------------------------------------------------------------------------------
# starved-role


@dataclass(frozen=True, slots=True)
class _Reach:
    """The states a role can reach: (tactic index, tactic, state name) -> path."""

    paths: dict[tuple[int, str], list[tuple[str, str]]]


def _role_reach(an: Analysis, role: r.Role, emitted: set[str]
                ) -> list[tuple[r.TacticCall, r.Tactic, set[str], nx.DiGraph]]:
    """The role's tactics in sequence with their reachable states (a later tactic
    only when the earlier one can reach a success state)."""
    out = []
    for call in role.tactics:
        t = an.res.tactics[call.tactic]
        dead = dead_transitions(an, t, None, emitted)
        g = tactic_graph(t, dead)
        reach = nx.descendants(g, t.initial) | {t.initial}
        out.append((call, t, reach, g))
        if not any(t.state(s).terminal == ir.TerminalKind.SUCCESS for s in reach):
            break
    return out


def _addressees(em: r.Emit, st: r.State, call: r.TacticCall, sender: int,
                filled: set[int]) -> set[int] | None:
    """The filled role indices ``em`` can reach (``None``: every role)."""
    to = em.to
    if to is None:
        return None
    if isinstance(to, r.Local):
        if to.kind == r.LocalKind.BINDING:
            for b in st.bindings:
                if b.name == to.name:
                    to = b.value
                    break
        elif to.kind == r.LocalKind.PARAM:
            for a in call.args:
                if a.param == to.name:
                    to = a.value
                    break
    if isinstance(to, r.RoleValue):
        return {to.index} & filled
    if isinstance(to, r.Decision):
        return filled - {sender}
    return set(filled)


def _starved(an: Analysis, play: r.Play, emitted: set[str]) -> list[Finding]:
    res = an.res
    outside = {o.robot for o in res.team.outside}
    team_play = len([i for i in range(res.team.own) if i not in outside])
    sizes = [n for n in range(max(1, play.min_robots), min(play.max_robots, team_play) + 1)]
    reach = {role.index: _role_reach(an, role, emitted) for role in play.roles}
    starved: dict[tuple[int, str, str], list[int]] = {}
    for n in sizes:
        filled = {role.index for role in play.roles[:n]}
        # what each event can reach: event -> set of addressed role indices (None: all)
        sends: dict[str, set[int]] = {}
        for role in play.roles[:n]:
            for call, t, states, _g in reach[role.index]:
                for sname in states:
                    st = t.state(sname)
                    for em in st.emits:
                        to = _addressees(em, st, call, role.index, filled)
                        sends.setdefault(em.event, set()).update(filled if to is None else to)
        for role in play.roles[:n]:
            for _call, t, states, g in reach[role.index]:
                for sname in sorted(states):
                    st = t.state(sname)
                    live = [tr for tr in st.transitions if g.has_edge(st.name, tr.target)
                            and tr.target != st.name]
                    if st.terminal is not None or not live or not all(
                            isinstance(tr.trigger, ir.OnEvent) for tr in live):
                        continue
                    can = False
                    for tr in live:
                        trig = tr.trigger
                        assert isinstance(trig, ir.OnEvent)
                        got = sends.get(trig.event, set())
                        # docs/semantics.md, "Events": `on e` and `on e to me` both
                        # take only an event addressed to the role (or broadcast)
                        if role.index in got:
                            can = True
                    if not can:
                        starved.setdefault((role.index, t.name, sname), []).append(n)
    out: list[Finding] = []
    for (idx, tname, sname), ns in sorted(starved.items()):
        role = play.roles[idx]
        t = res.tactics[tname]
        g = next(gr for _c, tt, _s, gr in reach[idx] if tt.name == tname)
        path = nx.shortest_path(g, t.initial, sname)
        waits = sorted({_trig(tr.trigger) for tr in t.state(sname).transitions
                        if tr.target != sname})
        trace = tuple({"role": role.name, "tactic": tname, "state": s,
                       "event": (g.edges[path[k - 1], s]["trigger"] if k else None)}
                      for k, s in enumerate(path))
        wit = _size_witness(an, play, ns[0])
        out.append(make(
            "starved-role", role.span or play.span,
            f"in `{play.name}` with {_sizes(ns)} play robots, role `{role.name}` can reach "
            f"`{tname}.{sname}`, which waits only for {', '.join(f'`{w}`' for w in waits)}, "
            "and no filled role sends it that event",
            plays=(play.name,), trace=trace, witness=wit,
            notes=tuple(f"step {k}: {step['role']} in {step['tactic']}.{step['state']}"
                        + (f" ({step['event']})" if step["event"] else "")
                        for k, step in enumerate(trace)),
            data={"team_sizes": ns, "role": role.name, "state": f"{tname}.{sname}"},
            key=f"{role.name}.{tname}.{sname}"))
    return out


def _sizes(ns: Iterable[int]) -> str:
    lst = list(ns)
    return ", ".join(map(str, lst)) if len(lst) < 3 else f"{lst[0]}..{lst[-1]}"


def _size_witness(an: Analysis, play: r.Play, n: int) -> Any:
    cond = z3.And(an.applies(play), an.enc.n_play_robots() == n)
    ans = an.guarded("a team-size witness", play.span, (play.name,),
                     lambda: an.solver.find(cond, z3.And(an.applies_robust(play),
                                                         an.enc.n_play_robots() == n)))
    return ans.witness if ans is not None and ans.sat else None
