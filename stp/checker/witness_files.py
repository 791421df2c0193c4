"""Witnesses as simulator set-up files (``stp lint --witnesses DIR``;
``docs/checker.md``, "Witnesses you can watch").

:func:`setup_for` turns a finding's witness into a set-up (JSON data in the format
of ``docs/simulator.md``, "Set-up files") together with the robots it leaves free;
:func:`setup_for_pair` does the same for two robots that hold different world
models at the same moment (a consensus pair: robot A believes witness A, robot B
witness B; the truth is A's but for the ball, placed near both). Each set-up names
its playbook and says what ``stp sim --setup F --confirm`` must see (``expect``),
computed with the reference evaluator on the witness (``docs/semantics.md``):

- the finding's plays apply or not, as the witness says, on every robot's model;
- in priority mode the team runs the first applicable play of the playbook, or its
  default play (``null``: none) when none applies; in weights mode, only when at
  most one applies;
- ``invariant-not-implied``: the adopted play's invariant fails at once;
- ``transient-gap``: at the start (timers just started) nothing applies, and once
  the hold timers have run out the settled plays apply;
- a pair: each robot votes as its own model says.

The set-up's world is the witness: ball, possession, game state, active flags,
robots where the witness puts them; free robots are moved to valid places by
:func:`stp.sim.setup_write.place_validly`. Sensing is ``ideal`` (each robot's world
model is the witness, or its own for a pair), opponents stand still (``idle``) and
hold timers have run out (``run_out``; per predicate for transient witnesses).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.semantics.plays import applicable_plays
from stp.semantics.reference import evaluate
from stp.world import RobotState, WorldState

from .findings import Finding
from .witness import Witness

__all__ = ["SetupData", "setup_for", "setup_for_pair", "playbook_for", "file_name",
           "relative_path", "placed_witness", "keeps", "pair_votes_differ", "CONFIRMABLE"]

CONFIRMABLE = ("precondition-overlap", "shadowed-play", "coverage-gap", "transient-gap",
               "invariant-not-implied", "starved-role", "boundary-only", "consensus-fragility")
"""The checks whose witnesses become set-ups (those with a witness state)."""

_SETTLE_MARGIN_S = 0.1
"""Added to the longest hold time for a transient witness's settle time: one
decision cycle at the runtime's 10 Hz, so that the timers are well over."""


@dataclass(frozen=True, slots=True)
class SetupData:
    """A set-up file's data and the robots it leaves free (``("ours"|"theirs", id)``);
    :meth:`expect_at` recomputes its ``expect`` on another placement, to check that
    moving robots the solver put somewhere did not change what the set-up shows."""

    data: Mapping[str, Any]
    movable: frozenset[tuple[str, int]]
    res: Resolved
    finding: Finding
    playbook: r.Playbook
    witnesses: tuple[tuple[int | None, Witness], ...]
    """The witness (robot ``None``), or the pair's two."""

    def expect_at(self, data: Mapping[str, Any]) -> Mapping[str, Any]:
        """``expect`` for the same witness with the ball and robots where ``data`` puts them."""
        # a pair's two robots believe their own balls (their world models), wherever
        # the placement puts the true ball
        one = len(self.witnesses) == 1
        ws = tuple((rid, placed_witness(w, data, ball=one)) for rid, w in self.witnesses)
        if len(ws) == 1:
            return _expect(self.res, self.playbook, self.finding, ws[0][1])
        (ra, wa), (rb, wb) = ws
        assert ra is not None and rb is not None
        return _pair_expect(self.res, self.playbook, self.finding, (ra, wa), (rb, wb))


def placed_witness(w: Witness, data: Mapping[str, Any], ball: bool = True) -> Witness:
    """``w`` with its robots' positions and headings (and, with ``ball``, a loose
    ball's position) taken from set-up ``data``."""
    pos = {(t, x["id"]): (tuple(x["pos"]), x.get("heading")) for t in ("ours", "theirs")
           for x in data.get(t, [])}

    def move(team: str, xs: tuple[RobotState, ...]) -> tuple[RobotState, ...]:
        out = []
        for x in xs:
            hit = pos.get((team, x.id))
            if hit is None:
                out.append(x)
                continue
            p, h = hit
            out.append(replace(x, pos=(float(p[0]), float(p[1])),
                               heading=float(h) if h is not None else x.heading))
        return tuple(out)

    world = replace(w.world, own=move("ours", w.world.own), opponents=move("theirs", w.world.opponents))
    b = data.get("ball", {})
    if ball and "pos" in b and "holder" not in b:
        world = replace(world, ball=replace(world.ball, pos=(float(b["pos"][0]),
                                                             float(b["pos"][1]))))
    return replace(w, world=world)


def playbook_for(res: Resolved, f: Finding, own_names: Iterable[str] = ()) -> r.Playbook | None:
    """The playbook a finding is about: the one it names, else the first that holds
    all its plays (the file's own playbooks first)."""
    name = f.data.get("playbook")
    if isinstance(name, str) and name in res.playbooks:
        return res.playbooks[name]
    own = set(own_names)
    pbs = sorted(res.playbooks.values(), key=lambda pb: (pb.name not in own, not pb.implied,
                                                         pb.name))
    for pb in pbs:
        names = {n for n, _ in pb.plays} | ({pb.default_play} if pb.default_play else set())
        if set(f.plays) <= names:
            return pb
    return None


def file_name(f: Finding) -> str:
    """A stable file name for a finding's set-up: code, check, plays, fingerprint."""
    plays = "-".join(f.plays)[:60]
    stem = f"{f.diagnostic.code}-{f.check}" + (f"-{plays}" if plays else "")
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", stem) + f"-{f.fingerprint[:8]}.json"


def _pos(v: Sequence[float]) -> list[float]:
    return [round(float(v[0]), 4), round(float(v[1]), 4)]


def _robots(world: WorldState, free: frozenset[tuple[str, int]], own: bool
            ) -> tuple[list[dict[str, Any]], set[tuple[str, int]]]:
    team, tag = ("ours", "own") if own else ("theirs", "opp")
    out: list[dict[str, Any]] = []
    movable: set[tuple[str, int]] = set()
    for x in (world.own if own else world.opponents):
        item: dict[str, Any] = {"id": x.id, "pos": _pos(x.pos)}
        if (tag, x.id) in free:
            movable.add((team, x.id))
            item["heading"] = 1.5708 if own else -1.5708
        else:
            item["heading"] = round(float(x.heading), 4)
        if not x.active:
            item["active"] = False
        out.append(item)
    return out, movable


def _holder(world: WorldState) -> tuple[str, RobotState] | None:
    for team, robots in (("ours", world.own), ("theirs", world.opponents)):
        for x in robots:
            if x.has_ball and x.active:
                return team, x
    return None


def _world_part(w: Witness) -> tuple[dict[str, Any], set[tuple[str, int]], list[str]]:
    world = w.world
    ours, mov_o = _robots(world, w.free_robots, True)
    theirs, mov_t = _robots(world, w.free_robots, False)
    movable = mov_o | mov_t
    notes: list[str] = []
    ball: dict[str, Any] = {"pos": _pos(world.ball.pos)}
    held = _holder(world)
    if held is not None:
        from stp.sim.setup_write import holder_pose

        team, x = held
        ball = {"holder": {"team": team, "id": x.id}, "pos": _pos(world.ball.pos)}
        lst = ours if team == "ours" else theirs
        item = next(i for i in lst if i["id"] == x.id)
        if (team, x.id) in movable:
            heading = 1.5708 if team == "ours" else -1.5708
            item["heading"] = heading
            item["pos"] = _pos(holder_pose(world.ball.pos, heading))
            movable.discard((team, x.id))  # placed: its mouth holds the ball
        else:
            import math

            dx, dy = world.ball.pos[0] - x.pos[0], world.ball.pos[1] - x.pos[1]
            item["heading"] = round(math.atan2(dy, dx), 4)
            notes.append(f"{team} {x.id} holds the ball where the witness puts both")
    elif world.ball.vel != (0.0, 0.0):
        ball["vel"] = _pos(world.ball.vel)
    data: dict[str, Any] = {
        "field": "msl22x14",
        "ball": ball,
        "possession": world.possession.value,
        "game": world.game.value,
        "ours": ours,
        "theirs": theirs,
    }
    if world.ball.age_s > 0:
        # the believing robot has not seen the ball for that long: so say all of ours
        data["world_models"] = {str(x["id"]): {"ball": {"age_s": round(world.ball.age_s, 4)}}
                                for x in ours if x.get("active", True)}
    if w.facts:
        notes.append("the witness sets free predicates, which the simulator's robots cannot be "
                     "told: " + ", ".join(f"{k} = {str(v).lower()}" for k, v in sorted(w.facts.items())))
    return data, movable, notes


def _applicability(res: Resolved, pb: r.Playbook, w: Witness, settled: bool = True) -> list[str]:
    return applicable_plays(res, pb, w.context(settled=settled), exact=True)


def _selected(pb: r.Playbook, applicable: Sequence[str]) -> tuple[bool, str | None]:
    """Whether the selection is predictable, and the play the team runs: the first
    applicable play of positive weight (``docs/semantics.md``: a weight-0 play is
    never selected), else the default play; in weights mode only when at most one
    play of positive weight applies (otherwise a weighted draw picks)."""
    weights = dict(pb.plays)
    live = [p for p in applicable if weights.get(p, 0) > 0]
    if pb.selection is ir.SelectionMode.PRIORITY or len(live) <= 1:
        return True, (live[0] if live else pb.default_play)
    return False, None


def _expect(res: Resolved, pb: r.Playbook, f: Finding, w: Witness) -> dict[str, Any]:
    names = [n for n, _ in pb.plays]
    about = [p for p in f.plays if p in names] or names
    claims: list[dict[str, Any]] = []
    settle = 0.0
    if f.check == "transient-gap" and w.holds is not None:
        now = _applicability(res, pb, w, settled=False)
        if about:
            claims.append({"at": "start", "robots": "all",
                           "applicable": {p: p in now for p in about},
                           "what": "start (hold timers just started): " + (
                               "no play applies" if not now else
                               ", ".join(f"`{p}`" for p in now) + " apply")})
        holds = [float(p.hold_s or 0) for p, ran in w.holds.items() if not ran]
        settle = round(max(holds, default=0.0) + _SETTLE_MARGIN_S, 3)
    app = _applicability(res, pb, w)
    claim: dict[str, Any] = {"at": "settled", "robots": "all"}
    if about:
        claim["applicable"] = {p: p in app for p in about}
    ok, sel = _selected(pb, app)
    keeps = sel is None or sel == pb.default_play or sel not in res.plays or bool(
        evaluate(res.plays[sel].invariant, w.context(settled=True)))
    if ok and (keeps or (f.check == "invariant-not-implied" and settle == 0.0)):
        # a play whose invariant fails here is dropped as soon as it is adopted: what the
        # team runs at a given tick then depends on when it was first adopted
        claim["play"] = sel
    claims.append(claim)
    if f.check == "invariant-not-implied" and ok and sel == f.plays[0]:
        ctx = w.context(settled=True)
        inv = bool(evaluate(res.plays[sel].invariant, ctx))
        claims.append({"at": "settled", "robots": "all", "play": sel, "invariant": inv,
                       "what": f"settled: `{sel}` is adopted and its invariant fails at once"})
    return {"check": f.check, "settle_s": settle, "claims": claims}


def _hold_timers(w: Witness) -> str | dict[str, str]:
    if w.holds is None:
        return "run_out"
    return {p.name: ("run_out" if ran else "start")
            for p, ran in sorted(w.holds.items(), key=lambda kv: kv[0].name)}


def _head(f: Finding, playbook: tuple[str, str]) -> dict[str, Any]:
    sp = f.diagnostic.span
    finding: dict[str, Any] = {"check": f.check, "code": f.diagnostic.code,
                               "severity": f.severity.name.lower(), "message": f.diagnostic.message,
                               "plays": list(f.plays), "fingerprint": f.fingerprint}
    if sp is not None:
        finding["file"] = str(sp.file)
        finding["line"] = int(sp.line)
    return {"format": "stp-setup", "version": 1, "name": f"{f.check}: {', '.join(f.plays)}",
            "finding": finding, "playbook": {"file": playbook[0], "name": playbook[1]}}


def setup_for(res: Resolved, f: Finding, playbook_file: str,
              own_names: Iterable[str] = ()) -> SetupData | str:
    """The set-up of ``f``'s witness for the playbook file ``playbook_file`` (a path
    as the set-up file should name it); a string says why there is none."""
    w = f.witness
    if w is None:
        return "the finding has no witness"
    pb = playbook_for(res, f, own_names)
    if pb is None:
        return "no playbook holds the finding's plays"
    data, movable, notes = _world_part(w)
    if w.boundary_only:
        notes.append("the witness lies on a boundary: sensing noise or float rounding may flip "
                     "a predicate there (sensing is ideal in this set-up)")
    out = _head(f, (playbook_file, pb.name))
    out.update(data)
    out.update({"own_policy": None, "opp_policy": "idle", "sensing": "ideal",
                "hold_timers": _hold_timers(w), "time_limit_s": 10,
                "expect": _expect(res, pb, f, w)})
    if notes:
        out["notes"] = notes
    return SetupData(out, frozenset(movable), res, f, pb, ((None, w),))


def setup_for_pair(res: Resolved, f: Finding, playbook_file: str,
                   a: tuple[int, Witness], b: tuple[int, Witness],
                   own_names: Iterable[str] = ()) -> SetupData | str:
    """The set-up of a consensus pair: our robot ``a[0]`` believes ``a[1]``'s world and
    robot ``b[0]`` believes ``b[1]``'s at the same moment. The truth, which every
    other robot sees, is A's world but for the ball, which lies where the finding's
    ``truth_ball`` puts it when the checker placed it (``Views.placeable``: both
    robots' estimates lie within sensing noise of it, and a placement the simulator
    accepts may need the truth elsewhere than either estimate, such as on the line
    when an estimate lies just over it); A's ball estimate and B's differences in
    what it senses for itself (the ball's position and velocity, the opponents'
    positions) become their ``world_models`` entries. A pair found while the team runs play ``P`` (``finding.data["running"]``)
    says so (``running``: every robot starts in ``P``). ``expect``: each of the two
    votes for what its own model gives: ``P`` where it keeps ``P`` (:func:`keeps`),
    else the play its model selects (in priority mode; in weights mode, when that is
    predictable)."""
    (ra, wa), (rb, wb) = a, b
    if ra == rb:
        return "the pair names one robot twice"
    pb = playbook_for(res, f, own_names)
    if pb is None:
        return "no playbook holds the finding's plays"
    truth = f.data.get("truth_ball")
    placed = wa
    if isinstance(truth, list) and len(truth) == 2:
        ball = replace(wa.world.ball, pos=(float(truth[0]), float(truth[1])))
        placed = replace(wa, world=replace(wa.world, ball=ball))
    data, movable, notes = _world_part(placed)
    ids = {x["id"] for x in data["ours"]}
    if ra not in ids or rb not in ids:
        return f"robots {ra} and {rb} are not both in the team"
    for rid in (ra, rb):
        item = next(x for x in data["ours"] if x["id"] == rid)
        item.pop("active", None)  # a robot that votes is active
    mb = wb.world
    wm: dict[str, Any] = {"ball": {"pos": _pos(mb.ball.pos), "vel": _pos(mb.ball.vel)}}
    if mb.ball.age_s > 0:
        wm["ball"]["age_s"] = round(mb.ball.age_s, 4)
    opp = [{"id": x.id, "pos": _pos(x.pos)} for x in mb.opponents
           if x.pos != next((y.pos for y in wa.world.opponents if y.id == x.id), x.pos)]
    if opp:
        wm["theirs"] = opp
    differs = [k for k in ("possession", "game") if getattr(mb, k) != getattr(wa.world, k)]
    if differs:
        notes.append("the pair differs in " + ", ".join(differs) + ", which robots share "
                     "(not sensed for themselves): the set-up uses robot A's")
    out = _head(f, (playbook_file, pb.name))
    out.update(data)
    models = dict(out.pop("world_models", {}))  # robots that do not see the ball
    models.update({str(ra): {"ball": _ball_belief(wa.world)}, str(rb): wm})
    out.update({"own_policy": None, "opp_policy": "idle", "sensing": "ideal",
                "hold_timers": "run_out", "time_limit_s": 10,
                "world_models": dict(sorted(models.items(), key=lambda kv: int(kv[0])))})
    running = f.data.get("running")
    if isinstance(running, str):
        if running not in {n for n, _ in pb.plays} or running == pb.default_play:
            return f"`{running}` is not a play the team of `{pb.name}` adopts"
        out["running"] = {"play": running}
    out["expect"] = _pair_expect(res, pb, f, a, b)
    if notes:
        out["notes"] = notes
    return SetupData(out, frozenset(movable), res, f, pb, ((ra, wa), (rb, wb)))


def _ball_belief(world: WorldState) -> dict[str, Any]:
    out: dict[str, Any] = {"pos": _pos(world.ball.pos), "vel": _pos(world.ball.vel)}
    if world.ball.age_s > 0:
        out["age_s"] = round(world.ball.age_s, 4)
    return out


def keeps(res: Resolved, play: str, w: Witness) -> bool:
    """Whether a robot of a team running ``play`` votes to keep it on world ``w``
    (``docs/semantics.md``, "Selection and keeping"): its invariant holds and none of
    its DONE conditions does (a DONE condition ends the play at once)."""
    p = res.plays[play]
    ctx = replace(w, holds=None).context(settled=True)
    return bool(evaluate(p.invariant, ctx)) and not any(bool(evaluate(e, ctx))
                                                         for _o, e in p.done)


def _pair_expect(res: Resolved, pb: r.Playbook, f: Finding, a: tuple[int, Witness],
                 b: tuple[int, Witness]) -> dict[str, Any]:
    claims = []
    running = f.data.get("running")
    for rid, w in (a, b):
        app = _applicability(res, pb, replace(w, holds=None))
        sel: str | None
        if isinstance(running, str) and running in res.plays and keeps(res, running, w):
            ok, sel = True, running
        else:
            ok, sel = _selected(pb, app)
        c: dict[str, Any] = {"at": "settled", "robots": [rid]}
        if pb.plays:
            c["applicable"] = {p: p in app for p in [n for n, _ in pb.plays]}
        if ok:
            c["vote"] = sel if sel != pb.default_play else None
        else:
            # weights mode: a weighted draw over the applicable plays of positive weight
            weights = dict(pb.plays)
            c["vote_among"] = [p for p in app if weights.get(p, 0) > 0]
        claims.append(c)
    return {"check": f.check, "settle_s": 0.0, "claims": claims}


def pair_votes_differ(expect: Mapping[str, Any]) -> bool:
    """Whether the two claims of a pair's ``expect`` make the votes differ whatever a
    weighted draw picks: the sets of votes each robot can cast are disjoint."""
    sets = [{c["vote"]} if "vote" in c else set(c.get("vote_among", ()))
            for c in expect["claims"]]
    return len(sets) == 2 and all(sets) and not (sets[0] & sets[1])


def relative_path(target: str, start_dir: str) -> str:
    """``target`` relative to ``start_dir`` where possible (set-ups name their
    playbook relative to their own folder)."""
    try:
        return os.path.relpath(os.path.abspath(target), os.path.abspath(start_dir))
    except ValueError:  # another drive (Windows)
        return os.path.abspath(target)
