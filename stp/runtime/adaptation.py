"""Play-weight adaptation from outcomes, as the CMDragons' weighted playbooks did.

Bowling, Browning and Veloso, "Plays as effective multiagent plans enabling
opponent-adaptive play selection" (ICAPS 2004), adapt a weighted playbook to the
opponent during a game: when a play ends, its weight is multiplied by a constant
that depends on how it ended, and plays are then chosen with probability
proportional to their weights. The rule here is that one:

    w(play) <- max(floor, w(play) * factor[outcome])

with, by default, ``succeeded`` 4/3, ``failed`` 3/4, ``completed`` and
``aborted`` 1 (:data:`DEFAULT_FACTORS`). **Source of the constants: estimate.**
The paper's form (one multiplicative constant per outcome, success above 1,
failure below 1, the other outcomes neutral) is as we recall it; its text was
not available to this project, so the values are ours: a success and a failure
cancel exactly (4/3 x 3/4 = 1), and one outcome moves a weight by a third at most,
so a single lucky attack does not decide the playbook. ``floor`` (1/100 by
default, ours) keeps every play selectable, so the team can recover from a run of
bad luck; a weight the playbook sets to 0 stays 0 (never chosen).

Weights are exact rationals (:class:`fractions.Fraction`): robots that record the
same outcomes in the same order hold bit-identical weights, and the weighted
choice (:func:`stp.semantics.selection.weighted_choice`) is a pure function of the
team seed, the decision cycle and the weighted candidates, so robots with the
same view still choose the same play. The update is optional
(:class:`stp.runtime.agent.AgentConfig` ``adaptation``), and off by default.

>>> from fractions import Fraction as F
>>> w = PlayWeights.of((("A", F(1)), ("B", F(1))))
>>> rule = AdaptationRule()
>>> w = rule.update(w, "A", "succeeded")
>>> w = rule.update(w, "B", "failed")
>>> w.weight("A"), w.weight("B")
(Fraction(4, 3), Fraction(3, 4))
>>> rule.update(w, "A", "failed").weight("A")
Fraction(1, 1)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from types import MappingProxyType

from stp.errors import ConfigError

__all__ = ["OUTCOMES", "DEFAULT_FACTORS", "DEFAULT_FLOOR", "AdaptationRule", "PlayWeights"]

OUTCOMES = ("succeeded", "failed", "completed", "aborted")
"""How a play ends (``docs/semantics.md``, "The order within a control tick")."""

DEFAULT_FACTORS: Mapping[str, Fraction] = MappingProxyType({
    "succeeded": Fraction(4, 3), "failed": Fraction(3, 4),
    "completed": Fraction(1), "aborted": Fraction(1)})
"""The multiplicative factor per outcome (estimate; see the module docstring)."""

DEFAULT_FLOOR = Fraction(1, 100)
"""The lowest weight adaptation leaves a play of positive weight (ours)."""


@dataclass(frozen=True, slots=True)
class PlayWeights:
    """The playbook's plays and their current weights, in playbook order."""

    plays: tuple[tuple[str, Fraction], ...]

    @classmethod
    def of(cls, plays: Iterable[tuple[str, Fraction | int]]) -> PlayWeights:
        """From ``(name, weight)`` pairs (a resolved playbook's ``plays``)."""
        out = tuple((str(n), Fraction(w)) for n, w in plays)
        if len({n for n, _ in out}) != len(out):
            raise ConfigError("a play is listed twice in the weights")
        if any(w < 0 for _, w in out):
            raise ConfigError("play weights must not be negative")
        return cls(out)

    def weight(self, play: str) -> Fraction:
        """The current weight of ``play`` (``KeyError`` if it is not listed)."""
        for n, w in self.plays:
            if n == play:
                return w
        raise KeyError(play)

    def with_weight(self, play: str, weight: Fraction) -> PlayWeights:
        """A copy with ``play``'s weight replaced."""
        return PlayWeights(tuple((n, weight if n == play else w) for n, w in self.plays))

    def as_json(self) -> dict[str, str]:
        """Name -> weight as an exact ``"p/q"`` string (for files and messages)."""
        return {n: str(w) for n, w in self.plays}


@dataclass(frozen=True, slots=True)
class AdaptationRule:
    """The multiplicative update per outcome (module docstring)."""

    factors: Mapping[str, Fraction] = field(default_factory=lambda: dict(DEFAULT_FACTORS))
    floor: Fraction = DEFAULT_FLOOR

    def __post_init__(self) -> None:
        unknown = sorted(set(self.factors) - set(OUTCOMES))
        if unknown:
            raise ConfigError(f"adaptation factors for unknown outcomes {unknown} "
                              f"(expected {', '.join(OUTCOMES)})")
        for o, f in self.factors.items():
            if not isinstance(f, Fraction | int) or f <= 0:
                raise ConfigError(f"adaptation factor for `{o}` must be a positive number, got {f!r}")
        if self.floor < 0:
            raise ConfigError(f"the adaptation floor must not be negative, got {self.floor}")

    def factor(self, outcome: str) -> Fraction:
        """The factor for ``outcome`` (1 for an outcome without one)."""
        if outcome not in OUTCOMES:
            raise ConfigError(f"unknown play outcome {outcome!r} (expected {', '.join(OUTCOMES)})")
        return Fraction(self.factors.get(outcome, 1))

    def update(self, weights: PlayWeights, play: str, outcome: str) -> PlayWeights:
        """``weights`` after ``play`` ended with ``outcome``; a play that is not
        listed (the default play) or has weight 0 is left as it is."""
        f = self.factor(outcome)
        try:
            w = weights.weight(play)
        except KeyError:
            return weights
        if w == 0:
            return weights
        return weights.with_weight(play, max(Fraction(self.floor), w * f))
