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


def _pair(f: Finding) -> Any:
    """The finding's consensus pair as two ``(robot id, Witness)`` items, or ``None``:
    ``data["witness_pair"]`` as given, or :attr:`Finding.pair` of a selection pair
    (robots 1 and 2 of the finding's notes are the two lowest active ids of A's world)."""
    given = f.data.get("witness_pair")
    if given is not None:
        return given
    if f.pair is None or f.data.get("running") is not None:
        return None
    w1, w2 = f.pair
    ids = [x.id for x in w1.world.own if x.active and any(
        y.id == x.id and y.active for y in w2.world.own)]
    if len(ids) >= 2:
        return ((ids[0], w1), (ids[1], w2))
    # each view has only its believer active: the second robot must take part (the set-up
    # then has both active in both views; its expect is recomputed on that)
    rest = [x.id for x in w1.world.own if x.id not in ids]
    if not ids or not rest:
        return None
    b = rest[0]

    def on(w: Witness) -> Witness:
        own = tuple(replace(x, active=True) if x.id == b else x for x in w.world.own)
        return replace(w, world=replace(w.world, own=own))

    return ((ids[0], on(w1)), (b, on(w2)))


def _place(sd: SetupData, place: Any) -> tuple[dict[str, Any], list[str]]:
    """Place the set-up validly: first moving only the robots the witness leaves
    free; where that is not enough, also the robots (and the ball) in the way, as long
    as the reference evaluator still gives the same ``expect`` there; otherwise the
    problems."""
    data, problems = place(sd.data, sd.movable)
    if not problems:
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
        pair = _pair(f)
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
        if f.pair is not None and pair is None:
            entry["problem"] = ("a pair while a play runs needs the team to be running it at "
                                "the start, which a set-up cannot say yet")
        elif isinstance(sd, str):
            entry["problem"] = sd
        elif pair is not None and len({str(c.get("vote", "?")) for c in
                                       sd.data["expect"]["claims"]}) < 2:
            entry["problem"] = ("with both robots of the pair active, their views no longer "
                                "select different plays")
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
