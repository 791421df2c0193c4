"""Role assignment (paper, Sections 3.2, 4.4 and 6).

With ``N`` play robots the first ``N`` roles by priority are filled (fewer if the
play has fewer roles). Costs are the distance, or the time, from each robot's
position to each role's target, quantised to integer millimetres or milliseconds
so that every robot computes exactly the same matrix from the same inputs and
averaging is exact. Methods:

- ``hungarian``: minimum total cost (``scipy.optimize.linear_sum_assignment``);
- ``greedy``: the CMDragons 2002 release's assignment: roles in priority order,
  each takes the cheapest robot still free (ties: lowest id);
- ``fixed``: cmd02 ``FIXEDROLES``: the play lists role permutations; the ``k``-th
  play robot by id takes role ``perm[k]`` (only roles among the first ``N``), and
  the listed permutation with the least total cost wins (ties: listing order).

Pinned roles (``pin 1``, the goalkeeper) keep their robot when it is one of the
play robots (if two roles pin one robot, the higher-priority role gets it); when it is not, the role is filled like any other, so the goal is
never left empty (a choice, stated here). Hysteresis: a robot's cost for the role
it already holds is lowered by ``switch_cost`` (same unit), so a marginally
better assignment does not make robots swap back and forth under sensing noise;
across a play change the caller passes the roles of the kind each robot held
(``held``), so a new play does not swap robots between like roles for a marginal
gain either.

Agreement (:func:`agree`): ``lowest-id`` uses the assignment proposed by the
lowest-id robot heard (Section 4.4); ``averaged-cost`` solves on the element-wise
mean of the cost matrices received (Section 6), so each robot's view counts.
"""

from __future__ import annotations

import enum
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from stp.errors import ConfigError
from stp.robot import DEFAULT_MOTION_LIMITS, MotionLimits
from stp.world import Vec

__all__ = [
    "CostKind", "Method", "AgreementMode", "RoleSpec", "Assignment", "cost_matrix", "assign",
    "agree", "brute_force", "COST_CAP",
]

COST_CAP = 10**9
"""Costs are clipped to this (a million metres or a million seconds: never reached)."""


class CostKind(enum.Enum):
    """What a cost measures."""

    DISTANCE = "distance"
    """Straight-line distance to the role's target, in millimetres (Tech United)."""
    TIME = "time"
    """Time to reach the target under the robot's speed and acceleration limits, in
    milliseconds (CMDragons)."""


class Method(enum.Enum):
    """How the assignment is solved."""

    HUNGARIAN = "hungarian"
    """Minimum total cost."""
    GREEDY = "greedy"
    """Roles in priority order pick their cheapest free robot (cmd02 release)."""
    FIXED = "fixed"
    """The cheapest of the play's ``FIXEDROLES`` permutations."""


class AgreementMode(enum.Enum):
    """How robots end up with the same assignment."""

    LOWEST_ID = "lowest-id"
    """Everyone uses the lowest-id robot's proposal."""
    AVERAGED_COST = "averaged-cost"
    """Everyone solves on the average of the cost matrices received."""


@dataclass(frozen=True, slots=True)
class RoleSpec:
    """One role as assignment sees it: priority index, target (``None``: no target,
    every robot costs 0 for it) and pinned robot."""

    index: int
    target: Vec | None = None
    pinned_robot: int | None = None


@dataclass(frozen=True, slots=True)
class Assignment:
    """Robot id per filled role index (roles beyond the robots stay unfilled)."""

    roles: tuple[tuple[int, int], ...]
    """``(role index, robot id)`` pairs, by role index."""
    total_cost: int

    def robot_of(self, role: int) -> int | None:
        """The robot holding ``role``."""
        for r, rob in self.roles:
            if r == role:
                return rob
        return None

    def role_of(self, robot: int) -> int | None:
        """The role ``robot`` holds."""
        for r, rob in self.roles:
            if rob == robot:
                return r
        return None

    def as_list(self, n_roles: int) -> tuple[int, ...]:
        """Robot id per role index, ``-1`` for unfilled (the message form)."""
        out = [-1] * n_roles
        for r, rob in self.roles:
            out[r] = rob
        return tuple(out)


def _quantise(x: float) -> int:
    if not math.isfinite(x) or x < 0:
        return COST_CAP
    return min(COST_CAP, int(round(x * 1000.0)))


def cost_matrix(robots: Sequence[int], positions: Mapping[int, Vec], roles: Sequence[RoleSpec],
                kind: CostKind = CostKind.DISTANCE,
                limits: Mapping[int, MotionLimits] | None = None) -> tuple[tuple[int, ...], ...]:
    """Integer costs, row per robot (in ``robots`` order), column per role."""
    rows = []
    targets = [role.target for role in roles]
    hypot, isfinite = math.hypot, math.isfinite
    for rid in robots:
        p = positions.get(rid)
        if p is None:
            raise ConfigError(f"no position for robot {rid}")
        px, py = p[0], p[1]
        if kind is CostKind.DISTANCE:  # _quantise inlined (the hot path)
            row = []
            for tg in targets:
                if tg is None:
                    row.append(0)
                    continue
                d = hypot(tg[0] - px, tg[1] - py)
                row.append(min(COST_CAP, int(round(d * 1000.0))) if isfinite(d) else COST_CAP)
            rows.append(tuple(row))
            continue
        lim = (limits or {}).get(rid, DEFAULT_MOTION_LIMITS)
        rows.append(tuple(0 if tg is None else _quantise(lim.travel_time_s(hypot(tg[0] - px, tg[1] - py)))
                          for tg in targets))
    return tuple(rows)


def _solve_hungarian(cost: np.ndarray) -> list[tuple[int, int]]:
    r, c = linear_sum_assignment(cost)
    return list(zip(r.tolist(), c.tolist(), strict=True))


def _solve_greedy(cost: np.ndarray) -> list[tuple[int, int]]:
    free = list(range(cost.shape[0]))
    out = []
    for j in range(cost.shape[1]):
        if not free:
            break
        best = min(free, key=lambda i: (cost[i, j], i))
        free.remove(best)
        out.append((best, j))
    return out


def assign(robots: Sequence[int], roles: Sequence[RoleSpec], cost: Sequence[Sequence[int]], *,
           method: Method = Method.HUNGARIAN, previous: Assignment | None = None,
           switch_cost: int = 0, fixed_roles: Sequence[Sequence[int]] = (),
           held: Sequence[tuple[int, int]] = ()) -> Assignment:
    """Assign the first ``len(robots)`` of ``roles`` (priority order) to ``robots``
    (sorted by id) on the integer matrix ``cost`` (row per robot, column per role).
    ``previous`` and ``switch_cost`` apply the hysteresis; ``held`` lists further
    ``(role index, robot)`` pairs that count as already held for it (across a play
    change: the roles of the kind the robot held in the previous play; a robot may
    appear for several roles); ``fixed_roles`` is the play's ``FIXEDROLES`` list
    for ``Method.FIXED``."""
    robots = list(robots)
    if sorted(robots) != robots or len(set(robots)) != len(robots):
        raise ConfigError("robots must be distinct and sorted by id")
    n = min(len(robots), len(roles))
    filled = list(roles[:n])
    if len(cost) != len(robots) or any(len(row) < n for row in cost):
        raise ConfigError(f"cost matrix must be {len(robots)} x {len(roles)}")
    # plain lists while the matrix is small and edited (numpy only for the solver)
    m = [list(map(int, row[:n])) for row in cost]
    if switch_cost:
        pairs_held = set(previous.roles if previous is not None else ()) | set(held)
        row_of = {rob: i for i, rob in enumerate(robots)}
        for prole, rob in sorted(pairs_held):
            i = row_of.get(rob)
            if i is not None and prole < n:
                m[i][prole] -= switch_cost
    # pinned roles whose robot plays: fixed; the rest solved
    fixed_pairs: list[tuple[int, int]] = []
    free_rows = list(range(len(robots)))
    free_cols = list(range(n))
    for j, role in enumerate(filled):
        if role.pinned_robot is not None and role.pinned_robot in robots:
            i = robots.index(role.pinned_robot)
            if i in free_rows:
                fixed_pairs.append((i, j))
                free_rows.remove(i)
                free_cols.remove(j)
    if not fixed_pairs:
        sub = m
    elif free_rows and free_cols:
        sub = [[m[i][j] for j in free_cols] for i in free_rows]
    else:
        sub = []
    if method is Method.FIXED and fixed_roles:
        pairs = _solve_fixed(np.array(m, dtype=np.int64).reshape(len(robots), n), robots, n,
                             fixed_roles, fixed_pairs)
    else:
        size = len(sub) * len(sub[0]) if sub else 0
        arr = np.array(sub, dtype=np.int64).reshape(len(sub), len(sub[0])) if size else None
        solved = (_solve_hungarian(arr) if method is Method.HUNGARIAN or method is Method.FIXED
                  else _solve_greedy(arr)) if arr is not None else []
        pairs = fixed_pairs + [(free_rows[a], free_cols[b]) for a, b in solved]
    total = int(sum(int(cost[i][j]) for i, j in pairs))
    out = tuple(sorted((filled[j].index, robots[i]) for i, j in pairs))
    return Assignment(out, total)


def _solve_fixed(m: np.ndarray, robots: list[int], n: int, perms: Sequence[Sequence[int]],
                 pinned: list[tuple[int, int]]) -> list[tuple[int, int]]:
    best: list[tuple[int, int]] | None = None
    best_cost = 0
    for perm in perms:
        cols = [r for r in perm if r < n]
        if len(cols) < min(n, len(robots)):
            continue
        pairs = list(zip(range(len(robots)), cols[:len(robots)], strict=False))
        if any((i, j) not in pairs for i, j in pinned):
            continue
        c = int(sum(int(m[i, j]) for i, j in pairs))
        if best is None or c < best_cost:
            best, best_cost = pairs, c
    if best is None:  # no listed permutation fits: the optimum, as without FIXEDROLES
        r, c = linear_sum_assignment(m)
        return list(zip(r.tolist(), c.tolist(), strict=True))
    return best


def agree(mode: AgreementMode, own_id: int, own: Assignment,
          proposals: Mapping[int, Assignment] | None = None,
          matrices: Sequence[Sequence[Sequence[int]]] = (), *,
          robots: Sequence[int] = (), roles: Sequence[RoleSpec] = (),
          method: Method = Method.HUNGARIAN, previous: Assignment | None = None,
          switch_cost: int = 0, fixed_roles: Sequence[Sequence[int]] = (),
          held: Sequence[tuple[int, int]] = ()) -> Assignment:
    """The team assignment this robot executes. ``lowest-id``: the proposal of the
    lowest id among ``proposals`` (teammates' proposals for the same play, by
    sender) and itself. ``averaged-cost``: solve on the integer mean (rounded
    down) of ``matrices`` (its own and the ones received for the same play, robots
    and roles), with the same method and hysteresis."""
    if mode is AgreementMode.LOWEST_ID:
        cands = dict(proposals or {})
        cands[own_id] = own
        return cands[min(cands)]
    if not matrices:
        return own
    arr = np.array(matrices, dtype=np.int64)
    mean = (arr.sum(axis=0) // arr.shape[0]).tolist()
    return assign(robots, roles, mean, method=method, previous=previous, switch_cost=switch_cost,
                  fixed_roles=fixed_roles, held=held)


def brute_force(robots: Sequence[int], roles: Sequence[RoleSpec],
                cost: Sequence[Sequence[int]]) -> int:
    """The minimum total cost over every injective robot-to-role map of the first
    ``len(robots)`` roles, pinned roles respected (for tests; ``N <= 7``)."""
    robots = list(robots)
    n = min(len(robots), len(roles))
    pins: dict[int, int] = {}  # role -> robot; the first role pinning a robot gets it
    for j in range(n):
        pr = roles[j].pinned_robot
        if pr is not None and pr in robots and pr not in pins.values():
            pins[j] = pr
    best = None
    for perm in itertools.permutations(range(len(robots)), n):
        ok = all(robots[perm[j]] == pr for j, pr in pins.items())
        if not ok:
            continue
        c = sum(int(cost[perm[j]][j]) for j in range(n))
        if best is None or c < best:
            best = c
    return int(best or 0)
