"""The snapshot's legibility fixes (issue 11, point 16): zone names clear of the
robots, readable robot ids, which goal is ours, the outcome in the title, and
targets kept inside the picture."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.geometry import rect
from stp.sim.recording import Frame, Recording
from stp.sim.render import (
    ROBOT_ID_FONT_PT,
    clamp_to_view,
    render_frame_png,
    snapshot_title,
    zone_label_anchor,
)
from stp.world import RobotState
from tests.sim._recording_fixtures import make_frames, make_header


def _texts(path: Path, monkeypatch: pytest.MonkeyPatch, frame: Frame, **kw: object) -> dict[str, object]:
    """Render ``frame`` and return the figure's artists by gid."""
    from matplotlib.figure import Figure

    seen: dict[str, object] = {}
    real_savefig = Figure.savefig

    def spy(self: Figure, *a: object, **k: object) -> None:
        for ax in self.axes:
            for artist in (*ax.texts, *ax.lines):
                gid = artist.get_gid()
                if gid:
                    seen[gid] = artist
        real_savefig(self, *a, **k)  # type: ignore[arg-type]

    monkeypatch.setattr(Figure, "savefig", spy)
    render_frame_png(frame, path, **kw)  # type: ignore[arg-type]
    return seen


def test_zone_label_moves_away_from_a_robot() -> None:
    zone = rect(-7, -8, 7, -3)  # x across, y along: screen x in [-8, -3], y in [-7, 7]
    free = zone_label_anchor(zone, [], "ballZone1")
    assert free[2:] == ("left", "top", True)
    # a robot on the top-left corner (screen (-7.5, 6.5)) sends the name elsewhere
    moved = zone_label_anchor(zone, [(-7.2, 6.6)], "ballZone1")
    assert moved[4] and moved[:4] != free[:4]
    # robots everywhere: no clear place, and the caller is told so
    crowd = [(x * 0.3, y * 0.3) for x in range(-30, 0) for y in range(-25, 25)]
    assert zone_label_anchor(zone, crowd, "ballZone1")[4] is False


def test_zone_names_are_drawn_above_robots_only_where_clear(tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    frame = make_frames(1)[0]
    zones = {"ballZone1": rect(-7, -8, 7, -3)}
    arts = _texts(tmp_path / "a.png", monkeypatch, frame, zones=zones)
    label = arts["zone-label:ballZone1"]
    x, y = label.get_position()  # type: ignore[attr-defined]
    for r in (*frame.state.own, *frame.state.opponents):
        sx, sy = r.pos[1], -r.pos[0]
        assert abs(sx - x) > 0.3 or abs(sy - y) > 0.3  # not on a robot
    assert label.get_zorder() > 5  # clear of robots: drawn on top, readable


def test_robot_ids_are_readable(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    frame = make_frames(1)[0]
    arts = _texts(tmp_path / "a.png", monkeypatch, frame)
    ids = [a for g, a in arts.items() if g.startswith("robot-id:")]
    assert len(ids) == sum(r.active for r in (*frame.state.own, *frame.state.opponents))
    assert ROBOT_ID_FONT_PT >= 8
    for t in ids:
        assert t.get_fontsize() >= 8 and t.get_fontweight() == "bold"  # type: ignore[attr-defined]


def test_goals_and_direction_are_named(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    arts = _texts(tmp_path / "a.png", monkeypatch, make_frames(1)[0])
    ours, theirs = arts["goal-note:our goal"], arts["goal-note:their goal"]
    assert ours.get_position()[0] < 0 < theirs.get_position()[0]  # type: ignore[attr-defined]
    assert "direction-note" in arts


def test_title_gives_the_outcome() -> None:
    frames = tuple(make_frames(3))
    rec = Recording(make_header(), frames, (), outcome="goal", outcome_time_s=0.05)
    assert snapshot_title(rec, frames[1]).endswith("outcome: goal at t = 0.05 s")
    assert "no outcome reached" in snapshot_title(Recording(make_header(), frames, ()), frames[0])
    unknown = Recording(make_header(), frames, (), outcome_known=False)
    assert "outcome unknown" in snapshot_title(unknown, frames[0])


def test_a_target_off_the_picture_stays_on_its_edge(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    assert clamp_to_view((0.0, 0.0), (-1, 1, -1, 1)) == ((0.0, 0.0), None)
    assert clamp_to_view((5.0, 0.5), (-1, 1, -1, 1)) == ((1.0, 0.5), "right")
    assert clamp_to_view((-3.0, -9.0), (-1, 1, -1, 1)) == ((-1.0, -1.0), "bottom")
    frame = make_frames(1)[0]
    r: RobotState = frame.state.own[0]
    far = Frame(frame.state, {r.id: {"role": "AttackerMain", "target_x": 0.0, "target_y": 40.0}})
    arts = _texts(tmp_path / "a.png", monkeypatch, far)
    marker = arts[f"target:{r.id}:off-picture"]
    x = marker.get_xdata()[0]  # type: ignore[attr-defined]
    assert x < 11.0 + 1.5 + 0.3  # inside the picture's right edge
