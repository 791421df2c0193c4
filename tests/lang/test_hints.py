"""Unknown names: suggestions of the right kind for their place, and the
shipped vocabulary that defines a name when its import is missing (issue 11, point 5)."""

from __future__ import annotations

from stp.lang.loader import compile_text


def _notes(text: str) -> list[tuple[str, tuple[str, ...]]]:
    r = compile_text(text, "h.stp")
    return [(d.message, d.notes) for d in r.diagnostics if d.code == "E101"]


def test_missing_import_is_named() -> None:
    ((msg, notes),) = _notes("play P { role 0 a: Goalkeeper }\n")
    assert msg == "unknown role type `Goalkeeper`"
    assert notes[0].startswith('help: `Goalkeeper` is defined in the `msl` vocabulary: '
                               'add `import "msl"`')


def test_missing_import_for_names_and_skills() -> None:
    found = dict(_notes("tactic T { state s { do go_to_target(BALL_POS) } }\n"))
    assert any('add `import "msl"`' in n for notes in found.values() for n in notes), found


def test_vocabulary_specific_names_name_their_vocabulary() -> None:
    ((_, notes),) = _notes('import "msl"\nplay P { pre ourBall; role 0 a: Goalkeeper }\n')
    assert notes and "the `tu` vocabulary" in notes[0], notes


def test_a_condition_is_not_offered_an_enum_member() -> None:
    ((msg, notes),) = _notes('import "msl"\nplay P { pre ourbal; role 0 a: Goalkeeper }\n')
    assert msg == "unknown name `ourbal`" and not any("`ours`" in n for n in notes), notes


def test_an_enum_place_is_offered_its_members() -> None:
    ((_, notes),) = _notes('import "msl"\nplay P { pre possession == our; role 0 a: Goalkeeper }\n')
    assert notes == ("help: did you mean `ours`?",)
