"""Confirm a consensus finding on its witness pair (``docs/checker.md``, "Witnesses"):
both world states, run through the reference evaluator (exact) and the fast
evaluator, must show the finding, and the two must be states two robots could
hold at one moment (everything not ``sensed`` equal, the sensed values within the
finding's bounds).
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.semantics.fast import compile_expr
from stp.semantics.plays import applicable_plays
from stp.semantics.reference import evaluate, read_binding
from stp.semantics.selection import choose

from .findings import Finding
from .views import ConsensusSettings
from .witness import Witness

__all__ = ["confirm_pair", "CYCLES", "within_bounds"]

CYCLES = 4096
"""Weighted playbooks: the decision cycles searched for one in which the two robots'
choices (team seed 0) are the finding's two votes."""

_TOL = 1e-9


def _settings(f: Finding) -> ConsensusSettings:
    d = f.data["settings"]
    return ConsensusSettings(*(Fraction(str(d[k])) for k in (
        "k", "clock_skew_s", "ball_speed_mps", "robot_speed_mps", "warn_share")))


def within_bounds(res: Resolved, w1: Witness, w2: Witness, st: ConsensusSettings,
                  skew: bool) -> list[str]:
    """What makes the two states impossible at one moment (empty: possible)."""
    out: list[str] = []
    a, b = w1.world, w2.world
    k = st.k
    for sv in res.state.values():
        if not isinstance(sv, r.StateVar):
            continue
        try:
            va, vb = read_binding(a, sv.binding), read_binding(b, sv.binding)
        except Exception:  # noqa: BLE001 - a binding the world model lacks: the evaluators say so
            continue
        err = sv.sensed_error
        if err is None:
            if va != vb:
                out.append(f"`{sv.name}` differs but is not sensed")
            continue
        if isinstance(va, tuple):
            pairs = list(zip(va, vb, strict=True))
        elif isinstance(va, int | float) and not isinstance(va, bool):
            pairs = [(va, vb)]
        else:
            continue
        bound = float(2 * k * err)
        if sv.binding == "ball.pos" and skew:
            bound += float(st.ball_travel_m)
        for x, y in pairs:
            if abs(float(x) - float(y)) > bound + _TOL:
                out.append(f"`{sv.name}` differs by more than {bound:g}")
    if a.own != b.own:
        out.append("our robots differ (they are shared)")
    err_o = res.team.opponent_error
    for oa, ob in zip(a.opponents, b.opponents, strict=True):
        if (oa.active, oa.has_ball, oa.vel, oa.heading) != (ob.active, ob.has_ball, ob.vel,
                                                            ob.heading):
            out.append(f"opponent {oa.id} differs in more than its position")
        bound = 0.0 if err_o is None else float(2 * k * err_o + (st.robot_travel_m if skew
                                                                  else 0))
        if any(abs(p - q) > bound + _TOL for p, q in zip(oa.pos, ob.pos, strict=True)):
            out.append(f"opponent {oa.id} is further apart than {bound:g}")
    if (a.possession, a.game) != (b.possession, b.game):
        out.append("possession or game state differ (they are shared)")
    if dict(w1.facts) != dict(w2.facts):
        out.append("free predicates differ")
    return out


def _cands(res: Resolved, pb: r.Playbook, w: Witness, exact: bool) -> list[str]:
    return applicable_plays(res, pb, w.context(), exact=exact)


def _invariant(res: Resolved, name: str, w: Witness, exact: bool) -> bool:
    e = res.plays[name].invariant
    ctx = w.context()
    return bool(evaluate(e, ctx) if exact else compile_expr(e)(ctx))


def _votes(res: Resolved, f: Finding, w1: Witness, w2: Witness, exact: bool) -> list[str]:
    pb = res.playbooks[f.data["playbook"]]
    v1, v2 = f.data["votes"]
    ws = (w1, w2)
    running = f.data.get("running")
    c1, c2 = _cands(res, pb, w1, exact), _cands(res, pb, w2, exact)
    out: list[str] = []
    if running is not None:
        keeper = 0 if v1 == running else 1
        if not _invariant(res, running, ws[keeper], exact):
            out.append(f"robot {keeper + 1} cannot keep `{running}` (its invariant fails)")
        if _invariant(res, running, ws[1 - keeper], exact):
            out.append(f"robot {2 - keeper}'s invariant of `{running}` holds")
        cands = (c1, c2)[1 - keeper]
        want = (v1, v2)[1 - keeper]
        if pb.selection == ir.SelectionMode.PRIORITY:
            got = choose(pb, cands, current=None, keep=False, seed=0, cycle=0)
            if got != want:
                out.append(f"robot {2 - keeper} selects {got!r}, not {want!r}")
        elif not any(choose(pb, cands, current=None, keep=False, seed=0, cycle=c) == want
                     for c in range(CYCLES)):
            out.append(f"robot {2 - keeper} never selects {want!r}")
        return out
    if pb.selection == ir.SelectionMode.PRIORITY:
        g1 = choose(pb, c1, current=None, keep=False, seed=0, cycle=0)
        g2 = choose(pb, c2, current=None, keep=False, seed=0, cycle=0)
        if (g1, g2) != (v1, v2):
            out.append(f"the robots select {g1!r} and {g2!r}, not {v1!r} and {v2!r}")
        return out
    if sorted(c1) == sorted(c2):
        out.append("the two robots' candidate sets are the same")
        return out
    if not any(choose(pb, c1, current=None, keep=False, seed=0, cycle=c) == v1 and
               choose(pb, c2, current=None, keep=False, seed=0, cycle=c) == v2
               for c in range(CYCLES)):
        out.append(f"no cycle in {CYCLES} in which the robots choose {v1!r} and {v2!r}")
    return out


def _chatter(res: Resolved, f: Finding, w1: Witness, w2: Witness, exact: bool) -> list[str]:
    from stp.semantics.plays import applicable, play_robots

    name = f.plays[0]
    out: list[str] = []
    ctx = w1.context()
    if not applicable(res.plays[name], len(play_robots(res, ctx.world)), ctx, exact=exact):
        out.append(f"`{name}` does not apply in the first state")
    if _invariant(res, name, w2, exact):
        out.append(f"the invariant of `{name}` holds in the second state")
    return out


def _nudged(w: Witness, dx: float, dy: float) -> Witness:
    b = w.world.ball
    return replace(w, world=replace(w.world, ball=replace(b, pos=(b.pos[0] + dx,
                                                                  b.pos[1] + dy))))


def confirm_pair(res: Resolved, f: Finding, nudge_m: float = 0.0) -> list[str]:
    """What of the finding its witness pair does not show (both evaluators); with
    ``nudge_m``, also with both balls moved that far each way, unless the pair is on
    a boundary."""
    if f.pair is None:
        return ["no witness pair"]
    w1, w2 = f.pair
    skew = f.check == "consensus-fragility"
    problems = [f"not one moment: {p}" for p in within_bounds(res, w1, w2, _settings(f), skew)]
    shifts: list[tuple[str, Any]] = [("", (0.0, 0.0))]
    if nudge_m and not w1.boundary_only:
        shifts += [(f" (balls nudged {dx:+g}, {dy:+g})", (dx, dy)) for dx, dy in
                   ((nudge_m, 0), (-nudge_m, 0), (0, nudge_m), (0, -nudge_m))]
    for label, (dx, dy) in shifts:
        a, b = (_nudged(w1, dx, dy), _nudged(w2, dx, dy)) if (dx or dy) else (w1, w2)
        for exact in (True, False):
            ev = "reference" if exact else "fast"
            got = (_votes if skew else _chatter)(res, f, a, b, exact)
            problems += [f"{p} by the {ev} evaluator{label}" for p in got]
    return problems
