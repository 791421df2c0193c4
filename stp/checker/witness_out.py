"""``stp lint --witnesses DIR``: write each reported finding's witness as a
simulator set-up file (:mod:`stp.checker.witness_files`), placed validly by
:func:`stp.sim.setup_write.place_validly`, and ``DIR/index.json`` listing every
finding with a witness: its file, or why none was written.

A consensus pair plugs in through ``finding.data["witness_pair"]``: two
``(robot id, Witness)`` items, one per robot holding its own world model
(:func:`~stp.checker.witness_files.setup_for_pair`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.lang import ir

from .findings import Finding
from .witness import Witness
from .witness_files import (
    CONFIRMABLE,
    SetupData,
    file_name,
    pair_votes_differ,
    relative_path,
    setup_for,
    setup_for_pair,
)

__all__ = ["write_witnesses", "INDEX_NAME"]

INDEX_NAME = "index.json"
"""The listing written next to the set-ups."""


def _origin(f: Finding, origins: Sequence[tuple[Any, str, Any]]) -> tuple[str, Any] | None:
    for g, path, cr in origins:
        if g is f or (g.fingerprint == f.fingerprint and g.diagnostic.message
                      == f.diagnostic.message):
            return path, cr
    return None


def _pair(f: Finding) -> tuple[Any, bool]:
    """The finding's consensus pair as two ``(robot id, Witness)`` items, or ``None``:
    ``data["witness_pair"]`` as given, or :attr:`Finding.pair` (robots 1 and 2 of the
    finding's notes are the two lowest active ids of A's world); also whether a robot
    had to be switched on for it (the witness has one active robot)."""
    given = f.data.get("witness_pair")
    if given is not None:
        return given, False
    if f.pair is None:
        return None, False
    w1, w2 = f.pair
    ids = [x.id for x in w1.world.own if x.active and any(
        y.id == x.id and y.active for y in w2.world.own)]
    if len(ids) >= 2:
        return ((ids[0], w1), (ids[1], w2)), False
    # only one robot is active (the views share our robots, so both views have it): a
    # second voter must take part, which changes the robot count both views see (the
    # set-up's expect is recomputed on that). The checker asks z3 for a pair with two
    # active robots first (Views.two_voters), so this happens only where none exists.
    rest = [x.id for x in w1.world.own if x.id not in ids]
    if not ids or not rest:
        return None, False
    b = rest[0]

    def on(w: Witness) -> Witness:
        own = tuple(replace(x, active=True) if x.id == b else x for x in w.world.own)
        return replace(w, world=replace(w.world, own=own))

    return ((ids[0], on(w1)), (b, on(w2))), True


def _place(sd: SetupData, place: Any) -> tuple[dict[str, Any], list[str]]:
    """Place the set-up validly: first moving only the robots the witness leaves
    free; where that is not enough, also the robots (and the ball) in the way, as long
    as the reference evaluator still gives the same ``expect`` there; otherwise the
    problems."""
    data, problems = place(sd.data, sd.movable)
    if not problems:
        if sd.expect_at(data) != sd.data["expect"]:
            return data, ["moving the robots the witness leaves free changes what it shows"]
        return data, []
    in_way = {k for k, _ in problems if k is not None}
    moved, again = place(sd.data, sd.movable | in_way, ball_movable=True)
    if not again and sd.expect_at(moved) == sd.data["expect"]:
        names = ", ".join(f"{t} {i}" for t, i in sorted(in_way))
        note = (f"moved from where the solver put them, to be physically valid, without "
                f"changing what the set-up shows: {names or 'the ball'}"
                + (" and the ball" if names and moved["ball"] != sd.data["ball"] else ""))
        moved["notes"] = [*moved.get("notes", []), note]
        return moved, []
    if not again:
        return data, [m for _k, m in problems] + ["moving them changes what the witness shows"]
    return data, [m for _k, m in problems]


def write_witnesses(findings: Sequence[Finding], origins: Sequence[tuple[Any, str, Any]],
                    out_dir: str | os.PathLike[str]) -> list[str]:
    """Write the set-ups of ``findings`` into ``out_dir``; returns lines for the user."""
    from stp.sim.setup_write import place_validly, write_setup

    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    index: list[dict[str, Any]] = []
    lines: list[str] = []
    written = 0
    for f in findings:
        pair, switched_on = _pair(f)
        if f.check not in CONFIRMABLE or (f.witness is None and pair is None):
            continue
        entry: dict[str, Any] = {"check": f.check, "code": f.diagnostic.code,
                                 "plays": list(f.plays), "fingerprint": f.fingerprint,
                                 "message": f.diagnostic.message, "file": None, "problem": None}
        index.append(entry)
        origin = _origin(f, origins)
        if origin is None:
            entry["problem"] = "the finding's program is not known"
            continue
        path, cr = origin
        own = ({pb.name for pb in cr.root.of_type(ir.Playbook)} if cr.root is not None else set())
        rel = relative_path(path, str(d))
        sd = (setup_for_pair(cr.resolved, f, rel, pair[0], pair[1], own) if pair is not None
              else setup_for(cr.resolved, f, rel, own))
        votes = [] if isinstance(sd, str) or pair is None else [
            c.get("vote", "?") for c in sd.data["expect"]["claims"]]
        if f.pair is not None and pair is None:
            entry["problem"] = "the witness pair has no robot of ours active to vote"
        elif isinstance(sd, str):
            entry["problem"] = sd
        elif pair is not None and "?" in votes and not pair_votes_differ(sd.data["expect"]):
            entry["problem"] = ("in weights mode each robot's vote is a weighted draw over the "
                                "plays that apply in its view; here both can draw the same "
                                "play, so the disagreement is not certain in one run")
        elif pair is not None and not pair_votes_differ(sd.data["expect"]):
            entry["problem"] = (
                "the pair exists only with one robot active; with a second robot active to "
                "vote, the robot count changes and both views select the same play"
                if switched_on else
                "on the witness, the two robots' votes (by the reference evaluator) are the "
                "same: " + ", ".join("no play" if v is None else f"`{v}`" for v in votes))
        else:
            data, problems = _place(sd, place_validly)
            if problems:
                entry["problem"] = ("the witness cannot be placed validly: "
                                    + "; ".join(problems))
            else:
                name = file_name(f)
                try:
                    write_setup(d / name, data)
                except ConfigError as exc:
                    entry["problem"] = f"the witness is not a valid set-up: {exc}"
                else:
                    entry["file"] = name
                    written += 1
        if entry["problem"]:
            lines.append(f"{f.diagnostic.code} {f.check} ({', '.join(f.plays)}): no set-up "
                         f"written: {entry['problem']}")
    (d / INDEX_NAME).write_text(json.dumps({"format": "stp-witness-index", "version": 1,
                                            "setups": index}, indent=2) + "\n",
                                encoding="utf-8")
    lines.insert(0, f"wrote {written} set-up file{'s' if written != 1 else ''} to {d} "
                    f"({len(index)} finding{'s' if len(index) != 1 else ''} with a witness; "
                    f"{d / INDEX_NAME} lists them)")
    return lines
