"""The ``rare-play`` sampler draws the states its docstring describes, with
``random.Random.uniform`` written out: the same numbers as drawing them with it (so
the shares of every playbook are what they were)."""

from __future__ import annotations

import random

from stp.checker.rare import SEED, _draw, field_box
from stp.lang.loader import compile_file
from stp.world import BallState, GameState, Possession, RobotState, WorldState

from .conftest import ROOT


def _reference(res, box, names, free, n, seed):  # type: ignore[no-untyped-def]
    """The sampler as first written, with ``rng.uniform``."""
    rng = random.Random(seed)
    x0, x1, y0, y1 = box
    games = [g for g in GameState if g.value in names] if names else list(GameState)
    poss = list(Possession)
    out = []
    for _ in range(n):
        k = rng.randint(1, max(1, res.team.own))
        active = set(rng.sample(range(res.team.own), k)) if res.team.own else set()
        own = tuple(RobotState(i, (rng.uniform(x0, x1), rng.uniform(y0, y1)), 0.0,
                               active=i in active) for i in range(res.team.own))
        opp = tuple(RobotState(i, (rng.uniform(x0, x1), rng.uniform(y0, y1)), 0.0,
                               active=rng.random() < 0.5) for i in range(res.team.opponents))
        world = WorldState(0.0, BallState((rng.uniform(x0, x1), rng.uniform(y0, y1))), own,
                           opp, rng.choice(poss), rng.choice(games))
        out.append((world, {f: rng.random() < 0.5 for f in free}))
    return out


def test_the_sampler_draws_what_uniform_draws() -> None:
    for path in ("playbooks/paper/table1.cmd", "playbooks/cmd02/main.plb"):
        res = compile_file(ROOT / path).resolved
        box = field_box(res)
        names = res.enums.get("GameState")
        free = ["p", "q"]
        got = _draw(res, box, names, free, 300, SEED)
        want = _reference(res, box, names, free, 300, SEED)
        assert [(c.world, dict(c.facts)) for c in got] == want
        assert all(c.settled for c in got)


def test_the_fast_robot_sets_every_field() -> None:
    import dataclasses

    from stp.checker.rare import ROBOT_FIELDS, _robot

    assert tuple(f.name for f in dataclasses.fields(RobotState)) == ROBOT_FIELDS
    assert _robot(3, (1.5, -2.0), True) == RobotState(3, (1.5, -2.0), 0.0, active=True)
    assert _robot(0, (0.0, 0.0), False) == RobotState(0, (0.0, 0.0), 0.0, active=False)
