"""cmd02 opponent roles (``OROLE n f``), as ``docs/semantics.md`` ("Opponent roles")
states them; the runtime's tactic interpreter uses these functions.

- When a play starts on a robot, its opponent roles are bound in order: ``opp<n>``
  is the opponent robot the decision function ``f`` returns on that robot's world
  model (the robot interface returns its id; a :class:`~stp.world.RobotState` is
  taken by its id). A negative id, a failing decision, or an opponent an earlier
  opponent role of the play already chose binds ``opp<n>`` to none: the 2002
  release passes each function the opponents not chosen yet, which a decision of
  the robot interface cannot take, so a repeat is refused rather than marked twice.
- The binding holds until the play ends on that robot (a robot that takes over a
  role mid-play binds its own when it starts running the play).
- ``opp<n>`` in a condition is the bound opponent's current state in the world
  model (the id is fixed, the pose is read each time); none if unbound or unseen.
- In a play that declares opponent roles, a tactic argument bound to a parameter
  named ``opponent`` (the ``mark`` tactic's: ``mark 0 from_ball``) is an opponent-role
  number ``n``. The tactic receives what the ``mark`` skill takes: the index, in the
  robot's world model's opponents, of the robot ``opp<n>`` names, found when the
  tactic starts, or :data:`NO_OPPONENT` when ``opp<n>`` is none or not in the world
  model (``mark`` then fails). In a play without opponent roles the argument is
  passed as written.

>>> from stp.lang.loader import compile_file
>>> play = compile_file("playbooks/cmd02/defend_the_goal.ply").resolved.plays["Defend_The_Goal"]
>>> ids = {"closest_to_ball": 3, "closest_to_shot": 3, "best_pass": 1}
>>> bound = bind_opponent_roles(play, lambda f: ids[f])
>>> bound
{'opp0': 3, 'opp1': None, 'opp2': 1}
>>> from stp.world import BallState, RobotState, WorldState
>>> world = WorldState(0.0, BallState((0.0, 0.0), (0.0, 0.0)), (),
...                    tuple(RobotState(i, (0.0, 2.0 * i), 0.0) for i in (1, 2, 3, 4, 5)))
>>> [opponent_argument(play, "opponent", n, bound, world) for n in (0, 1, 2)]
[2, -1, 0]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

from stp.lang.ir import resolved as r
from stp.world import RobotState, WorldState

__all__ = ["bind_opponent_roles", "opponent_argument", "opponent_locals", "OPPONENT_PARAM",
           "NO_OPPONENT"]

OPPONENT_PARAM = "opponent"
"""The tactic parameter that holds an opponent-role number in a play with opponent roles."""

NO_OPPONENT = -1
"""The id a tactic receives for an opponent role bound to none (``mark`` fails on it)."""


def _id(v: Any) -> int | None:
    if isinstance(v, RobotState):
        return v.id
    if isinstance(v, bool) or not isinstance(v, int | Fraction | float):
        return None
    i = int(v)
    return i if i == v and i >= 0 else None


def bind_opponent_roles(play: r.Play, decide: Callable[[str], Any]) -> dict[str, int | None]:
    """``opp<n>`` -> the chosen opponent's id (or none), in the play's order."""
    out: dict[str, int | None] = {}
    taken: set[int] = set()
    for o in play.opponent_roles:
        try:
            rid = _id(decide(o.function))
        except Exception:  # noqa: BLE001 - a decision that fails binds none (module docstring)
            rid = None
        if rid is not None and rid in taken:
            rid = None
        if rid is not None:
            taken.add(rid)
        out[f"opp{o.index}"] = rid
    return out


def opponent_argument(play: r.Play, param: str, value: Any,
                      bound: Mapping[str, int | None], world: WorldState) -> Any:
    """The value a tactic parameter receives: an opponent-role number turned into the
    bound opponent's index in ``world.opponents`` (see the module docstring);
    anything else as it is."""
    if param != OPPONENT_PARAM or not play.opponent_roles:
        return value
    n = _id(value)
    rid = bound.get(f"opp{n}") if n is not None else None
    for i, o in enumerate(world.opponents):
        if rid is not None and o.id == rid:
            return i
    return NO_OPPONENT


def opponent_locals(bound: Mapping[str, int | None], world: WorldState) -> dict[str, Any]:
    """``opp<n>`` as the evaluators read it: the bound opponent's current state."""
    by_id = {o.id: o for o in world.opponents}
    return {name: (by_id.get(rid) if rid is not None else None) for name, rid in bound.items()}
