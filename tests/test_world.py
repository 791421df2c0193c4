"""The world-state contract agrees with the MSL vocabulary."""

from stp.lang import ir
from stp.lang.loader import compile_file, prelude_path
from stp.world import BallState, GameState, Possession, RobotState, WorldState


def test_game_states_match_the_vocabulary() -> None:
    result = compile_file(prelude_path("msl"))
    assert result.ok, result.render_diagnostics()
    decl = result.program.game_states
    assert isinstance(decl, ir.GameStatesDecl)
    assert [g.value for g in GameState] == list(decl.members)


def test_possession_values_match_the_vocabulary() -> None:
    result = compile_file(prelude_path("msl"))
    enum = result.program.vocabulary["Possession"]
    assert isinstance(enum, ir.EnumDecl)
    assert sorted(p.value for p in Possession) == sorted(enum.members)


def test_world_state_counts_active_robots() -> None:
    own = (RobotState(1, (0.0, -10.0), 0.0), RobotState(2, (1.0, 0.0), 0.0, active=False))
    w = WorldState(0.0, BallState((0.0, 0.0)), own, ())
    assert w.n_own_active == 1
    assert w.robot(2) is own[1]
    assert w.robot(9) is None
