"""The outcome of an attack (the paper's Section 5), from the referee's event log.

One definition, used by :meth:`stp.sim.scenarios.Attack.outcome` and by the
experiment (:mod:`stp.experiments`). The rules, which are the paper's and which
are ours, are the section "Attack outcomes" of ``docs/semantics.md``; each rule
there has a test in ``tests/sim/test_attack_outcome.py``.

In short, in the order they are checked, event by event:

- ``goal``: the ball enters their goal (whoever touched it last).
- after our first shot, the attack ends when the shot's flight ends: ``goal`` if
  it scores, else ``attempt`` (out, taken by anyone, come to rest).
- ``possession``: our fourth completed pass (paper), or the time limit reached
  with the ball ours or loose (ours), or the ball out off a defender (ours: the
  restart is ours).
- ``lost``: their possession (interception, tackle, a loose ball they take), the
  ball out off us, a goal in our own goal, or an announced pass of ours that
  comes to rest with nobody (a failed pass).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from stp.sim.referee import Event, EventKind

__all__ = ["OUTCOMES", "AttackVerdict", "judge_attack", "verdict_at_limit"]

OUTCOMES: tuple[str, ...] = ("goal", "attempt", "possession", "lost")
"""The four outcomes, in the order of the paper's Fig. 5."""

_OURS = "ours"
_THEIRS = "theirs"


@dataclass(frozen=True, slots=True)
class AttackVerdict:
    """What an attack's log says so far."""

    outcome: str | None
    """One of :data:`OUTCOMES`, or ``None`` (undecided)."""
    reason: str
    """Which rule decided it (``""`` while undecided), e.g. ``"interception"``."""
    t_s: float | None
    """When it was decided (the deciding event's time)."""
    passes: int
    """Completed passes of ours (announced or not) up to the decision."""
    shots: int
    """Shots of ours up to the decision."""
    first_capture: str | None
    """The team that first took the ball into a handler (``None``: nobody yet)."""


def judge_attack(log: Sequence[Event], passes_for_possession: int = 4) -> AttackVerdict:
    """Apply the attack outcome rules to ``log`` (see the module docstring)."""
    passes = shots = 0
    in_shot = False
    pass_pending = False
    first: str | None = None

    def done(outcome: str, reason: str, e: Event) -> AttackVerdict:
        return AttackVerdict(outcome, reason, e.t_s, passes, shots, first)

    for e in log:
        k, team = e.kind, e.team
        if k is EventKind.CAPTURE and first is None:
            first = team
        if k is EventKind.GOAL:
            if team == _OURS:
                return done("goal", "goal", e)
            return done("attempt" if in_shot else "lost", "own goal", e)
        if in_shot:
            # the shot's flight ends: out, any capture, a change of possession
            if k is EventKind.OUT:
                return done("attempt", "shot out", e)
            if k is EventKind.CAPTURE or k is EventKind.INTERCEPTION:
                return done("attempt", "shot taken", e)
            if k is EventKind.POSSESSION and team != _OURS:
                return done("attempt", "shot stopped" if team is None else "shot taken", e)
            continue
        if k is EventKind.SHOT and team == _OURS:
            shots += 1
            in_shot = True
            pass_pending = False
        elif k is EventKind.PASS and team == _OURS:
            pass_pending = True
        elif k is EventKind.KICK and team == _OURS:
            pass_pending = False  # a new kick: the PASS event (if any) follows it
        elif k is EventKind.PASS_COMPLETED and team == _OURS:
            pass_pending = False
            passes += 1
            if passes >= passes_for_possession:
                return done("possession", "passes", e)
        elif k is EventKind.INTERCEPTION and team == _THEIRS:
            return done("lost", "interception", e)
        elif k is EventKind.TACKLE and team == _THEIRS:
            return done("lost", "tackle", e)
        elif k is EventKind.OUT:
            if team == _THEIRS:
                return done("possession", "out off a defender", e)
            return done("lost", "out", e)
        elif k is EventKind.POSSESSION:
            if team == _THEIRS:
                return done("lost", "their ball", e)
            if team is None and pass_pending:
                return done("lost", "failed pass", e)
        elif k is EventKind.CAPTURE:
            pass_pending = False
    return AttackVerdict(None, "", None, passes, shots, first)


def verdict_at_limit(log: Sequence[Event], t_s: float,
                     passes_for_possession: int = 4) -> AttackVerdict:
    """The verdict when the time limit is reached at ``t_s``: the log's, if it has
    one; otherwise ``possession`` (ours: an undecided attack has the ball ours or
    loose, since their possession would have ended it as ``lost``), or ``attempt``
    if a shot is still in flight."""
    v = judge_attack(log, passes_for_possession)
    if v.outcome is not None:
        return v
    in_flight = v.shots > 0
    return AttackVerdict("attempt" if in_flight else "possession",
                         "time limit", t_s, v.passes, v.shots, v.first_capture)
