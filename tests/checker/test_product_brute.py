"""Brute force (issue 8, section 9): on generated small plays with their own tactics,
every tactic verdict (``dead-transition``, ``stuck-state``, ``unreachable-state``,
``no-exit``) and every cross-role verdict (``starved-role``, ``play-deadlock``,
``waits-for-end``, with the shortest trace) agrees with an explicit search written
here from the generator's own description of the play (:mod:`stp.testing.
tactic_strategies`), following ``docs/semantics.md`` directly: the full product of
positions and latched flags, without any reduction."""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from stp.checker.context import Analysis
from stp.checker.fsm import check_tactics
from stp.checker.product import check_cross_roles
from stp.lang.loader import compile_text
from stp.testing.tactic_strategies import (
    GUARDS,
    SKILLS,
    PlaySpec,
    StateSpec,
    TacticSpec,
    play_specs,
    render,
)

CROSS = ("starved-role", "play-deadlock", "waits-for-end")
TACTIC = ("dead-transition", "stuck-state", "unreachable-state", "no-exit")
TEAM = 5  # tu: 5 play robots


# ------------------------------------------------------------------ the oracle: tactics

def _emitted(spec: PlaySpec) -> set[str]:
    return {e for t in spec.tactics for s in t.states for e, _to in s.emits}


def _dead(spec: PlaySpec, s: StateSpec, trig: str, in_play: bool) -> bool:
    if trig in ("on succeeded", "on failed"):
        return s.skill is None or trig[3:] not in SKILLS[s.skill]
    if trig.startswith("on "):
        return trig.split()[1] not in _emitted(spec)
    if trig.startswith("when "):
        anywhere, with_inv = GUARDS[trig[5:]]
        return not (with_inv if in_play and spec.invariant == "ourBall" else anywhere)
    return False  # after


def _tactic_oracle(spec: PlaySpec) -> set[tuple[str, str, bool]]:
    out: set[tuple[str, str, bool]] = set()
    used = {t for seq in spec.roles for t, _m in seq}
    for t in spec.tactics:
        by = {s.name: s for s in t.states}
        live: dict[str, list[str]] = {s.name: [] for s in t.states}
        stuck = set()
        for s in t.states:
            for i, (trig, tgt) in enumerate(s.transitions):
                if _dead(spec, s, trig, False):
                    out.add(("dead-transition", f"{t.name}.{s.name}.{i}", False))
                else:
                    live[s.name].append(tgt)
                if (t.name in used and any(tr.startswith("when ") for st_ in t.states
                                           for tr, _ in st_.transitions)
                        and _dead(spec, s, trig, True) and not _dead(spec, s, trig, False)):
                    out.add(("dead-transition", f"{t.name}.{s.name}.{i}", True))
            if (s.terminal is None and any(tg != s.name for _tr, tg in s.transitions)
                    and not live[s.name]):
                stuck.add(s.name)
                out.add(("stuck-state", f"{t.name}.{s.name}", False))
        g = nx.DiGraph()
        g.add_nodes_from(by)
        g.add_edges_from((a, b) for a, bs in live.items() for b in bs)
        init = t.states[0].name
        reach = {init} | nx.descendants(g, init)
        for s in t.states:
            if s.name not in reach:
                out.add(("unreachable-state", f"{t.name}.{s.name}", False))
        terms = {s.name for s in t.states if s.terminal}
        holds = {s.name for s in t.states
                 if s.terminal is None and all(tg == s.name for _tr, tg in s.transitions)}
        if terms:
            for s in t.states:
                if s.name in reach and s.name not in terms | holds | stuck and \
                        not nx.descendants(g, s.name) & (terms | holds):
                    out.add(("no-exit", f"{t.name}.{s.name}", False))
    return out


# ------------------------------------------------------------------ the oracle: the product

Flag = tuple[str, int]
PState = tuple[tuple[tuple[int, str], ...], frozenset[Flag]]


@dataclass
class _Product:
    spec: PlaySpec
    n: int
    graph: nx.DiGraph
    depth: dict[PState, int]
    init: list[PState]
    sent: set[Flag]


def _tac(spec: PlaySpec, name: str) -> dict[str, StateSpec]:
    return {s.name: s for s in next(t for t in spec.tactics if t.name == name).states}


def _enter(spec: PlaySpec, role: int, n: int, k: int, name: str) -> list[tuple[tuple[int, str],
                                                                               frozenset[Flag]]]:
    """Entering state ``name`` of the role's ``k``-th tactic: (position, flags set)."""
    seq = spec.roles[role]
    filled = range(n)
    s = _tac(spec, seq[k][0])[name]
    fixed: set[Flag] = set()
    decide: list[str] = []
    for e, to in s.emits:
        if to is None:
            fixed |= {(e, i) for i in filled}
        elif to == "mate":
            if seq[k][1] < n:
                fixed.add((e, seq[k][1]))
        else:
            decide.append(e)
    alts = [frozenset(fixed)]
    if decide:
        alts = [frozenset(fixed | {(e, who) for e in decide} if who is not None else fixed)
                for who in [*[i for i in filled if i != role], None]]
    if s.terminal is not None and k + 1 < len(seq):
        nxt = seq[k + 1][0]
        first = next(t for t in spec.tactics if t.name == nxt).states[0].name
        return [(p, a | b) for a in alts for p, b in _enter(spec, role, n, k + 1, first)]
    return [((k, name), a) for a in alts]


def _moves(spec: PlaySpec, role: int, n: int, pos: tuple[int, str]
           ) -> list[tuple[str, str | None, tuple[int, str], frozenset[Flag]]]:
    """(trigger, event consumed, position entered, flags set) per live transition."""
    k, name = pos
    s = _tac(spec, spec.roles[role][k][0])[name]
    if s.terminal is not None:
        return []
    out = []
    for trig, tgt in s.transitions:
        if _dead(spec, s, trig, True):
            continue
        ev = trig.split()[1] if trig.startswith("on ") and trig not in (
            "on succeeded", "on failed") else None
        for p, fl in _enter(spec, role, n, k, tgt):
            out.append((trig, ev, p, fl))
    return out


def _explore(spec: PlaySpec, n: int) -> _Product:
    g = nx.DiGraph()
    depth: dict[PState, int] = {}
    sent: set[Flag] = set()
    starts = [_enter(spec, i, n, 0, _first(spec, i)) for i in range(n)]
    init = []
    for combo in itertools.product(*starts):
        st0: PState = (tuple(p for p, _ in combo), frozenset().union(*(f for _, f in combo)))
        sent |= st0[1]
        if st0 not in depth:
            depth[st0] = 0
            init.append(st0)
            g.add_node(st0)
    todo = deque(init)
    while todo:
        cur = todo.popleft()
        pos, flags = cur
        for i in range(n):
            for trig, ev, p, fl in _moves(spec, i, n, pos[i]):
                if ev is not None and (ev, i) not in flags:
                    continue
                rest = flags - {(ev, i)} if ev is not None else flags
                nxt: PState = ((*pos[:i], p, *pos[i + 1:]), rest | fl)
                sent |= fl
                # one edge per pair of states, with every (role, trigger) that takes it
                # (two transitions of one state, `on e` and `on e to me`, may lead to
                # the same state)
                if g.has_edge(cur, nxt):
                    g.edges[cur, nxt]["steps"].add((i, trig))
                else:
                    g.add_edge(cur, nxt, steps={(i, trig)})
                if nxt not in depth:
                    depth[nxt] = depth[cur] + 1
                    todo.append(nxt)
    return _Product(spec, n, g, depth, init, sent)


def _first(spec: PlaySpec, role: int) -> str:
    t = spec.roles[role][0][0]
    return next(x for x in spec.tactics if x.name == t).states[0].name


def _waiting(spec: PlaySpec, role: int, n: int, pos: tuple[int, str]) -> set[str] | None:
    """The events the role waits for at ``pos`` (``None``: it does not wait there)."""
    leave = [(ev, p) for _t, ev, p, _f in _moves(spec, role, n, pos) if p != pos]
    if not leave or any(ev is None for ev, _p in leave):
        return None
    return {ev for ev, _p in leave if ev is not None}


def _stuck(prod: _Product) -> dict[tuple[int, tuple[int, str]], tuple[int, PState]]:
    """(role, position) -> (depth, a shallowest state where the role is left waiting)."""
    out: dict[tuple[int, tuple[int, str]], tuple[int, PState]] = {}
    rev = prod.graph.reverse(copy=True)
    for j in range(prod.n):
        for w in {s[0][j] for s in prod.depth}:
            ev = _waiting(prod.spec, j, prod.n, w)
            if ev is None:
                continue
            good = [s for s in prod.depth if s[0][j] == w and any((e, j) in s[1] for e in ev)]
            rev.add_node("SRC")
            rev.add_edges_from(("SRC", s) for s in good)
            can = nx.descendants(rev, "SRC")
            rev.remove_node("SRC")
            for s, d in prod.depth.items():
                if s[0][j] == w and s not in can and ((j, w) not in out or d < out[(j, w)][0]):
                    out[(j, w)] = (d, s)
    return out


def _cross_oracle(spec: PlaySpec) -> tuple[set[tuple[str, str, int]],
                                           dict[tuple[str, int], set[int]], dict[int, _Product]]:
    """(check, role.Tactic.state, team size) for every role left waiting; per
    (role.Tactic.state, team size), the shortest depth of each position of that name
    (two when the role's sequence repeats the tactic); and the products."""
    ends = spec.timeout is not None or spec.invariant == "ourBall"
    out = set()
    depth = {}
    prods = {}
    for n in range(spec.robots[0], min(spec.robots[1], TEAM) + 1):
        prod = prods[n] = _explore(spec, n)
        for (j, w), (d, _s) in _stuck(prod).items():
            where = f"r{j}.{spec.roles[j][w[0]][0]}.{w[1]}"
            ev = _waiting(spec, j, n, w) or set()
            never = not any((e, j) in prod.sent for e in ev)
            check = "play-deadlock" if not ends else ("starved-role" if never else "waits-for-end")
            out.add((check, where, n))
            # a role whose sequence repeats a tactic has two positions of one name
            # (`T0.s0` of its first and of its second `T0`): one depth per position
            depth.setdefault((where, n), set()).add(d)
    return out, depth, prods


def _replay(prod: _Product, trace: Iterable[dict[str, object]]) -> bool:
    """The checker's trace is a path of the oracle's product."""
    steps = list(trace)
    starts = [s for s in steps if s["event"] is None]
    moves = steps[len(starts):]
    names = [f"r{i}" for i in range(prod.n)]
    cur = [s for s in prod.init
           if [f"{prod.spec.roles[i][p[0]][0]}.{p[1]}" for i, p in enumerate(s[0])]
           == [f"{x['tactic']}.{x['state']}" for x in starts]]
    for mv in moves:
        role = names.index(str(mv["role"]))
        nxt = []
        for s in cur:
            for t in prod.graph.successors(s):
                p = t[0][role]
                same = any(i == role and (trig == mv["event"] or (
                    mv["event"] == "when ..." and trig.startswith("when ")))
                    for i, trig in prod.graph.edges[s, t]["steps"])
                if same and \
                        f"{prod.spec.roles[role][p[0]][0]}.{p[1]}" == f"{mv['tactic']}.{mv['state']}":
                    nxt.append(t)
        cur = nxt
    return bool(cur)


# ------------------------------------------------------------------ the checker's verdicts

def _checker(spec: PlaySpec, reduce: bool | None) -> tuple[set[tuple[str, str, bool]], list]:
    cr = compile_text(render(spec), "gen.stp")
    assert cr.ok, cr.render_diagnostics()
    an = Analysis(cr.resolved)
    play = cr.resolved.plays["Gen"]
    tac = {(f.check, f.key, bool(f.plays)) for f in check_tactics(an, [play])
           if f.check in TACTIC}
    return tac, check_cross_roles(an, play, reduce=reduce)


def _cross_set(findings: list) -> set[tuple[str, str, int]]:
    out = set()
    for f in findings:
        if f.check == "play-deadlock":
            for w in f.data["waiting"]:
                for n in f.data["team_sizes"]:
                    out.add((f.check, f"{w['role']}.{w['state']}", n))
        else:
            for n in f.data["team_sizes"]:
                out.add((f.check, f"{f.data['role']}.{f.data['state']}", n))
    return out


_SETTINGS = settings(max_examples=60, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


_S = StateSpec

# found by Hypothesis on main: r0's sequence `T0(r0), T0(r0)` has `T0.s0` twice. With 2
# robots, r0 is left waiting in the first `T0.s0` at the start (r1's decision sent it
# nothing) and in the second after one move; the oracle kept whichever position it met
# last (an order of a set of strings, so it varied with the hash seed) and wanted 1 move
# where the checker's trace of 0 is the shortest
_REPEATED_TACTIC = PlaySpec(
    tactics=(TacticSpec("T0", (_S("s0", None, "stop()", (("e1", "decide"),), (("on e1", "s1"),)),
                               _S("s1", "success", None, (), ()))),
             TacticSpec("T1", (_S("s0", None, "stop()", (), ()),
                               _S("s1", "success", None, (), ())))),
    roles=((("T0", 0), ("T0", 0)), (("T0", 0),), (("T0", 0),)),
    robots=(1, 2), invariant="ourBall", timeout=20)

# and the checker's side of it: r0 is left waiting in the first `T0.s0` only after r1
# fails three times (3 moves), in the second after r1 sends `e0` and r0 takes it (2
# moves); the checker reported the first position's trace, not the shortest to `T0.s0`
_REPEATED_TACTIC_DEEP = PlaySpec(
    tactics=(
        TacticSpec("T0", (_S("s0", None, "block()", (), (("on e0", "s1"),)),
                          _S("s1", "success", None, (), ()))),
        TacticSpec("T1", (
            _S("s0", None, "receive_pass()", (), (("on succeeded", "s1"), ("on failed", "s2"))),
            _S("s1", None, "block()", (("e0", "mate"),), ()),
            _S("s2", None, "receive_pass()", (), (("on succeeded", "s1"), ("on failed", "s3"))),
            _S("s3", None, "receive_pass()", (), (("on succeeded", "s1"), ("on failed", "s4"))),
            _S("s4", "success", None, (), ())))),
    roles=((("T0", 1), ("T0", 1)), (("T1", 0),)), robots=(2, 2), invariant="ourBall", timeout=20)


@_SETTINGS
@given(play_specs(max_roles=3, max_states=4, max_events=2))
@example(_REPEATED_TACTIC)
@example(_REPEATED_TACTIC_DEEP)
def test_verdicts_agree_with_the_explicit_product(spec: PlaySpec) -> None:
    tac, cross = _checker(spec, None)
    assert tac == _tactic_oracle(spec)
    want, depth, prods = _cross_oracle(spec)
    # every (role, state, size) left waiting is reported, under the right check
    assert _cross_set(cross) == want
    for f in cross:
        n = f.data["trace_team_size"]
        assert _replay(prods[n], f.trace), f.trace
        moves = sum(1 for s in f.trace if s["event"] is not None)
        if not f.data["reduced"]:
            if f.check == "play-deadlock":
                # per set W: the shortest to where one of its positions is left waiting
                keys = [(f"{w['role']}.{w['state']}", n) for w in f.data["waiting"]]
                assert moves in set().union(*(depth[k] for k in keys)), (moves, keys, depth)
            else:
                # the shortest to where the role is left waiting in the state it names
                key = (f"{f.data['role']}.{f.data['state']}", n)
                assert moves == min(depth[key]), (moves, key, depth)


@_SETTINGS
@given(play_specs(max_roles=3, max_states=4, max_events=2))
def test_partial_order_reduction_keeps_every_verdict(spec: PlaySpec) -> None:
    _tac, full = _checker(spec, False)
    _tac2, reduced = _checker(spec, True)
    assert _cross_set(full) == _cross_set(reduced)
    _want, _depth, prods = _cross_oracle(spec)
    for f in reduced:
        assert _replay(prods[f.data["trace_team_size"]], f.trace)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000))
def test_larger_plays_agree(seed: int) -> None:
    import random

    from stp.testing.tactic_strategies import random_spec

    spec = random_spec(random.Random(seed), roles=3, states=5, events=2)
    want, _depth, _prods = _cross_oracle(spec)
    _tac, cross = _checker(spec, True)
    assert _cross_set(cross) == want


def test_a_trace_through_one_of_two_parallel_transitions_replays() -> None:
    # found by Hypothesis in a fresh clone: `on e0` and `on e0 to me` both lead from
    # s0 to s1; the oracle kept only one of the two triggers per pair of states
    spec = PlaySpec(
        tactics=(TacticSpec(name="T0", states=(
            StateSpec(name="s0", terminal=None, skill="stop()", emits=(("e0", None),),
                      transitions=(("on e0", "s1"), ("on e0 to me", "s1"),
                                   ("on succeeded", "s0"))),
            StateSpec(name="s1", terminal=None, skill="stop()", emits=(("e0", "decide"),),
                      transitions=(("on e0", "s0"),)))),),
        roles=((("T0", 0),),), robots=(1, 1), invariant="ourBall", timeout=20)
    test_partial_order_reduction_keeps_every_verdict.hypothesis.inner_test(spec)  # type: ignore[attr-defined]
