"""Tactic state machines and the roles of a play (``docs/checker.md``, "Tactics").

Graphs (:class:`~stp.checker.digraph.DiGraph`) are of one tactic's states over its *live*
transitions. A transition is dead when its guard is unsatisfiable under the domain
constraints (and, per play, under the play's invariant), when it waits for a skill
outcome the state's skill never reports, or when it waits for an event no tactic
emits. A non-terminal state with no transitions, or with self-loops only, is a
*hold* state: it runs its skill until the play ends (intended, never a finding).

The cross-role checks (``starved-role``, ``play-deadlock``, ``waits-for-end``)
search the product of the filled roles' machines: :mod:`stp.checker.product`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

from stp.diagnostics import Related
from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.loader import PRELUDE_DISPLAY

from . import boxform
from .context import Analysis
from .digraph import DiGraph, descendants, shortest_path
from .findings import Finding, make
from .z3fast import And

__all__ = ["check_tactics", "tactic_graph", "dead_transitions", "is_hold", "emitted_events",
           "trigger_text", "team_sizes", "size_witness", "Dead"]


def _own(span: Any) -> bool:
    return span is not None and not str(span.file).startswith(PRELUDE_DISPLAY)


def is_hold(st: r.State) -> bool:
    """A non-terminal state with no transitions or self-loops only."""
    return st.terminal is None and all(t.target == st.name for t in st.transitions)


def emitted_events(res: Any) -> set[str]:
    """Every event some tactic of the program emits."""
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
    emitted = emitted_events(an.res) if emitted is None else emitted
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


def tactic_graph(t: r.Tactic, dead: dict[tuple[str, int], Dead]) -> DiGraph[str]:
    """The tactic's states and live transitions."""
    g: DiGraph[str] = DiGraph()
    for st in t.states:
        g.add_node(st.name)
    for st in t.states:
        for i, tr in enumerate(st.transitions):
            if (st.name, i) not in dead:
                g.add_edge(st.name, tr.target)
    return g


def trigger_text(tr: ir.Trigger) -> str:
    """A trigger as written (``on pass to me``, ``after 2``)."""
    if isinstance(tr, ir.OnSkill):
        return f"on {tr.outcome.value}"
    if isinstance(tr, ir.OnEvent):
        return f"on {tr.event}{' to me' if tr.to_me else ''}"
    if isinstance(tr, ir.OnTimeout):
        return f"after {float(tr.seconds):g}"
    return "when ..."


def check_tactics(an: Analysis, plays: list[r.Play]) -> list[Finding]:
    """``dead-transition``, ``stuck-state``, ``unreachable-state``, ``no-exit`` for
    the user's tactics (the cross-role checks are :mod:`stp.checker.product`'s)."""
    res = an.res
    emitted = emitted_events(res)
    out: list[Finding] = []
    for t in res.tactics.values():
        if not _own(t.span):
            continue
        dead = dead_transitions(an, t, None, emitted)
        out += _tactic_findings(t, dead)
    for play in plays:
        out += _play_guards(an, play, emitted)
    return out


def _tactic_findings(t: r.Tactic, dead: dict[tuple[str, int], Dead],
                     play: str | None = None) -> list[Finding]:
    out: list[Finding] = []
    plays = (play,) if play else ()
    where = f" in `{play}`" if play else ""
    for (sname, i), d in sorted(dead.items()):
        tr = t.state(sname).transitions[i]
        out.append(make("dead-transition", tr.span or t.state(sname).span,
                        f"the transition `{trigger_text(tr.trigger)} -> {tr.target}` of "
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
    reach = descendants(g, t.initial) | {t.initial}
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
            if not (descendants(g, st.name) & ends):
                path = shortest_path(g, t.initial, st.name)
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
                            f"the transition `{trigger_text(tr.trigger)} -> {tr.target}` of "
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


def team_sizes(res: Any, play: r.Play) -> list[int]:
    """The numbers of play robots ``play`` can run with (its range within the team's
    play robots)."""
    outside = {o.robot for o in res.team.outside}
    team_play = len([i for i in range(res.team.own) if i not in outside])
    return list(range(max(1, play.min_robots), min(play.max_robots, team_play) + 1))


def size_witness(an: Analysis, play: r.Play, n: int) -> Any:
    """A state in which ``play`` applies with ``n`` play robots (``None``: none found)."""
    app, size = an.applies(play), an.enc.n_play_robots() == n
    dom, form = an.box_domain(), an.form(play)
    if dom is not None and form is not None:
        # decided exactly off the box form (stp.checker.boxform), without a z3 search
        an.solver.remember((app, size), boxform.applies_with(dom, form, frozenset({n})))
    cond = And(app, size)
    ans = an.guarded("a team-size witness", play.span, (play.name,),
                     lambda: an.solver.find(cond, And(an.applies_robust(play),
                                                         an.enc.n_play_robots() == n)))
    return ans.witness if ans is not None and ans.sat else None
