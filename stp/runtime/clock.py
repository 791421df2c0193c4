"""Decision cycles on a named clock.

Every robot numbers its decision cycles from the same shared clock, so that a
vote can say which cycle it belongs to: cycle ``n`` covers the clock interval
``[t0 + n / rate, t0 + (n + 1) / rate)``. The clock is named, because what it is
differs by deployment:

- ``sim``: simulation time (:attr:`stp.world.WorldState.t_s`), exact and shared;
- ``refbox``: the referee box's match time, received by every robot;
- ``synced``: each robot's system clock, synchronised (NTP/PTP) to within a bound.

Clocks of real robots are skewed: a robot may already be in cycle ``n + 1``
while another is still in ``n``. The agreement rules never assume otherwise;
they tally each cycle's votes by its number (see :mod:`stp.runtime.agreement`).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from stp.errors import ConfigError

__all__ = ["ClockSource", "DecisionClock", "DEFAULT_DECISION_RATE_HZ"]

DEFAULT_DECISION_RATE_HZ = 10.0
"""Decisions (selection, vote, assignment) run at 10 Hz by default: half the
simulator's 20 Hz control rate, so every decision cycle spans two control ticks
and a vote sent at the start of a cycle has one tick to arrive (estimate: Tech
United's strategy runs at the control rate; a slower decision rate leaves room
for the network's latency)."""


class ClockSource(enum.Enum):
    """Which shared clock numbers the decision cycles."""

    SIM = "sim"
    """Simulation time: exact and identical on every robot."""
    REFBOX = "refbox"
    """The referee box's match time, as every robot receives it."""
    SYNCED = "synced"
    """Each robot's own synchronised system clock (skew bounded by the sync)."""


@dataclass(frozen=True, slots=True)
class DecisionClock:
    """Maps a clock reading (seconds) to a decision-cycle number."""

    rate_hz: float = DEFAULT_DECISION_RATE_HZ
    source: ClockSource = ClockSource.SIM
    t0_s: float = 0.0
    """Clock reading at which cycle 0 begins."""

    def __post_init__(self) -> None:
        r = self.rate_hz
        if isinstance(r, bool) or not isinstance(r, int | float) or not (0 < r <= 1000):
            raise ConfigError(f"decision rate must be in (0, 1000] Hz, got {r!r}")
        if not isinstance(self.source, ClockSource):
            raise ConfigError(f"clock source must be a ClockSource, got {self.source!r}")
        if not math.isfinite(self.t0_s):
            raise ConfigError(f"clock origin must be finite, got {self.t0_s!r}")

    @property
    def period_s(self) -> float:
        """Length of one decision cycle."""
        return 1.0 / self.rate_hz

    def cycle(self, t_s: float) -> int:
        """The cycle that clock reading ``t_s`` falls in (a small epsilon absorbs
        floating-point error at exact boundaries: ``cycle(0.3) == 3`` at 10 Hz)."""
        return math.floor((t_s - self.t0_s) * self.rate_hz + 1e-9)

    def start_s(self, cycle: int) -> float:
        """Clock reading at which ``cycle`` begins."""
        return self.t0_s + cycle / self.rate_hz
