"""The replay page is one self-contained file with the recording embedded."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from stp.errors import RecordingError
from stp.sim.recording import Frame, Recording
from stp.sim.replay_html import render_replay_html, replay_data, write_replay_html
from tests.sim._recording_fixtures import make_events, make_frames, make_header


def _rec(frames: list[Frame] | None = None) -> Recording:
    return Recording(make_header(), tuple(frames or make_frames(40)), tuple(make_events()))


def _embedded(page: str) -> dict[str, Any]:
    m = re.search(r'<script type="application/json" id="stp-data">(.*?)</script>', page, re.S)
    assert m
    return json.loads(m.group(1))


def test_page_is_self_contained(tmp_path: Path) -> None:
    out = write_replay_html(_rec(), tmp_path / "r.html")
    page = out.read_text()
    assert "__STP_" not in page
    assert not re.search(r"https?://", page)  # nothing to fetch
    assert not re.search(r"<(link|img|iframe)\b", page)
    assert not re.search(r"<script[^>]*\bsrc=", page)
    assert "default-src 'none'" in page  # the CSP forbids any network access
    assert "<canvas" in page and 'id="play"' in page and 'id="slider"' in page
    assert 'id="speed"' in page and 'id="robot"' in page


def test_embedded_data(tmp_path: Path) -> None:
    rec = _rec()
    data = _embedded(render_replay_html(rec))
    assert data == json.loads(json.dumps(replay_data(rec)))
    assert len(data["frames"]) == 40
    assert data["header"]["own_ids"] == [1, 2, 3, 4] and data["header"]["opponent_ids"] == [7, 8]
    f0 = data["frames"][0]
    assert len(f0) == 5 + 4 * 6
    assert f0[5:9] == [0, -10.5, 1.571, 1]  # robot 1: x, y, heading, flags (active)
    assert f0[9 + 3] == 3  # robot 2 is active and holds the ball
    assert [e["kind"] for e in data["events"]] == [e.kind for e in rec.events]
    # annotations are stored when they change: robot 1's once, robot 2's every frame
    keys = [a[1] for a in data["annotations"]]
    assert keys.count("o1") == 1 and keys.count("o2") == 40 and keys.count("t7") == 1


def test_script_close_tag_in_data_is_escaped() -> None:
    frames = make_frames(2)
    nasty = Frame(frames[0].state, {2: {"role": "</script><script>alert(1)</script>"}})
    page = render_replay_html(_rec([nasty, frames[1]]))
    assert "alert(1)</script>" not in page
    data = _embedded(page)
    assert data["annotations"][0][2]["role"] == "</script><script>alert(1)</script>"


def test_title_is_escaped() -> None:
    rec = Recording(make_header(scenario="<b>x</b>"), tuple(make_frames(2)), ())
    page = render_replay_html(rec)
    assert "<title>stp replay: &lt;b&gt;x&lt;/b&gt;, seed 42</title>" in page


def test_empty_recording_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(RecordingError, match="no frames"):
        write_replay_html(Recording(make_header(), (), ()), tmp_path / "r.html")
