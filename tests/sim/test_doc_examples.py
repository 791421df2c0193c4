"""The Python examples of the simulator's docs run as written (issue 11, point 10:
``env.observe(id)`` right after ``reset`` in docs/simulator-skills.md)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
_BLOCK = re.compile(r"```python\n(.*?)```", re.S)


def _blocks(name: str) -> list[str]:
    return _BLOCK.findall((DOCS / name).read_text(encoding="utf-8"))


def test_simulator_md_example_runs() -> None:
    blocks = _blocks("simulator.md")
    assert blocks
    for code in blocks:
        ns: dict[str, object] = {}
        exec(compile(code, "docs/simulator.md", "exec"), ns)  # noqa: S102 - our own docs
        assert ns["r"].terminated or ns["r"].truncated  # type: ignore[attr-defined]


@pytest.mark.parametrize("code", _blocks("simulator-skills.md"))
def test_simulator_skills_md_example_runs_right_after_reset(code: str) -> None:
    from stp.sim import Attack, SimEnv

    env = SimEnv(Attack(zone=1), own_policy=None)
    env.reset(seed=2)  # and nothing else: no step before the example observes
    ns: dict[str, object] = {"env": env}
    exec(compile(code, "docs/simulator-skills.md", "exec"), ns)  # noqa: S102 - our own docs
    assert env.step_count == 1


def test_simulator_md_set_up_files_load(tmp_path: Path) -> None:
    """The JSON set-ups of docs/simulator.md are valid set-up files."""
    from stp.sim.setup_file import load_setup

    blocks = re.findall(r"```json\n(.*?)```", (DOCS / "simulator.md").read_text(encoding="utf-8"),
                        re.S)
    assert len(blocks) >= 2
    for k, text in enumerate(blocks):
        f = tmp_path / f"s{k}.json"
        f.write_text(text)
        sc = load_setup(f)
        assert sc.own_ids
    assert sc.expect is not None and sc.start.hold_timers == "run_out"
