"""Strip a ``stp lint --format json`` report to its choice-free parts (the helper of
``test_speed_equivalence.py``; also how ``tests/checker/baseline/*.json`` were made
from the checker before its speed work, commit c0df35d)."""

from __future__ import annotations

import os
from typing import Any

__all__ = ["strip", "CHOICE_CHECKS"]

CHOICE_CHECKS = frozenset({"coverage-gap", "transient-gap"})
"""Checks whose message is built from the witness z3 chose: a gap region is grown
from its witness, a transient note names the held predicates its witness waits on."""


def _gap_key(d: dict[str, Any]) -> bool:
    return d["check"] in CHOICE_CHECKS or (
        d["check"] == "boundary-only" and "region" in (d.get("data") or {}))


def strip(report: dict[str, Any]) -> dict[str, Any]:
    """The parts of a report that do not depend on which witness z3 chose."""
    out = []
    for d in report["diagnostics"]:
        # witness_pair: a field added since (the consensus checks), None elsewhere
        e = {k: v for k, v in d.items() if k not in ("witness", "notes", "witness_pair")}
        e["file"] = os.path.basename(e["file"]) if e.get("file") else e.get("file")
        e["related"] = [{**r, "file": os.path.basename(r["file"]) if r.get("file") else None}
                        for r in e.get("related", [])]
        e["notes"] = [n for n in d.get("notes", []) if "witness" not in n
                      and not n.startswith("more gap regions")]
        if _gap_key(d):
            e.pop("message", None)
            data = dict(e.get("data") or {})
            data.pop("region", None)
            data.pop("waiting", None)
            e["data"] = data
        out.append(e)
    summary = {k: v for k, v in report["summary"].items() if k not in ("solver_queries",
                                                                          "solver_time_s")}
    summary["files"] = [os.path.basename(f) for f in summary.get("files", [])]
    return {"diagnostics": out, "summary": summary}
