"""The two teams of a simulated game."""

from __future__ import annotations

import enum

from stp.world import Possession

__all__ = ["Team"]


class Team(enum.StrEnum):
    """A team. *Ours* attacks towards +y; *theirs* towards -y."""

    OURS = "ours"
    """The team the toolkit controls (the attackers of the paper's experiment)."""
    THEIRS = "theirs"
    """The opponents."""

    @property
    def other(self) -> Team:
        """The opposing team."""
        return Team.THEIRS if self is Team.OURS else Team.OURS

    @property
    def sign(self) -> int:
        """+1 for ours, -1 for theirs: the y direction this team attacks."""
        return 1 if self is Team.OURS else -1

    def possession(self, viewer: Team) -> Possession:
        """This team's possession as ``viewer`` calls it (OURS if it is the viewer's)."""
        return Possession.OURS if self is viewer else Possession.THEIRS
