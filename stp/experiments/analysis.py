"""From stored attack results to the ``zones`` of ``results.json``: counts, shares
with Wilson intervals, and the tests fixed before any run (``docs/experiments.md``,
"Statistics").

Per zone, on the paired attacks (attack ``n`` of both arms):

- primary: goals plus attempts, STP against default, exact McNemar, with the
  paired difference and its 95 % interval; the claim holds in the zone when p <
  alpha and STP has more; "held" overall when it holds in both zones; Holm over
  the zones for "in at least one";
- secondary: Fisher's exact test on the same endpoint, unpaired;
- lost balls: exact McNemar, the paired difference with its interval, TOST
  against the margin;
- the whole 4 x 4 table: within-pair permutation test (seeded), and
  Stuart-Maxwell;
- each outcome: exact McNemar, Holm-adjusted within the zone;
- the default arm's share of possession with its interval.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from stp.experiments import stats as st
from stp.experiments.config import AttackConfig
from stp.experiments.runner import AttackResult
from stp.sim.attack_outcome import OUTCOMES

__all__ = ["analyse", "pairs_by_zone", "IncompleteResults"]


class IncompleteResults(ValueError):
    """Some attack of the requested range has no result for an arm."""


def pairs_by_zone(cfg: AttackConfig, results: Iterable[AttackResult]
                  ) -> dict[int, list[tuple[AttackResult, AttackResult]]]:
    """``(stp, default)`` per attack number ``0 .. cfg.attacks - 1``, per zone."""
    by: dict[tuple[int, int, str], AttackResult] = {(r.zone, r.attack, r.arm): r for r in results}
    out: dict[int, list[tuple[AttackResult, AttackResult]]] = {}
    missing = []
    for z in cfg.zones:
        rows = []
        for n in range(cfg.attacks):
            s, d = by.get((z, n, "stp")), by.get((z, n, "default"))
            if s is None or d is None:
                missing.append((z, n))
                continue
            rows.append((s, d))
        out[z] = rows
    if missing:
        raise IncompleteResults(f"{len(missing)} attacks have no result for both arms "
                                f"(first: zone {missing[0][0]}, attack {missing[0][1]})")
    return out


def _share(k: int, n: int) -> dict[str, Any]:
    lo, hi = st.wilson(k, n)
    return {"count": k, "n": n, "share": round(k / n, 6) if n else 0.0,
            "ci95": [round(lo, 6), round(hi, 6)]}


def _zone(cfg: AttackConfig, zone: int, pairs: list[tuple[AttackResult, AttackResult]]
          ) -> dict[str, Any]:
    n = len(pairs)
    s_out = [p[0].outcome for p in pairs]
    d_out = [p[1].outcome for p in pairs]
    out: dict[str, Any] = {"n_pairs": n}
    for arm, outs, rs in (("stp", s_out, [p[0] for p in pairs]),
                          ("default", d_out, [p[1] for p in pairs])):
        counts = {o: outs.count(o) for o in OUTCOMES}
        out[arm] = dict(counts)
        out[f"{arm}_shares"] = {o: _share(counts[o], n) for o in OUTCOMES}
        out[f"{arm}_mean_duration_s"] = {
            o: round(float(np.mean([r.duration_s for r in rs if r.outcome == o])), 3)
            for o in OUTCOMES if counts[o]}
    zp = sum(1 for p in pairs if p[0].zone_play)
    out["stp_zone_play_adopted"] = _share(zp, n)
    tests: dict[str, Any] = {}
    # primary
    ga_s = [o in ("goal", "attempt") for o in s_out]
    ga_d = [o in ("goal", "attempt") for o in d_out]
    a, b, c, d = st.discordant(ga_s, ga_d)
    prim = st.mcnemar_exact(b, c)
    diff, lo, hi = st.paired_difference(a, b, c, d)
    tests["goals_and_attempts"] = {
        **prim.to_json(), "difference": round(diff, 6), "difference_ci95": [round(lo, 6),
                                                                           round(hi, 6)],
        "stp_more": b > c,
        "holds": bool(prim.p < cfg.alpha and b > c)}
    tests["goals_and_attempts_p"] = prim.p
    fis = st.fisher_2x2(sum(ga_s), n, sum(ga_d), n)
    tests["goals_and_attempts_fisher"] = fis.to_json()
    # lost balls
    lost_s = [o == "lost" for o in s_out]
    lost_d = [o == "lost" for o in d_out]
    a, b, c, d = st.discordant(lost_s, lost_d)
    lost = st.mcnemar_exact(b, c)
    ldiff, llo, lhi = st.paired_difference(a, b, c, d)
    tost = st.tost_paired(b, c, n, cfg.equivalence_margin)
    tests["lost"] = {**lost.to_json(), "difference": round(ldiff, 6),
                     "difference_ci95": [round(llo, 6), round(lhi, 6)],
                     "differ": bool(lost.p < cfg.alpha),
                     "equivalence": {**tost.to_json(), "equivalent": bool(tost.p < cfg.alpha)}}
    tests["lost_p"] = lost.p
    # whole table
    idx = {o: i for i, o in enumerate(OUTCOMES)}
    xs, ys = [idx[o] for o in s_out], [idx[o] for o in d_out]
    table = np.zeros((4, 4), dtype=int)
    for x, y in zip(xs, ys, strict=True):
        table[x, y] += 1
    perm_seed = int(np.random.SeedSequence([cfg.seed, zone, 0x7AB1E]).generate_state(1)[0])
    perm = st.permutation_table(xs, ys, 4, cfg.resamples, perm_seed)
    sm = st.stuart_maxwell(table.tolist())
    tests["table"] = {**perm.to_json(), "paired_table": table.tolist(),
                      "rows": "stp", "columns": "default", "order": list(OUTCOMES),
                      "stuart_maxwell": sm.to_json()}
    tests["table_p"] = perm.p
    # each outcome, Holm within the zone
    per = []
    for o in OUTCOMES:
        a, b, c, d = st.discordant([x == o for x in s_out], [y == o for y in d_out])
        per.append((o, st.mcnemar_exact(b, c), st.paired_difference(a, b, c, d)))
    adj = st.holm([t.p for _, t, _ in per])
    tests["per_outcome"] = {o: {**t.with_adjusted(pa).to_json(), "difference": round(df[0], 6),
                                "difference_ci95": [round(df[1], 6), round(df[2], 6)]}
                            for (o, t, df), pa in zip(per, adj, strict=True)}
    out["default_possession"] = _share(d_out.count("possession"), n)
    out["tests"] = tests
    return out


def analyse(cfg: AttackConfig, results: Iterable[AttackResult]) -> dict[str, Any]:
    """``{"zones": {...}, "claim": {...}, "power": {...}}`` for ``results.json``."""
    pairs = pairs_by_zone(cfg, results)
    zones = {str(z): _zone(cfg, z, pairs[z]) for z in cfg.zones}
    prim = [zones[str(z)]["tests"]["goals_and_attempts"] for z in cfg.zones]
    adj = st.holm([t["p"] for t in prim])
    for t, pa in zip(prim, adj, strict=True):
        t["p_adjusted"] = round(pa, 12)
    holds = [bool(t["holds"]) for t in prim]
    any_holm = any(pa < cfg.alpha and t["stp_more"] for t, pa in zip(prim, adj, strict=True))
    claim = {"held": all(holds), "held_in_at_least_one_zone_holm": any_holm,
             "zones_held": [z for z, h in zip(cfg.zones, holds, strict=True) if h]}
    power = {"detectable_difference_80": round(st.detectable_difference(cfg.attacks,
                                                                        cfg.alpha), 4),
             "n_per_arm": cfg.attacks, "alpha": cfg.alpha,
             "statement": (f"{cfg.attacks} attacks per arm detect a difference of about "
                           f"{100 * st.detectable_difference(cfg.attacks, cfg.alpha):.0f} "
                           "points in a share (near 50 %) with 80 % power at the 5 % level "
                           "(unpaired design; the paired McNemar test's power also depends "
                           "on the number of discordant pairs).")}
    return {"zones": zones, "claim": claim, "power": power}
