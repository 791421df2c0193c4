"""Hand-made recordings for the recording, render and replay tests (no simulator needed)."""

from __future__ import annotations

import math

from stp.geometry import Disc, rect
from stp.sim.recording import Frame, RecordedEvent, RecordingHeader, Scalar
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = ["make_header", "make_frames", "make_events"]


def make_header(**kw: object) -> RecordingHeader:
    """A header for 4 of ours (ids 1-4) against 2 opponents (ids 7, 8)."""
    args: dict[str, object] = {
        "scenario": "attack-zone1",
        "own_ids": (1, 2, 3, 4),
        "opponent_ids": (7, 8),
        "dt_s": 0.01,
        "sample_every": 5,
        "seed": 42,
        "zones": {
            "ballZone1": rect(-7, -8, 7, -3),
            "ZONE_A": rect(-7, 0, -2, 6),
            "spot": Disc((0.0, 3.0), 1.0),
        },
        "meta": {"playbook": "paper.tu", "note": "hand-made"},
    }
    args.update(kw)
    return RecordingHeader(**args)  # type: ignore[arg-type]


def make_frames(n: int = 120, frame_dt_s: float = 0.05) -> list[Frame]:
    """``n`` frames of a made-up attack: robot 2 dribbles the ball up the field."""
    frames = []
    for i in range(n):
        t = i * frame_dt_s
        bx, by = 3 * math.sin(t / 2), -6 + t * 0.8
        own = (
            RobotState(1, (0.0, -10.5), math.pi / 2),
            RobotState(2, (bx, by - 0.3), math.pi / 2, vel=(0.1, 0.8), has_ball=True),
            RobotState(3, (-4.0 + 0.1 * t, 2.0), 0.3),
            RobotState(4, (4.0, -2.0 + 0.05 * t), -0.3, active=i < n // 2),
        )
        opp = (
            RobotState(7, (1.0, -2.0 + math.cos(t)), -math.pi / 2, omega=0.5),
            RobotState(8, (-1.0, -1.0), -1.5),
        )
        state = WorldState(
            t, BallState((bx, by), (0.1, 0.8)), own, opp,
            Possession.OURS if i > 10 else Possession.NONE,
            GameState.RUNNING,
        )
        ann: dict[int, dict[str, Scalar]] = {
            1: {"role": "Goalkeeper"},
            2: {"role": "AttackerMain", "play": "AttackWithThree", "tactic": "dribble",
                "target_x": round(bx + 1.0, 3), "target_y": round(by + 1.5, 3), "vote": "AttackWithThree",
                "ballZone1": by < -3},
            3: {"role": "AttackerAssist", "zone": "ZONE_A", "target_x": -5.0, "target_y": 3.0},
            4: {"role": "DefenderMain" if i < 60 else "Defender", "cost": 1.25, "note": None},
        }
        frames.append(Frame(state, ann, {7: {"role": "Defender"}}))
    return frames


def make_events() -> list[RecordedEvent]:
    """A few referee events."""
    return [
        RecordedEvent(0.55, "possession_change", "ours", (2,), {"from": "none"}),
        RecordedEvent(2.0, "pass", "ours", (2, 3)),
        RecordedEvent(2.8, "pass_completed", "ours", (2, 3), {"distance_m": 4.5}),
        RecordedEvent(5.0, "shot", "ours", (2,), {"speed_mps": 9.5, "on_target": True}),
    ]
