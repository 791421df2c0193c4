"""Glue from a playbook file to an agent team: which playbook runs, bad files."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.errors import CompileError, ConfigError
from stp.runtime.run import team_for_file
from stp.sim.env import SimEnv
from stp.sim.scenarios import Attack


def test_section5_runs_its_own_playbook_by_default() -> None:
    team, name = team_for_file("playbooks/paper/section5.stp")
    assert name == "section5"
    env = SimEnv(Attack(zone=1), own_policy=team)
    env.reset(seed=1)
    for _ in range(50):
        env.step()
    assert team.log and set(team.log[-1]) == {1, 2, 3, 4}
    assert team_for_file("playbooks/paper/section5.stp", "msl_default")[1] == "msl_default"
    with pytest.raises(ConfigError, match="no playbook `nope`"):
        team_for_file("playbooks/paper/section5.stp", "nope")


def test_a_legacy_file_runs_its_implied_playbook() -> None:
    assert team_for_file("playbooks/paper/table2.tu")[1] == "table2"


def test_a_file_with_errors_is_refused(tmp_path: Path) -> None:
    bad = tmp_path / "bad.stp"
    bad.write_text("play {")
    with pytest.raises(CompileError):
        team_for_file(bad)
