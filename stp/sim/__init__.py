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
