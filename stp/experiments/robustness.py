"""``stp experiment robustness``: the STP arm under sensing noise, sensing latency
and packet loss, for each quorum mode (``heard``, ``roster``) and each assignment
agreement mode (``lowest-id``, ``averaged-cost``).

Each condition is an attack experiment of its own (its own results store in
``OUT/runs/<name>``, resumable), run for the ``stp`` arm only. Reported per
condition and mode:

- agreement: the share of attacks in which the whole team adopted a zone play,
  the share of decision cycles in which two robots ran different non-default
  plays (split), and the share in which a robot ran the default play while
  another voted for a play (fallback), and cycles with no majority;
- the attack outcomes, with Wilson intervals.

Writes ``robustness.json``, ``robustness.md`` and ``robustness.png``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from stp.experiments import stats as st
from stp.experiments.config import AttackConfig
from stp.experiments.runner import AttackResult
from stp.experiments.store import STORE_NAME, Store
from stp.sim.attack_outcome import OUTCOMES

__all__ = ["run_robustness", "conditions", "summarise"]

QUORUMS = ("heard", "roster")
AGREEMENTS = ("lowest-id", "averaged-cost")


def conditions(losses: Sequence[float], noises: Sequence[float],
               latencies: Sequence[float]) -> list[dict[str, float]]:
    """The sweep: every packet loss at the first noise and latency, then every other
    noise and every other latency at no loss (one factor at a time)."""
    n0, l0 = noises[0], latencies[0]
    out = [{"packet_loss": p, "noise_scale": n0, "latency_s": l0} for p in losses]
    out += [{"packet_loss": losses[0], "noise_scale": n, "latency_s": l0} for n in noises[1:]]
    out += [{"packet_loss": losses[0], "noise_scale": n0, "latency_s": lt}
            for lt in latencies[1:]]
    return out


def _name(c: dict[str, Any]) -> str:
    return (f"{c['quorum']}_{c['agreement']}_loss{c['packet_loss']:g}_noise{c['noise_scale']:g}"
            f"_lat{c['latency_s']:g}")


def summarise(results: Sequence[AttackResult]) -> dict[str, Any]:
    """Agreement and outcome figures of one condition's results."""
    n = len(results)
    cycles = sum(r.cycles for r in results)
    out: dict[str, Any] = {"attacks": n, "cycles": cycles}
    k = sum(1 for r in results if r.zone_play)
    lo, hi = st.wilson(k, n)
    out["agreed"] = {"count": k, "share": k / n if n else 0.0, "ci95": [lo, hi]}
    for key in ("split", "fallback", "no_agreement"):
        c = sum(getattr(r, key) for r in results)
        out[key] = {"cycles": c, "share": c / cycles if cycles else 0.0,
                    "attacks": sum(1 for r in results if getattr(r, key) > 0)}
    outs = {}
    for o in OUTCOMES:
        c = sum(1 for r in results if r.outcome == o)
        lo, hi = st.wilson(c, n)
        outs[o] = {"count": c, "share": c / n if n else 0.0, "ci95": [lo, hi]}
    out["outcomes"] = outs
    return out


def run_robustness(base: AttackConfig, out: Path, *, jobs: int, backend: str = "local",
                   losses: Sequence[float] = (0.0, 0.2, 0.4),
                   noises: Sequence[float] = (1.0, 3.0), latencies: Sequence[float] = (0.05,),
                   progress: bool = True) -> Path:
    """Run the sweep; returns the path of ``robustness.md``."""
    from stp.experiments.driver import lint_arms, run_attacks

    errors = lint_arms(base)
    if errors:
        from stp.experiments.driver import LintFailed

        raise LintFailed("the playbooks have lint errors:\n  " + "\n  ".join(errors))
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for q in QUORUMS:
        for a in AGREEMENTS:
            for c in conditions(losses, noises, latencies):
                cond = {"quorum": q, "agreement": a, **c}
                cfg = base.replace(quorum=q, agreement=a, packet_loss=c["packet_loss"],
                                   noise_scale=c["noise_scale"], latency_s=c["latency_s"])
                folder = out / "runs" / _name(cond)
                run_attacks(cfg, folder, jobs=jobs, backend=backend, progress=progress,
                            lint=False, write=False, arms=("stp",))
                with Store.open_existing(folder / STORE_NAME) as s:
                    res = [r for r in s.results()
                           if r.arm == "stp" and r.attack < cfg.attacks and r.zone in cfg.zones]
                rows.append({"condition": cond, **summarise(res)})
    doc = {"config": base.to_json(), "losses": list(losses), "noises": list(noises),
           "latencies": list(latencies), "rows": rows}
    (out / "robustness.json").write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    _plot(out, rows)
    return _report(out, base, rows)


def _outcome_share(o: str) -> Any:
    def f(r: dict[str, Any]) -> float:
        share: float = r["outcomes"][o]["share"]
        return share
    return f


def _plot(out: Path, rows: list[dict[str, Any]]) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from stp.experiments.outputs import figure_context, save_figure

    with figure_context():
        panels = [("agreed (share of attacks)", lambda r: r["agreed"]["share"]),
                  ("split (share of cycles)", lambda r: r["split"]["share"]),
                  ("fallback (share of cycles)", lambda r: r["fallback"]["share"])]
        panels += [(f"{o} (share of attacks)", _outcome_share(o)) for o in OUTCOMES]
        fig = Figure(figsize=(14, 7), dpi=100)
        FigureCanvasAgg(fig)
        axes = fig.subplots(2, 4).ravel()
        modes = sorted({(r["condition"]["quorum"], r["condition"]["agreement"]) for r in rows})
        for ax, (title, f) in zip(axes, panels, strict=False):
            for m in modes:
                sel = [r for r in rows
                       if (r["condition"]["quorum"], r["condition"]["agreement"]) == m]
                labels = [f"loss {r['condition']['packet_loss']:g}\nnoise "
                          f"x{r['condition']['noise_scale']:g}\nlat "
                          f"{r['condition']['latency_s']:g}" for r in sel]
                ax.plot(range(len(sel)), [f(r) for r in sel], marker="o", label=f"{m[0]}, {m[1]}")
                ax.set_xticks(range(len(sel)), labels, fontsize=6)
            ax.set_title(title, fontsize=9)
            ax.set_ylim(-0.02, 1.02)
        axes[0].legend(fontsize=7)
        axes[-1].set_axis_off()
        fig.tight_layout()
        save_figure(fig, out / "robustness.png")


def _report(out: Path, base: AttackConfig, rows: list[dict[str, Any]]) -> Path:
    lines = ["# Robustness of the STP arm", "",
             f"{base.attacks} attacks per zone (zones {', '.join(map(str, base.zones))}), seed "
             f"{base.seed}, STP arm only. One factor at a time: packet loss, sensing noise "
             "(multiplier of the simulator's defaults), sensing latency.", "",
             "![robustness](robustness.png)", "",
             "| quorum | agreement | loss | noise | latency (s) | agreed | split cycles | "
             "fallback cycles | " + " | ".join(OUTCOMES) + " |",
             "|" + "---|" * (8 + len(OUTCOMES))]
    for r in rows:
        c = r["condition"]
        lines.append(f"| {c['quorum']} | {c['agreement']} | {c['packet_loss']:g} | "
                     f"{c['noise_scale']:g} | {c['latency_s']:g} | "
                     f"{r['agreed']['count']}/{r['attacks']} | {100 * r['split']['share']:.1f} % | "
                     f"{100 * r['fallback']['share']:.1f} % | "
                     + " | ".join(f"{r['outcomes'][o]['count']}" for o in OUTCOMES) + " |")
    p = out / "robustness.md"
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p
