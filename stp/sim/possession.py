"""Team possession, as the design defines it.

A team has possession while one of its robots holds the ball, and keeps it while
its own pass or shot is in flight, until an opponent controls (holds) the ball or
the ball leaves the field. A ball that comes to rest without anyone taking it is
no longer in flight: possession becomes nobody's. A ball lost without a kick (a
tackle knocks it loose, the dribbler lets go) is nobody's until someone takes it.
"""

from __future__ import annotations

from dataclasses import dataclass

from stp.sim.teams import Team
from stp.world import Possession

__all__ = ["PossessionConfig", "PossessionTracker"]


@dataclass(frozen=True, slots=True)
class PossessionConfig:
    """When a kicked ball stops being "in flight"."""

    rest_speed_mps: float = 0.1
    """Below this ball speed an unclaimed pass or shot has ended."""


class PossessionTracker:
    """Follows team possession through captures, kicks, losses and the ball going out.

    ``team`` is the team in possession (or ``None``); ``in_flight`` says whether
    that possession is a kicked ball rather than a held one."""

    __slots__ = ("config", "team", "in_flight")

    def __init__(self, config: PossessionConfig | None = None) -> None:
        self.config = config if config is not None else PossessionConfig()
        self.team: Team | None = None
        self.in_flight = False

    def reset(self, team: Team | None = None) -> None:
        """Start with ``team`` in possession (holding), or nobody."""
        self.team, self.in_flight = team, False

    def view(self, viewer: Team) -> Possession:
        """Possession as ``viewer`` calls it."""
        if self.team is None:
            return Possession.NONE
        return self.team.possession(viewer)

    def on_capture(self, team: Team) -> bool:
        """A robot of ``team`` took the ball; returns True if possession changed."""
        changed = self.team is not team
        self.team, self.in_flight = team, False
        return changed

    def on_kick(self, team: Team) -> bool:
        """A robot of ``team`` kicked the ball: its pass or shot is now in flight."""
        changed = self.team is not team
        self.team, self.in_flight = team, True
        return changed

    def on_loss(self) -> bool:
        """The holder lost the ball without kicking it."""
        return self._clear()

    def on_out(self) -> bool:
        """The ball left the field (or entered a goal)."""
        return self._clear()

    def on_ball_speed(self, speed_mps: float) -> bool:
        """Called with the ball's speed; a pass or shot that has come to rest ends."""
        if self.in_flight and speed_mps < self.config.rest_speed_mps:
            return self._clear()
        return False

    def _clear(self) -> bool:
        changed = self.team is not None
        self.team, self.in_flight = None, False
        return changed
