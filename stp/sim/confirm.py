"""``stp sim --setup F --confirm``: run a set-up until its situation has settled and
check what its ``expect`` says (``docs/simulator.md``, "Confirming a finding").

The simulator knows no playbook: it reads what our team's policy reports through
the annotations hook (:mod:`stp.sim.runner`): per robot and control tick its
``cycle`` (the decision cycle), ``vote``, ``play`` (the play it executes: the
adopted one, the default play by name, or ``None``), ``pred:applicable:<play>``
and ``pred:invariant``. The runtime's agents report exactly these.

**When a situation has settled.** Let ``S`` be ``expect.settle_s`` (the longest
hold time still to run; 0 when the set-up's hold timers have already run out).
The *settled cycle* is the first decision cycle whose first control tick is at
``t >= S``, not counting the run's first cycle (robots that have just started
abstain in the cycle they started in, ``docs/runtime.md``): its votes are cast on a
world in which every hold timer has run out.
Claims ``at: "settled"`` are read there:

- ``applicable``, ``vote`` and ``vote_among`` (the vote is one of these plays: a
  weighted draw's candidates): at the settled cycle's first tick (what each robot
  evaluated and voted);
- ``play``: at the first tick of the next cycle, when the settled cycle has been
  tallied and its decision is executed (one decision cycle after ``S``);
- ``invariant``: at the tick after that (the adopted play's invariant is first
  evaluated there).

Claims ``at: "start"`` are read the same way on the first cycle after the run's
first (at the runtime's 10 Hz, voted at t = 0.1 s), before a hold timer that
started with the run has run out (the vocabularies' holds are 0.2 s). A claim names the
robots it is about (``"all"``: every active robot of ours) and holds when it holds
for each of them. The run stops once every claim has been read, or
:data:`MAX_EXTRA_S` after ``S`` at the latest (then the claims not read fail).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from stp.sim.teams import Team

__all__ = ["MAX_EXTRA_S", "ClaimResult", "ConfirmResult", "confirm_run", "judge", "Tick"]

MAX_EXTRA_S = 5.0
"""How long after the settle time a confirming run goes on at most, waiting for a
decision cycle to begin and be tallied (at the runtime's 10 Hz one cycle takes
0.1 s; 5 s is fifty of them)."""

_EPS_S = 1e-9


@dataclass(frozen=True, slots=True)
class Tick:
    """One control tick of our team: its time and each robot's annotations."""

    t_s: float
    annotations: Mapping[int, Mapping[str, Any]]


@dataclass(frozen=True, slots=True)
class ClaimResult:
    """One claim of ``expect`` and whether the run shows it."""

    claim: Mapping[str, Any]
    holds: bool
    detail: str


@dataclass(frozen=True, slots=True)
class ConfirmResult:
    """What a confirming run showed."""

    confirmed: bool
    results: tuple[ClaimResult, ...]
    settle_s: float
    settled_cycle: int | None
    settled_at_s: float | None
    """The settled cycle's first tick."""
    decided_at_s: float | None
    """The first tick of the cycle after it (its tally is executed)."""
    end_s: float


def _phase_ticks(ticks: Sequence[Tick], robots: Sequence[int], since_s: float
                 ) -> tuple[int, int, int, int | None] | None:
    """For the first cycle whose first tick is at or after ``since_s``: (its cycle,
    the index of its first tick, the index of the next cycle's first tick, the tick
    after that or ``None``); ``None`` while not all of them have happened."""
    ref = min(robots)
    prev: Any = None
    first: tuple[int, int] | None = None
    for k, tk in enumerate(ticks):
        ann = tk.annotations.get(ref)
        cyc = ann.get("cycle") if ann is not None else None
        if not isinstance(cyc, int) or k == 0:
            prev = cyc  # the run's first cycle: robots that have just started abstain in it
            continue
        if first is None:
            if cyc != prev and tk.t_s >= since_s - _EPS_S:
                first = (cyc, k)
        elif cyc != first[0]:
            after = k + 1 if k + 1 < len(ticks) else None
            return first[0], first[1], k, after
        prev = cyc
    return None


def _robots(claim: Mapping[str, Any], active: Sequence[int]) -> list[int]:
    r = claim.get("robots", "all")
    return list(active) if r == "all" else [int(x) for x in r]


def _fmt(v: Any) -> str:
    return "no play" if v is None else f"`{v}`"


def judge(expect: Mapping[str, Any], ticks: Sequence[Tick], active: Sequence[int]
          ) -> tuple[list[ClaimResult], dict[str, Any]]:
    """Each claim of ``expect`` against the ticks of a run (see the module
    docstring); also the phases found (for the report)."""
    settle = float(expect.get("settle_s", 0.0))
    phases = {"start": _phase_ticks(ticks, active, 0.0),
              "settled": _phase_ticks(ticks, active, settle)}
    out: list[ClaimResult] = []
    for claim in expect["claims"]:
        ph = phases[claim.get("at", "settled")]
        bad: list[str] = []
        good: list[str] = []
        robots = _robots(claim, active)
        if ph is None:
            out.append(ClaimResult(claim, False, "the run ended before the cycle was tallied"))
            continue
        _cyc, i_vote, i_play, i_inv = ph
        for rid in robots:
            vote_ann = ticks[i_vote].annotations.get(rid)
            play_ann = ticks[i_play].annotations.get(rid)
            if vote_ann is None or play_ann is None:
                bad.append(f"robot {rid} reports nothing (no annotations)")
                continue
            for name, want in dict(claim.get("applicable", {})).items():
                got = vote_ann.get(f"pred:applicable:{name}")
                if got is None:
                    bad.append(f"robot {rid} does not evaluate a play `{name}`")
                elif bool(got) != want:
                    bad.append(f"robot {rid}: `{name}` {'applies' if got else 'does not apply'}")
            if "vote" in claim:
                got = vote_ann.get("vote")
                (good if got == claim["vote"] else bad).append(
                    f"robot {rid} votes {_fmt(got)}")
            if "vote_among" in claim:
                got = vote_ann.get("vote")
                (good if got in claim["vote_among"] else bad).append(
                    f"robot {rid} votes {_fmt(got)}")
            if "play" in claim:
                got = play_ann.get("play")
                (good if got == claim["play"] else bad).append(
                    f"robot {rid} runs {_fmt(got)}")
            if "invariant" in claim:
                inv_ann = ticks[i_inv].annotations.get(rid) if i_inv is not None else None
                got = None if inv_ann is None else inv_ann.get("pred:invariant")
                if got is None:
                    bad.append(f"robot {rid}: no invariant reported after the decision")
                elif bool(got) != claim["invariant"]:
                    bad.append(f"robot {rid}: the invariant {'holds' if got else 'fails'}")
        what = claim.get("what") or _describe(claim)
        ok = not bad
        detail = what + (": " + "; ".join(bad) if bad else "")
        if ok and good:
            detail += " (" + "; ".join(dict.fromkeys(good)) + ")"
        out.append(ClaimResult(claim, ok, detail))
    info = {"settle_s": settle, "phase": phases["settled"]}
    return out, info


def _describe(claim: Mapping[str, Any]) -> str:
    who = "every active robot" if claim.get("robots", "all") == "all" else (
        "robot" + ("s " if len(claim["robots"]) > 1 else " ")
        + ", ".join(str(r) for r in claim["robots"]))
    parts = []
    for name, want in dict(claim.get("applicable", {})).items():
        parts.append(f"`{name}` {'applies' if want else 'does not apply'}")
    if "vote" in claim:
        parts.append(f"votes {_fmt(claim['vote'])}")
    if "vote_among" in claim:
        parts.append("votes one of " + ", ".join(_fmt(v) for v in claim["vote_among"]))
    if "play" in claim:
        parts.append(f"runs {_fmt(claim['play'])}")
    if "invariant" in claim:
        parts.append("its invariant " + ("holds" if claim["invariant"] else "fails"))
    return f"{claim.get('at', 'settled')}: {who}: " + ", ".join(parts)


def confirm_run(env: Any, expect: Mapping[str, Any], *, seed: int = 0) -> ConfirmResult:
    """Reset ``env`` (a :class:`~stp.sim.env.SimEnv` whose own team's policy has an
    ``annotations`` hook) with ``seed`` and run it until every claim of ``expect``
    can be read; returns what it showed."""
    pols = getattr(env, "policies", None) or getattr(env, "_policies", {})
    policy = pols.get(Team.OURS)
    hook = getattr(policy, "annotations", None)
    if not callable(hook):
        raise ValueError("our team's policy reports no annotations (plays, votes): "
                         "confirming needs a playbook's agents")
    env.reset(seed=seed)
    start = getattr(env.scenario, "start", None)
    off = set(start.inactive) if start is not None else set()
    active = [i for i in env.robot_ids(Team.OURS) if (Team.OURS, i) not in off]
    if not active:
        raise ValueError("the set-up has no active robot of ours")
    settle = float(expect.get("settle_s", 0.0))
    limit = settle + MAX_EXTRA_S
    ticks: list[Tick] = []
    every = env.control_every
    needs_inv = any("invariant" in c for c in expect["claims"])
    while env.t_s <= limit:
        tick = env.step_count % every == 0
        t = env.t_s
        env.step()
        if tick:
            ticks.append(Tick(t, {int(k): dict(v) for k, v in hook(env, Team.OURS).items()}))
            done = [_phase_ticks(ticks, active, s) for s in (0.0, settle)]
            if all(p is not None and (p[3] is not None or not needs_inv) for p in done):
                break
    results, info = judge(expect, ticks, active)
    ph = info["phase"]
    return ConfirmResult(all(r.holds for r in results), tuple(results), settle,
                         ph[0] if ph else None, ticks[ph[1]].t_s if ph else None,
                         ticks[ph[2]].t_s if ph else None, env.t_s)
