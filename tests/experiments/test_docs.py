"""The `stp experiment` commands of the README and docs/experiments.md parse as
written, and the README's figure exists."""

from __future__ import annotations

import argparse
import re
import shlex
from pathlib import Path

from stp.experiments.cli import add_arguments

ROOT = Path(__file__).resolve().parents[2]


def _commands(text: str) -> list[str]:
    out = []
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
            line = line.split("#")[0].strip()
            if line.startswith("stp experiment"):
                out.append(line)
    return out


def test_documented_commands_parse() -> None:
    cmds = _commands((ROOT / "docs" / "experiments.md").read_text())
    cmds += _commands((ROOT / "README.md").read_text())
    assert len(cmds) >= 8
    for c in cmds:
        p = argparse.ArgumentParser(prog="stp experiment", exit_on_error=False)
        add_arguments(p)
        p.parse_args(shlex.split(c)[2:])


def test_readme_figure_exists() -> None:
    readme = (ROOT / "README.md").read_text()
    for img in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", readme):
        assert (ROOT / img).is_file(), img
