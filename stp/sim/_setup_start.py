"""The parts of a set-up file beyond the placement (``docs/simulator.md``, "Set-up
files"): possession, game state, inactive robots, hold timers, the sensing model,
our robots' own world models (``world_models``), the play the team is running at
the start (``running``), the playbook, the finding it came from and what
``stp sim --confirm`` expects (``expect``).

Each is validated key by key like the rest of :mod:`stp.sim.setup_file`: a problem
raises :class:`~stp.errors.ConfigError` naming the file and the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from stp.errors import ConfigError
from stp.sim.scenarios import Belief, RobotPlacement, StartState
from stp.sim.teams import Team
from stp.world import GameState, Vec

__all__ = ["START_KEYS", "CLAIM_KEYS", "HOLD_VALUES", "parse_start", "parse_expect",
           "parse_playbook", "parse_finding", "check_notes"]

START_KEYS = frozenset({"possession", "game", "hold_timers", "sensing", "world_models",
                        "expect", "playbook", "finding", "notes", "running"})
"""Top-level keys this module reads."""

CLAIM_KEYS = frozenset({"at", "robots", "applicable", "vote", "vote_among", "play", "invariant",
                        "what"})
"""The keys of one claim of ``expect.claims``."""

HOLD_VALUES = ("run_out", "start")
"""Values of ``hold_timers`` (all predicates, or per predicate name)."""

_MAX_SETTLE_S = 60.0


class _Ctx(Protocol):
    where: str

    def fail(self, key: str, msg: str) -> ConfigError: ...

    def number(self, v: Any, key: str, *, positive: bool = False,
               nonneg: bool = False) -> float: ...

    def vec(self, v: Any, key: str) -> Vec: ...

    def obj(self, v: Any, key: str, allowed: set[str]) -> Mapping[str, Any]: ...


def _show(v: Any) -> str:
    import json

    try:
        return json.dumps(v)[:60]
    except (TypeError, ValueError, RecursionError):
        return type(v).__name__


def _name(c: _Ctx, v: Any, key: str, *, null: bool = False) -> str | None:
    if v is None and null:
        return None
    if not isinstance(v, str) or not v or len(v) > 200:
        raise c.fail(key, f"expected a name{' or null' if null else ''}, got {_show(v)}")
    return v


def _bool(c: _Ctx, v: Any, key: str) -> bool:
    if not isinstance(v, bool):
        raise c.fail(key, f"expected true or false, got {_show(v)}")
    return v


def parse_start(c: _Ctx, top: Mapping[str, Any], robots: list[RobotPlacement],
                inactive: set[tuple[Team, int]], holder: tuple[Team, int] | None
                ) -> tuple[StartState, str]:
    """The start state and the sensing model name of a set-up's top-level object."""
    possession = top.get("possession")
    if possession is not None:
        if possession not in ("ours", "theirs", "none"):
            raise c.fail("possession", f"expected \"ours\", \"theirs\" or \"none\", got "
                         f"{_show(possession)}")
        if holder is not None and possession != holder[0].value:
            raise c.fail("possession", f"{_show(possession)} contradicts ball.holder "
                         f"({holder[0].value} {holder[1]}): a team holding the ball has it")
    game_v = top.get("game", GameState.RUNNING.value)
    try:
        game = GameState(game_v) if isinstance(game_v, str) else None
    except ValueError:
        game = None
    if game is None:
        raise c.fail("game", f"unknown game state {_show(game_v)} (known: "
                     f"{', '.join(g.value for g in GameState)})")
    holds = _hold_timers(c, top.get("hold_timers"))
    sensing = top.get("sensing", "default")
    if sensing not in ("default", "ideal"):
        raise c.fail("sensing", f"expected \"default\" or \"ideal\", got {_show(sensing)}")
    beliefs = _world_models(c, top.get("world_models"), robots)
    for t, i in sorted(inactive, key=lambda k: (k[0].value, k[1])):
        if holder == (t, i):
            raise c.fail("ball.holder", f"{t.value} {i} is inactive and cannot hold the ball")
    running = _running(c, top.get("running"))
    return StartState(possession, game, frozenset(inactive), beliefs, holds,
                      running), str(sensing)


def _running(c: _Ctx, v: Any) -> str | None:
    """``running``: ``{"play": name}``, the play the team has been running at the
    start (``null`` or absent: none); the name is checked by the team's policy."""
    if v is None:
        return None
    m = c.obj(v, "running", {"play"})
    if "play" not in m:
        raise c.fail("running.play", "missing: the name of the play the team is running")
    return _name(c, m["play"], "running.play")


def _hold_timers(c: _Ctx, v: Any) -> str | Mapping[str, str] | None:
    if v is None:
        return None
    if isinstance(v, str):
        if v not in HOLD_VALUES:
            raise c.fail("hold_timers", f"expected one of {', '.join(HOLD_VALUES)} or an object "
                         f"of predicate names, got {_show(v)}")
        return v
    if not isinstance(v, dict):
        raise c.fail("hold_timers", f"expected \"run_out\", \"start\" or an object of "
                     f"predicate names, got {_show(v)}")
    out: dict[str, str] = {}
    for name, x in v.items():
        _name(c, name, f"hold_timers.{name}")
        if x not in HOLD_VALUES:
            raise c.fail(f"hold_timers.{name}", f"expected one of {', '.join(HOLD_VALUES)}, "
                         f"got {_show(x)}")
        out[name] = x
    return out


def _world_models(c: _Ctx, v: Any, robots: list[RobotPlacement]) -> dict[int, Belief]:
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise c.fail("world_models", "expected an object from our robots' ids to their world "
                     "models")
    ours = {r.id for r in robots if r.team is Team.OURS}
    theirs = {r.id for r in robots if r.team is Team.THEIRS}
    out: dict[int, Belief] = {}
    for k, wm in v.items():
        key = f"world_models.{k}"
        if not (k.isdigit() and int(k) in ours):
            raise c.fail(key, f"expected the id of one of our robots ({', '.join(map(str, sorted(ours)))})")
        m = c.obj(wm, key, {"ball", "theirs"})
        pos = vel = age = None
        if "ball" in m:
            b = c.obj(m["ball"], f"{key}.ball", {"pos", "vel", "age_s"})
            pos = c.vec(b["pos"], f"{key}.ball.pos") if "pos" in b else None
            vel = c.vec(b["vel"], f"{key}.ball.vel") if "vel" in b else None
            if "age_s" in b:
                age = c.number(b["age_s"], f"{key}.ball.age_s", nonneg=True)
                if age > 3600:
                    raise c.fail(f"{key}.ball.age_s", f"expected at most 3600 s, got {age}")
        opp: dict[int, Vec] = {}
        lst = m.get("theirs", [])
        if not isinstance(lst, list):
            raise c.fail(f"{key}.theirs", "expected a list of {\"id\", \"pos\"} objects")
        for j, item in enumerate(lst):
            rk = f"{key}.theirs[{j}]"
            o = c.obj(item, rk, {"id", "pos"})
            oid = o.get("id")
            if isinstance(oid, bool) or oid not in theirs:
                raise c.fail(f"{rk}.id", f"no robot {_show(oid)} in 'theirs'")
            if oid in opp:
                raise c.fail(f"{rk}.id", f"robot {oid} appears twice")
            if "pos" not in o:
                raise c.fail(f"{rk}.pos", "missing")
            opp[int(oid)] = c.vec(o["pos"], f"{rk}.pos")
        out[int(k)] = Belief(pos, vel, opp, age)
    return out


def parse_expect(c: _Ctx, v: Any, own_ids: set[int]) -> Mapping[str, Any] | None:
    """``expect``: ``{"settle_s": S, "claims": [claim, ...]}``, each claim
    ``{"at": "start"|"settled", "robots": "all"|[ids], "applicable": {play: bool},
    "vote": play|null, "vote_among": [play, ...], "play": play|null, "invariant": bool,
    "what": text}``."""
    if v is None:
        return None
    e = c.obj(v, "expect", {"settle_s", "claims", "check"})
    settle = c.number(e.get("settle_s", 0.0), "expect.settle_s", nonneg=True)
    if settle > _MAX_SETTLE_S:
        raise c.fail("expect.settle_s", f"expected at most {_MAX_SETTLE_S:g} s, got {settle}")
    claims = e.get("claims")
    if not isinstance(claims, list) or not claims:
        raise c.fail("expect.claims", "expected a non-empty list of claims")
    out: list[dict[str, Any]] = []
    for k, item in enumerate(claims):
        key = f"expect.claims[{k}]"
        cl = c.obj(item, key, set(CLAIM_KEYS))
        at = cl.get("at", "settled")
        if at not in ("start", "settled"):
            raise c.fail(f"{key}.at", f"expected \"start\" or \"settled\", got {_show(at)}")
        robots = cl.get("robots", "all")
        if robots != "all" and (not isinstance(robots, list) or not robots or any(
                isinstance(r, bool) or r not in own_ids for r in robots)):
            raise c.fail(f"{key}.robots", f"expected \"all\" or a list of our robots' ids "
                         f"({', '.join(map(str, sorted(own_ids)))}), got {_show(robots)}")
        claim: dict[str, Any] = {"at": at, "robots": robots}
        if "applicable" in cl:
            ap = cl["applicable"]
            if not isinstance(ap, dict) or not ap:
                raise c.fail(f"{key}.applicable", "expected an object of play names to true/false")
            claim["applicable"] = {_name(c, n, f"{key}.applicable"): _bool(
                c, x, f"{key}.applicable.{n}") for n, x in ap.items()}
        for k2 in ("vote", "play"):
            if k2 in cl:
                claim[k2] = _name(c, cl[k2], f"{key}.{k2}", null=True)
        if "vote_among" in cl:
            va = cl["vote_among"]
            if not isinstance(va, list) or not va:
                raise c.fail(f"{key}.vote_among", f"expected a non-empty list of play names "
                             f"(the votes a weighted draw may cast), got {_show(va)}")
            claim["vote_among"] = [_name(c, n, f"{key}.vote_among[{j}]") for j, n in enumerate(va)]
        if "invariant" in cl:
            claim["invariant"] = _bool(c, cl["invariant"], f"{key}.invariant")
        if "what" in cl:
            if not isinstance(cl["what"], str):
                raise c.fail(f"{key}.what", "expected a string")
            claim["what"] = cl["what"]
        if not set(claim) & {"applicable", "vote", "vote_among", "play", "invariant"}:
            raise c.fail(key, "a claim needs at least one of applicable, vote, vote_among, play, "
                         "invariant")
        out.append(claim)
    check = e.get("check")
    if check is not None:
        _name(c, check, "expect.check")
    return {"settle_s": settle, "claims": tuple(out), "check": check}


def parse_playbook(c: _Ctx, v: Any) -> tuple[str, str | None] | None:
    """``playbook``: ``{"file": path, "name": playbook or null}``."""
    if v is None:
        return None
    p = c.obj(v, "playbook", {"file", "name"})
    f = p.get("file")
    if not isinstance(f, str) or not f or "\x00" in f:
        raise c.fail("playbook.file", f"expected a path, got {_show(f)}")
    return f, _name(c, p.get("name"), "playbook.name", null=True)


def parse_finding(c: _Ctx, v: Any) -> None:
    """``finding`` (what the set-up shows, informational): an object of strings,
    numbers and lists of strings; ``notes``: a list of strings."""
    if v is None:
        return
    f = c.obj(v, "finding", {"check", "code", "severity", "message", "plays", "fingerprint",
                             "file", "line", "witness"})
    for k, x in f.items():
        if k == "plays":
            if not isinstance(x, list) or not all(isinstance(s, str) for s in x):
                raise c.fail("finding.plays", "expected a list of play names")
        elif k == "line":
            if isinstance(x, bool) or not isinstance(x, int) or x < 0:
                raise c.fail("finding.line", f"expected a line number, got {_show(x)}")
        elif not isinstance(x, str):
            raise c.fail(f"finding.{k}", f"expected a string, got {_show(x)}")


def check_notes(c: _Ctx, v: Any) -> None:
    """``notes``: a list of strings."""
    if v is not None and (not isinstance(v, list) or not all(isinstance(s, str) for s in v)):
        raise c.fail("notes", "expected a list of strings")

