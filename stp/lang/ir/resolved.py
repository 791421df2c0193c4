"""The resolved, typed IR: what a playbook *means*, with every name linked.

:func:`stp.lang.ir.resolve.resolve` builds it from a type-checked
:class:`~stp.lang.ir.program.Program`. Every expression is a node of this module
with its type (``ty``); no node holds a name that a later pass must look up:

- constants are folded to their exact value (the name is kept for messages);
- state variables carry their declaration's binding, type and sensing error;
  ``n_own_active`` / ``n_opponents_active`` are counts over the declared team;
- derived predicates keep their name *and* their body (with parameters
  substituted), so a finding can say "`ourBall` is `possession == ours`";
- zones are lowered to exact shapes (:class:`Polygon`, :class:`Disc`) or are
  opaque (:class:`OpaqueZone`, a zone a decision function returns or a zone
  parameter bound at run time).

Both evaluators (:mod:`stp.semantics`), the checker and the runtime read only
this IR. Spans take no part in equality, so two nodes that mean the same are
equal and hash alike (a held predicate's timer is keyed by its node).

The semantics of each node is stated in ``docs/semantics.md``.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from fractions import Fraction

from stp.diagnostics import Span
from stp.lang import ir
from stp.lang.typecheck._types import BOOL, INT, POINT, REAL, ROBOT, ROLE, SYMBOL, ZONE, Ty

__all__ = [
    "Ty", "BOOL", "INT", "REAL", "POINT", "ZONE", "ROLE", "ROBOT", "SYMBOL",
    "ConstValue", "Const", "EnumValue", "StateVar", "ActiveCount", "Pred", "Local", "RoleValue",
    "RobotVar", "Attr", "Not", "BoolOp", "Compare", "DistCompare", "Arith", "Neg", "PointOf",
    "Func", "InZone", "Count", "Decision", "Symbol", "Expr",
    "Polygon", "Disc", "OpaqueZone", "Zone",
    "EvalTime", "Argument", "SkillAction", "Binding", "Emit", "Transition", "State", "Tactic",
    "TacticCall", "Role", "Play", "Playbook", "Team", "OutsideRobot", "Constraint",
    "MICROMETRE", "ROTATION_PRECISION",
]

MICROMETRE = Fraction(1, 10**6)
"""The grid to which the corners of a constant rotated rectangle are rounded (once,
at compile time): 1 µm, far below any robot's positioning accuracy."""

ROTATION_PRECISION = Fraction(1, 10**12)
"""The grid of the rational cosine and sine used for a rotated rectangle whose centre
or size depends on the world (its corners are then linear terms)."""


def _span() -> Span | None:
    return field(default=None, compare=False, kw_only=True, repr=False)


ConstValue = bool | Fraction | tuple[Fraction, Fraction]
"""A constant: a boolean, an exact number, or an exact point ``(x, y)``."""


# ---------------------------------------------------------------------------
# Expressions


@dataclass(frozen=True, slots=True)
class Const:
    """A literal or a named constant, folded to its exact value. ``name`` is the
    constant's or point's name when it had one (for messages)."""

    value: ConstValue
    ty: Ty
    name: str | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class EnumValue:
    """A member of an enum (``ours`` of ``Possession``)."""

    enum: str
    member: str
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``enum`` of :attr:`enum`."""
        return Ty("enum", self.enum)


@dataclass(frozen=True, slots=True)
class StateVar:
    """A state variable of the world model. ``binding`` is the world-model field
    (``ball.pos``, ``possession``, ``game``...); ``sensed_error`` its standard error
    as each robot senses it (``None``: shared exactly). ``lo``/``hi`` are its
    declared numeric bounds, if any."""

    name: str
    binding: str
    ty: Ty
    sensed_error: Fraction | None = None
    lo: Fraction | None = None
    hi: Fraction | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class ActiveCount:
    """The number of active robots of a side (``n_own_active``: ours, counting the
    robot itself), between 0 and the declared team ``size``."""

    collection: ir.Collection
    size: int
    name: str
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``int``."""
        return INT


@dataclass(frozen=True, slots=True)
class Pred:
    """A predicate of the vocabulary. ``body`` is its definition with the arguments
    substituted (``None``: a free predicate, supplied by the world model);
    ``hold_s`` its hysteresis; ``args`` the resolved arguments it was called with."""

    name: str
    body: Expr | None
    hold_s: Fraction | None = None
    args: tuple[Expr, ...] = ()
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


class LocalKind(enum.Enum):
    """What a :class:`Local` names."""

    PARAM = "param"
    """A tactic parameter (bound when the tactic starts, from the role's call)."""
    BINDING = "binding"
    """A ``let`` binding (bound at state entry)."""
    OPPONENT_ROLE = "opponent_role"
    """A cmd02 opponent role ``opp<n>`` (bound when the play starts)."""


@dataclass(frozen=True, slots=True)
class Local:
    """A name bound at run time in the evaluation context."""

    name: str
    kind: LocalKind
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class RoleValue:
    """A role of the running play, by priority index (a pass receiver)."""

    index: int
    name: str
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``role``."""
        return ROLE


@dataclass(frozen=True, slots=True)
class RobotVar:
    """The robot a :class:`Count` iterates with."""

    name: str
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``robot``."""
        return ROBOT


@dataclass(frozen=True, slots=True)
class Attr:
    """``p.x`` / ``p.y`` of a point; ``r.pos``, ``r.vel``, ``r.heading``,
    ``r.active``, ``r.has_ball``, ``r.id`` of a robot."""

    value: Expr
    attr: str
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Not:
    """``!x``."""

    operand: Expr
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


@dataclass(frozen=True, slots=True)
class BoolOp:
    """``&&`` / ``||`` of two or more operands."""

    op: ir.BoolOperator
    operands: tuple[Expr, ...]
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


@dataclass(frozen=True, slots=True)
class Compare:
    """A comparison of two numbers, or ``==`` / ``!=`` of enums or booleans.
    Strictness is kept."""

    op: ir.CmpOp
    left: Expr
    right: Expr
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


@dataclass(frozen=True, slots=True)
class DistCompare:
    """``dist(a, b) op bound``, the only use of ``dist``: evaluated exactly by
    squaring both sides (``docs/semantics.md``, "Numbers")."""

    op: ir.CmpOp
    a: Expr
    b: Expr
    bound: Expr
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


@dataclass(frozen=True, slots=True)
class Arith:
    """``+ - * /`` on numbers; ``+``/``-`` of points, point times or over a number."""

    op: ir.ArithOp
    left: Expr
    right: Expr
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Neg:
    """``-x`` of a number or a point."""

    operand: Expr
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class PointOf:
    """``{x, y}`` with at least one non-constant coordinate."""

    x: Expr
    y: Expr
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``point``."""
        return POINT


@dataclass(frozen=True, slots=True)
class Func:
    """``abs(x)``, ``min(x, y, ...)``, ``max(...)`` on numbers."""

    func: str
    args: tuple[Expr, ...]
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class InZone:
    """``point in zone``; zones are closed (the boundary is inside)."""

    point: Expr
    zone: Zone
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``bool``."""
        return BOOL


@dataclass(frozen=True, slots=True)
class Count:
    """How many robots of ``collection`` (its declared ``size`` slots, inactive
    robots never counted) satisfy ``condition``, in which :class:`RobotVar` ``var``
    names the robot."""

    var: str
    collection: ir.Collection
    condition: Expr
    size: int
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``int``."""
        return INT


@dataclass(frozen=True, slots=True)
class Decision:
    """A call of a decision function, computed by the robot interface."""

    name: str
    args: tuple[Expr, ...]
    ty: Ty
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Symbol:
    """A bare word passed to a ``symbol`` parameter."""

    text: str
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``symbol``."""
        return SYMBOL


@dataclass(frozen=True, slots=True)
class ZoneValue:
    """A zone used as a value (an argument of a skill or tactic)."""

    zone: Zone
    span: Span | None = _span()

    @property
    def ty(self) -> Ty:
        """``zone``."""
        return ZONE


Expr = (
    Const | EnumValue | StateVar | ActiveCount | Pred | Local | RoleValue | RobotVar | Attr | Not
    | BoolOp | Compare | DistCompare | Arith | Neg | PointOf | Func | InZone | Count | Decision
    | Symbol | ZoneValue
)


# ---------------------------------------------------------------------------
# Zones


@dataclass(frozen=True, slots=True)
class Polygon:
    """A convex polygon. Its vertices are point expressions; when all are constant
    they are exact rationals in counter-clockwise order. ``name`` is the zone's
    declared name, if any."""

    vertices: tuple[Expr, ...]
    name: str | None = None
    span: Span | None = _span()

    @property
    def constant(self) -> bool:
        """Whether every vertex is a constant."""
        return all(isinstance(v, Const) for v in self.vertices)


@dataclass(frozen=True, slots=True)
class Disc:
    """A closed disc; ``center`` a point expression, ``radius`` a number expression."""

    center: Expr
    radius: Expr
    name: str | None = None
    span: Span | None = _span()

    @property
    def constant(self) -> bool:
        """Whether centre and radius are constants."""
        return isinstance(self.center, Const) and isinstance(self.radius, Const)


@dataclass(frozen=True, slots=True)
class OpaqueZone:
    """A zone known only at run time: returned by a decision function
    (``source`` a :class:`Decision`) or bound to a zone parameter (a
    :class:`Local`). The checker treats it as an unknown convex zone."""

    source: Expr
    name: str | None = None
    span: Span | None = _span()

    @property
    def constant(self) -> bool:
        """Never constant."""
        return False


Zone = Polygon | Disc | OpaqueZone


# ---------------------------------------------------------------------------
# Tactics


class EvalTime(enum.Enum):
    """When an argument is evaluated (``docs/semantics.md``, "Arguments")."""

    TICK = "tick"
    """Every control tick (skill arguments; cmd02 ``dynamic(...)`` coordinates)."""
    STATE_ENTRY = "state_entry"
    """On entering the state (``let`` bindings)."""
    TACTIC_START = "tactic_start"
    """When the tactic starts (tactic arguments without ``dynamic``)."""


@dataclass(frozen=True, slots=True)
class Argument:
    """An argument bound to parameter ``param``, evaluated at ``when``."""

    param: str
    value: Expr
    when: EvalTime
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class SkillAction:
    """``do skill(args)``; ``outcomes`` the skill's declared outcomes (all of them
    when the declaration does not say)."""

    skill: str
    args: tuple[Argument, ...]
    outcomes: frozenset[ir.SkillOutcome]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Binding:
    """``let name = value``, evaluated on entering the state."""

    name: str
    value: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Emit:
    """``emit event(arg)`` on entering the state; ``to`` the addressed role
    (``None``: every role)."""

    event: str
    to: Expr | None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Transition:
    """A transition; ``condition`` is set for ``when``, and the trigger is the IR's."""

    trigger: ir.Trigger
    target: str
    condition: Expr | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class State:
    """A tactic state: bindings, emits, one skill action, transitions in order."""

    name: str
    bindings: tuple[Binding, ...]
    emits: tuple[Emit, ...]
    action: SkillAction | None
    transitions: tuple[Transition, ...]
    terminal: ir.TerminalKind | None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Tactic:
    """A tactic state machine; ``states`` in declaration order."""

    name: str
    params: tuple[ir.Param, ...]
    initial: str
    states: tuple[State, ...]
    span: Span | None = _span()

    def state(self, name: str) -> State:
        """The state called ``name`` (it exists: the type checker made sure)."""
        for s in self.states:
            if s.name == name:
                return s
        raise KeyError(name)


# ---------------------------------------------------------------------------
# Plays


@dataclass(frozen=True, slots=True)
class TacticCall:
    """One tactic of a role's sequence, its arguments bound to its parameters
    (defaults filled in)."""

    tactic: str
    args: tuple[Argument, ...]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Role:
    """A role: priority ``index``, its tactic sequence (the role type's when the
    play names only the type), its assignment target and zone (the role type's
    defaults applied), and a pinned robot."""

    index: int
    name: str
    role_type: str | None
    tactics: tuple[TacticCall, ...]
    target: Expr | None
    zone: Zone | None
    pinned_robot: int | None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Play:
    """A play with resolved conditions. ``robots_defaulted`` / ``invariant_defaulted``
    say the front end supplied them (no robot range, no invariant in the source)."""

    name: str
    precondition: Expr
    invariant: Expr
    min_robots: int
    max_robots: int
    roles: tuple[Role, ...]
    timeout_s: Fraction | None
    weight: Fraction
    done: tuple[tuple[ir.Outcome, Expr], ...]
    opponent_roles: tuple[ir.OpponentRole, ...]
    fixed_roles: tuple[tuple[int, ...], ...]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Playbook:
    """A playbook: its plays in order with their effective weights, its selection
    mode and its default play (the vocabulary's when it names none). ``implied``
    is set for the playbook of a file without one (``docs/semantics.md``)."""

    name: str
    plays: tuple[tuple[str, Fraction], ...]
    selection: ir.SelectionMode
    default_play: str | None
    coverage: Expr | None
    implied: bool = False
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class OutsideRobot:
    """A robot kept outside plays, and the tactic it runs."""

    robot: int
    tactic: TacticCall


@dataclass(frozen=True, slots=True)
class Team:
    """The declared team: sizes per side, opponents' sensing error, robots kept
    outside plays."""

    own: int
    opponents: int
    opponent_error: Fraction | None
    outside: tuple[OutsideRobot, ...]


@dataclass(frozen=True, slots=True)
class Constraint:
    """A domain constraint: every world state satisfies ``expr``."""

    name: str
    expr: Expr
    span: Span | None = _span()
