"""``stp experiment adapt``: play-weight adaptation against a fixed opponent.

Over a sequence of attacks (alternating the configured zones), the team chooses
between the zone play (the ``stp`` arm: the Section 5 playbook) and the default
strategy (the ``default`` arm) by weights, with the runtime's own adaptation
(:mod:`stp.runtime.adaptation`, the agents' rule when ``AgentConfig.adaptation`` is
on): the multiplicative update per outcome of Bowling, Browning and Veloso
("Plays as effective multiagent plans enabling opponent-adaptive play selection",
ICAPS 2004), and the agents' deterministic weighted choice
(:func:`stp.semantics.selection.weighted_choice`, keyed by the team seed and the
attack number), so the study and the agents adapt alike. An attack's outcome
becomes the chosen arm's play outcome (ours): a goal ``succeeded``, a lost ball
``failed``, an attempt or possession ``completed``. The opponent is the
simulator's fixed scripted defenders.

Each attack's result depends only on its seed and its arm, so both arms are run
once for every attack (in parallel, stored, resumable), and the adaptation then
replays its choices over the stored results: the same as running it online.
Writes ``adapt.json``, ``adapt.md`` and ``adapt.png`` (the weights over time).
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from stp.experiments.config import ARMS, AttackConfig
from stp.experiments.runner import AttackResult
from stp.experiments.store import STORE_NAME, Store
from stp.runtime.adaptation import OUTCOMES, AdaptationRule, PlayWeights
from stp.semantics.selection import weighted_choice

__all__ = ["REWARD", "PLAY_OUTCOME", "adapt_weights", "run_adapt"]

PLAY_OUTCOME = {"goal": "succeeded", "attempt": "completed", "possession": "completed",
                "lost": "failed"}
"""The play outcome an attack outcome counts as for the update (ours)."""

REWARD = {"goal": 1.0, "attempt": 0.5, "possession": 0.25, "lost": 0.0}
"""A score per outcome, used only to summarise the run (ours); the update reads
:data:`PLAY_OUTCOME`."""


def adapt_weights(results: dict[tuple[int, int, str], AttackResult], order: list[tuple[int, int]],
                  seed: int, rule: AdaptationRule | None = None) -> dict[str, Any]:
    """Adapt over the attacks in ``order`` (``(zone, attack)``); returns the weights
    and the choice probabilities before every attack, the choices and rewards."""
    rule = rule if rule is not None else AdaptationRule()
    weights = PlayWeights.of((a, Fraction(1)) for a in ARMS)
    probs, wts, choices, rewards = [], [], [], []
    for i, (z, n) in enumerate(order):
        total = sum(w for _, w in weights.plays)
        probs.append([round(float(w / total), 6) for _, w in weights.plays])
        wts.append([str(w) for _, w in weights.plays])
        arm = weighted_choice(weights.plays, seed, i)
        assert arm is not None
        outcome = results[(z, n, arm)].outcome
        weights = rule.update(weights, arm, PLAY_OUTCOME[outcome])
        choices.append(arm)
        rewards.append(REWARD[outcome])
    mean = {a: float(np.mean([REWARD[results[(z, n, a)].outcome] for z, n in order]))
            for a in ARMS}
    return {"arms": list(ARMS), "probabilities": probs, "weights": wts, "choices": choices,
            "rewards": rewards, "final_weights": weights.as_json(),
            "rule": {"factors": {o: str(rule.factor(o)) for o in OUTCOMES},
                     "floor": str(rule.floor)},
            "mean_reward_if_always": mean,
            "mean_reward": float(np.mean(rewards)) if rewards else math.nan}


def run_adapt(cfg: AttackConfig, out: Path, *, jobs: int | None = None,
              progress: bool = True) -> Path:
    """Run the study; returns the path of ``adapt.md``."""
    from stp.experiments.driver import run_attacks
    from stp.experiments.executor import default_jobs

    run_attacks(cfg, out, jobs=jobs or default_jobs(), progress=progress, write=False)
    with Store.open_existing(out / STORE_NAME) as s:
        res = {(r.zone, r.attack, r.arm): r for r in s.results()}
    order = [(z, n) for n in range(cfg.attacks) for z in cfg.zones]
    doc = {"config": cfg.to_json(), "play_outcome": PLAY_OUTCOME, "reward": REWARD,
           **adapt_weights(res, order, cfg.seed)}
    (out / "adapt.json").write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    _plot(out, doc)
    lines = ["# Play-weight adaptation against the scripted defenders", "",
             f"{len(order)} attacks (zones {', '.join(map(str, cfg.zones))} alternating), "
             "the runtime's multiplicative update per outcome (`stp.runtime.adaptation`: "
             f"factors {doc['rule']['factors']}, floor {doc['rule']['floor']}; a goal counts "
             "as `succeeded`, a lost ball as `failed`, an attempt or possession as "
             f"`completed`), the agents' seeded weighted choice, seed {cfg.seed}.", "",
             "![weights](adapt.png)", "",
             f"- final probability of the zone play: {doc['probabilities'][-1][0]:.2f}"
             if order else "- no attacks",
             f"- final weights: {doc['final_weights']}",
             f"- mean score: {doc['mean_reward']:.3f} (always STP: "
             f"{doc['mean_reward_if_always']['stp']:.3f}, always default: "
             f"{doc['mean_reward_if_always']['default']:.3f}; score per outcome {REWARD})"]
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
