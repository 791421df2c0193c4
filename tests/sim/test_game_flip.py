"""The opponents see our restarts as theirs and the other way round."""

from stp.sim.opponents import _FLIP_GAME
from stp.world import GameState


def test_every_ours_state_flips_to_theirs_and_back() -> None:
    for g in GameState:
        flipped = _FLIP_GAME[g]
        assert _FLIP_GAME[flipped] is g
        if g.value.endswith("_ours"):
            assert flipped.value == g.value[:-5] + "_theirs"
        elif not g.value.endswith("_theirs"):
            assert flipped is g
