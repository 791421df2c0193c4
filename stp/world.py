"""The world state as one robot believes it (or, in the simulator, as it truly is).

Units: metres, seconds, radians. MSL axes: origin at the centre spot, +y towards
the opponent goal, x across the field; our half is y < 0. Headings are measured
from +x, counter-clockwise.

Predicates of the vocabulary are functions of a :class:`WorldState`; the
runtime evaluates them on it and the simulator produces it (true or noisy).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

__all__ = ["Vec", "Possession", "GameState", "RobotState", "BallState", "WorldState"]

Vec = tuple[float, float]
"""A 2-D point or vector in metres (or metres per second)."""


class Possession(enum.Enum):
    """Team possession: exactly one of these holds. A team keeps possession while its
    own pass or shot is in flight, until an opponent controls the ball or the ball
    leaves the field."""

    OURS = "ours"
    """We control the ball, or our pass/shot is in flight."""
    THEIRS = "theirs"
    """The opponents control the ball, or their pass/shot is in flight."""
    NONE = "none"
    """Loose ball: nobody controls it."""


class GameState(enum.Enum):
    """Refbox game states, ours and theirs. The values are the members of the MSL
    vocabulary's ``gamestates`` declaration (``kickoff_ours``...), so that a value
    names the same state in an IR expression and here."""

    STOPPED = "stopped"
    """Play is stopped (refbox STOP)."""
    RUNNING = "running"
    """Normal play."""
    KICKOFF_OURS = "kickoff_ours"
    """We take the kick-off."""
    KICKOFF_THEIRS = "kickoff_theirs"
    """They take the kick-off."""
    FREEKICK_OURS = "freekick_ours"
    """We take a free kick."""
    FREEKICK_THEIRS = "freekick_theirs"
    """They take a free kick."""
    GOALKICK_OURS = "goalkick_ours"
    """We take a goal kick."""
    GOALKICK_THEIRS = "goalkick_theirs"
    """They take a goal kick."""
    THROWIN_OURS = "throwin_ours"
    """We take a throw-in."""
    THROWIN_THEIRS = "throwin_theirs"
    """They take a throw-in."""
    CORNER_OURS = "corner_ours"
    """We take a corner kick."""
    CORNER_THEIRS = "corner_theirs"
    """They take a corner kick."""
    PENALTY_OURS = "penalty_ours"
    """We take a penalty."""
    PENALTY_THEIRS = "penalty_theirs"
    """They take a penalty."""
    DROPPED_BALL = "dropped_ball"
    """Dropped ball."""


@dataclass(frozen=True, slots=True)
class RobotState:
    """One robot: id, pose, velocity, whether it is active (on the field and
    working) and whether it holds the ball in its mouth."""

    id: int
    pos: Vec
    heading: float
    vel: Vec = (0.0, 0.0)
    omega: float = 0.0
    active: bool = True
    has_ball: bool = False


@dataclass(frozen=True, slots=True)
class BallState:
    """The ball: position and velocity, and how old that estimate is (``age_s``: 0
    when the robot saw the ball at this observation; a robot that does not see it
    keeps its last estimate, and ``age_s`` grows)."""

    pos: Vec
    vel: Vec = (0.0, 0.0)
    age_s: float = 0.0


@dataclass(frozen=True, slots=True)
class WorldState:
    """What one robot believes at time ``t_s``. ``own`` and ``opponents`` are in id
    order. ``n_own_active`` counts our active robots, including ourselves."""

    t_s: float
    ball: BallState
    own: tuple[RobotState, ...]
    opponents: tuple[RobotState, ...]
    possession: Possession = Possession.NONE
    game: GameState = GameState.RUNNING

    @property
    def n_own_active(self) -> int:
        """Number of our active robots."""
        return sum(1 for r in self.own if r.active)

    @property
    def n_opponents_active(self) -> int:
        """Number of active opponents."""
        return sum(1 for r in self.opponents if r.active)

    def robot(self, robot_id: int) -> RobotState | None:
        """Our robot with this id, if any."""
        for r in self.own:
            if r.id == robot_id:
                return r
        return None
