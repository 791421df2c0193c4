"""PNG snapshots in the style of the paper's Fig. 4."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from stp.errors import RecordingError
from stp.sim.recording import Recording
from stp.sim.render import render_frame_png, render_recording_png, role_label
from tests.sim._recording_fixtures import make_events, make_frames, make_header


def _png_size(p: Path) -> tuple[int, int]:
    data = p.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    return w, h


def _pixels(p: Path) -> np.ndarray:
    import matplotlib.image

    img = matplotlib.image.imread(str(p))
    return (img[..., :3] * 255).round().astype(int)


def _mask(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> np.ndarray:
    return np.all(np.abs(img - np.array(rgb)) <= tol, axis=-1)


@pytest.fixture
def recording() -> Recording:
    return Recording(make_header(), tuple(make_frames()), tuple(make_events()))


def test_png_written_with_the_requested_size(tmp_path: Path, recording: Recording) -> None:
    out = render_recording_png(recording, tmp_path / "a.png", time_s=1.0, size_px=(900, 600))
    assert _png_size(out) == (900, 600)
    out2 = render_recording_png(recording, tmp_path / "b.png")
    assert _png_size(out2) == (1200, 800)


def test_png_shows_field_robots_and_ball(tmp_path: Path, recording: Recording) -> None:
    out = render_recording_png(recording, tmp_path / "a.png", time_s=1.0)
    img = _pixels(out)
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50  # not blank
    assert _mask(img, (0x3C, 0x9A, 0x3C)).mean() > 0.2  # mostly green field
    assert _mask(img, (255, 255, 255), 5).sum() > 2000  # white lines (and labels)
    assert _mask(img, (0x11, 0x11, 0x11)).sum() > 4 * 150  # four black robots
    assert _mask(img, (0xD0, 0x19, 0x19)).sum() > 2 * 150  # two red opponents
    ball = _mask(img, (0xFF, 0x8C, 0x00), 20)
    assert ball.sum() > 50
    # the ball is at y = -5.2 m, i.e. in our (left) half of the landscape picture
    cols = np.nonzero(ball)[1]
    assert cols.mean() < img.shape[1] / 2
    # a crosses: red for the AttackerMain target, blue for the AttackerAssist
    assert _mask(img, (0xE4, 0x1A, 0x1C)).sum() > 20
    assert _mask(img, (0x1F, 0x5F, 0xD1), 20).sum() > 20


def test_snapshot_moves_with_time(tmp_path: Path, recording: Recording) -> None:
    a = _pixels(render_recording_png(recording, tmp_path / "a.png", time_s=0.0))
    b = _pixels(render_recording_png(recording, tmp_path / "b.png", time_s=5.0))
    ball_a = np.nonzero(_mask(a, (0xFF, 0x8C, 0x00), 20))[1].mean()
    ball_b = np.nonzero(_mask(b, (0xFF, 0x8C, 0x00), 20))[1].mean()
    assert ball_b > ball_a + 50  # the ball went up the field (to the right)


def test_render_frame_without_annotations_or_zones(tmp_path: Path) -> None:
    frame = make_frames(1)[0]
    bare = type(frame)(frame.state)
    out = render_frame_png(bare, tmp_path / "bare.png", size_px=(400, 300))
    assert _png_size(out) == (400, 300)


def test_role_labels() -> None:
    assert role_label({"role": "AttackerMain"}) == "AM"
    assert role_label({"role": "AttackerAssist"}) == "AA"
    assert role_label({"role": "DefenderMain"}) == "DM"
    assert role_label({"role": "WingBack"}) == "WB"
    assert role_label({"role": "AttackerMain", "label": "AM*"}) == "AM*"
    assert role_label({"play": "x"}) is None


def test_errors(tmp_path: Path, recording: Recording) -> None:
    with pytest.raises(RecordingError, match="no frames"):
        render_recording_png(Recording(make_header(), (), ()), tmp_path / "x.png")
    with pytest.raises(RecordingError, match="cannot write"):
        render_recording_png(recording, tmp_path / "no" / "such" / "dir.png")
