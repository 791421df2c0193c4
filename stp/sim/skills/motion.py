"""Moving without the ball: go_to_target, position_in_zone, stop."""

from __future__ import annotations

import math
from collections.abc import Mapping

from stp.geometry import Zone
from stp.robot import Command, SkillStatus, Value
from stp.sim._fast import command as _command
from stp.sim.skills._common import (
    STOP,
    RobotMemory,
    SkillConfig,
    SkillController,
    angle_to,
    drive_velocity,
    face_omega,
)
from stp.sim.skills.decisions import find_optimal_position
from stp.world import RobotState, Vec, WorldState

__all__ = ["GoToTarget", "PositionInZone", "Stop"]


def _point(args: Mapping[str, Value], name: str) -> Vec:
    v = args[name]
    assert isinstance(v, tuple)
    return v


class GoToTarget(SkillController):
    """Drive to ``target`` at full speed, braking in time, steering round robots in
    the way; face the ball while driving. SUCCEEDED within
    ``motion.arrive_tolerance_m`` (0.1 m)."""

    name = "go_to_target"
    params = (("target", "point"),)

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        target = _point(args, "target")
        m = self.cfg.motion
        omega = face_omega(me, angle_to(me.pos, world.ball.pos), m)
        if math.hypot(target[0] - me.pos[0], target[1] - me.pos[1]) <= m.arrive_tolerance_m:
            return _command((0.0, 0.0), omega, 0.0, False), SkillStatus.SUCCEEDED
        vel = drive_velocity(world, me, target, m)
        return _command(vel, omega, 0.0, False), SkillStatus.RUNNING


class PositionInZone(SkillController):
    """Go to the best open point of ``zone`` near ``target`` (see
    :func:`find_optimal_position`), re-searching every ``position.refresh_s``
    seconds; faces the ball. Always RUNNING (positioning has no end)."""

    name = "position_in_zone"
    params = (("zone", "zone"), ("target", "point"))

    def __init__(self, cfg: SkillConfig, robot_id: int) -> None:
        super().__init__(cfg, robot_id)
        self._spot: Vec | None = None
        self._spot_t = -math.inf
        self._key: tuple[object, object] | None = None

    @property
    def spot(self) -> Vec | None:
        """The open point of the zone the robot is currently driving to (None before
        the first tick)."""
        return self._spot

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        zone = args["zone"]
        target = _point(args, "target")
        key = self._key
        same = key is not None and (key[0] is zone or key[0] == zone) and key[1] == target
        if (self._spot is None or not same
                or world.t_s - self._spot_t >= self.cfg.position.refresh_s):
            assert not isinstance(zone, (bool, int, float, str, tuple))
            z: Zone = zone
            self._spot = find_optimal_position(world, self.robot_id, z, self.cfg, target)
            self._spot_t, self._key = world.t_s, (zone, target)
        m = self.cfg.motion
        omega = face_omega(me, angle_to(me.pos, world.ball.pos), m)
        if math.hypot(self._spot[0] - me.pos[0], self._spot[1] - me.pos[1]) <= m.arrive_tolerance_m:
            return _command((0.0, 0.0), omega, 0.0, False), SkillStatus.RUNNING
        return _command(drive_velocity(world, me, self._spot, m), omega, 0.0, False), SkillStatus.RUNNING


class Stop(SkillController):
    """Stand still (zero velocity and turn rate). A robot that holds the ball keeps
    it: its dribbler stays on while it has the ball (standing still is no reason to
    let the ball go; dropping it would hand a loose ball to whoever is near). Always
    SUCCEEDED."""

    name = "stop"
    params = ()

    def update(self, world: WorldState, me: RobotState, args: Mapping[str, Value],
               mem: RobotMemory) -> tuple[Command, SkillStatus]:
        return (_STOP_HOLDING if me.has_ball else STOP), SkillStatus.SUCCEEDED


_STOP_HOLDING = Command(vel=(0.0, 0.0), omega=0.0, dribble=True)
""":class:`Stop`'s command while the robot holds the ball."""
