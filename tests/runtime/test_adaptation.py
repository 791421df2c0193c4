"""Play-weight adaptation (``stp.runtime.adaptation``): the multiplicative update
per outcome, and agents of one team that record the same outcomes holding the same
weights, which their selection then uses."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

from stp.errors import ConfigError
from stp.lang import ir
from stp.lang.loader import compile_file
from stp.runtime.adaptation import DEFAULT_FACTORS, AdaptationRule, PlayWeights
from stp.runtime.agent import Agent, AgentConfig, decision_params
from stp.runtime.network import SimulatedNetwork
from stp.runtime.selection import View, choose_vote
from stp.world import BallState, Possession, RobotState, WorldState

COMP = compile_file("playbooks/paper/section5.stp")
RES = COMP.resolved
PB = RES.playbook("section5")


def test_the_update_multiplies_by_the_outcomes_factor_with_a_floor() -> None:
    rule = AdaptationRule()
    w = PlayWeights.of((("A", 1), ("B", 2), ("Z", 0)))
    assert rule.update(w, "A", "succeeded").weight("A") == F(4, 3)
    assert rule.update(w, "B", "failed").weight("B") == F(3, 2)
    assert rule.update(w, "A", "completed") == w and rule.update(w, "A", "aborted") == w
    assert rule.update(w, "Z", "succeeded").weight("Z") == 0  # weight 0: never chosen
    assert rule.update(w, "MSLDefault", "failed") == w  # not a listed play
    for _ in range(40):
        w = rule.update(w, "A", "failed")
    assert w.weight("A") == F(1, 100)  # the floor keeps it selectable
    assert dict(DEFAULT_FACTORS)["succeeded"] * dict(DEFAULT_FACTORS)["failed"] == 1
    assert PlayWeights.of((("A", F(4, 3)),)).as_json() == {"A": "4/3"}


def test_bad_rules_and_weights_are_clear_errors() -> None:
    with pytest.raises(ConfigError, match="unknown outcomes"):
        AdaptationRule(factors={"won": F(2)})
    with pytest.raises(ConfigError, match="positive"):
        AdaptationRule(factors={"failed": F(0)})
    with pytest.raises(ConfigError, match="unknown play outcome"):
        AdaptationRule().update(PlayWeights.of((("A", 1),)), "A", "won")
    with pytest.raises(ConfigError, match="twice"):
        PlayWeights.of((("A", 1), ("A", 2)))
    net = SimulatedNetwork((0,), np.random.default_rng(0))
    with pytest.raises(ConfigError, match="weights name"):
        Agent(RES, PB, _Robot(0), net.endpoint(0), AgentConfig(key=b"12345678"), roster=(0,),
              weights=PlayWeights.of((("Other", 1),)))


def test_weighted_choice_follows_the_adapted_weights() -> None:
    pb = PB.__class__("w", (("A", F(1)), ("B", F(1))), ir.SelectionMode.WEIGHTS, None, None)
    from stp.runtime.selection import SelectionSpec

    rule = AdaptationRule(factors={"failed": F(1, 100)}, floor=F(1, 10**6))
    w = PlayWeights.of(pb.plays)
    for _ in range(3):
        w = rule.update(w, "A", "failed")
    spec = SelectionSpec.from_playbook(pb.__class__("w", w.plays, pb.selection, None, None))
    votes = [choose_vote(spec, View(frozenset({"A", "B"})), None, None, 5, c)[0]
             for c in range(200)]
    assert votes.count("B") >= 195  # A's weight fell to a millionth of B's


class _Robot:
    def __init__(self, rid: int) -> None:
        self._id = rid
        self.w = _world(0.0, Possession.OURS)

    @property
    def robot_id(self) -> int:
        return self._id

    def world(self) -> WorldState:
        return self.w

    def run_skill(self, skill, args):  # type: ignore[no-untyped-def]
        from stp.robot import SkillStatus

        return SkillStatus.RUNNING

    def decide(self, decision, args):  # type: ignore[no-untyped-def]
        return 0


def _world(t: float, possession: Possession) -> WorldState:
    own = (RobotState(0, (0.0, -10.5), 1.57), RobotState(1, (0.5, -5.5), 1.57),
           RobotState(2, (-4.0, 1.0), 1.57), RobotState(3, (4.0, 1.0), 1.57))
    return WorldState(t, BallState((0.0, -5.0)), own, (), possession)


@pytest.mark.parametrize("adapt", [True, False])
def test_a_team_adapts_its_weights_alike_when_a_play_ends(adapt: bool) -> None:
    net = SimulatedNetwork((0, 1, 2, 3), np.random.default_rng(0))
    rule = AdaptationRule(factors={"aborted": F(1, 2)}) if adapt else None
    cfg = AgentConfig(key=b"adaptive team key", adaptation=rule)
    robots = [_Robot(i) for i in range(4)]
    agents = [Agent(RES, PB, rb, net.endpoint(i), cfg, roster=(0, 1, 2, 3),
                    decision_params=decision_params(COMP.program)) for i, rb in enumerate(robots)]
    t = 0.0
    for poss, t1 in ((Possession.OURS, 0.6), (Possession.THEIRS, 1.0)):
        while t < t1 - 1e-9:
            net.set_time(t)
            for a, rb in zip(agents, robots, strict=True):
                rb.w = _world(t, poss)
                a.tick(t)
            t = round(t + 0.05, 6)
    assert all([(h.play, h.outcome) for h in a.history] == [("AttackWithThree", "aborted")]
               for a in agents)
    weights = {a.weights for a in agents}
    assert len(weights) == 1  # the same outcomes, the same exact weights
    w = weights.pop()
    assert w.weight("AttackWithThree") == (F(1, 2) if adapt else F(1))
    assert w.weight("AttackFromZone2") == 1
    assert all(dict((p.name, p.weight) for p in a.node.config.spec.plays) == dict(w.plays)
               for a in agents)  # the selection uses them
