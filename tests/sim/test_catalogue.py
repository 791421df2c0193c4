"""The skills and decision functions the simulator implements are exactly the ones
the vocabulary declares (names, parameter names and kinds)."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.sim.robot_impl import catalogue

# The catalogue of /work/notes/skills.md (the contract between vocabulary and simulator).
EXPECTED = {
    "go_to_target": ("skill", (("target", "point"),)),
    "intercept_ball": ("skill", ()),
    "dribble_to": ("skill", (("target", "point"),)),
    "pass_to": ("skill", (("receiver", "role"),)),
    "pass_to_point": ("skill", (("target", "point"),)),
    "shoot_at_target": ("skill", (("target", "point"),)),
    "receive_pass": ("skill", ()),
    "block": ("skill", ()),
    "keep_goal": ("skill", ()),
    "mark": ("skill", (("opponent", "real"),)),
    "position_in_zone": ("skill", (("zone", "zone"), ("target", "point"))),
    "stop": ("skill", ()),
    "choose_pass_receiver": ("decision", ()),
    "find_optimal_position": ("decision", (("zone", "zone"),)),
}

# The cmd02 dialect's decisions (stp/lang/prelude/cmd02.stp): OROLE functions,
# coordinate functions and regions.
_P = (("p", "point"),)
_A = (("a", "real"),)
EXPECTED_CMD02 = {
    **{n: ("decision", ()) for n in ("best_shot", "most_downfield", "most_upfield",
                                     "closest_to_ball", "closest_to_shot", "best_pass",
                                     "goalie")},
    **{n: ("decision", _P) for n in ("side_ball", "side_strong", "side_ball_or_strong",
                                     "side_gui", "dynamic")},
    **{n: ("decision", _A) for n in ("side_ball_angle", "side_strong_angle",
                                     "side_ball_or_strong_angle", "side_gui_angle",
                                     "dynamic_angle")},
    "seg_region": ("decision", (("p1", "point"), ("p2", "point"), ("half_width", "real"))),
    "circle_region": ("decision", (("center", "point"), ("radius", "real"))),
}

MSL = Path(__file__).resolve().parents[2] / "stp" / "lang" / "prelude" / "msl.stp"


def test_registry_matches_the_catalogue() -> None:
    assert catalogue() == {**EXPECTED, **EXPECTED_CMD02}


def _kind(t: object) -> str:
    from stp.lang import ir

    if t is None:
        return "symbol"
    if isinstance(t, ir.PointType):
        return "point"
    if isinstance(t, ir.ZoneType):
        return "zone"
    if isinstance(t, (ir.RoleRefType, ir.RobotType)):
        return "role"
    if isinstance(t, (ir.RealType, ir.IntType)):
        return "real"
    return type(t).__name__


def test_registry_matches_the_vocabulary() -> None:
    if not MSL.exists():
        pytest.skip(f"{MSL} does not exist yet (written by the native-language helper)")
    try:
        from stp.lang import ir
        from stp.lang.frontends.native import parse
    except ImportError as e:  # pragma: no cover - depends on another helper's progress
        pytest.skip(f"native front end not importable: {e}")
    declared: dict[str, tuple[str, tuple[tuple[str, str], ...]]] = {}
    # msl.stp and the prelude files it imports (msl_base, msl_tactics, ...).
    todo, seen = [MSL], set()
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        module, diags = parse(path.read_text(encoding="utf-8"), str(path))
        assert not diags, [d.message for d in diags]
        for item in module.items:
            if isinstance(item, ir.Import):
                nxt = MSL.parent / f"{item.path}.stp"
                if nxt.exists():
                    todo.append(nxt)
            elif isinstance(item, ir.SkillDecl):
                declared[item.name] = ("skill", tuple((p.name, _kind(p.type)) for p in item.params))
            elif isinstance(item, ir.DecisionDecl):
                declared[item.name] = ("decision",
                                       tuple((p.name, _kind(p.type)) for p in item.params))
    msl_part = {k: v for k, v in catalogue().items() if k not in EXPECTED_CMD02}
    assert declared == msl_part


def test_registry_implements_the_cmd02_vocabulary() -> None:
    """Every decision cmd02.stp declares (its own and msl's, through the import) is
    implemented with the same parameter names and kinds, and the result kinds agree."""
    from stp.lang import ir
    from stp.lang.loader import compile_file, prelude_path
    from stp.sim.skills import DECISIONS

    result = compile_file(prelude_path("cmd02"), use_cache=False)
    assert result.ok, [d.message for d in result.diagnostics]
    decls = {k: v for k, v in result.vocabulary.items() if isinstance(v, ir.DecisionDecl)}
    assert set(EXPECTED_CMD02) <= set(decls)
    have = catalogue()
    for name, decl in decls.items():
        assert name in have, f"cmd02 decision `{name}` is not implemented"
        assert have[name] == ("decision", tuple((p.name, _kind(p.type)) for p in decl.params))
        assert DECISIONS[name].result == _kind(decl.returns), name
    implemented = {k for k, v in have.items() if v[0] == "decision"}
    assert implemented == set(decls)
