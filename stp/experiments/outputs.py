"""Writers of a results folder: ``results.json``, ``attacks.csv`` and ``fig5``.

Figures are byte-reproducible: matplotlib's SVG hash salt is fixed and the date
and software metadata dropped.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from stp.experiments.runner import RESULT_FIELDS, AttackResult
from stp.sim.attack_outcome import OUTCOMES

__all__ = ["write_results_json", "write_attacks_csv", "write_fig5", "figure_context",
           "save_figure"]

SVG_SALT = "stp-experiment"


def write_results_json(path: Path, doc: Mapping[str, Any]) -> Path:
    """``results.json`` (sorted keys, two-space indent, final newline)."""
    path.write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return path


def write_attacks_csv(path: Path, results: Iterable[AttackResult]) -> Path:
    """``attacks.csv``: one row per attack and arm, ordered by zone, attack, arm."""
    rows = sorted(results, key=lambda r: (r.zone, r.attack, r.arm))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(RESULT_FIELDS)
    for r in rows:
        d = r.to_row()
        w.writerow([int(d[k]) if isinstance(d[k], bool) else d[k] for k in RESULT_FIELDS])
    path.write_text(buf.getvalue(), encoding="utf-8")
    return path


def figure_context() -> Any:
    """A matplotlib rc context for reproducible output."""
    import matplotlib

    return matplotlib.rc_context({"svg.hashsalt": SVG_SALT, "svg.fonttype": "none",
                                  "font.family": "DejaVu Sans"})


def save_figure(fig: Any, path: Path) -> Path:
    """Save a figure as PNG or SVG without dates or version stamps."""
    meta: dict[str, Any] = ({"Date": None, "Creator": None} if path.suffix == ".svg"
                            else {"Software": None})
    fig.savefig(path, metadata=meta)
    return path


def write_fig5(out_dir: Path, zones: Mapping[str, Any], title_note: str = "") -> list[Path]:
    """``fig5.png`` and ``fig5.svg``: per zone, the share of each outcome for both
    arms with Wilson 95 % intervals (like the paper's Fig. 5)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    paths = []
    with figure_context():
        keys = sorted(zones, key=int)
        fig = Figure(figsize=(5.2 * len(keys), 4.0), dpi=100)
        FigureCanvasAgg(fig)
        axes = fig.subplots(1, len(keys), squeeze=False)[0]
        labels = {"goal": "goal", "attempt": "goal attempt", "possession": "ball possession",
                  "lost": "lost ball"}
        for ax, z in zip(axes, keys, strict=True):
            zd = zones[z]
            for j, (arm, colour, name) in enumerate((("stp", "#1f4e9c", "STP"),
                                                     ("default", "#b0b0b0", "no STP"))):
                sh = zd[f"{arm}_shares"]
                xs = [i + (j - 0.5) * 0.38 for i in range(len(OUTCOMES))]
                ys = [100 * sh[o]["share"] for o in OUTCOMES]
                lo = [100 * (sh[o]["share"] - sh[o]["ci95"][0]) for o in OUTCOMES]
                hi = [100 * (sh[o]["ci95"][1] - sh[o]["share"]) for o in OUTCOMES]
                ax.bar(xs, ys, width=0.36, color=colour, label=name, edgecolor="black",
                       linewidth=0.5)
                ax.errorbar(xs, ys, yerr=[lo, hi], fmt="none", ecolor="black", capsize=3,
                            linewidth=0.8)
            ax.set_xticks(range(len(OUTCOMES)), [labels[o] for o in OUTCOMES], fontsize=8)
            ax.set_ylim(0, 100)
            ax.set_ylabel("attacks (%)")
            ax.set_title(f"attacks from zone {z} (n = {zd['n_pairs']} per arm)", fontsize=10)
            ax.legend(fontsize=8, loc="upper left")
        if title_note:
            fig.suptitle(title_note, fontsize=9)
        fig.tight_layout()
        for suffix in (".png", ".svg"):
            paths.append(save_figure(fig, out_dir / f"fig5{suffix}"))
    return paths
