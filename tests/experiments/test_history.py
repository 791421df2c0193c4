"""The data file of earlier runs (before and after each fix) and its table."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from stp.errors import ConfigError
from stp.experiments.history import (
    HISTORY_FILE,
    HISTORY_HEADER,
    entry_from_results,
    history_rows,
    load_history,
    parse_history,
)

COUNTS = {"goal": 1, "attempt": 2, "possession": 3, "lost": 4}


def _doc() -> dict:  # type: ignore[type-arg]
    zone = {"stp": COUNTS, "default": {**COUNTS, "goal": 0},
            "tests": {"goals_and_attempts_p": 0.5, "lost_p": 1.0},
            "stp_zone_play_adopted": {"count": 9}}
    return {"config": {"seed": 3, "attacks": 10}, "zones": {"1": zone}}


def test_the_shipped_history_names_real_commits_and_runs_of_the_papers_size() -> None:
    runs = load_history()
    assert runs, "the shipped history is empty"
    repo = Path(__file__).resolve().parents[2]
    known = subprocess.run(["git", "-C", str(repo), "rev-list", "--all"], capture_output=True,
                           text=True, check=False).stdout
    for r in runs:
        assert r.attacks == 60 and {z for z, _ in r.zones} == {"1", "2"}
        for _, z in r.zones:
            assert sum(n for _, n in z.stp) == 60 == sum(n for _, n in z.default)
        if known:  # inside a git checkout: every commit is one of its own
            assert any(line.startswith(r.commit) for line in known.splitlines()), r.commit
    assert {r.seed for r in runs} >= {0, 1}


def test_rows_show_each_run_then_this_one() -> None:
    runs = parse_history({"runs": [entry_from_results(_doc(), "abcdef1", "before")]})
    rows = history_rows(runs, _doc(), "1234567890")
    assert len(rows) == 2 and all(len(r) == len(HISTORY_HEADER) for r in rows)
    assert rows[0][:2] == ["abcdef1", "before"]
    assert rows[1][0] == "1234567 (this run)"
    assert rows[0][4] == "3 / 2 of 10" and rows[0][6] == "4 / 4" and rows[0][8] == "9 of 10"


@pytest.mark.parametrize("data, message", [
    ("[]", "a `runs` list"),
    ('{"runs": [{"commit": "xyz"}]}', r"runs\[0\].commit: not a git commit"),
    ('{"runs": [{"commit": "abcdef1", "change": "c", "seed": 0, "attacks": 1, '
     '"zones": {"1": {"stp": {"goal": 1, "attempt": 0, "possession": 0, "lost": 0}}}}]}',
     r"runs\[0\].zones.1: missing `default`"),
    ('{"runs": [{"commit": "abcdef1", "change": "c", "seed": "0", "zones": {}}]}',
     r"seed: expected int"),
    ("{not json", "not JSON"),
])
def test_a_bad_history_file_is_a_clear_error(tmp_path: Path, data: str, message: str) -> None:
    p = tmp_path / "h.json"
    p.write_text(data)
    with pytest.raises(ConfigError, match=message):
        load_history(p)


def test_the_history_file_is_plain_json() -> None:
    assert "runs" in json.loads(HISTORY_FILE.read_text())


def test_the_docs_table_shows_every_shipped_run_as_recorded() -> None:
    # docs/experiments.md, "What it found here": one row per run of fix_history.json
    import re

    text = (Path(__file__).resolve().parents[2] / "docs" / "experiments.md").read_text()
    rows = {}
    for m in re.finditer(r"^\| (\d) \| ([0-9a-f]{7}) \(([^)]*)\) \| (.*) \|$", text, flags=re.M):
        rows[(int(m.group(1)), m.group(2))] = [c.strip() for c in m.group(4).split("|")]
    for r in load_history():
        cells = rows.get((r.seed, r.commit[:7]))
        assert cells is not None, (r.seed, r.commit)
        want = []
        for _, z in r.zones:
            ga = [z.count(a, "goal") + z.count(a, "attempt") for a in ("stp", "default")]
            want += [f"{ga[0]} / {ga[1]}", f"{z.count('stp', 'lost')} / {z.count('default', 'lost')}"]
        got = [cells[0].split(" (")[0], cells[1], cells[2].split(" (")[0], cells[3]]
        assert got == want, (r.seed, r.commit, got, want)
