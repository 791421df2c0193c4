"""Which shipped vocabulary defines a name, for the hint of an unknown name
(``E101``): "`Goalkeeper` is defined in the `msl` vocabulary: add `import "msl"`".

The shipped vocabularies (:data:`stp.lang.loader.PRELUDES`) are compiled once per
process, on the first unknown name only (the prelude cache makes this cheap).
"""

from __future__ import annotations

from stp.lang import ir

__all__ = ["KINDS", "defining_vocabularies", "import_hint"]

KINDS = ("name", "function", "skill", "tactic", "role type", "enum", "opponent-role function")
"""The kinds of unknown name (the ``what`` of ``E101``) a hint is looked up for."""

_INDEX: dict[str, dict[str, set[str]]] | None = None
_BUSY = False


def _names_of(prog: object) -> dict[str, set[str]]:
    from stp.lang.ir.program import Program

    assert isinstance(prog, Program)
    out: dict[str, set[str]] = {k: set() for k in KINDS}
    for name, decl in prog.vocabulary.items():
        if isinstance(decl, ir.SkillDecl):
            out["skill"].add(name)
        elif isinstance(decl, ir.DecisionDecl):
            out["function"].add(name)
            out["opponent-role function"].add(name)
        elif isinstance(decl, ir.PredicateDecl) and decl.params:
            out["function"].add(name)
        elif isinstance(decl, ir.EnumDecl):
            out["enum"].add(name)
        elif not isinstance(decl, ir.GameStatesDecl):
            out["name"].add(name)
    out["name"].update(prog.enum_members())
    out["tactic"].update(prog.tactics)
    out["role type"].update(prog.role_types)
    return out


def _index() -> dict[str, dict[str, set[str]]]:
    global _INDEX, _BUSY
    if _INDEX is None:
        from stp.lang.loader import PRELUDES, compile_text

        _BUSY = True
        try:
            index: dict[str, dict[str, set[str]]] = {}
            for vocab in PRELUDES:
                result = compile_text(f'import "{vocab}"\n', f"<{vocab}>", "stp")
                if result.ok:
                    index[vocab] = _names_of(result.program)
            _INDEX = index
        finally:
            _BUSY = False
    return _INDEX


def defining_vocabularies(what: str, name: str) -> list[str]:
    """The shipped vocabularies that define ``name`` as a ``what`` (one of
    :data:`KINDS`), in :data:`~stp.lang.loader.PRELUDES` order."""
    if what not in KINDS or _BUSY:
        return []
    return [v for v, kinds in _index().items() if name in kinds[what]]


def import_hint(what: str, name: str) -> str | None:
    """``help: `X` is defined in the `msl` vocabulary: add `import "msl"` `` (or ``None``)."""
    found = defining_vocabularies(what, name)
    if not found:
        return None
    also = f" (also in {', '.join(f'`{v}`' for v in found[1:])})" if len(found) > 1 else ""
    return (f"help: `{name}` is defined in the `{found[0]}` vocabulary: add "
            f"`import \"{found[0]}\"`{also}")
