"""Team policies: who commands a team's robots when the caller does not.

A policy is called by :class:`~stp.sim.env.SimEnv` at every control tick with the
team it drives; it reads each robot's own world model (``env.observe(id, team)``,
in the team's frame) and returns commands in that frame, keyed by robot id.

Built-in names, resolved lazily so that importing the simulator stays cheap:

- ``"scripted"``: our built-in scripted team behaviour (:mod:`stp.sim.scripted`);
- ``"defenders"``: the paper's scripted defenders (:mod:`stp.sim.opponents`);
- ``"idle"``: every robot stands still (for free set-ups and tests of the world).

A module providing a named policy exposes ``make_policy(**options) -> TeamPolicy``.

This module does not import the environment (the environment imports it): the
``env`` a policy receives is a :class:`~stp.sim.env.SimEnv`, typed here by the
small :class:`PolicyEnv` protocol of what every policy may rely on.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any, Protocol

import numpy as np

from stp.errors import ConfigError
from stp.robot import Command
from stp.sim.teams import Team
from stp.world import WorldState

__all__ = ["TeamPolicy", "PolicyEnv", "Idle", "POLICY_MODULES", "register_policy", "make_policy",
           "known_policies"]


class PolicyEnv(Protocol):
    """What a policy may rely on in the environment that calls it (a
    :class:`~stp.sim.env.SimEnv` provides it)."""

    def robot_ids(self, team: Team) -> tuple[int, ...]:
        """The ids of ``team``'s robots."""
        ...

    def observe(self, robot_id: int, team: Team = ...) -> WorldState:
        """That robot's world model, in its team's frame."""
        ...


class TeamPolicy(Protocol):
    """Drives one team at the control rate. ``env`` is the calling
    :class:`~stp.sim.env.SimEnv` (typed ``Any`` so that implementations may
    annotate it as the environment itself; see :class:`PolicyEnv`)."""

    def reset(self, env: Any, team: Team, rng: np.random.Generator) -> None:
        """A new run starts; ``rng`` is this policy's own random stream."""
        ...

    def act(self, env: Any, team: Team) -> Mapping[int, Command]:
        """Commands for this control period, in ``team``'s frame, by robot id."""
        ...


class Idle:
    """Every robot stands still with its dribbler off."""

    def reset(self, env: PolicyEnv, team: Team, rng: np.random.Generator) -> None:
        """Nothing to prepare."""

    def act(self, env: PolicyEnv, team: Team) -> Mapping[int, Command]:
        """Zero velocity for everyone."""
        return {rid: _STOP for rid in env.robot_ids(team)}


_STOP = Command()

POLICY_MODULES: dict[str, str] = {
    "scripted": "stp.sim.scripted",
    "defenders": "stp.sim.opponents",
}
"""Policy name -> module exposing ``make_policy(**options)``."""

_FACTORIES: dict[str, Callable[..., TeamPolicy]] = {"idle": lambda **_: Idle()}


def register_policy(name: str, factory: Callable[..., TeamPolicy]) -> None:
    """Make ``factory(**options)`` available under ``name``."""
    _FACTORIES[name] = factory


def known_policies() -> tuple[str, ...]:
    """The names :func:`make_policy` accepts, sorted."""
    return tuple(sorted(set(_FACTORIES) | set(POLICY_MODULES)))


def make_policy(name: str, **options: Any) -> TeamPolicy:
    """The policy called ``name`` (see the module docstring)."""
    factory = _FACTORIES.get(name)
    if factory is None:
        modname = POLICY_MODULES.get(name)
        if modname is None:
            known = ", ".join(known_policies())
            raise ConfigError(f"unknown team policy {name!r} (known: {known})")
        try:
            mod = importlib.import_module(modname)
        except ImportError as e:
            raise ConfigError(f"team policy {name!r} is not available: {e}") from None
        factory = getattr(mod, "make_policy", None)
        if factory is None:
            raise ConfigError(f"team policy {name!r}: {modname} has no make_policy()")
    return factory(**options)
