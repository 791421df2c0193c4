"""Diagnostics point at the word they are about (legacy role types, NUMROBOTS,
playbook entries) and are worded naturally."""

from __future__ import annotations

from stp.lang.loader import compile_text


def _only(text: str, path: str, dialect: str = "auto") -> tuple[str, int, int, str, tuple[str, ...]]:
    result = compile_text(text, path, dialect, use_cache=False)
    [d] = result.diagnostics
    assert d.span is not None
    return d.code, d.span.line, d.span.column, d.message, d.notes


def test_unknown_tu_role_type_points_at_the_word() -> None:
    code, line, col, msg, notes = _only("P\nPRECOND ourBall\nrole[0]\n  Goalkeepr\n  GOAL\n", "p.tu")
    assert (code, line, col) == ("E101", 4, 3)
    assert notes == ("help: did you mean `Goalkeeper`?",)


def test_unknown_cmd_role_type_points_at_the_word() -> None:
    code, line, col, _, _ = _only("PRECOND offense\nROLE 0\n  Goalkeepr\n", "p.cmd")
    assert (code, line, col) == ("E101", 3, 3)


def test_cmd_robot_count_errors_point_at_numrobots() -> None:
    text = "# a comment\nPRECOND offense\nNUMROBOTS 1 3\nROLE 0\n  AttackerMain\nROLE 1\n  Defender\n"
    code, line, col, msg, _ = _only(text, "p.cmd")
    assert (code, line, col) == ("E110", 3, 1)
    assert "up to 3 robots but has only 2 roles" in msg


def test_unknown_plays_of_a_playbook_are_worded_naturally() -> None:
    base = "import \"msl\"\nplay Attack {\n  role 0 main: AttackerMain\n}\n"
    code, line, col, msg, notes = _only(base + "playbook B {\n  play PP\n}\n", "p.stp")
    assert (code, line, col) == ("E101", 6, 3)
    assert msg == "unknown play `PP` in playbook `B`"
    assert notes == ("help: the plays in scope are `MSLDefault`, `Attack`",)
    code, _, _, msg, notes = _only(base + "playbook B {\n  play Attack\n  default Atack\n}\n", "p.stp")
    assert msg == "unknown default play `Atack` of playbook `B`"
    assert notes == ("help: did you mean `Attack`?",)
