"""``stp experiment adapt``: play-weight adaptation against a fixed opponent.

Over a sequence of attacks (alternating the configured zones), the team chooses
between the zone play (the ``stp`` arm: the Section 5 playbook) and the default
strategy (the ``default`` arm) by weights, and updates the chosen one's weight
from the attack's outcome, in the manner of the weighted playbooks of Bowling,
Browning and Veloso ("Plays as effective multiagent plans enabling
opponent-adaptive play selection", ICAPS 2004): Exp3 (Auer et al. 2002), with a
reward of 1 for a goal, 0.5 for an attempt, 0.25 for possession and 0 for a lost
ball (ours; the paper rewards success and failure), an importance-weighted update
``w <- w * exp(rate * reward / p)`` and choice probabilities mixed with ``rate``
of uniform exploration. The opponent is the simulator's fixed scripted defenders.

Each attack's result depends only on its seed and its arm, so both arms are run
once for every attack (in parallel, stored, resumable), and the adaptation then
replays its choices over the stored results: the same as running it online.
Writes ``adapt.json``, ``adapt.md`` and ``adapt.png`` (the weights over time).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from stp.experiments.config import ARMS, AttackConfig
from stp.experiments.runner import AttackResult
from stp.experiments.store import STORE_NAME, Store

__all__ = ["REWARD", "adapt_weights", "run_adapt"]

REWARD = {"goal": 1.0, "attempt": 0.5, "possession": 0.25, "lost": 0.0}
"""Reward per outcome (ours)."""


def adapt_weights(results: dict[tuple[int, int, str], AttackResult], order: list[tuple[int, int]],
                  rate: float, seed: int) -> dict[str, Any]:
    """Run Exp3 over the attacks in ``order`` (``(zone, attack)``); returns the
    probability of choosing each arm before every attack, the choices and rewards."""
    if not 0 < rate <= 1:
        raise ValueError(f"rate must be in (0, 1], got {rate}")
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0xADA97]))
    k = len(ARMS)
    logw = np.zeros(k)
    probs, choices, rewards = [], [], []
    for z, n in order:
        w = np.exp(logw - logw.max())
        p = (1 - rate) * w / w.sum() + rate / k
        i = int(rng.choice(k, p=p))
        r = REWARD[results[(z, n, ARMS[i])].outcome]
        logw[i] += rate * r / p[i] / k
        probs.append([round(float(x), 6) for x in p])
        choices.append(ARMS[i])
        rewards.append(r)
    mean = {a: float(np.mean([REWARD[results[(z, n, a)].outcome] for z, n in order]))
            for a in ARMS}
    return {"arms": list(ARMS), "probabilities": probs, "choices": choices, "rewards": rewards,
            "mean_reward_if_always": mean,
            "mean_reward": float(np.mean(rewards)) if rewards else math.nan}


def run_adapt(cfg: AttackConfig, out: Path, *, rate: float = 0.1, jobs: int | None = None,
              progress: bool = True) -> Path:
    """Run the study; returns the path of ``adapt.md``."""
    from stp.experiments.driver import run_attacks
    from stp.experiments.executor import default_jobs

    run_attacks(cfg, out, jobs=jobs or default_jobs(), progress=progress, write=False)
    with Store.open_existing(out / STORE_NAME) as s:
        res = {(r.zone, r.attack, r.arm): r for r in s.results()}
    order = [(z, n) for n in range(cfg.attacks) for z in cfg.zones]
    doc = {"config": cfg.to_json(), "rate": rate, "reward": REWARD,
           **adapt_weights(res, order, rate, cfg.seed)}
    (out / "adapt.json").write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    _plot(out, doc)
    lines = ["# Play-weight adaptation against the scripted defenders", "",
             f"{len(order)} attacks (zones {', '.join(map(str, cfg.zones))} alternating), Exp3 "
             f"with rate {rate:g}, seed {cfg.seed}.", "", "![weights](adapt.png)", "",
             f"- final probability of the zone play: {doc['probabilities'][-1][0]:.2f}",
             f"- mean reward: {doc['mean_reward']:.3f} (always STP: "
             f"{doc['mean_reward_if_always']['stp']:.3f}, always default: "
             f"{doc['mean_reward_if_always']['default']:.3f})",
             f"- rewards: {REWARD}"]
    p = out / "adapt.md"
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


def _plot(out: Path, doc: dict[str, Any]) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from stp.experiments.outputs import figure_context, save_figure

    with figure_context():
        fig = Figure(figsize=(8, 4), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        pr = np.array(doc["probabilities"])
        for j, arm in enumerate(doc["arms"]):
            ax.plot(range(1, len(pr) + 1), pr[:, j], label=f"P({arm})")
        ax.set_xlabel("attack")
        ax.set_ylabel("choice probability")
        ax.set_ylim(0, 1)
        ax.legend()
        fig.tight_layout()
        save_figure(fig, out / "adapt.png")
