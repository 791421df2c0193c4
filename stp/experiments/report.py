"""``report.md`` and ``report.html``: the set-up, the tables, the tests, the
figures and a plain-words conclusion, written from ``results.json``'s document.

The report is built as blocks (headings, paragraphs, tables, images) and rendered
twice, so the two files say the same thing.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from stp.experiments.config import AttackConfig
from stp.experiments.history import HISTORY_HEADER, history_rows, load_history
from stp.experiments.runner import AttackResult
from stp.sim.attack_outcome import OUTCOMES

__all__ = ["write_report", "conclusion", "headline"]

Block = tuple[str, Any]


def _pct(x: float) -> str:
    return f"{100 * x:.0f} %"


def _ci(ci: Sequence[float]) -> str:
    return f"[{100 * ci[0]:.0f}, {100 * ci[1]:.0f}]"


def _p(p: float) -> str:
    return "< 0.0001" if p < 1e-4 else f"{p:.4f}"


def _zone_words(z: str, zd: dict[str, Any], alpha: float) -> str:
    t = zd["tests"]["goals_and_attempts"]
    lost = zd["tests"]["lost"]
    d = t["difference"]
    ci = t["difference_ci95"]
    if t["holds"]:
        main = (f"Zone {z}: with STP, goals plus attempts were significantly more frequent "
                f"(paired difference {100 * d:+.0f} points, 95 % CI {_ci(ci)}, exact McNemar "
                f"p = {_p(t['p'])}).")
    elif t["p"] < alpha:
        main = (f"Zone {z}: goals plus attempts differed significantly, but in favour of the "
                f"default strategy ({100 * d:+.0f} points, 95 % CI {_ci(ci)}, "
                f"p = {_p(t['p'])}): the claim does not hold here.")
    else:
        main = (f"Zone {z}: more goals plus attempts with STP is not shown at this sample size "
                f"({100 * d:+.0f} points, 95 % CI {_ci(ci)}, exact McNemar p = {_p(t['p'])}).")
    eq = lost["equivalence"]
    if lost["differ"]:
        lw = (f" Lost balls differed ({100 * lost['difference']:+.0f} points, 95 % CI "
              f"{_ci(lost['difference_ci95'])}, p = {_p(lost['p'])}).")
    elif eq["equivalent"]:
        lw = (f" Lost balls were shown equivalent within +-{100 * eq['margin']:.0f} points "
              f"(TOST p = {_p(eq['p'])}; difference {100 * lost['difference']:+.0f} points).")
    else:
        lw = (f" Lost balls: not shown to differ, not shown equivalent (difference "
              f"{100 * lost['difference']:+.0f} points, 95 % CI "
              f"{_ci(lost['difference_ci95'])}; TOST p = {_p(eq['p'])} against "
              f"+-{100 * eq['margin']:.0f} points).")
    return main + lw


def conclusion(doc: dict[str, Any]) -> str:
    """The plain-words answer: did the paper's claim hold here?"""
    cfg = doc["config"]
    claim = doc["claim"]
    zones = doc["zones"]
    if claim["held"]:
        head = ("The paper's claim held here: in every zone, STP gave significantly more goals "
                "plus attempts than the default strategy.")
    elif claim["held_in_at_least_one_zone_holm"]:
        head = ("The paper's claim held in part: STP gave significantly more goals plus "
                f"attempts in zone(s) {', '.join(map(str, claim['zones_held']))} only "
                "(Holm-adjusted over the zones).")
    else:
        head = ("The paper's claim did not hold here: more goals plus attempts with STP is not "
                "shown in any zone at this sample size.")
    parts = [head] + [_zone_words(z, zones[z], cfg["alpha"]) for z in sorted(zones, key=int)]
    return " ".join(parts)


def headline(doc: dict[str, Any]) -> list[str]:
    """A few lines for the terminal."""
    out = []
    for z in sorted(doc["zones"], key=int):
        zd = doc["zones"][z]
        t = zd["tests"]["goals_and_attempts"]
        s, d = zd["stp"], zd["default"]
        out.append(f"zone {z}: goals+attempts STP {s['goal'] + s['attempt']}/{zd['n_pairs']}, "
                   f"default {d['goal'] + d['attempt']}/{zd['n_pairs']} (McNemar p = "
                   f"{_p(t['p'])}); lost STP {s['lost']}, default {d['lost']}; zone play "
                   f"adopted in {zd['stp_zone_play_adopted']['count']}/{zd['n_pairs']}")
    out.append("claim held: " + ("yes" if doc["claim"]["held"] else "no"))
    return out


def _blocks(cfg: AttackConfig, doc: dict[str, Any], results: Sequence[AttackResult],
            fig4: Path | None, replays: Sequence[Path]) -> list[Block]:
    c = doc["config"]
    env = c["environment"]
    b: list[Block] = [("h1", "Attacks with and without STP (the paper's Section 5)")]
    b.append(("h2", "Conclusion"))
    b.append(("p", conclusion(doc)))
    b.append(("p", doc["power"]["statement"] + " A result that is not significant reads "
              "\"not shown at this sample size\", not \"the claim failed\"."))
    b.append(("h2", "Set-up"))
    b.append(("ul", [
        f"{cfg.attacks} attacks per zone and arm, zones {', '.join(map(str, cfg.zones))}, "
        f"seed {cfg.seed}; attack n of both arms has the same seed, so the same start "
        "(paired runs).",
        f"Arm `stp`: playbook `{cfg.stp.playbook}` of `{cfg.stp.path}`; arm `default`: "
        f"playbook `{cfg.default.playbook}` of `{cfg.default.path}`; both run by the "
        "runtime's agents (one per robot, voting over a simulated network, quorum "
        f"`{cfg.quorum}`, assignment agreement `{cfg.agreement}`).",
        "4 attackers (goalkeeper and three field robots) against the simulator's two "
        "scripted defenders; the ball starts loose in the zone, and the attack starts at "
        "t = 0: outcomes count from then on (a defender taking the loose ball first is "
        "`lost`).",
        f"Outcomes by the rules of `docs/semantics.md`, \"Attack outcomes\"; time limit "
        f"{cfg.time_limit_s:g} s (then `possession`); {cfg.passes_for_possession} completed "
        "passes are `possession` (paper).",
        f"Sensing `{cfg.sensing}` (noise x{cfg.noise_scale:g}), packet loss "
        f"{cfg.packet_loss:g}, message delay up to {cfg.net_delay_s:g} s.",
        f"Statistics fixed before the run: alpha {cfg.alpha:g}; TOST margin "
        f"+-{100 * cfg.equivalence_margin:.0f} points; {cfg.resamples} resamples for the "
        "table's permutation test (seeded from the run's seed).",
        f"stp-toolkit {env['versions']['stp-toolkit']}, git {str(env['git_commit'])[:12]}"
        f"{' (dirty tree)' if env['git_dirty'] else ''}, {env['platform']}, {env['cpu']}.",
    ]))
    b.append(("h2", "Results"))
    b.append(("img", ("fig5.png", "Fig. 5: outcome shares per zone with Wilson 95 % intervals")))
    rows = []
    for z in sorted(doc["zones"], key=int):
        zd = doc["zones"][z]
        for arm in ("stp", "default"):
            sh = zd[f"{arm}_shares"]
            rows.append([z, arm] + [f"{sh[o]['count']} ({_pct(sh[o]['share'])}, "
                                    f"{_ci(sh[o]['ci95'])})" for o in OUTCOMES])
    b.append(("table", (["zone", "arm", *OUTCOMES], rows)))
    b.append(("h2", "Tests"))
    trows = []
    for z in sorted(doc["zones"], key=int):
        t = doc["zones"][z]["tests"]
        ga = t["goals_and_attempts"]
        trows.append([z, "goals+attempts (primary)", ga["name"], f"{ga['statistic']:g}",
                      _p(ga["p"]), _p(ga["p_adjusted"]),
                      f"{100 * ga['difference']:+.0f} {_ci(ga['difference_ci95'])}"])
        f = t["goals_and_attempts_fisher"]
        trows.append([z, "goals+attempts (unpaired)", f["name"], f"{f['statistic']:.3g}",
                      _p(f["p"]), "", ""])
        lo = t["lost"]
        trows.append([z, "lost", lo["name"], f"{lo['statistic']:g}", _p(lo["p"]), "",
                      f"{100 * lo['difference']:+.0f} {_ci(lo['difference_ci95'])}"])
        eq = lo["equivalence"]
        trows.append([z, f"lost equivalent (+-{100 * eq['margin']:.0f})", eq["name"],
                      f"{eq['statistic']:.3g}", _p(eq["p"]), "", ""])
        tb = t["table"]
        trows.append([z, "whole 4x4 table", f"{tb['name']} ({tb['resamples']}, seed "
                      f"{tb['seed']})", f"{tb['statistic']:.3g}", _p(tb["p"]), "", ""])
        sm = tb["stuart_maxwell"]
        trows.append([z, "whole 4x4 table", f"{sm['name']} (df {sm['df']})",
                      f"{sm['statistic']:.3g}", _p(sm["p"]), "", ""])
        for o, po in t["per_outcome"].items():
            trows.append([z, o, po["name"], f"{po['statistic']:g}", _p(po["p"]),
                          _p(po["p_adjusted"]),
                          f"{100 * po['difference']:+.0f} {_ci(po['difference_ci95'])}"])
    b.append(("table", (["zone", "endpoint", "test", "statistic", "p", "p (Holm)",
                         "STP - default, points [95 % CI]"], trows)))
    b.append(("h2", "The paper's observations, here"))
    obs = []
    for z in sorted(doc["zones"], key=int):
        zd = doc["zones"][z]
        dp = zd["default_possession"]
        zp = zd["stp_zone_play_adopted"]
        obs.append(f"Zone {z}: the default arm ended in possession in {dp['count']} of "
                   f"{dp['n']} attacks ({_pct(dp['share'])}, 95 % CI {_ci(dp['ci95'])}); the "
                   f"paper says attacks without the plays \"resulted mostly in ball "
                   f"possession\". The zone play was adopted by the whole team in "
                   f"{zp['count']} of {zp['n']} STP attacks ({_pct(zp['share'])}).")
    b.append(("ul", obs))
    b.append(("p", "The paper's Fig. 5 values are not available to us. The only copy of the "
              "paper this project has is its text, and the text states no number of Fig. 5 "
              "(not a count, not a share): it says only that STP gave \"significantly more "
              "goals and goal attempts\", that the number of lost balls \"is equal for both\", "
              "and that attacks without the plays \"resulted mostly in ball possession\". So "
              "there are no paper values to set beside ours, and none are read off the "
              "figure."))
    runs = load_history()
    if runs:
        b.append(("h2", "Results before and after each fix"))
        b.append(("p", "Earlier runs of this experiment, each at the commit named (from "
                  "`stp/experiments/fix_history.json`; `docs/experiments.md` says what each "
                  "fix changed and why), then this run. Each fix is a rule of the runtime "
                  "that was wrong against the paper's Algorithm 1 or `docs/semantics.md`; "
                  "the simulator, the opponents, the plays, the time limit and the outcome "
                  "rules were not changed."))
        b.append(("table", (HISTORY_HEADER, history_rows(
            runs, doc, str(env.get("git_commit") or "unknown")))))
    b.append(("h2", "The same start with and without STP (Fig. 4)"))
    if fig4 is not None:
        b.append(("img", (fig4.name, "Fig. 4: attack 0 of the first zone, with STP (left) "
                          "and without (right)")))
    if replays:
        b.append(("ul", [f"[{p.name}](replays/{p.name})" for p in replays
                         if p.suffix == ".html"]))
    b.append(("h2", "Files"))
    b.append(("ul", ["`results.json`: configuration, counts, every test.",
                     "`attacks.csv`: one row per attack and arm (seed, outcome, passes, "
                     "shots, duration, plays, agreement counts, trajectory digest).",
                     "`results.sqlite`: the store (resume, extend, merge).",
                     "`stp experiment replay DIR --zone Z --attack N --arm A` re-runs a row."]))
    return b


def _md(blocks: list[Block]) -> str:
    out = []
    for kind, v in blocks:
        if kind == "h1":
            out.append(f"# {v}\n")
        elif kind == "h2":
            out.append(f"## {v}\n")
        elif kind == "p":
            out.append(f"{v}\n")
        elif kind == "ul":
            out.append("\n".join(f"- {x}" for x in v) + "\n")
        elif kind == "img":
            out.append(f"![{v[1]}]({v[0]})\n")
        elif kind == "table":
            head, rows = v
            lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
            out.append("\n".join(lines) + "\n")
    return "\n".join(out)


def _inline(text: str) -> str:
    import re

    t = html.escape(text)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    return re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', t)


def _html(blocks: list[Block]) -> str:
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
           "<title>STP attack experiment</title>",
           "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto;}"
           "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #999;"
           "padding:2px 6px}img{max-width:100%}</style></head><body>"]
    for kind, v in blocks:
        if kind in ("h1", "h2"):
            out.append(f"<{kind}>{html.escape(v)}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{_inline(v)}</p>")
        elif kind == "ul":
            out.append("<ul>" + "".join(f"<li>{_inline(x)}</li>" for x in v) + "</ul>")
        elif kind == "img":
            out.append(f"<figure><img src=\"{html.escape(v[0])}\" alt=\"{html.escape(v[1])}\">"
                       f"<figcaption>{html.escape(v[1])}</figcaption></figure>")
        elif kind == "table":
            head, rows = v
            out.append("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head)
                       + "</tr>" + "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>"
                                                            for c in r) + "</tr>" for r in rows)
                       + "</table>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write_report(cfg: AttackConfig, out: Path, doc: dict[str, Any],
                 results: Sequence[AttackResult], *, fig4: Path | None = None,
                 replays: Sequence[Path] = ()) -> list[Path]:
    """Write ``report.md`` and ``report.html`` in ``out``."""
    blocks = _blocks(cfg, doc, results, fig4, replays)
    md = out / "report.md"
    md.write_text(_md(blocks), encoding="utf-8")
    h = out / "report.html"
    h.write_text(_html(blocks), encoding="utf-8")
    return [md, h]
