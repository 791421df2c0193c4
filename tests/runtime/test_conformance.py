"""Conformance of the runtime with the checker (issue 9, "Done when" 5): in seeded
attacks run by the runtime's agents, every recorded sequence of the running play's
roles and tactic states is a path of the checker's product of the same play's
state machines (:mod:`stp.checker.product`, followed by :func:`stp.checker.paths.follow`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pytest

from stp.checker.context import Analysis
from stp.checker.paths import follow, position_of
from stp.checker.product import Model, build_model
from stp.lang.loader import compile_file
from stp.runtime.agent import AgentConfig
from stp.runtime.sim_team import AgentTeam
from stp.sim.env import SimEnv
from stp.sim.scenarios import Attack

COMP = compile_file("playbooks/paper/section5.stp")
AN = Analysis(COMP.resolved)


def _attack(zone: int, seed: int, seconds: float = 12.0) -> AgentTeam:
    res = COMP.resolved
    team = AgentTeam(res, res.playbook("section5"), AgentConfig(key=b"attack team key"),
                     program=COMP.program)
    env = SimEnv(Attack(zone=zone), own_policy=team)
    env.reset(seed=seed)
    for _ in range(int(seconds / env.dt_s)):
        if env.step().terminated:
            break
    return team


def episodes(log: Sequence[dict[int, Any]]) -> list[tuple[str, int, list[list[tuple[str, str] | None]]]]:
    """Runs of one play: (play, filled roles, per tick the (tactic, state) per role).
    A run ends when no robot runs the play any more, or the filled roles change."""
    out: list[tuple[str, int, list[list[tuple[str, str] | None]]]] = []
    cur: tuple[str, tuple[int, ...]] | None = None
    for tick in log:
        runs = [a for a in tick.values() if a.play is not None and a.role is not None
                and a.assignment]
        key = None
        if runs:
            play = runs[0].play
            filled = tuple(i for i, rob in enumerate(runs[0].assignment) if rob >= 0)
            key = (play, filled)
        if key != cur:
            cur = key
            if key is not None:
                out.append((key[0], len(key[1]), []))
        if key is None:
            continue
        n = len(key[1])
        row: list[tuple[str, str] | None] = [None] * n
        for a in runs:
            if a.play == key[0] and a.role < n and a.tactic is not None and a.state is not None:
                seen = row[a.role]
                assert seen is None or seen == (a.tactic, a.state), (
                    f"two robots hold role {a.role} in different states: {seen} and "
                    f"{(a.tactic, a.state)}")
                row[a.role] = (a.tactic, a.state)
        out[-1][2].append(row)
    return out


def _check(team: AgentTeam) -> int:
    """Every run of a selected play in the log is a path of its product; returns the
    number of role transitions followed. The default play is left out: it is regular
    game play, whose roles are taken afresh at each reassignment (``docs/semantics.md``,
    "Events"), which the product of one holder per role does not describe."""
    moves = 0
    default = COMP.resolved.playbook("section5").default_play
    for play, n, rows in episodes(team.log):
        if play == default:
            continue
        model: Model = build_model(AN, COMP.resolved.plays[play], n)
        ticks = []
        for row in rows:
            obs = []
            for i, x in enumerate(row):
                p = None if x is None else position_of(model, i, *x)
                assert x is None or p is not None, f"{play}: role {i} in {x}, not in the product"
                obs.append(p)
            ticks.append(obs)
        bad = follow(model, ticks)
        assert bad is None, f"{play} with {n} play robots: {bad}"
        last: list[int | None] = [None] * n
        for obs in ticks:
            moves += sum(1 for i, p in enumerate(obs) if p is not None and last[i] not in (None, p))
            last = [p if p is not None else q for p, q in zip(obs, last, strict=True)]
    return moves


def test_recorded_runs_are_paths_of_the_product() -> None:
    moves = 0
    for zone, seed in ((1, 1), (1, 2), (2, 1), (2, 2), (1, 3), (2, 3), (1, 4)):
        moves += _check(_attack(zone, seed))
    assert moves > 5  # the roles really moved (the pass of Algorithm 2 among them)


@pytest.mark.slow
def test_many_recorded_runs_are_paths_of_the_product() -> None:
    for zone in (1, 2):
        for seed in range(3, 15):
            _check(_attack(zone, seed))
