"""Eleven agents run the 11-a-side playbook (``playbooks/msl11_match.stp``) in the
simulator's 11 v 11 scene: they agree on a play and fill its eleven roles, one
robot each (issue 9, "Speed": the 11-robot decision cycle is measured on it)."""

from __future__ import annotations

from pathlib import Path

from stp.runtime.run import team_for_file
from stp.sim.env import SimEnv
from stp.sim.scenarios import eleven_v_eleven

ROOT = Path(__file__).resolve().parents[2]


def test_eleven_agents_agree_on_a_play_and_fill_eleven_roles() -> None:
    team, name = team_for_file(ROOT / "playbooks/msl11_match.stp")
    assert name == "msl11_match"
    env = SimEnv(eleven_v_eleven(), own_policy=team)
    env.reset(seed=0)
    for _ in range(int(3.0 / env.dt_s)):
        env.step()
    assert sorted(team.agents) == list(range(1, 12))
    ticks = team.log[4:]  # the first tally comes at the end of the first decision cycle
    assert len(ticks) >= 50
    full = 0
    for tick in ticks:
        plays = {a.play for a in tick.values()}
        roles = sorted(a.role for a in tick.values() if a.role is not None)
        if len(plays) == 1 and None not in plays and roles == list(range(11)):
            full += 1
    # every agent runs the same play with all eleven roles filled, one robot each,
    # in nearly every tick (a play change reaches the robots within a tick or two)
    assert full >= 0.9 * len(ticks), (full, len(ticks))
    # and no two robots ever adopt different plays for the same cycle (roster quorum)
    adopted: dict[int, set[str | None]] = {}
    for tick in team.log:
        for a in tick.values():
            if a.tally is not None:
                adopted.setdefault(a.tally.cycle, set()).add(a.tally.adopted)
    assert len(adopted) >= 25
    assert all(len(v - {None}) <= 1 for v in adopted.values())
    # the keeper is robot 1 (pinned) in every play
    assert all(t[1].role == 0 for t in ticks if t[1].play is not None)
