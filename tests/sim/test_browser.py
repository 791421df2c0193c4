"""The HTML replay page, played in real headless Chromium (marked ``browser``).

Skipped, with the reason, only when chromium is not installed (``make test``
installs it through the Makefile target ``browser-deps``)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from stp.sim.recording import Recording
from stp.sim.replay_html import write_replay_html
from tests.sim._chromium import chromium_path, dump_dom, probe_values
from tests.sim._recording_fixtures import make_events, make_frames, make_header

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(chromium_path() is None,
                       reason="chromium is not installed (apt-get install chromium; "
                              "`make browser-deps` does it)"),
]


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    rec = Recording(make_header(), tuple(make_frames(200)), tuple(make_events()))
    return write_replay_html(rec, tmp_path_factory.mktemp("replay") / "replay.html")


def test_page_autoplays_and_draws(page: Path) -> None:
    p = probe_values(dump_dom(page, "autoplay&speed=2", budget_ms=3000))
    assert p["frames"] == "200"
    assert p["status"] in ("playing", "ended"), p
    frame, draws, distinct = int(p["frame"]), int(p["draws"]), int(p["distinct"])
    # 3 s of page time at 2x is ~6 s of the 10 s run: well past the start, not at the end
    assert 60 <= frame < 199, p
    assert distinct >= 30 and draws >= distinct, p
    assert int(p["ballpx"]) > 10, p  # the orange ball is on the canvas
    assert int(p["colours"]) > 8, p  # field, lines, robots, ball, zones
    assert int(p["checksum"]) > 0


def test_frames_advance_with_time(page: Path) -> None:
    early = probe_values(dump_dom(page, "autoplay", budget_ms=1000))
    late = probe_values(dump_dom(page, "autoplay", budget_ms=4000))
    assert int(late["frame"]) > int(early["frame"]) + 20, (early, late)
    assert early["checksum"] != late["checksum"]  # the picture changed


def test_page_waits_without_autoplay_and_seeks(page: Path) -> None:
    idle = probe_values(dump_dom(page, "", budget_ms=1500))
    assert idle["status"] == "ready" and idle["frame"] == "0", idle
    assert int(idle["draws"]) >= 1 and int(idle["ballpx"]) > 10
    seek = probe_values(dump_dom(page, "t=5.0", budget_ms=500))
    assert seek["frame"] == "100", seek  # frames are 0.05 s apart


def _panel(dom: str) -> str:
    m = re.search(r'<table id="ann">(.*?)</table>', dom, re.S)
    assert m, "no annotation panel in the page"
    return m.group(1)


def test_selected_robot_annotations_shown(page: Path) -> None:
    panel = _panel(dump_dom(page, "robot=o3", budget_ms=500))
    assert "<td>role</td><td>AttackerAssist</td>" in panel, panel
    assert "<td>zone</td><td>ZONE_A</td>" in panel
    # default selection: the robot holding AttackerMain
    panel = _panel(dump_dom(page, "", budget_ms=500))
    assert "<td>tactic</td><td>dribble</td>" in panel and "<td>id</td><td>2</td>" in panel, panel
    # an opponent's annotations
    assert "<td>role</td><td>Defender</td>" in _panel(dump_dom(page, "robot=t7", budget_ms=500))


def test_plays_to_the_end(page: Path) -> None:
    p = probe_values(dump_dom(page, "autoplay&speed=16", budget_ms=2000))
    assert p["status"] == "ended" and p["frame"] == "199", p


def test_the_issue_replay_plays(tmp_path: Path) -> None:
    """Done-when 6: `stp sim ... --record x.rec`, `stp replay x.rec --html x.html`, played."""
    from stp.cli import main

    rec, html = tmp_path / "x.rec", tmp_path / "x.html"
    assert main(["sim", "--scenario", "attack", "--zone", "1", "--seed", "1", "--duration", "30",
                 "--record", str(rec), "--quiet"]) == 0
    assert main(["replay", str(rec), "--html", str(html)]) == 0
    p = probe_values(dump_dom(html, "autoplay&speed=4", budget_ms=3000))
    assert p["frames"] == "1501" and p["status"] == "playing", p
    assert 300 <= int(p["frame"]) < 1500 and int(p["distinct"]) >= 30, p
    assert int(p["ballpx"]) > 10 and int(p["colours"]) > 8, p


def test_probe_is_hidden_unless_asked_for(page: Path) -> None:
    # issue 11, point 17: users never see the test counters
    plain = dump_dom(page, "autoplay", budget_ms=500)
    assert re.search(r'<div id="probe"[^>]*\bhidden\b', plain), "the probe shows by default"
    asked = dump_dom(page, "autoplay&probe", budget_ms=500)
    probe_tag = re.search(r'<div id="probe"[^>]*>', asked)
    assert probe_tag and "hidden" not in probe_tag.group(0)
    assert probe_values(plain)["status"] in ("playing", "ended")  # still kept up to date
