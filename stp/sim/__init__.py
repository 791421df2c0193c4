"""stp.sim: a fast, deterministic pymunk Middle Size League simulator.

Public API (import-light: no matplotlib here):

- :class:`SimEnv` / :class:`SimConfig` / :class:`StepResult` — the environment
  (``reset(*, seed, options)``, ``step(commands)``);
- scenarios: :class:`Attack`, :class:`Match`, :class:`FreeSetup`,
  :func:`eleven_v_eleven`, :func:`make_scenario`, :func:`load_setup`;
- the world: :class:`FieldGeometry` (``MSL_22x14``, ``MSL_18x12``), the physics
  specs, :class:`SensingConfig`;
- the referee's :class:`Event` / :class:`EventKind`; :class:`Team`;
- :func:`check_determinism`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from stp.sim.check import DeterminismReport, check_determinism
    from stp.sim.env import SimConfig, SimEnv, StepResult
    from stp.sim.field import FieldGeometry, MSL_18x12, MSL_22x14
    from stp.sim.physics import BallSpec, HandlerSpec, PhysicsConfig, RobotLimits, RobotSpec
    from stp.sim.policy import TeamPolicy, make_policy, register_policy
    from stp.sim.referee import Event, EventKind
    from stp.sim.scenarios import (
        ZONE_1,
        ZONE_2,
        Attack,
        FreeSetup,
        Match,
        Placement,
        RobotPlacement,
        Scenario,
        eleven_v_eleven,
        make_scenario,
    )
    from stp.sim.sensing import SensingConfig
    from stp.sim.setup_file import load_setup
    from stp.sim.teams import Team

_LAZY = {
    "DeterminismReport": "stp.sim.check",
    "check_determinism": "stp.sim.check",
    "SimConfig": "stp.sim.env",
    "SimEnv": "stp.sim.env",
    "StepResult": "stp.sim.env",
    "FieldGeometry": "stp.sim.field",
    "MSL_18x12": "stp.sim.field",
    "MSL_22x14": "stp.sim.field",
    "BallSpec": "stp.sim.physics",
    "HandlerSpec": "stp.sim.physics",
    "PhysicsConfig": "stp.sim.physics",
    "RobotLimits": "stp.sim.physics",
    "RobotSpec": "stp.sim.physics",
    "TeamPolicy": "stp.sim.policy",
    "make_policy": "stp.sim.policy",
    "register_policy": "stp.sim.policy",
    "Event": "stp.sim.referee",
    "EventKind": "stp.sim.referee",
    "ZONE_1": "stp.sim.scenarios",
    "ZONE_2": "stp.sim.scenarios",
    "Attack": "stp.sim.scenarios",
    "FreeSetup": "stp.sim.scenarios",
    "Match": "stp.sim.scenarios",
    "Placement": "stp.sim.scenarios",
    "RobotPlacement": "stp.sim.scenarios",
    "Scenario": "stp.sim.scenarios",
    "eleven_v_eleven": "stp.sim.scenarios",
    "make_scenario": "stp.sim.scenarios",
    "SensingConfig": "stp.sim.sensing",
    "load_setup": "stp.sim.setup_file",
    "Team": "stp.sim.teams",
}
"""Where each public name lives: imported on first use, so that importing a
submodule (``stp.sim.setup_write`` for the checker) does not load pymunk and numpy."""


__all__ = [
    "SimEnv", "SimConfig", "StepResult",
    "FieldGeometry", "MSL_22x14", "MSL_18x12",
    "BallSpec", "HandlerSpec", "PhysicsConfig", "RobotLimits", "RobotSpec", "SensingConfig",
    "TeamPolicy", "make_policy", "register_policy",
    "Event", "EventKind", "Team",
    "Scenario", "Attack", "Match", "FreeSetup", "Placement", "RobotPlacement", "ZONE_1", "ZONE_2",
    "eleven_v_eleven", "make_scenario", "load_setup",
    "check_determinism", "DeterminismReport",
]


def __getattr__(name: str) -> Any:
    """Import a public name's module on first use (PEP 562)."""
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module 'stp.sim' has no attribute {name!r}")
    value = getattr(importlib.import_module(mod), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
