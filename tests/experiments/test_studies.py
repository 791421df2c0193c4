"""The robustness and adaptation studies run and make their plots (tiny sizes)."""

from __future__ import annotations

import json
from pathlib import Path

from stp.cli import main
from stp.experiments.adapt import PLAY_OUTCOME, REWARD, adapt_weights
from stp.experiments.robustness import conditions
from stp.experiments.runner import AttackResult
from stp.runtime.adaptation import AdaptationRule, PlayWeights

TINY = ["--attacks", "1", "--zones", "1", "--seed", "2", "--set", "time_limit_s=4",
        "--quiet", "--jobs", "1"]


def test_robustness_runs_every_mode_and_plots(tmp_path: Path) -> None:
    assert main(["experiment", "robustness", *TINY, "--loss", "0", "0.5", "--noise", "1",
                 "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "robustness.json").read_text())
    modes = {(r["condition"]["quorum"], r["condition"]["agreement"]) for r in doc["rows"]}
    assert modes == {("heard", "lowest-id"), ("heard", "averaged-cost"),
                     ("roster", "lowest-id"), ("roster", "averaged-cost")}
    assert len(doc["rows"]) == 8
    for r in doc["rows"]:
        assert r["attacks"] == 1 and sum(o["count"] for o in r["outcomes"].values()) == 1
        assert 0 <= r["split"]["share"] <= 1
    assert (tmp_path / "robustness.png").read_bytes()[:4] == b"\x89PNG"
    assert "| quorum |" in (tmp_path / "robustness.md").read_text()


def test_conditions_one_factor_at_a_time() -> None:
    c = conditions([0.0, 0.2], [1.0, 3.0], [0.05, 0.2])
    assert c == [{"packet_loss": 0.0, "noise_scale": 1.0, "latency_s": 0.05},
                 {"packet_loss": 0.2, "noise_scale": 1.0, "latency_s": 0.05},
                 {"packet_loss": 0.0, "noise_scale": 3.0, "latency_s": 0.05},
                 {"packet_loss": 0.0, "noise_scale": 1.0, "latency_s": 0.2}]


def _res(arm: str, outcome: str, n: int) -> AttackResult:
    return AttackResult(1, n, arm, 0, outcome, "", 0, 0, 1.0, "ours", "", False, 1, 0, 0, 0, "")


def test_adaptation_moves_towards_the_better_arm_by_the_runtimes_rule() -> None:
    order = [(1, n) for n in range(60)]
    res = {(1, n, "stp"): _res("stp", "goal", n) for n in range(60)}
    res.update({(1, n, "default"): _res("default", "lost", n) for n in range(60)})
    out = adapt_weights(res, order, seed=1)
    assert out["probabilities"][0] == [0.5, 0.5]
    assert out["probabilities"][-1][0] > 0.9
    assert out["mean_reward_if_always"] == {"stp": REWARD["goal"], "default": 0.0}
    assert adapt_weights(res, order, seed=1) == out  # seeded
    # replaying the choices with the runtime's own rule gives the recorded weights
    rule = AdaptationRule()
    w = PlayWeights.of((("stp", 1), ("default", 1)))
    for arm in out["choices"]:
        w = rule.update(w, arm, PLAY_OUTCOME[res[(1, 0, arm)].outcome])
    assert w.as_json() == out["final_weights"]
    assert out["weights"][0] == ["1", "1"]


def test_adapt_command_plots_the_weights(tmp_path: Path) -> None:
    assert main(["experiment", "adapt", *TINY[:-2], "--attacks", "2", "--jobs", "1",
                 "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "adapt.json").read_text())
    assert len(doc["probabilities"]) == 2
    assert (tmp_path / "adapt.png").read_bytes()[:4] == b"\x89PNG"
