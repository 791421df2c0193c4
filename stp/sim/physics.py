"""The pymunk (Chipmunk2D) world: field walls, goals, the ball and the robots.

Design for speed: every per-physics-step effect runs inside Chipmunk, in C.

- **Robots are velocity controlled** the way Chipmunk's top-down "tank" example
  does it: each robot is a dynamic body tied to an invisible kinematic *control
  body* by a pivot joint and a gear joint with ``max_bias = 0``. Setting the
  control body's velocity sets the commanded velocity; the joints' ``max_force``
  (mass x acceleration limit, moment x turn-acceleration limit) make the robot
  reach it with bounded acceleration and push realistically against other robots
  and walls. Python only writes the command, at the control rate.
- **Rolling resistance** is a pivot joint between the ball and the static body
  with ``max_bias = 0`` and ``max_force = m a``: exactly a constant deceleration
  ``a`` that stops at rest. After a kick the same joint's force is the sliding
  friction ``m mu g`` until the ball has slowed to ``rolling_fraction`` of its
  kick speed (one speed check per physics step while it slides), then the
  rolling resistance again (:class:`~stp.sim.specs.BallSpec`).
- **Ball handler**: a pre-solve callback runs only while the ball touches a
  robot. A ball meeting the front (the mouth) slower than ``catch_speed_mps`` is
  absorbed (restitution 0) and, once slow relative to the robot, held by a
  pivot joint to the mouth point. Holding caps the robot's speed. The distance
  driven while holding is tracked for the rules' 3 m limit.
- **Kicker**: sets the ball's velocity along the robot's heading, at most
  ``max_kick_speed_mps``.
- **Sub-steps**: a physics step of ``dt_s`` is split so that the ball moves at
  most ``max_ball_travel_m`` (relative to a robot at full speed) per sub-step;
  a 10 m/s shot at ``dt_s = 10 ms`` therefore takes three sub-steps
  (``ceil((10 + 2.5) * 0.01 / 0.06)``) and never
  tunnels through a post (radius 0.0625 m), a wall or a robot.

Default numbers and where they come from are given on each field below.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import pymunk
import pymunk.batch

try:  # pymunk's C library: stepping through it skips the Python wrapper's bookkeeping
    from pymunk._chipmunk import ffi as _ffi
    from pymunk._chipmunk import lib as _cp
except ImportError:  # pragma: no cover - other pymunk builds
    _cp = _ffi = None

from stp.sim.field import FieldGeometry
from stp.sim.specs import (
    BallSpec,
    HandlerSpec,
    PhysicsConfig,
    PhysicsEvent,
    RobotLimits,
    RobotSetup,
    RobotSpec,
)
from stp.world import Vec

__all__ = ["RobotLimits", "RobotSpec", "BallSpec", "HandlerSpec", "PhysicsConfig", "RobotSetup",
           "PhysicsEvent", "Physics"]
# The specs live in stp.sim.specs and are re-exported here.

_CT_BALL, _CT_ROBOT, _CT_STATIC = 1, 2, 3
_cos, _sin, _hypot = math.cos, math.sin, math.hypot


class Physics:
    """The pymunk space with the field, the ball and the robots. Robots are
    addressed by their index in ``setups``."""

    def __init__(self, geometry: FieldGeometry, setups: Sequence[RobotSetup],
                 config: PhysicsConfig | None = None) -> None:
        self.geometry = geometry
        self.config = cfg = config if config is not None else PhysicsConfig()
        self.setups = tuple(setups)
        self.space = space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = cfg.iterations
        space.collision_slop = cfg.collision_slop_m
        self._build_field()
        b = cfg.ball
        self.ball = pymunk.Body(b.mass_kg, math.inf)
        self._ball_shape = bs = pymunk.Circle(self.ball, b.radius_m)
        bs.elasticity, bs.friction, bs.collision_type = b.elasticity, b.friction, _CT_BALL
        space.add(self.ball, bs)
        roll = pymunk.PivotJoint(space.static_body, self.ball, (0.0, 0.0), (0.0, 0.0))
        roll.max_bias = 0.0
        roll.max_force = b.mass_kg * b.rolling_decel_mps2
        space.add(roll)
        self._roll = roll
        self._roll_force = b.mass_kg * b.rolling_decel_mps2
        self._slide_force = b.mass_kg * b.sliding_decel_mps2
        self._slide_until2 = 0.0
        """While > 0 the ball slides (after a kick) until its speed squared falls to this."""
        self.bodies: list[pymunk.Body] = []
        self._ctrl: list[pymunk.Body] = []
        self._pivots: list[pymunk.PivotJoint] = []
        self._gears: list[pymunk.GearJoint] = []
        self._front: list[float] = []
        self._shape_index: dict[pymunk.Shape, int] = {}
        for i, s in enumerate(self.setups):
            sp = s.spec
            body = pymunk.Body(sp.mass_kg, pymunk.moment_for_box(sp.mass_kg, (sp.size_m, sp.size_m)))
            body.position, body.angle = s.pos, s.heading
            shape = pymunk.Poly.create_box(body, (sp.size_m, sp.size_m))
            shape.elasticity, shape.friction, shape.collision_type = (sp.elasticity, sp.friction,
                                                                      _CT_ROBOT)
            ctrl = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            ctrl.position = s.pos
            pivot = pymunk.PivotJoint(ctrl, body, (0.0, 0.0), (0.0, 0.0))
            pivot.max_bias, pivot.max_force = 0.0, sp.mass_kg * sp.limits.max_accel_mps2
            gear = pymunk.GearJoint(ctrl, body, 0.0, 1.0)
            gear.max_bias, gear.max_force = 0.0, body.moment * sp.limits.max_turn_accel_radps2
            space.add(body, shape, ctrl, pivot, gear)
            self.bodies.append(body)
            self._ctrl.append(ctrl)
            self._pivots.append(pivot)
            self._gears.append(gear)
            self._front.append(sp.size_m / 2)
            self._shape_index[shape] = i
        n = len(self.setups)
        self.dribble = [False] * n
        self.holder = -1
        """Index of the robot holding the ball, or -1."""
        self._hold_joint: pymunk.PivotJoint | None = None
        self.carry_start: Vec = (0.0, 0.0)
        self.carry_flagged = False
        self.last_touch = -1
        """Index of the last robot that touched the ball (or -1)."""
        self.events: list[PhysicsEvent] = []
        """Handler events since the owner last cleared this list."""
        self._touch: list[int] = []
        self._contest: dict[int, float] = {}
        self.substeps = 1
        self._want_substeps = 1
        self._sub_dt = cfg.dt_s
        self.time_s = 0.0
        """Physics time since construction."""
        self._lost_at = [-math.inf] * n
        space.on_collision(_CT_BALL, _CT_ROBOT, pre_solve=self._ball_robot)
        self._batch_fields = (pymunk.batch.BodyFields.ANGLE | pymunk.batch.BodyFields.POSITION
                              | pymunk.batch.BodyFields.VELOCITY
                              | pymunk.batch.BodyFields.ANGULAR_VELOCITY)
        self._batch = pymunk.batch.Buffer()
        self._batch_order = self._body_order()
        self._space_ptr = space._space if _cp is not None else None
        self._ball_ptr = self.ball._body
        self._ctrl_ptr = [c._body for c in self._ctrl]
        self._robot_offsets = [6 * o for o in self._batch_order[1:]] if self._batch_order else []
        self._raw_batch = self._raw_batch_reader()
        self._limits: list[tuple[tuple[float, ...], tuple[float, ...]]] = []
        """Per robot, (without the ball, holding it): forward, backward and sideways
        speed, turn rate; the forces of the forward, backward, sideways,
        forward-braking and sideways-braking accelerations; the turn and
        turn-braking torques; the kick speed."""
        for st, body in zip(self.setups, self.bodies, strict=True):
            lim, m = st.spec.limits, st.spec.mass_kg
            pair = tuple(
                (*lim.speeds(h), lim.holding_turn_rate_radps if h else lim.max_turn_rate_radps,
                 *(m * a for a in lim.accels(h)), body.moment * lim.max_turn_accel_radps2,
                 body.moment * lim.turn_brake_radps2, lim.max_kick_speed_mps)
                for h in (False, True))
            self._limits.append((pair[0], pair[1]))
        self._body_ptr = [b._body for b in self.bodies]
        self._read: tuple[float, tuple[tuple[float, ...], ...]] = (-1.0, ())
        """(physics time, robot states) of the last batch read (valid until a step)."""
        self._pivot_ptr = [j._constraint for j in self._pivots]
        hs = cfg.handler
        self._hold_d = [f + cfg.ball.radius_m + hs.hold_gap_m for f in self._front]
        """Per robot, the distance from its centre to a held ball's centre."""
        self._release_d = hs.release_distance_m
        self._carry_limit = hs.carry_limit_m
        self._dt, self._travel = cfg.dt_s, cfg.max_ball_travel_m
        self._gear_ptr = [j._constraint for j in self._gears]

    def _raw_batch_reader(self) -> tuple[Any, Any, Any, Any] | None:
        """The cffi pieces of ``pymunk.batch.get_space_bodies`` (made once), or None."""
        if _cp is None or _ffi is None or self._batch_order is None:
            return None
        try:
            buf = self._batch
            data = _ffi.new("pmBatchedData *")
            data.fields = self._batch_fields.value
            data.floatArray = buf._float_arr
            data.intArray = buf._int_arr
            it = _ffi.addressof(_cp, "pmSpaceBodyGetIteratorFuncBatched")
            return (data, it, buf._float_arr, buf._int_arr)
        except Exception:  # pragma: no cover - another pymunk: use the public call
            return None

    def _body_order(self) -> list[int] | None:
        """Record index (in pymunk's batch order) of the ball and of each robot, or
        None if the batch API cannot be used."""
        buf = pymunk.batch.Buffer()
        try:
            pymunk.batch.get_space_bodies(self.space, pymunk.batch.BodyFields.BODY_ID, buf)
            ids = memoryview(buf.int_buf()).cast("q").tolist()
        except Exception:  # pragma: no cover - defensive: fall back to per-body reads
            return None
        where = {v: k for k, v in enumerate(ids)}
        try:
            return [where[b.id] for b in [self.ball, *self.bodies]]
        except KeyError:  # pragma: no cover
            return None

    # ------------------------------------------------------------------ building

    def _build_field(self) -> None:
        g, cfg, space = self.geometry, self.config, self.space
        st = space.static_body
        wx, wy = g.wall_half_extents
        corners = [(-wx, -wy), (wx, -wy), (wx, wy), (-wx, wy)]
        shapes: list[pymunk.Shape] = []
        for k in range(4):
            seg = pymunk.Segment(st, corners[k], corners[(k + 1) % 4], cfg.wall_radius_m)
            seg.elasticity = cfg.wall_elasticity
            shapes.append(seg)
        gw, depth, hl = g.goal_width_m / 2, g.goal_depth_m, g.half_length_m
        for side in (1, -1):
            for c in g.post_centres(side):
                post = pymunk.Circle(st, g.post_radius_m, c)
                post.elasticity = cfg.post_elasticity
                shapes.append(post)
            yb = side * (hl + depth)
            net = [((-gw - g.post_radius_m, side * hl), (-gw - g.post_radius_m, yb)),
                   ((-gw - g.post_radius_m, yb), (gw + g.post_radius_m, yb)),
                   ((gw + g.post_radius_m, yb), (gw + g.post_radius_m, side * hl))]
            for a, b in net:
                seg = pymunk.Segment(st, a, b, 0.02)
                seg.elasticity = cfg.net_elasticity
                shapes.append(seg)
        for s in shapes:
            s.friction = 0.2
            s.collision_type = _CT_STATIC
        space.add(*shapes)

    # ------------------------------------------------------------------ callbacks

    def _ball_robot(self, arb: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        i = self._shape_index[arb.shapes[1]]
        body = self.bodies[i]
        self.last_touch = i
        lx, ly = body.world_to_local(self.ball.position)
        if lx > self._front[i] and abs(ly) <= self.config.handler.mouth_half_width_m:
            bv, rv = self.ball.velocity, body.velocity
            c, s = math.cos(body.angle), math.sin(body.angle)
            closing = -((bv[0] - rv[0]) * c + (bv[1] - rv[1]) * s)
            if self.dribble[i] and closing <= self.config.handler.catch_speed_mps:
                arb.restitution = 0.0
            self._touch.append(i)

    # ------------------------------------------------------------------ commands

    def set_command(self, i: int, vx: float, vy: float, omega: float,
                    kick_mps: float = 0.0, dribble: bool = False) -> None:
        """Command robot ``i``: world-frame velocity, turn rate, kick and dribbler.

        The velocity is clipped, keeping its direction, to the robot's forward,
        backward and sideways limits (lower while it holds the ball), and the turn
        rate to its turn limit. The physics then reaches them with the acceleration
        of the direction of the change, in the robot's frame: along the heading the
        forward or backward acceleration, or the braking one when the change opposes
        the motion along that axis; across it the sideways acceleration or braking
        (:class:`~stp.sim.specs.RobotLimits`). The forces are set here, at the
        control rate, from the robot's velocity now."""
        (fwd, bwd, side, max_w, f_acc, b_acc, s_acc, f_brk, s_brk, t_acc, t_brk,
         max_kick) = self._limits[i][self.holder == i]
        read_t, read = self._read
        if read_t == self.time_s:  # read_all ran since the last step: the same numbers
            _x, _y, ang, rvx, rvy, w0 = read[i]
        elif _cp is not None:
            bp = self._body_ptr[i]
            ang = _cp.cpBodyGetAngle(bp)
            rv = _cp.cpBodyGetVelocity(bp)
            rvx, rvy = rv.x, rv.y
            w0 = _cp.cpBodyGetAngularVelocity(bp)
        else:  # pragma: no cover
            b = self.bodies[i]
            ang, (rvx, rvy), w0 = b.angle, b.velocity, b.angular_velocity
        c, s = _cos(ang), _sin(ang)
        f, lat = vx * c + vy * s, vy * c - vx * s
        k = 1.0
        fl = fwd if f >= 0.0 else bwd
        if f > fl or -f > fl:
            k = fl / abs(f)
        if abs(lat) * k > side:
            k = side / abs(lat)
        if k < 1.0:
            vx, vy, f, lat = vx * k, vy * k, f * k, lat * k
        if omega > max_w:
            omega = max_w
        elif omega < -max_w:
            omega = -max_w
        rf, rl = rvx * c + rvy * s, rvy * c - rvx * s
        df, dl = f - rf, lat - rl
        af = f_brk if df * rf < 0.0 else (f_acc if df > 0.0 else b_acc)
        al = s_brk if dl * rl < 0.0 else s_acc
        adf, adl = abs(df), abs(dl)
        if adf > 1e-12 and adl > 1e-12:
            n = _hypot(df, dl)
            force, f2 = af * n / adf, al * n / adl
            if f2 < force:  # min(), without the call
                force = f2
        else:
            force = af if adf >= adl else al
        torque = t_brk if (omega - w0) * w0 < 0.0 else t_acc
        if _cp is not None:
            ptr = self._ctrl_ptr[i]
            _cp.cpBodySetVelocity(ptr, (vx, vy))
            _cp.cpBodySetAngularVelocity(ptr, omega)
            _cp.cpConstraintSetMaxForce(self._pivot_ptr[i], force)
            _cp.cpConstraintSetMaxForce(self._gear_ptr[i], torque)
        else:  # pragma: no cover
            ctrl = self._ctrl[i]
            ctrl.velocity = (vx, vy)
            ctrl.angular_velocity = omega
            self._pivots[i].max_force = force
            self._gears[i].max_force = torque
        if kick_mps > 0.0:  # the kick first: it releases the ball whatever the dribbler
            self._kick(i, min(kick_mps, max_kick))
        self.dribble[i] = dribble
        if not dribble and self.holder == i:
            self._release("dribbler off")

    def _kick(self, i: int, speed: float) -> None:
        body = self.bodies[i]
        if self.holder != i and not self.in_mouth(i, slack_m=0.03):
            return
        if self.holder == i:
            self._release("kick")
        c, s = math.cos(body.angle), math.sin(body.angle)
        d = self._front[i] + self.config.ball.radius_m + 0.005
        x, y = body.position
        self.ball.position = (x + c * d, y + s * d)
        self.ball.velocity = (c * speed, s * speed)
        self._start_slide(speed)
        self.last_touch = i
        self.events.append(PhysicsEvent("kick", i, speed))
        self._update_substeps()

    def _start_slide(self, speed: float) -> None:
        f = self.config.ball.rolling_fraction
        if f < 1.0 and self._slide_force > 0.0:
            self._slide_until2 = (f * speed) ** 2
            self._roll.max_force = self._slide_force

    def _end_slide(self) -> None:
        if self._slide_until2 > 0.0:
            self._slide_until2 = 0.0
            self._roll.max_force = self._roll_force

    @property
    def sliding(self) -> bool:
        """True while the kicked ball still slides."""
        return self._slide_until2 > 0.0

    # ------------------------------------------------------------------ the handler

    def in_mouth(self, i: int, slack_m: float = 0.0) -> bool:
        """True if the ball touches (within ``slack_m``) robot ``i``'s front, inside the mouth."""
        lx, ly = self.bodies[i].world_to_local(self.ball.position)
        r = self.config.ball.radius_m
        return (self._front[i] < lx <= self._front[i] + r + slack_m + 0.02
                and abs(ly) <= self.config.handler.mouth_half_width_m)

    def _grab(self, i: int) -> None:
        if self.holder >= 0:
            self._release("tackled")
        body = self.bodies[i]
        d = self._front[i] + self.config.ball.radius_m + self.config.handler.hold_gap_m
        j = pymunk.PivotJoint(body, self.ball, (d, 0.0), (0.0, 0.0))
        j.max_force = self.config.handler.grip_force_n
        self.space.add(j)
        self._end_slide()
        self._hold_joint = j
        self.holder = i
        self.last_touch = i
        self._contest.clear()
        x, y = body.position
        self.carry_start = (x, y)
        self.carry_flagged = False
        self.events.append(PhysicsEvent("capture", i))

    def _release(self, reason: str) -> None:
        if self._hold_joint is not None:
            self.space.remove(self._hold_joint)
            self._hold_joint = None
        i, self.holder = self.holder, -1
        self._contest.clear()
        self._lost_at[i] = self.time_s
        self.events.append(PhysicsEvent("release", i, reason=reason))

    def _after_substep(self) -> None:
        touched, self._touch = self._touch, []
        hs = self.config.handler
        seen: set[int] = set()
        for i in touched:
            if i in seen or not self.dribble[i]:
                continue
            seen.add(i)
            if self.holder < 0:
                bv, rv = self.ball.velocity, self.bodies[i].velocity
                if math.hypot(bv[0] - rv[0], bv[1] - rv[1]) < hs.capture_speed_mps:
                    self._grab(i)
            elif (self.holder != i and self.setups[i].team is not self.setups[self.holder].team
                  and self.time_s - self._lost_at[i] >= hs.tackle_cooldown_s):
                t = self._contest.get(i, 0.0) + self._sub_dt
                self._contest[i] = t
                if t >= hs.tackle_time_s:
                    self.events.append(PhysicsEvent("tackle", i, float(self.holder)))
                    self._grab(i)
        if self._contest:
            for k in [k for k in self._contest if k not in seen]:
                del self._contest[k]

    def carry_distance_m(self) -> float:
        """Straight-line distance the holder has moved since it took the ball (0 if
        nobody holds it)."""
        if self.holder < 0:
            return 0.0
        x, y = self.bodies[self.holder].position
        return math.hypot(x - self.carry_start[0], y - self.carry_start[1])

    def control_tick(self) -> None:
        """Checks done at the control rate: the held ball pushed out of the mouth is
        lost; the 3 m carry limit; the sub-step count for the ball's speed."""
        if self.holder >= 0:
            i = self.holder
            d = self._hold_d[i]
            if _cp is not None:  # the calls pymunk's properties make, without the wrappers
                bp = self._body_ptr[i]
                m = _cp.cpBodyLocalToWorld(bp, (d, 0.0))
                b = _cp.cpBodyGetPosition(self._ball_ptr)
                mx, my, bx, by = m.x, m.y, b.x, b.y
            else:  # pragma: no cover
                mx, my = self.bodies[i].local_to_world((d, 0.0))
                bx, by = self.ball.position
            if math.hypot(bx - mx, by - my) > self._release_d:
                self._release("lost")
            elif not self.carry_flagged:
                if _cp is not None:
                    p = _cp.cpBodyGetPosition(bp)
                    dist = math.hypot(p.x - self.carry_start[0], p.y - self.carry_start[1])
                else:  # pragma: no cover
                    dist = self.carry_distance_m()
                if dist > self._carry_limit:
                    self.carry_flagged = True
                    self.events.append(PhysicsEvent("carry_limit", i, dist))
        self._update_substeps()

    def _update_substeps(self, reset: bool = False) -> None:
        if _cp is not None:
            v = _cp.cpBodyGetVelocity(self._ball_ptr)
            vx, vy = v.x, v.y
        else:  # pragma: no cover
            vx, vy = self.ball.velocity
        rel = math.hypot(vx, vy) + 2.5
        n = max(1, math.ceil(rel * self._dt / self._travel - 1e-9))
        # Fewer sub-steps only once the ball has been slow for a whole control period:
        # Chipmunk warm-starts a contact with its cached impulse scaled by the ratio
        # of the new and old time steps, so lengthening the step right after a bounce
        # would push the ball away again (a 4.7 m/s ball bounced off the net at 5.6).
        if reset:  # the ball was put somewhere: no contact to keep
            self.substeps = self._want_substeps = n
        else:
            self.substeps, self._want_substeps = max(n, min(self._want_substeps, self.substeps)), n
        self._sub_dt = self.config.dt_s / self.substeps

    # ------------------------------------------------------------------ stepping and state

    def step(self) -> None:
        """Advance ``dt_s``, in :attr:`substeps` sub-steps."""
        sub = self._sub_dt
        ptr = self._space_ptr
        for _ in range(self.substeps):
            if ptr is not None:
                _cp.cpSpaceStep(ptr, sub)  # nothing is ever added or removed during a step
            else:  # pragma: no cover
                self.space.step(sub)
            self.time_s += sub
            if self._touch:
                self._after_substep()
        if self._slide_until2 > 0.0:
            if _cp is not None:
                v = _cp.cpBodyGetVelocity(self._ball_ptr)
                vx, vy = v.x, v.y
            else:  # pragma: no cover
                vx, vy = self.ball.velocity
            v2 = vx * vx + vy * vy
            if v2 <= self._slide_until2:
                # it reached the rolling speed during this step: start rolling from
                # exactly that speed (unless something else slowed it: a bounce)
                vr = math.sqrt(self._slide_until2)
                low = vr - self._slide_force / self.config.ball.mass_kg * self.config.dt_s
                if v2 > 0.0 and v2 >= low * low:
                    k = vr / math.sqrt(v2)
                    self.ball.velocity = (vx * k, vy * k)
                self._end_slide()

    def ball_xy(self) -> tuple[float, float]:
        """The ball's position (fast path)."""
        if _cp is not None:
            p = _cp.cpBodyGetPosition(self._ball_ptr)
            return (p.x, p.y)
        x, y = self.ball.position  # pragma: no cover
        return (x, y)

    def read_all(self) -> tuple[tuple[float, float, float, float],
                                tuple[tuple[float, float, float, float, float, float], ...]]:
        """The ball ``(x, y, vx, vy)`` and every robot ``(x, y, heading, vx, vy, omega)``,
        read in one batch call."""
        order = self._batch_order
        if order is None:  # pragma: no cover
            return self.ball_state(), tuple(self.robot_state(i) for i in range(len(self.bodies)))
        raw = self._raw_batch
        if raw is not None:
            # pymunk.batch.get_space_bodies without its per-call set-up
            data, it, floats, ints = raw
            floats.num = 0
            ints.num = 0
            _cp.cpSpaceEachBody(self._space_ptr, it, data)
            v = _ffi.unpack(floats.arr, floats.num)
        else:  # pragma: no cover
            buf = self._batch
            buf.clear()
            pymunk.batch.get_space_bodies(self.space, self._batch_fields, buf)
            v = memoryview(buf.float_buf()).cast("d").tolist()
        k = 6 * order[0]
        ball = (v[k + 1], v[k + 2], v[k + 3], v[k + 4])
        robots = tuple([(v[k + 1], v[k + 2], v[k], v[k + 3], v[k + 4], v[k + 5])
                        for k in self._robot_offsets])
        self._read = (self.time_s, robots)
        return ball, robots

    def place_ball(self, pos: Vec, vel: Vec = (0.0, 0.0)) -> None:
        """Put the ball somewhere (releases it if held)."""
        if self.holder >= 0:
            self._release("placed")
        self._end_slide()
        self.ball.position, self.ball.velocity = pos, vel
        self._update_substeps(reset=True)

    def give_ball(self, i: int) -> None:
        """Put the ball in robot ``i``'s mouth, held."""
        if self.holder >= 0:
            self._release("placed")
        body = self.bodies[i]
        d = self._front[i] + self.config.ball.radius_m + self.config.handler.hold_gap_m
        self.ball.position = body.local_to_world((d, 0.0))
        self.ball.velocity = body.velocity
        self.dribble[i] = True
        self._grab(i)

    def place_robot(self, i: int, pos: Vec, heading: float) -> None:
        """Put robot ``i`` somewhere, at rest."""
        body, ctrl = self.bodies[i], self._ctrl[i]
        body.position, body.angle = pos, heading
        body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
        ctrl.position, ctrl.velocity, ctrl.angular_velocity = pos, (0.0, 0.0), 0.0
        self.space.reindex_shapes_for_body(body)
        self._read = (-1.0, ())

    def ball_state(self) -> tuple[float, float, float, float]:
        """``(x, y, vx, vy)`` of the ball."""
        x, y = self.ball.position
        vx, vy = self.ball.velocity
        return (x, y, vx, vy)

    def robot_state(self, i: int) -> tuple[float, float, float, float, float, float]:
        """``(x, y, heading, vx, vy, omega)`` of robot ``i``."""
        b = self.bodies[i]
        x, y = b.position
        vx, vy = b.velocity
        return (x, y, b.angle, vx, vy, b.angular_velocity)
