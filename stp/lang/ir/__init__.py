"""The typed intermediate representation (IR) shared by every front end, the
checker, the runtime and the simulator.

Every node is a frozen, slotted dataclass with tuple children. Every node has a
keyword-only ``span`` (where it came from) that takes no part in equality, so an
IR parsed from a legacy file equals the IR parsed from its native translation.
Top-level items also carry ``comments`` (leading ``#`` comments, kept by
``stp fmt``), likewise ignored by equality.

Numbers are exact: every numeric literal is a :class:`fractions.Fraction` holding
the literal's decimal value, and comparisons keep their strictness, so that z3
and the runtime evaluate one expression identically.

Units are metres, seconds and radians; axes are the MSL ones (origin at the
centre spot, +y towards the opponent goal, own half is y < 0).

The IR is *unresolved*: names are strings, resolved against the vocabulary by
the type checker (:mod:`stp.lang.typecheck.check`). A front end only builds the tree.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TypeVar

from stp.diagnostics import Span

__all__ = [
    "IR_VERSION",
    # types
    "Type", "BoolType", "IntType", "RealType", "EnumType", "PointType", "ZoneType",
    "RoleRefType", "RobotType",
    # expressions
    "Expr", "BoolLit", "NumLit", "Symbol", "Name", "Attr", "Call", "Not", "BoolOp",
    "BoolOperator", "Compare", "CmpOp", "Arith", "ArithOp", "Neg", "PointLit", "InZone",
    "Count", "Collection",
    # zones
    "Shape", "RectShape", "PolygonShape", "RotatedRectShape", "DiscShape",
    # vocabulary
    "Param", "Import", "ConstDecl", "EnumDecl", "StateVarDecl", "PointDecl", "ZoneDecl",
    "PredicateDecl", "ConstraintDecl", "SkillDecl", "DecisionDecl", "RoleTypeDecl",
    "SettingDecl", "GameStatesDecl", "TeamDecl", "OutsideRobot",
    # tactics
    "Arg", "SkillCall", "Binding", "Emit", "Trigger", "WhenCond", "OnEvent", "OnTimeout",
    "OnSkill", "SkillOutcome", "Transition", "TerminalKind", "TacticState", "Tactic",
    # plays
    "Outcome", "DoneCond", "OpponentRole", "TacticCall", "Role", "Play",
    "SelectionMode", "PlayRef", "Playbook",
    # containers
    "Module", "Item",
]

_T = TypeVar("_T")

IR_VERSION = 3
"""Bumped on any incompatible change of the IR or its JSON form (2: vocabulary
plays, team, skill outcomes, sensed errors; 3: spans are objects with their end,
clauses keep their own spans, defaulted fields are listed)."""


def _span() -> Span | None:
    return field(default=None, compare=False, kw_only=True, repr=False)


def _comments() -> tuple[str, ...]:
    return field(default=(), compare=False, kw_only=True, repr=False)


# ---------------------------------------------------------------------------
# Types


@dataclass(frozen=True, slots=True)
class BoolType:
    """``bool``."""

    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class IntType:
    """``int[lo..hi]``; bounds inclusive, ``None`` for unbounded."""

    lo: int | None = None
    hi: int | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class RealType:
    """``real[lo..hi]``; bounds inclusive and exact, ``None`` for unbounded."""

    lo: Fraction | None = None
    hi: Fraction | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class EnumType:
    """A reference to an enum declared with :class:`EnumDecl`."""

    name: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class PointType:
    """A point of the field, in metres."""

    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class ZoneType:
    """A region of the field (rectangle, convex polygon or disc)."""

    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class RoleRefType:
    """A reference to a role of the running play (an event argument, a pass receiver)."""

    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class RobotType:
    """A robot (own or opponent), as iterated by :class:`Count`."""

    span: Span | None = _span()


Type = BoolType | IntType | RealType | EnumType | PointType | ZoneType | RoleRefType | RobotType


# ---------------------------------------------------------------------------
# Expressions


@dataclass(frozen=True, slots=True)
class BoolLit:
    """``true`` / ``false``."""

    value: bool
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class NumLit:
    """An exact number; ``1.5`` is ``Fraction(3, 2)``."""

    value: Fraction
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Symbol:
    """A bare word passed as a parameter (a cmd02 mode letter ``A``, ``from_ball``).
    Symbols are never resolved as names; tactic parameters of type symbol accept them."""

    text: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Name:
    """A reference to a constant, state variable, point, zone, predicate (0-ary),
    enum member, role, tactic parameter or state binding."""

    id: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Attr:
    """``value.attr``: ``p.x``, ``p.y`` of a point; ``r.pos``, ``r.active`` of a robot."""

    value: Expr
    attr: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Call:
    """``f(args)``: a parameterised predicate, a decision function, or a built-in
    function (``dist``, ``abs``, ``min``, ``max``...)."""

    func: str
    args: tuple[Expr, ...]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Not:
    """``!x``."""

    operand: Expr
    span: Span | None = _span()


class BoolOperator(enum.Enum):
    """N-ary boolean connectives."""

    AND = "&&"
    """All operands hold."""
    OR = "||"
    """At least one operand holds."""


@dataclass(frozen=True, slots=True)
class BoolOp:
    """``a && b && c`` or ``a || b``; at least two operands, flattened by front ends."""

    op: BoolOperator
    operands: tuple[Expr, ...]
    span: Span | None = _span()


class CmpOp(enum.Enum):
    """Comparisons; strict and non-strict are distinct."""

    LT = "<"
    """Strictly less."""
    LE = "<="
    """Less or equal."""
    GT = ">"
    """Strictly greater."""
    GE = ">="
    """Greater or equal."""
    EQ = "=="
    """Equal (numbers, enums, booleans)."""
    NE = "!="
    """Not equal."""


@dataclass(frozen=True, slots=True)
class Compare:
    """``left op right``."""

    op: CmpOp
    left: Expr
    right: Expr
    span: Span | None = _span()


class ArithOp(enum.Enum):
    """Binary arithmetic; on points ``+``/``-`` are vector operations and ``*`` scales."""

    ADD = "+"
    """Addition."""
    SUB = "-"
    """Subtraction."""
    MUL = "*"
    """Multiplication (linear use keeps z3 in linear arithmetic)."""
    DIV = "/"
    """Division (by a constant, for linear arithmetic)."""


@dataclass(frozen=True, slots=True)
class Arith:
    """``left op right``."""

    op: ArithOp
    left: Expr
    right: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Neg:
    """``-x``."""

    operand: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class PointLit:
    """``{x, y}``: a point computed from two numeric expressions."""

    x: Expr
    y: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class InZone:
    """``point in zone``."""

    point: Expr
    zone: Expr
    span: Span | None = _span()


class Collection(enum.Enum):
    """What :class:`Count` iterates over."""

    OWN = "own"
    """Our active robots."""
    OPPONENTS = "opponents"
    """The opponents' active robots."""


@dataclass(frozen=True, slots=True)
class Count:
    """``count(r in opponents: cond)``: how many robots of the collection satisfy
    ``cond``, in which ``var`` names the robot."""

    var: str
    collection: Collection
    condition: Expr
    span: Span | None = _span()


Expr = (
    BoolLit | NumLit | Symbol | Name | Attr | Call | Not | BoolOp | Compare | Arith | Neg
    | PointLit | InZone | Count
)


# ---------------------------------------------------------------------------
# Zones


@dataclass(frozen=True, slots=True)
class RectShape:
    """Axis-aligned rectangle between two corners (any order)."""

    corner1: Expr
    corner2: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class PolygonShape:
    """Convex polygon; vertices in order (either orientation)."""

    vertices: tuple[Expr, ...]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class RotatedRectShape:
    """Rectangle of ``length`` (along its axis) by ``width``, centred at ``center``,
    its axis at ``angle`` radians from +x. (cmd02 ``{R p1 p2 w}`` is a segment
    p1-p2 widened by w; the front end converts it to this.)"""

    center: Expr
    length: Expr
    width: Expr
    angle: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class DiscShape:
    """Disc of ``radius`` around ``center``."""

    center: Expr
    radius: Expr
    span: Span | None = _span()


Shape = RectShape | PolygonShape | RotatedRectShape | DiscShape


# ---------------------------------------------------------------------------
# Vocabulary declarations


@dataclass(frozen=True, slots=True)
class Param:
    """A typed parameter of a predicate, skill, decision function or tactic.
    ``type`` is ``None`` for the parameter kind ``symbol`` (bare words)."""

    name: str
    type: Type | None
    default: Expr | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Import:
    """``import "path"``: another file's vocabulary, tactics and plays; ``path``
    is relative to the importing file, or a prelude name such as ``msl``."""

    path: str
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class ConstDecl:
    """``const NAME = expr``: a number (or point) known before the match."""

    name: str
    value: Expr
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class EnumDecl:
    """``enum Name { a, b, c }``."""

    name: str
    members: tuple[str, ...]
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class StateVarDecl:
    """``state name: type [= binding] [sensed e]``: a variable of the world state
    (set by perception). ``binding`` names the world-model field the runtime reads
    (``ball.pos``, ``possession``, ``n_own_active``...); ``None`` means the same as
    ``name``. ``sensed_error`` is the standard error (metres for points) of the
    variable as each robot senses it for itself (``sensed 0.05``); ``None`` means the
    team shares the value exactly (own poses, possession, game state, counts).
    See ``docs/semantics.md``, "What each robot senses"."""

    name: str
    type: Type
    binding: str | None = None
    sensed_error: Fraction | None = None
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class PointDecl:
    """``point NAME = expr``: fixed (``{0, 11}``), computed, or bound to state."""

    name: str
    value: Expr
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class ZoneDecl:
    """``zone NAME = shape``."""

    name: str
    shape: Shape
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class PredicateDecl:
    """``pred name(params) = expr [hold 0.5]``. ``body`` is ``None`` for a predicate
    whose meaning the vocabulary leaves open (a free boolean for the checker,
    supplied by the world model at run time). ``hold_s`` is the hysteresis: the
    condition must hold that long before the predicate counts as true."""

    name: str
    params: tuple[Param, ...]
    body: Expr | None
    hold_s: Fraction | None = None
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class ConstraintDecl:
    """``constraint name: expr``: a domain fact every world state satisfies
    (the ball is on the field; at most 5 robots per team)."""

    name: str
    expr: Expr
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class SkillDecl:
    """``skill name(params) [outcomes ...]``: a low-level behaviour the robot
    interface implements. ``outcomes`` are the outcomes its controller can report by
    itself: ``()`` for a skill that runs until it is pre-empted (``outcomes none``),
    ``None`` when the declaration does not say (then it may report either)."""

    name: str
    params: tuple[Param, ...]
    outcomes: tuple[SkillOutcome, ...] | None = None
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class DecisionDecl:
    """``decision name(params) -> type``: a function the robot interface computes
    (``choose_pass_receiver() -> role``)."""

    name: str
    params: tuple[Param, ...]
    returns: Type
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class RoleTypeDecl:
    """``roletype Name { tactics ...; target expr; zone expr }``: what a role of
    this type does when a play names only the type (Table 2), and its default
    target for assignment cost."""

    name: str
    tactics: tuple[TacticCall, ...]
    default_target: Expr | None = None
    default_zone: Expr | None = None
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class SettingDecl:
    """``setting name = value``: a vocabulary setting (``tu_bare_int = own_robots_at_least``)."""

    name: str
    value: Expr
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class GameStatesDecl:
    """``gamestates { stopped, running, ... }``: the refbox states; they become the
    members of the enum ``GameState`` and the state variable ``game``."""

    members: tuple[str, ...]
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


@dataclass(frozen=True, slots=True)
class OutsideRobot:
    """``outside robot 0: Goalie``: robot id ``robot`` is kept outside plays and runs
    the tactic ``tactic`` (the cmd02 goalie). It stays outside plays when it is not
    active: nobody takes its place (``docs/semantics.md``, "Play robots")."""

    robot: int
    tactic: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class TeamDecl:
    """``team { own 5; opponents 5 sensed 0.1; outside robot 0: Goalie }``: the
    declared team sizes per side (``count(...)`` ranges over them, and
    ``n_own_active`` / ``n_opponents_active`` count their active robots), the
    standard error in metres of an opponent's position as each robot senses it
    (``None``: exact), and the robots kept outside plays."""

    own: int
    opponents: int
    opponent_error: Fraction | None = None
    outside: tuple[OutsideRobot, ...] = ()
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()


# ---------------------------------------------------------------------------
# Tactics


@dataclass(frozen=True, slots=True)
class Arg:
    """An argument, positional (``name`` is ``None``) or named."""

    name: str | None
    value: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class SkillCall:
    """``do skill(args)``: the one action of a tactic state."""

    skill: str
    args: tuple[Arg, ...]
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Binding:
    """``let name = decision(args)``: evaluated once on entering the state."""

    name: str
    value: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Emit:
    """``emit event(arg)`` on entering a state; ``arg`` names a role (or is ``None``)."""

    event: str
    arg: Expr | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class WhenCond:
    """``when expr``: a local condition on the robot's world model."""

    condition: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class OnEvent:
    """``on event`` (any sender), or ``on event to me``: only when the event's role
    argument is the role of the waiting robot."""

    event: str
    to_me: bool = False
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class OnTimeout:
    """``after 3.5``: seconds since entering the state."""

    seconds: Fraction
    span: Span | None = _span()


class SkillOutcome(enum.Enum):
    """How the state's skill ended."""

    SUCCEEDED = "succeeded"
    """The skill reached its goal (ball intercepted, target reached)."""
    FAILED = "failed"
    """The skill gave up."""


@dataclass(frozen=True, slots=True)
class OnSkill:
    """``on succeeded`` / ``on failed``: the state's skill finished."""

    outcome: SkillOutcome
    span: Span | None = _span()


Trigger = WhenCond | OnEvent | OnTimeout | OnSkill


@dataclass(frozen=True, slots=True)
class Transition:
    """``trigger -> target``; transitions are tried in order."""

    trigger: Trigger
    target: str
    span: Span | None = _span()


class TerminalKind(enum.Enum):
    """Terminal states end the tactic."""

    SUCCESS = "success"
    """The tactic achieved its goal; the role moves to its next tactic."""
    FAILURE = "failure"
    """The tactic failed."""


@dataclass(frozen=True, slots=True)
class TacticState:
    """A state: bindings, then events emitted on entry, one skill action, transitions.
    A terminal state has ``terminal`` set (and may still run an action)."""

    name: str
    bindings: tuple[Binding, ...] = ()
    emits: tuple[Emit, ...] = ()
    action: SkillCall | None = None
    transitions: tuple[Transition, ...] = ()
    terminal: TerminalKind | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Tactic:
    """``tactic Name(params) { initial s; state s { ... } ... }``."""

    name: str
    params: tuple[Param, ...]
    initial: str
    states: tuple[TacticState, ...]
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()
    initial_span: Span | None = _span()
    """The ``initial`` clause (``None`` when the first state is the initial one)."""


# ---------------------------------------------------------------------------
# Plays and playbooks


class Outcome(enum.Enum):
    """How a play ended (cmd02 DONE outcomes)."""

    SUCCEEDED = "succeeded"
    """The play achieved its aim (a goal)."""
    FAILED = "failed"
    """The play failed (possession lost)."""
    COMPLETED = "completed"
    """Every role finished, or the timeout ran out; neither success nor failure."""
    ABORTED = "aborted"
    """The play was cut short (invariant broken, situation changed)."""


@dataclass(frozen=True, slots=True)
class DoneCond:
    """``done outcome when expr``; the first matching one sets the outcome."""

    outcome: Outcome
    condition: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class OpponentRole:
    """``orole n = function``: opponent number ``index`` is the one chosen by the
    decision function (``closest_to_ball``); tactics refer to it as ``opp<n>``."""

    index: int
    function: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class TacticCall:
    """One tactic of a role's sequence, with its arguments."""

    tactic: str
    args: tuple[Arg, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Role:
    """A role of a play. ``index`` is its priority (0 first). ``role_type`` is the
    Table 1/2 type (``AttackerMain``), ``tactics`` the sequence to run (empty:
    the role type's tactics). ``target`` is used for assignment cost (``None``:
    the role type's default target); ``zone`` bounds its positioning;
    ``pinned_robot`` fixes the robot id that holds the role."""

    index: int
    name: str
    role_type: str | None = None
    tactics: tuple[TacticCall, ...] = ()
    target: Expr | None = None
    zone: Expr | None = None
    pinned_robot: int | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Play:
    """A team plan. ``fixed_roles`` lists role-index permutations (cmd02
    FIXEDROLES); ``timeout_s`` ``None`` means no timeout, and ``0`` means the
    play ends as soon as the game is running (cmd02 semantics)."""

    name: str
    precondition: Expr
    invariant: Expr
    min_robots: int
    max_robots: int
    roles: tuple[Role, ...]
    timeout_s: Fraction | None = None
    weight: Fraction = Fraction(1)
    done: tuple[DoneCond, ...] = ()
    opponent_roles: tuple[OpponentRole, ...] = ()
    fixed_roles: tuple[tuple[int, ...], ...] = ()
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()
    robots_span: Span | None = _span()
    """The robot-count clause (``robots``, ``NUMROBOTS``), if the source has one."""
    timeout_span: Span | None = _span()
    """The timeout clause, if the source has one."""
    weight_span: Span | None = _span()
    """The weight clause, if the source has one."""
    defaulted: tuple[str, ...] = field(default=(), compare=False, kw_only=True, repr=False)
    """The fields the front end filled in by default because the source does not
    give them: ``"precondition"`` and ``"invariant"`` (``true``), ``"robots"``
    (``1..len(roles)``). Like spans, they take no part in equality."""


class SelectionMode(enum.Enum):
    """How a playbook picks among applicable plays."""

    PRIORITY = "priority"
    """The first applicable play in playbook order."""
    WEIGHTS = "weights"
    """A weighted random choice, deterministic per shared seed and cycle."""


@dataclass(frozen=True, slots=True)
class PlayRef:
    """A play in a playbook, optionally overriding its weight."""

    play: str
    weight: Fraction | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Playbook:
    """``playbook name { ... }``. ``coverage``: a condition under which some play
    (other than the default) must be applicable; the checker verifies it."""

    name: str
    plays: tuple[PlayRef, ...]
    selection: SelectionMode = SelectionMode.PRIORITY
    default_play: str | None = None
    coverage: Expr | None = None
    span: Span | None = _span()
    comments: tuple[str, ...] = _comments()
    select_span: Span | None = _span()
    """The ``select`` clause, if the source has one."""
    default_span: Span | None = _span()
    """The ``default`` clause, if the source has one."""


Item = (
    Import | ConstDecl | EnumDecl | StateVarDecl | PointDecl | ZoneDecl | PredicateDecl
    | ConstraintDecl | SkillDecl | DecisionDecl | RoleTypeDecl | SettingDecl
    | GameStatesDecl | TeamDecl | Tactic | Play | Playbook
)


@dataclass(frozen=True, slots=True)
class Module:
    """One source file, as a front end produced it: its items in source order.
    ``dialect`` is the front end's name (``stp``, ``tu``, ``cmd``, ``cmd02``) and
    takes no part in equality, so a legacy file and its native translation compare
    equal. ``path`` likewise."""

    items: tuple[Item, ...]
    dialect: str = field(default="stp", compare=False)
    path: str = field(default="", compare=False)

    def of_type(self, kind: type[_T]) -> tuple[_T, ...]:
        """The items that are instances of ``kind``, in order."""
        return tuple(i for i in self.items if isinstance(i, kind))
