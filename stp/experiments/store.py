"""The results store: one SQLite file per results folder, written only by the
driver process.

It holds the configuration's identity (:meth:`AttackConfig.identity`) and JSON, and
one row per finished attack and arm, keyed by ``(zone, attack, arm)``. Each row is
committed as it arrives, so an interrupted run loses at most the attacks in
flight; starting again with the same configuration runs only what is missing. A
folder whose identity differs is refused (:class:`StoreMismatch`).

The file is in SQLite's write-ahead-log mode with ``synchronous=NORMAL``: a commit
is written to the operating system at once (a killed run keeps every row it
committed, which the next open reads back) but not forced to the disk, which cost
about 11 ms per attack here (2.7 s of the driver's wall time per 240 attacks,
against 0.1 s now). A power cut may lose the last rows, never the file; the run
then simply does them again. While a run is open (or after it was killed) the
log is the ``results.sqlite-wal`` file next to the store; closing the store folds
it back in.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.experiments.runner import RESULT_FIELDS, AttackResult

__all__ = ["Store", "StoreMismatch", "STORE_NAME"]

STORE_NAME = "results.sqlite"
_SCHEMA = 1


class StoreMismatch(ConfigError):
    """The folder holds results of a different configuration."""


_COLS = {
    "zone": "INTEGER", "attack": "INTEGER", "arm": "TEXT", "seed": "INTEGER",
    "outcome": "TEXT", "reason": "TEXT", "passes": "INTEGER", "shots": "INTEGER",
    "duration_s": "REAL", "first_capture": "TEXT", "plays": "TEXT", "zone_play": "INTEGER",
    "cycles": "INTEGER", "no_agreement": "INTEGER", "split": "INTEGER", "fallback": "INTEGER",
    "digest": "TEXT",
}
assert tuple(_COLS) == RESULT_FIELDS


class Store:
    """An open results store (use as a context manager)."""

    def __init__(self, path: Path, identity: str, config_json: dict[str, Any], *,
                 create: bool = True) -> None:
        self.path = Path(path)
        if not create and not self.path.exists():
            raise ConfigError(f"{self.path}: no results store here")
        try:
            self.db = sqlite3.connect(self.path)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            self.db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
            cols = ", ".join(f"{k} {t}" for k, t in _COLS.items())
            self.db.execute(f"CREATE TABLE IF NOT EXISTS attacks ({cols}, "
                            "PRIMARY KEY (zone, attack, arm))")
            got = dict(self.db.execute("SELECT key, value FROM meta").fetchall())
        except sqlite3.DatabaseError as exc:
            raise ConfigError(f"{self.path}: not a results store ({exc})") from None
        if not got:
            self.db.executemany("INSERT INTO meta VALUES (?, ?)", [
                ("schema", str(_SCHEMA)), ("identity", identity),
                ("config", json.dumps(config_json, sort_keys=True))])
            self.db.commit()
        elif got.get("identity") != identity:
            old = got.get("config", "{}")
            raise StoreMismatch(
                f"{self.path.parent}: holds results of a different configuration "
                f"(identity {got.get('identity', '?')[:12]}, this run {identity[:12]}); "
                f"use another --out folder. Stored configuration: {old}")
        self.identity = identity

    @classmethod
    def open_existing(cls, path: Path) -> Store:
        """Open a store without knowing its configuration (for ``merge``)."""
        if not Path(path).exists():
            raise ConfigError(f"{path}: no results store here")
        try:
            db = sqlite3.connect(path)
            meta = dict(db.execute("SELECT key, value FROM meta").fetchall())
            db.close()
        except sqlite3.DatabaseError as exc:
            raise ConfigError(f"{path}: not a results store ({exc})") from None
        if "identity" not in meta:
            raise ConfigError(f"{path}: not a results store (no identity)")
        return cls(path, meta["identity"], json.loads(meta["config"]))

    @property
    def config_json(self) -> dict[str, Any]:
        """The configuration stored with the results."""
        row = self.db.execute("SELECT value FROM meta WHERE key='config'").fetchone()
        out: dict[str, Any] = json.loads(row[0])
        return out

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the file."""
        self.db.close()

    def done(self) -> set[tuple[int, int, str]]:
        """The ``(zone, attack, arm)`` keys already stored."""
        return {(z, a, arm) for z, a, arm in self.db.execute(
            "SELECT zone, attack, arm FROM attacks")}

    def add(self, result: AttackResult) -> None:
        """Store one result and commit (an existing key is an error)."""
        row = result.to_row()
        q = ", ".join("?" for _ in _COLS)
        self.db.execute(f"INSERT INTO attacks VALUES ({q})", [row[k] for k in _COLS])
        self.db.commit()

    def add_many(self, results: Iterable[AttackResult]) -> None:
        """Store results whose keys are new; an existing key must hold the same row."""
        have = {(r.zone, r.attack, r.arm): r for r in self.results()}
        for r in results:
            old = have.get((r.zone, r.attack, r.arm))
            if old is None:
                self.add(r)
                have[(r.zone, r.attack, r.arm)] = r
            elif old != r:
                raise ConfigError(f"attack {r.zone}/{r.attack}/{r.arm} differs between shards "
                                  f"(digest {old.digest} vs {r.digest})")

    def results(self) -> Iterator[AttackResult]:
        """Every stored result, by zone, attack, arm."""
        cur = self.db.execute(f"SELECT {', '.join(_COLS)} FROM attacks "
                              "ORDER BY zone, attack, arm")
        for row in cur:
            yield AttackResult.from_row(dict(zip(_COLS, row, strict=True)))
