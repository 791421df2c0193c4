"""Results of earlier runs, before and after each fix (``docs/experiments.md``,
"What it found here").

The paper's experiment was run at every commit that changed the runtime's rules in
answer to issue 10's "Honesty" point. Each run's headline counts are kept in a small
data file, ``fix_history.json`` next to this module, one entry per run, labelled with
the commit it ran at and the change that commit made. The report shows them beside
the current run (:func:`history_rows`), so a reader sees what each fix changed.

Each entry: ``commit`` (hex), ``change`` (what the commit changed), ``seed``,
``attacks`` (per zone and arm), and ``zones`` keyed ``"1"``, ``"2"``, each with
``stp`` and ``default`` outcome counts (``goal``, ``attempt``, ``possession``,
``lost``), ``goals_and_attempts_p`` (the primary exact McNemar p), ``lost_p`` and
``zone_play`` (STP attacks in which the whole team adopted a zone play).
:func:`entry_from_results` makes one from a run's ``results.json``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.sim.attack_outcome import OUTCOMES

__all__ = ["HISTORY_FILE", "ZoneRecord", "RunRecord", "load_history", "parse_history",
           "entry_from_results", "history_rows", "HISTORY_HEADER"]

HISTORY_FILE = Path(__file__).with_name("fix_history.json")
"""The shipped data file of earlier runs."""


@dataclass(frozen=True, slots=True)
class ZoneRecord:
    """One zone of one run."""

    stp: tuple[tuple[str, int], ...]
    default: tuple[tuple[str, int], ...]
    goals_and_attempts_p: float
    lost_p: float
    zone_play: int

    def count(self, arm: str, outcome: str) -> int:
        """The number of ``arm``'s attacks that ended in ``outcome``."""
        return dict(self.stp if arm == "stp" else self.default)[outcome]


@dataclass(frozen=True, slots=True)
class RunRecord:
    """One earlier run."""

    commit: str
    change: str
    seed: int
    attacks: int
    zones: tuple[tuple[str, ZoneRecord], ...]


def _need(d: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(d, dict) or key not in d:
        raise ConfigError(f"{where}: missing `{key}`")
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, kind):
        raise ConfigError(f"{where}.{key}: expected {getattr(kind, '__name__', kind)}, "
                          f"got {type(v).__name__}")
    return v


def _counts(d: Any, where: str) -> tuple[tuple[str, int], ...]:
    out = []
    for o in OUTCOMES:
        n = _need(d, o, int, where)
        if n < 0:
            raise ConfigError(f"{where}.{o}: a count must not be negative")
        out.append((o, n))
    return tuple(out)


def load_history(path: Path | None = None) -> tuple[RunRecord, ...]:
    """The runs in ``path`` (default :data:`HISTORY_FILE`), validated; a bad file is
    a :class:`ConfigError` naming the entry and field."""
    p = path or HISTORY_FILE
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read ({exc.strerror or exc})") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{p}:{exc.lineno}:{exc.colno}: not JSON ({exc.msg})") from None
    return parse_history(raw, str(p))


def parse_history(raw: Any, where: str = "<history>") -> tuple[RunRecord, ...]:
    """The runs of a history document already read (``{"runs": [...]}``)."""
    if not isinstance(raw, dict) or not isinstance(raw.get("runs"), list):
        raise ConfigError(f"{where}: expected an object with a `runs` list")
    out = []
    for i, e in enumerate(raw["runs"]):
        at = f"{where}: runs[{i}]"
        commit = _need(e, "commit", str, at)
        if not re.fullmatch(r"[0-9a-f]{7,40}", commit):
            raise ConfigError(f"{at}.commit: not a git commit ({commit!r})")
        zones = _need(e, "zones", dict, at)
        zs = []
        for z in sorted(zones, key=lambda k: (len(k), k)):
            zw = f"{at}.zones.{z}"
            zd = zones[z]
            zs.append((z, ZoneRecord(
                _counts(_need(zd, "stp", dict, zw), zw + ".stp"),
                _counts(_need(zd, "default", dict, zw), zw + ".default"),
                float(_need(zd, "goals_and_attempts_p", (int, float), zw)),
                float(_need(zd, "lost_p", (int, float), zw)),
                _need(zd, "zone_play", int, zw))))
        out.append(RunRecord(commit, _need(e, "change", str, at), _need(e, "seed", int, at),
                             _need(e, "attacks", int, at), tuple(zs)))
    return tuple(out)


def entry_from_results(doc: dict[str, Any], commit: str, change: str) -> dict[str, Any]:
    """A history entry (plain data) from a run's ``results.json`` document."""
    zones = {}
    for z, zd in doc["zones"].items():
        t = zd["tests"]
        zones[z] = {"stp": {o: zd["stp"][o] for o in OUTCOMES},
                    "default": {o: zd["default"][o] for o in OUTCOMES},
                    "goals_and_attempts_p": t["goals_and_attempts_p"], "lost_p": t["lost_p"],
                    "zone_play": zd["stp_zone_play_adopted"]["count"]}
    return {"commit": commit, "change": change, "seed": doc["config"]["seed"],
            "attacks": doc["config"]["attacks"], "zones": zones}


HISTORY_HEADER = ["commit", "change", "seed", "zone", "goals+attempts STP / default",
                  "p (McNemar)", "lost STP / default", "possession STP / default",
                  "zone play adopted (STP)"]
"""The columns of :func:`history_rows`."""


def _p(p: float) -> str:
    return "< 0.0001" if p < 1e-4 else f"{p:.4f}"


def history_rows(runs: tuple[RunRecord, ...], doc: dict[str, Any] | None = None,
                 commit: str | None = None) -> list[list[str]]:
    """Table rows: every earlier run of the same size, then the current run ``doc``
    (labelled ``this run``)."""
    rows = []
    entries = [(r.commit[:7], r.change, r) for r in runs]
    if doc is not None:
        e = entry_from_results(doc, commit or "0000000", "this run")
        e["commit"] = "0000000"
        cur = parse_history({"runs": [e]}, "results.json")[0]
        entries.append(((commit or "?")[:7] + " (this run)", "this run", cur))
    for label, change, r in entries:
        for z, zr in r.zones:
            n = r.attacks
            ga = [zr.count(a, "goal") + zr.count(a, "attempt") for a in ("stp", "default")]
            rows.append([label, change, str(r.seed), z, f"{ga[0]} / {ga[1]} of {n}",
                         _p(zr.goals_and_attempts_p),
                         f"{zr.count('stp', 'lost')} / {zr.count('default', 'lost')}",
                         f"{zr.count('stp', 'possession')} / {zr.count('default', 'possession')}",
                         f"{zr.zone_play} of {n}"])
    return rows
