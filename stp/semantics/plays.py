"""Plays on a world state: play robots, applicability, the roles that are filled,
and the order of a control tick (``docs/semantics.md``). Used by the runtime and
by the checker's agreement tests, so both read one definition.

>>> from stp.lang.loader import compile_file
>>> res = compile_file("playbooks/paper/table2.tu").resolved
>>> play = res.plays["AttackWithThree"]
>>> [role.name for role in filled_roles(play, 4)]
['role0', 'role1', 'role2', 'role3']
"""

from __future__ import annotations

import enum
from collections.abc import Sequence

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.semantics.context import Context
from stp.semantics.fast import compile_expr
from stp.semantics.reference import evaluate
from stp.world import WorldState

__all__ = ["play_robots", "outside_robots", "applicable", "applicable_plays", "filled_roles",
           "effective_pin", "fixed_orders", "timed_out", "tick_outcome", "TickStep", "TICK_ORDER",
           "OUTCOME_PRIORITY"]


def outside_robots(res: Resolved, world: WorldState) -> tuple[int, ...]:
    """The active robots the vocabulary keeps outside plays (the cmd02 goalie)."""
    active = {x.id for x in world.own[: res.team.own] if x.active}
    return tuple(o.robot for o in res.team.outside if o.robot in active)


def play_robots(res: Resolved, world: WorldState) -> tuple[int, ...]:
    """The robots plays are run with: the active robots of the declared team (the
    first ``team.own`` of the world model, in id order) minus the robots the
    vocabulary keeps outside plays (whether those are active or not: a missing
    goalie is not replaced by a field player). ``n_own_active`` counts everyone."""
    team = res.team
    if not team.outside:
        return tuple([x.id for x in world.own[: team.own] if x.active])
    out = _outside_ids(team)
    return tuple([x.id for x in world.own[: team.own] if x.active and x.id not in out])


_OUTSIDE: dict[int, tuple[r.Team, frozenset[int]]] = {}


def _outside_ids(team: r.Team) -> frozenset[int]:
    """The ids of ``team.outside``, once per team object (every control tick)."""
    hit = _OUTSIDE.get(id(team))
    if hit is not None and hit[0] is team:
        return hit[1]
    if len(_OUTSIDE) >= 64:
        _OUTSIDE.clear()
    ids = frozenset(o.robot for o in team.outside)
    _OUTSIDE[id(team)] = (team, ids)
    return ids


def applicable(play: r.Play, n_play_robots: int, ctx: Context, exact: bool = False) -> bool:
    """A play applies when its precondition holds and the number of play robots is
    within its robot range."""
    if not play.min_robots <= n_play_robots <= play.max_robots:
        return False
    if exact:
        return bool(evaluate(play.precondition, ctx))
    return bool(compile_expr(play.precondition)(ctx))


def applicable_plays(res: Resolved, playbook: r.Playbook, ctx: Context,
                     exact: bool = True) -> list[str]:
    """The names of the playbook's applicable plays, in playbook order (the default
    play is not one of them unless listed). ``exact`` uses the reference evaluator."""
    n = len(play_robots(res, ctx.world))
    return [name for name, _w in playbook.plays if applicable(res.plays[name], n, ctx, exact)]


def filled_roles(play: r.Play, n_play_robots: int) -> Sequence[r.Role]:
    """With N play robots the first N roles by priority are filled; robots beyond
    the last role get none (they run nothing)."""
    return play.roles[: max(0, n_play_robots)]


class TickStep(enum.Enum):
    """The steps of a control tick, in order (``TICK_ORDER``)."""

    INVARIANT = "invariant"
    """The running play's invariant; false ends the play, aborted."""
    DONE = "done"
    """Its DONE conditions, in order; the first true one ends it with its outcome."""
    TIMEOUT = "timeout"
    """Its timeout; reached ends it, completed."""
    ROLES_DONE = "roles_done"
    """Every filled role finished its tactic sequence: the play ends, completed."""
    TRANSITIONS = "transitions"
    """At most one transition per role (the first whose trigger holds), only when no
    earlier step ended the play."""


TICK_ORDER = (TickStep.INVARIANT, TickStep.DONE, TickStep.TIMEOUT, TickStep.ROLES_DONE,
              TickStep.TRANSITIONS)
"""The order of the checks within one control tick; the first step that ends the
play decides its outcome and no transition fires in that tick."""

OUTCOME_PRIORITY = ("aborted", "done", "completed")
"""Which outcome wins when several happen in one tick: the earliest step of
:data:`TICK_ORDER` (a broken invariant, aborted, beats a DONE condition, which beats
the timeout's completed)."""


def effective_pin(role: r.Role, play_robot_ids: Sequence[int]) -> int | None:
    """The robot a role is pinned to, if that robot is a play robot; a role pinned to
    a robot that is not (inactive, or kept outside plays) is filled as if unpinned."""
    pin = role.pinned_robot
    return pin if pin is not None and pin in play_robot_ids else None


def fixed_orders(play: r.Play, play_robot_ids: Sequence[int]) -> list[dict[int, int]]:
    """The role assignments a cmd02 ``FIXEDROLES`` allows: for each listed order
    ``p0 p1 ...``, the play robots in increasing id order take roles ``p0, p1, ...``
    (roles beyond the filled ones are skipped). Empty when the play has none."""
    robots = sorted(play_robot_ids)
    n = min(len(robots), len(play.roles))
    out = []
    for perm in play.fixed_roles:
        roles = [i for i in perm if i < n]
        out.append({role: robot for role, robot in zip(roles, robots, strict=False)})
    return out


def timed_out(play: r.Play, elapsed_s: float, game_running: bool) -> bool:
    """Whether the play's timeout has run out: ``elapsed_s`` since it started reached
    ``timeout``; ``timeout 0`` ends the play as soon as the game is running (a set
    play ends at the kick)."""
    if play.timeout_s is None:
        return False
    if play.timeout_s == 0:
        return game_running
    return elapsed_s >= float(play.timeout_s)


def tick_outcome(invariant: bool, done: ir.Outcome | None, timeout: bool,
                 roles_done: bool) -> ir.Outcome | None:
    """How the running play ends in this tick, by :data:`TICK_ORDER` (``None``: it
    goes on, and the roles' transitions fire). The earliest step wins.

    >>> tick_outcome(False, ir.Outcome.SUCCEEDED, True, False).value
    'aborted'
    >>> tick_outcome(True, None, True, True).value
    'completed'
    >>> tick_outcome(True, None, False, False) is None
    True
    """
    if not invariant:
        return ir.Outcome.ABORTED
    if done is not None:
        return done
    if timeout or roles_done:
        return ir.Outcome.COMPLETED
    return None
