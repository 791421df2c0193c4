"""The linked program: every declaration of a compilation, by namespace and name.

Linking is pure: :func:`link` takes modules in dependency order (imports before
importers) and returns a :class:`Program` plus diagnostics for duplicate
declarations (``E106``). Namespaces:

- *vocabulary*: constants, enums, state variables, points, zones, predicates,
  skills and decision functions (they share one namespace because expressions
  refer to them by bare name), plus the implicit ``GameState`` enum and ``game``
  state variable of a ``gamestates`` declaration;
- role types, tactics, plays, playbooks, constraints and settings, each on its own
  (a role type is usually named like its tactic).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang import ir

__all__ = ["Program", "VocabDecl", "link", "GAME_STATE_ENUM", "GAME_STATE_VAR", "DEFAULT_TEAM"]

GAME_STATE_ENUM = "GameState"
"""The enum a ``gamestates { ... }`` declaration defines."""
GAME_STATE_VAR = "game"
"""The state variable a ``gamestates { ... }`` declaration defines."""

DEFAULT_TEAM = ir.TeamDecl(5, 5)
"""The team of a vocabulary that declares none: 5 a side, the Middle Size League's
number of robots per team on the field (MSL rules, "Number of robots")."""

VocabDecl = (
    ir.ConstDecl | ir.EnumDecl | ir.StateVarDecl | ir.PointDecl | ir.ZoneDecl
    | ir.PredicateDecl | ir.SkillDecl | ir.DecisionDecl | ir.GameStatesDecl
)


@dataclass(slots=True)
class Program:
    """All declarations of one compilation, each dict in declaration order.

    ``game_states`` is the merged ``gamestates`` declaration (``None`` if there is
    none); its enum is :data:`GAME_STATE_ENUM` and its variable :data:`GAME_STATE_VAR`.
    ``team`` is the vocabulary's ``team`` declaration (``None``: the default of
    :data:`DEFAULT_TEAM`, see ``docs/semantics.md``).
    """

    vocabulary: dict[str, VocabDecl] = field(default_factory=dict)
    role_types: dict[str, ir.RoleTypeDecl] = field(default_factory=dict)
    tactics: dict[str, ir.Tactic] = field(default_factory=dict)
    plays: dict[str, ir.Play] = field(default_factory=dict)
    playbooks: dict[str, ir.Playbook] = field(default_factory=dict)
    constraints: dict[str, ir.ConstraintDecl] = field(default_factory=dict)
    settings: dict[str, ir.SettingDecl] = field(default_factory=dict)
    imports: tuple[ir.Import, ...] = ()
    game_states: ir.GameStatesDecl | None = None
    team: ir.TeamDecl | None = None

    def team_decl(self) -> ir.TeamDecl:
        """The declared team, or :data:`DEFAULT_TEAM`."""
        return self.team if self.team is not None else DEFAULT_TEAM

    def tactics_of(self, role: ir.Role) -> tuple[ir.TacticCall, ...]:
        """The tactic sequence a role runs: its own, else its role type's."""
        if role.tactics:
            return role.tactics
        rt = self.role_types.get(role.role_type or "")
        return rt.tactics if rt is not None else ()

    def target_of(self, role: ir.Role) -> ir.Expr | None:
        """The role's target for assignment cost: its own, else its role type's default."""
        if role.target is not None:
            return role.target
        rt = self.role_types.get(role.role_type or "")
        return rt.default_target if rt is not None else None

    def zone_of(self, role: ir.Role) -> ir.Expr | None:
        """The zone bounding the role's positioning: its own, else its role type's default."""
        if role.zone is not None:
            return role.zone
        rt = self.role_types.get(role.role_type or "")
        return rt.default_zone if rt is not None else None

    def plays_of(self, playbook: ir.Playbook) -> list[tuple[ir.Play, Fraction]]:
        """The playbook's plays in order, each with its effective weight (the
        playbook's override, else the play's own); unknown names are skipped."""
        out = []
        for ref in playbook.plays:
            play = self.plays.get(ref.play)
            if play is not None:
                out.append((play, ref.weight if ref.weight is not None else play.weight))
        return out

    def enum_members(self) -> dict[str, list[str]]:
        """Member name -> the enums that have it (``GameState`` included)."""
        out: dict[str, list[str]] = {}
        for decl in self.vocabulary.values():
            if isinstance(decl, ir.EnumDecl):
                for m in decl.members:
                    out.setdefault(m, []).append(decl.name)
        if self.game_states is not None:
            for m in self.game_states.members:
                out.setdefault(m, []).append(GAME_STATE_ENUM)
        return out

    def enum(self, name: str) -> tuple[str, ...] | None:
        """The members of enum ``name``, or ``None`` if there is no such enum."""
        if name == GAME_STATE_ENUM and self.game_states is not None:
            return self.game_states.members
        decl = self.vocabulary.get(name)
        return decl.members if isinstance(decl, ir.EnumDecl) else None


def _dup(kind: str, name: str, span: Span | None, first: Span | None) -> Diagnostic:
    return Diagnostic(
        "E106",
        Severity.ERROR,
        span,
        f"{kind} `{name}` is declared twice",
        check="resolve",
        notes=("help: rename one of them, or remove the second declaration",),
        related=(Related(first, "first declared here"),),
    )


def _kind(item: ir.Item) -> str:
    return {
        ir.ConstDecl: "constant", ir.EnumDecl: "enum", ir.StateVarDecl: "state variable",
        ir.PointDecl: "point", ir.ZoneDecl: "zone", ir.PredicateDecl: "predicate",
        ir.SkillDecl: "skill", ir.DecisionDecl: "decision function",
    }.get(type(item), "name")


def link(modules: Iterable[ir.Module]) -> tuple[Program, list[Diagnostic]]:
    """Collect the declarations of ``modules`` (dependency order) into a :class:`Program`."""
    prog = Program()
    diags: list[Diagnostic] = []
    imports: list[ir.Import] = []

    def put(table: dict[str, Any], kind: str, name: str, item: object, span: Span | None) -> None:
        if name in table:
            diags.append(_dup(kind, name, span, getattr(table[name], "span", None)))
        else:
            table[name] = item

    for module in modules:
        for item in module.items:
            if isinstance(item, ir.Import):
                imports.append(item)
            elif isinstance(item, ir.GameStatesDecl):
                if prog.game_states is None:
                    prog.game_states = item
                    put(prog.vocabulary, "enum", GAME_STATE_ENUM, item, item.span)
                else:
                    diags.append(_dup("gamestates", "gamestates", item.span, prog.game_states.span))
            elif isinstance(item, ir.TeamDecl):
                if prog.team is None:
                    prog.team = item
                else:
                    diags.append(_dup("team", "team", item.span, prog.team.span))
            elif isinstance(item, ir.RoleTypeDecl):
                put(prog.role_types, "role type", item.name, item, item.span)
            elif isinstance(item, ir.Tactic):
                put(prog.tactics, "tactic", item.name, item, item.span)
            elif isinstance(item, ir.Play):
                put(prog.plays, "play", item.name, item, item.span)
            elif isinstance(item, ir.Playbook):
                put(prog.playbooks, "playbook", item.name, item, item.span)
            elif isinstance(item, ir.ConstraintDecl):
                put(prog.constraints, "constraint", item.name, item, item.span)
            elif isinstance(item, ir.SettingDecl):
                put(prog.settings, "setting", item.name, item, item.span)
            else:
                put(prog.vocabulary, _kind(item), item.name, item, item.span)
    prog.imports = tuple(imports)
    return prog, diags
