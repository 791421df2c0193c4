"""The data model of recordings (see :mod:`stp.sim.recording`, which re-exports
everything here): format constants, header, frames, events, loaded recordings."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from dataclasses import field as dc_field

from stp.errors import RecordingError
from stp.geometry import Zone
from stp.sim.field import MSL_22x14
from stp.world import WorldState

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "Scalar",
    "Annotations",
    "FIELD_KEYS",
    "DEFAULT_FIELD",
    "RecordingHeader",
    "RecordedEvent",
    "Frame",
    "Recording",
    "RecordingSummary",
]

FORMAT_NAME = "stp-recording"
FORMAT_VERSION = 2
"""Version 2 added the run's outcome to the end line; version-1 files still load
(with no outcome)."""

Scalar = str | int | float | bool | None
"""A JSON scalar: the values an annotation or an event datum may take."""

Annotations = Mapping[int, Mapping[str, Scalar]]
"""Per-robot annotations: robot id -> (key -> JSON scalar)."""

FIELD_KEYS: tuple[str, ...] = (
    "length_m",
    "width_m",
    "penalty_area_width_m",
    "penalty_area_depth_m",
    "goal_area_width_m",
    "goal_area_depth_m",
    "centre_circle_radius_m",
    "goal_width_m",
    "goal_depth_m",
    "runoff_m",
)
"""The field dimensions every header carries (metres; length along y, width along x).
A header may carry more numeric dimensions (e.g. ``post_radius_m``); they are kept."""

DEFAULT_FIELD: dict[str, float] = {key: float(getattr(MSL_22x14, key)) for key in FIELD_KEYS}
"""The MSL 22 x 14 m field, used when a header is built without explicit geometry."""



# ----------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True)
class RecordingHeader:
    """What a recording is about. ``dt_s`` is the physics step; frames are taken
    every ``sample_every`` steps. ``zones`` are named regions the renderer shades
    (the scenario's ball zones, the roles' zones); annotations may refer to them
    by name under the key ``zone``."""

    scenario: str
    own_ids: tuple[int, ...]
    opponent_ids: tuple[int, ...]
    dt_s: float = 0.01
    sample_every: int = 1
    seed: int | None = None
    field: Mapping[str, float] = dc_field(default_factory=lambda: dict(DEFAULT_FIELD))
    zones: Mapping[str, Zone] = dc_field(default_factory=dict)
    meta: Mapping[str, Scalar] = dc_field(default_factory=dict)
    version: int = FORMAT_VERSION

    @property
    def frame_dt_s(self) -> float:
        """Time between two recorded frames."""
        return self.dt_s * self.sample_every


@dataclass(frozen=True, slots=True)
class RecordedEvent:
    """One referee event: time, kind (``goal``, ``pass``, ``shot`` ...), the team
    it concerns (``ours``/``theirs`` or ``None``), the robots involved and free
    scalar data."""

    t_s: float
    kind: str
    team: str | None = None
    robots: tuple[int, ...] = ()
    data: Mapping[str, Scalar] = dc_field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class Frame:
    """The true state at one moment, as seen from our team, plus annotations for
    our robots (``annotations``) and the opponents (``opponent_annotations``)."""

    state: WorldState
    annotations: Annotations = dc_field(default_factory=dict)
    opponent_annotations: Annotations = dc_field(default_factory=dict)

    @property
    def t_s(self) -> float:
        """The frame's time."""
        return self.state.t_s


@dataclass(frozen=True, slots=True)
class Recording:
    """A loaded recording. ``complete`` is False when the run was aborted (the
    writer closed on an exception) or, with ``allow_truncated``, the file ended
    early. ``outcome`` is the scenario's outcome (``goal``, ``lost``, ... or
    ``None``: none reached, or unknown, see ``outcome_known``) and ``outcome_time_s``
    when it was reached."""

    header: RecordingHeader
    frames: tuple[Frame, ...]
    events: tuple[RecordedEvent, ...]
    complete: bool = True
    source: str = "<memory>"
    outcome: str | None = None
    outcome_time_s: float | None = None
    outcome_known: bool = True
    """Whether the outcome fields are known: False for a version-1 file (which did
    not record the outcome) and for a file without its end line."""

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame."""
        return self.frames[-1].t_s - self.frames[0].t_s if self.frames else 0.0

    def frame_at(self, t_s: float) -> Frame:
        """The last frame at or before ``t_s`` (the first frame if ``t_s`` is earlier)."""
        if not self.frames:
            raise RecordingError(f"{self.source}: the recording has no frames")
        lo, hi = 0, len(self.frames) - 1
        if t_s <= self.frames[0].t_s:
            return self.frames[0]
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if self.frames[mid].t_s <= t_s:
                lo = mid
            else:
                hi = mid - 1
        return self.frames[lo]


@dataclass(frozen=True, slots=True)
class RecordingSummary:
    """What :func:`~stp.sim.recording.scan_recording` found in one pass over a file
    of any length: the header, counts, the time span, the events per kind, the
    outcome, and the one frame it was asked for (``frame``)."""

    header: RecordingHeader
    frames: int
    events: int
    event_counts: Mapping[str, int]
    first_t_s: float | None
    last_t_s: float | None
    frame: Frame | None
    complete: bool = True
    source: str = "<memory>"
    outcome: str | None = None
    outcome_time_s: float | None = None
    outcome_known: bool = True

    def snapshot(self) -> Recording:
        """A recording of the one chosen frame, with the header and the outcome (what
        the renderer needs to draw it)."""
        return Recording(self.header, () if self.frame is None else (self.frame,), (),
                         complete=self.complete, source=self.source, outcome=self.outcome,
                         outcome_time_s=self.outcome_time_s, outcome_known=self.outcome_known)
