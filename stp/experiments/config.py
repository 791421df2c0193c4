"""The attack experiment's configuration, its identity (hash) and per-attack seeds.

Everything that shapes a result is a field of :class:`AttackConfig`; ``--jobs``,
``--backend``, ``--out`` and ``--shard`` are not (they change how, not what). The
number of attacks is a field but not part of the identity, so that a run can grow:
:meth:`AttackConfig.identity` is the hash a results folder is keyed by.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from stp.errors import ConfigError

__all__ = ["ARMS", "AttackConfig", "ArmSpec", "attack_seed", "parse_set", "apply_sets",
           "file_digest", "DEFAULT_STP", "DEFAULT_BASELINE"]

ARMS: tuple[str, ...] = ("stp", "default")
"""The two arms: the Section 5 playbook, and the default strategy alone."""


@dataclass(frozen=True, slots=True)
class ArmSpec:
    """A playbook file and the playbook in it that an arm runs."""

    path: str
    playbook: str

    def text(self) -> str:
        """``PATH:PLAYBOOK``."""
        return f"{self.path}:{self.playbook}"

    def file(self) -> str:
        """The playbook file: ``path`` as given if it exists (relative to the current
        folder); else, for a path under ``playbooks/``, the shipped playbook of that
        name (:func:`stp.shipped.shipped_playbooks_dir`), so that the defaults work
        from any folder."""
        p = Path(self.path)
        if p.exists() or p.is_absolute() or not p.parts or p.parts[0] != "playbooks":
            return str(p)
        from stp.shipped import shipped_playbooks_dir

        shipped = shipped_playbooks_dir().joinpath(*p.parts[1:])
        return str(shipped) if shipped.exists() else str(p)


DEFAULT_STP = ArmSpec("playbooks/paper/section5.stp", "section5")
DEFAULT_BASELINE = ArmSpec("playbooks/msl_default.stp", "msl_default")


@dataclass(frozen=True, slots=True)
class AttackConfig:
    """Every parameter of an attack experiment (see ``docs/experiments.md``)."""

    attacks: int = 60
    """Attacks per zone and arm (the paper: 60). Not part of :meth:`identity`."""
    zones: tuple[int, ...] = (1, 2)
    seed: int = 0
    stp: ArmSpec = DEFAULT_STP
    default: ArmSpec = DEFAULT_BASELINE
    time_limit_s: float = 60.0
    """An attack still undecided after this long is ``possession`` (ours; estimate:
    several times the longest attack the paper's Fig. 4 suggests; the outcome rules
    are in ``docs/semantics.md``, "Attack outcomes")."""
    passes_for_possession: int = 4
    """Paper, Section 5.1: four completed passes count as possession."""
    quorum: str = "roster"
    """``heard`` or ``roster`` (``docs/runtime.md``)."""
    agreement: str = "lowest-id"
    """``lowest-id`` or ``averaged-cost`` (``docs/runtime.md``)."""
    sensing: str = "default"
    """``default`` (the simulator's ``SensingConfig`` defaults) or ``ideal``."""
    noise_scale: float = 1.0
    """Multiplies every sensing noise of the ``default`` sensing (1: as documented)."""
    latency_s: float | None = None
    """Sensing latency (``None``: the simulator's default)."""
    packet_loss: float = 0.0
    """Probability that a message between two robots is lost (the runtime's
    ``NetworkFaults.loss``)."""
    net_delay_s: float = 0.0
    """Upper end of the uniform message delay (the lower is 0)."""
    alpha: float = 0.05
    """Significance level of every test (fixed before any run)."""
    equivalence_margin: float = 0.15
    """TOST margin for lost balls, as a share: +-15 points (the issue's)."""
    resamples: int = 9999
    """Resamples of the within-pair permutation test of the whole table."""

    def __post_init__(self) -> None:
        _int("attacks", self.attacks, 1, 1_000_000)
        if not self.zones or len(set(self.zones)) != len(self.zones) or any(
                isinstance(z, bool) or z not in (1, 2) for z in self.zones):
            raise ConfigError(f"zones must be distinct values of 1 and 2, got {list(self.zones)}")
        _int("seed", self.seed, 0, 2**63 - 1)
        _num("time_limit_s", self.time_limit_s, 1.0, 3600.0)
        _int("passes_for_possession", self.passes_for_possession, 1, 100)
        if self.quorum not in ("heard", "roster"):
            raise ConfigError(f"quorum must be heard or roster, got {self.quorum!r}")
        if self.agreement not in ("lowest-id", "averaged-cost"):
            raise ConfigError(f"agreement must be lowest-id or averaged-cost, got {self.agreement!r}")
        if self.sensing not in ("default", "ideal"):
            raise ConfigError(f"sensing must be default or ideal, got {self.sensing!r}")
        _num("noise_scale", self.noise_scale, 0.0, 20.0)
        if self.latency_s is not None:
            _num("latency_s", self.latency_s, 0.0, 2.0)
        _num("packet_loss", self.packet_loss, 0.0, 1.0)
        _num("net_delay_s", self.net_delay_s, 0.0, 5.0)
        _num("alpha", self.alpha, 1e-6, 0.5)
        _num("equivalence_margin", self.equivalence_margin, 0.001, 1.0)
        _int("resamples", self.resamples, 99, 10_000_000)

    def to_json(self) -> dict[str, Any]:
        """Every field, JSON-ready."""
        d = dataclasses.asdict(self)
        d["zones"] = list(self.zones)
        d["stp"] = self.stp.text()
        d["default"] = self.default.text()
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> AttackConfig:
        """The inverse of :meth:`to_json` (unknown keys are a :class:`ConfigError`)."""
        d = dict(d)
        names = {f.name for f in dataclasses.fields(cls)}
        bad = sorted(set(d) - names)
        if bad:
            raise ConfigError(f"unknown experiment setting(s): {', '.join(bad)}")
        for arm in ARMS:
            if arm in d:
                d[arm] = _arm(arm, d[arm])
        if "zones" in d:
            d["zones"] = tuple(d["zones"]) if isinstance(d["zones"], list | tuple) else d["zones"]
        try:
            return cls(**d)
        except TypeError as exc:  # pragma: no cover - names are checked above
            raise ConfigError(str(exc)) from None

    def identity(self, playbook_digests: dict[str, str]) -> str:
        """The hash a results folder is keyed by: every field but ``attacks``, and the
        digests of the playbooks' sources."""
        d = self.to_json()
        del d["attacks"]
        text = json.dumps({"config": d, "playbooks": playbook_digests}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def replace(self, **kw: Any) -> AttackConfig:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **kw)


def _int(name: str, v: Any, lo: int, hi: int) -> None:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ConfigError(f"{name} must be an integer in [{lo}, {hi}], got {v!r}")


def _num(name: str, v: Any, lo: float, hi: float) -> None:
    if (isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)
            or not lo <= v <= hi):
        raise ConfigError(f"{name} must be a number in [{lo}, {hi}], got {v!r}")


def _arm(name: str, v: Any) -> ArmSpec:
    if isinstance(v, ArmSpec):
        return v
    if not isinstance(v, str) or ":" not in v:
        raise ConfigError(f"{name} must be PATH:PLAYBOOK, got {v!r}")
    path, _, pb = v.rpartition(":")
    if not path or not pb:
        raise ConfigError(f"{name} must be PATH:PLAYBOOK, got {v!r}")
    return ArmSpec(path, pb)


def attack_seed(seed: int, zone: int, attack: int) -> int:
    """The seed of attack number ``attack`` (from 0) from ``zone``: a numpy
    ``SeedSequence`` keyed by the run's seed, the zone and the number, so that any
    attack can be re-run alone and a run can grow. Both arms of an attack use it
    (paired runs: the same start)."""
    ss = np.random.SeedSequence([int(seed), int(zone), int(attack)])
    return int(ss.generate_state(2, dtype=np.uint32).astype(np.uint64) @ np.array(
        [1 << 32, 1], dtype=np.uint64)) & ((1 << 63) - 1)


_FIELDS = {f.name: f for f in dataclasses.fields(AttackConfig)}


def parse_set(item: str) -> tuple[str, Any]:
    """``key=value`` of ``--set``; the value is read as JSON where it parses (numbers,
    lists, null), else kept as a string."""
    key, eq, raw = item.partition("=")
    key = key.strip().replace("-", "_")
    if not eq or key not in _FIELDS:
        known = ", ".join(sorted(_FIELDS))
        raise ConfigError(f"--set {item!r}: expected KEY=VALUE with KEY one of {known}")
    try:
        value: Any = json.loads(raw)
    except json.JSONDecodeError:
        value = raw
    return key, value


def apply_sets(base: dict[str, Any], items: list[str]) -> dict[str, Any]:
    """``base`` (a :meth:`AttackConfig.to_json`-shaped dict) with ``--set`` items applied."""
    out = dict(base)
    for item in items:
        k, v = parse_set(item)
        out[k] = v
    return out


def file_digest(paths: list[str]) -> str:
    """SHA-256 over the named files' bytes, in the given order."""
    h = hashlib.sha256()
    for p in paths:
        h.update(p.encode() + b"\0")
        h.update(Path(p).read_bytes())
        h.update(b"\0")
    return h.hexdigest()

