"""Run one attack of one arm: the only module of the experiment that touches the
runtime and the simulator.

An attack is the simulator's :class:`~stp.sim.scenarios.Attack` from a zone, our
team driven by the runtime's agents (:class:`~stp.runtime.sim_team.AgentTeam`, one
agent per robot over a simulated network) running the arm's playbook, the two
defenders by the simulator's scripted ``defenders`` policy. Both arms of an attack
number use the same seed (:func:`stp.experiments.config.attack_seed`), so they start
alike (the placement is the seed's first stream).

The attack starts at t = 0 with the ball loose, and outcomes count from then on
(``docs/semantics.md``, "Attack outcomes"). A run ends at its outcome, which the
simulator's ``Attack.outcome`` decides (one definition).

:func:`run_attack` takes and returns plain data (a dict), so that it can run in a
worker process or on a Ray worker unchanged; compiled playbooks are cached per
process.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import struct
from dataclasses import dataclass
from typing import Any

from stp.errors import ConfigError
from stp.experiments.config import AttackConfig, attack_seed

__all__ = ["AttackResult", "run_attack", "arm_spec", "playbook_digest", "build_env",
           "compiled_arm", "preload", "RESULT_FIELDS"]


@dataclass(frozen=True, slots=True)
class AttackResult:
    """One attack of one arm."""

    zone: int
    attack: int
    arm: str
    seed: int
    outcome: str
    reason: str
    """The outcome rule that decided it (``docs/semantics.md``, "Attack outcomes")."""
    passes: int
    shots: int
    duration_s: float
    """Simulated time until the outcome."""
    first_capture: str
    """``ours``, ``theirs`` or ``""`` (nobody captured the ball)."""
    plays: str
    """The plays that ran (any robot), in order of first adoption, ``+``-joined."""
    zone_play: bool
    """A non-default play was adopted by the whole team at some cycle."""
    cycles: int
    """Decision cycles (control ticks of robot 1's clock) in the attack."""
    no_agreement: int
    """Cycles in which some robot voted for a non-default play but its count adopted none."""
    split: int
    """Cycles in which two robots ran different non-default plays."""
    fallback: int
    """Cycles in which a robot ran the default play while some robot voted for another."""
    digest: str
    """SHA-256 (first 16 hex digits) of the ball and robot positions at every control
    tick and of the event log: equal digests mean equal runs."""

    def to_row(self) -> dict[str, Any]:
        """As a plain dict (the store's and ``attacks.csv``'s columns). Every field is
        a plain scalar, so this equals ``dataclasses.asdict`` without its deep copy."""
        return {name: getattr(self, name) for name in RESULT_FIELDS}

    @classmethod
    def from_row(cls, row: dict[str, Any]) -> AttackResult:
        """The inverse of :meth:`to_row`."""
        kw = {f.name: row[f.name] for f in dataclasses.fields(cls)}
        kw["zone_play"] = bool(kw["zone_play"])
        return cls(**kw)


RESULT_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(AttackResult))

_CACHE: dict[tuple[str, str], tuple[Any, Any, str]] = {}


def compiled_arm(path: str, playbook: str) -> tuple[Any, Any, str]:
    """``(compile result, resolved playbook, digest)`` of an arm, cached per process.
    A file with errors or without the playbook is a :class:`ConfigError`."""
    key = (path, playbook)
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    from stp.lang.loader import compile_file

    try:
        cr = compile_file(path)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the playbook ({exc.strerror or exc})") from None
    if not cr.ok:
        raise ConfigError(f"{path} has errors:\n{cr.render_diagnostics()}")
    res = cr.resolved
    try:
        pb = res.playbook(playbook)
    except (KeyError, ValueError, LookupError):
        names = ", ".join(sorted(res.playbooks)) or "none"
        raise ConfigError(f"{path}: no playbook {playbook!r} (playbooks: {names})") from None
    out = (cr, pb, playbook_digest(cr))
    _CACHE[key] = out
    return out


def playbook_digest(cr: Any) -> str:
    """SHA-256 over the digests of every source text a compilation used (the file,
    its imports and the vocabularies), sorted; the file names are left out, so the
    digest does not depend on the folder the run starts from."""
    h = hashlib.sha256()
    for d in sorted(hashlib.sha256(t.encode()).hexdigest() for t in cr.sources.values()):
        h.update(d.encode())
    return h.hexdigest()


def arm_spec(cfg: AttackConfig, arm: str) -> tuple[str, str]:
    """The ``(file, playbook)`` an arm runs."""
    if arm == "stp":
        return cfg.stp.file(), cfg.stp.playbook
    if arm == "default":
        return cfg.default.file(), cfg.default.playbook
    raise ConfigError(f"unknown arm {arm!r} (expected stp or default)")


def _sim_config(cfg: AttackConfig) -> Any:
    from stp.sim.env import SimConfig
    from stp.sim.sensing import SensingConfig

    if cfg.sensing == "ideal":
        sensing = SensingConfig.ideal()
    else:
        base = SensingConfig()
        s = cfg.noise_scale
        kw = {f: getattr(base, f) * s for f in (
            "pos_noise_m", "heading_noise_rad", "vel_noise_mps", "ball_pos_noise_m",
            "ball_vel_noise_mps", "ball_noise_per_m", "ball_vel_noise_per_m",
            "robot_pos_noise_m", "robot_noise_per_m")}
        if cfg.latency_s is not None:
            kw["latency_s"] = cfg.latency_s
        sensing = dataclasses.replace(base, **kw)
    return SimConfig(sensing=sensing)


_KEY = b"stp experiment team key"
"""The team's message-authentication key (any 8+ bytes; the simulated network is
in-process)."""


def build_env(cfg: AttackConfig, zone: int, arm: str) -> tuple[Any, Any]:
    """``(SimEnv, AgentTeam)`` for one attack of ``arm`` from ``zone`` (not reset)."""
    from stp.runtime.agent import AgentConfig
    from stp.runtime.agreement import QuorumMode
    from stp.runtime.assignment import AgreementMode
    from stp.runtime.network import NetworkFaults
    from stp.runtime.sim_team import AgentTeam
    from stp.sim.env import SimEnv
    from stp.sim.scenarios import Attack

    path, name = arm_spec(cfg, arm)
    cr, pb, _ = compiled_arm(path, name)
    agent_cfg = AgentConfig(key=_KEY, quorum=QuorumMode(cfg.quorum),
                            agreement=AgreementMode(cfg.agreement))
    faults = NetworkFaults(loss=cfg.packet_loss, delay_s=(0.0, cfg.net_delay_s))
    team = AgentTeam(cr.resolved, pb, agent_cfg, program=cr.program, faults=faults)
    scenario = Attack(zone=zone, time_limit_s=cfg.time_limit_s,
                      passes_for_possession=cfg.passes_for_possession)
    env = SimEnv(scenario, _sim_config(cfg), own_policy=team)
    return env, team


def preload(cfg_json: dict[str, Any], tasks: Any) -> None:
    """Import and compile everything the attacks of ``tasks`` (``(zone, attack,
    arm)``) need, in this process, so that worker processes forked from it start
    warm instead of each importing the runtime and the simulator again (about 1 s
    of CPU per worker on this machine, more under load)."""
    import numpy.random  # noqa: F401  (the sim's streams)

    import stp.sim.robot_impl  # noqa: F401  (imported at the agents' first reset)

    cfg = AttackConfig.from_json(cfg_json)
    for zone, arm in sorted({(z, arm) for z, _a, arm in tasks}):
        build_env(cfg, zone, arm)


_LAST_CFG: list[tuple[dict[str, Any], AttackConfig]] = []
"""The last configuration :func:`run_attack` read, with a copy of its JSON: a worker
runs every task of a run with the same configuration, and reading it again for
each attack cost about 0.4 % of an attack's CPU."""


def _config(cfg_json: dict[str, Any]) -> AttackConfig:
    """``AttackConfig.from_json(cfg_json)``, reusing the last one read when the JSON
    is equal (compared with a private deep copy, so mutating the caller's dict later
    cannot make a stale hit)."""
    if _LAST_CFG and _LAST_CFG[0][0] == cfg_json:
        return _LAST_CFG[0][1]
    cfg = AttackConfig.from_json(cfg_json)
    _LAST_CFG[:] = [(copy.deepcopy(cfg_json), cfg)]
    return cfg


def run_attack(cfg_json: dict[str, Any], zone: int, attack: int, arm: str) -> dict[str, Any]:
    """Run attack number ``attack`` from ``zone`` for ``arm``; returns
    :meth:`AttackResult.to_row`."""
    return simulate(_config(cfg_json), zone, attack, arm)[0].to_row()


def simulate(cfg: AttackConfig, zone: int, attack: int, arm: str, *,
             recorder: Any = None) -> tuple[AttackResult, Any, Any]:
    """Run one attack; returns ``(result, env, team)``. ``recorder`` (optional) is
    called after every control tick with the env (for replays)."""
    from stp.sim.attack_outcome import judge_attack, verdict_at_limit

    seed = attack_seed(cfg.seed, zone, attack)
    env, team = build_env(cfg, zone, arm)
    env.reset(seed=seed)
    h = hashlib.sha256()
    pack = struct.Struct("<2d").pack
    ph = env.physics
    every = env.control_every
    # the ball positions of every control tick, hashed at once at the end (the same
    # digest as one update per tick: SHA-256 hashes the concatenation)
    track = bytearray()
    step = env.step
    while True:
        r = step()
        if r.step % every == 0:
            track += pack(*ph.ball_xy())
            if recorder is not None:
                recorder(env)
        if r.terminated or r.truncated:
            break
    h.update(track)
    for e in env.events:
        h.update(repr((e.t_s, e.kind.value, e.team, e.robots, sorted(e.data.items()))).encode())
    v = judge_attack(env.events, cfg.passes_for_possession)
    if v.outcome is None:
        v = verdict_at_limit(env.events, env.t_s, cfg.passes_for_possession)
    assert v.outcome is not None and v.outcome == r.outcome, (v, r.outcome)
    default_name = _default_name(team)
    stats = _agreement_stats(team.log, default_name)
    h.update(repr(env.true_state()).encode())
    res = AttackResult(
        zone=zone, attack=attack, arm=arm, seed=seed, outcome=v.outcome, reason=v.reason,
        passes=v.passes, shots=v.shots, duration_s=round(float(v.t_s or env.t_s), 3),
        first_capture=v.first_capture or "", plays=stats["plays"], zone_play=stats["zone_play"],
        cycles=stats["cycles"], no_agreement=stats["no_agreement"], split=stats["split"],
        fallback=stats["fallback"], digest=h.hexdigest()[:16])
    return res, env, team


def _default_name(team: Any) -> str | None:
    name: str | None = team.playbook.default_play
    return name


def _agreement_stats(log: list[dict[int, Any]], default: str | None) -> dict[str, Any]:
    """Agreement counts from the agents' per-tick annotations (see
    :class:`AttackResult`)."""
    order: list[str] = []
    zone_play = False
    no_agree = split = fallback = cycles = 0
    last_cycle = None
    for tick in log:
        anns = list(tick.values())
        if not anns:
            continue
        cyc = anns[0].cycle
        if cyc == last_cycle:
            continue
        last_cycle = cyc
        cycles += 1
        running = [a.play for a in anns]
        for p in running:
            if p is not None and p not in order:
                order.append(p)
        nondefault = {p for p in running if p is not None and p != default}
        if len(nondefault) > 1:
            split += 1
        if len(nondefault) == 1 and all(p in nondefault for p in running):
            zone_play = True
        votes = {a.vote for a in anns if a.vote is not None and a.vote != default}
        if votes:
            if any(a.tally is not None and a.tally.adopted is None for a in anns):
                no_agree += 1
            if any(p == default or p is None for p in running):
                fallback += 1
    return {"plays": "+".join(order), "zone_play": zone_play, "cycles": cycles,
            "no_agreement": no_agree, "split": split, "fallback": fallback}
