"""Field geometry: presets, derived areas, construction from vocabulary constants."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from stp.errors import ConfigError
from stp.sim.field import CONSTANT_NAMES, FieldGeometry, MSL_18x12, MSL_22x14

# The cited values, written out from the sources (not from the presets or the
# vocabulary): the Falcons' config/cEnvironment14x22.yaml and cEnvironment12x18.yaml
# (Falcons-Robocup/code, commit 073b99f5), which quote the MSL rulebook's field
# letters, and the 2016 "Requirements for RoboCup MSL" tutorial for the run-off.
_FALCONS_14X22 = {"length": 22.0, "width": 14.0, "goalAreaOffset": 0.75, "penaltyAreaOffset": 2.25,
                  "penaltySpotOffset": 3.0, "centerCircleRadius": 2.0,
                  "safetyBoundaryOffset": 1.50, "goalDepth": 0.6, "goalPostOffset": 1.2,
                  "goalPostWidth": 0.125}
_FALCONS_12X18 = dict(_FALCONS_14X22, length=18.0, width=12.0, goalPostOffset=1.0)


@pytest.mark.parametrize("preset, cited", [(MSL_22x14, _FALCONS_14X22), (MSL_18x12, _FALCONS_12X18)])
def test_presets_match_the_cited_values(preset: FieldGeometry, cited: dict[str, float]) -> None:
    g, c = preset, cited
    assert (g.length_m, g.width_m) == (c["length"], c["width"])
    assert g.goal_width_m == pytest.approx(2 * c["goalPostOffset"])
    assert g.penalty_area_width_m == pytest.approx(2 * (c["goalPostOffset"] + c["penaltyAreaOffset"]))
    assert g.goal_area_width_m == pytest.approx(2 * (c["goalPostOffset"] + c["goalAreaOffset"]))
    assert g.penalty_area_depth_m == c["penaltyAreaOffset"]
    assert g.goal_area_depth_m == c["goalAreaOffset"]
    assert g.penalty_mark_distance_m == c["penaltySpotOffset"]
    assert g.centre_circle_radius_m == c["centerCircleRadius"]
    assert g.goal_depth_m == c["goalDepth"]
    assert g.post_radius_m == pytest.approx(c["goalPostWidth"] / 2)
    assert g.runoff_m == c["safetyBoundaryOffset"]
    assert g.line_width_m == 0.125  # 12.5 cm, the 2016 MSL requirements tutorial


def test_msl_22x14_preset() -> None:
    g = MSL_22x14
    assert (g.length_m, g.width_m) == (22.0, 14.0)
    assert g.goal_centre(1) == (0.0, 11.0) and g.goal_centre(-1) == (0.0, -11.0)
    assert g.goal_width_m == 2.4 and g.centre_circle_radius_m == 2.0
    assert g.centre_circle().contains((1.9, 0.5)) and not g.centre_circle().contains((2.1, 0.0))
    pa = g.penalty_area(-1)
    assert pa.contains((3.4, -8.8)) and not pa.contains((3.5, -10.0)) and not pa.contains((0, -8.7))
    ga = g.goal_area(1)
    assert ga.contains((1.9, 10.3)) and not ga.contains((0.0, 10.2)) and not ga.contains((2.0, 10.5))
    assert g.goal_box(1).contains((0.0, 11.5)) and not g.goal_box(1).contains((0.0, 10.9))
    assert g.in_field((7.0, 11.0)) and not g.in_field((7.1, 0.0))
    assert g.wall_half_extents == (8.5, 12.5)
    left, right = g.post_centres(1)
    assert left[0] < -1.2 < 1.2 < right[0] and left[1] == 11.0
    assert g.half(-1).contains((0.0, -5.0)) and not g.half(-1).contains((0.0, 5.0))
    assert g.penalty_mark(1) == (0.0, 8.0)


def test_msl_18x12_variant() -> None:
    g = MSL_18x12
    assert (g.length_m, g.width_m) == (18.0, 12.0)
    assert g.goal_width_m == 2.0
    assert g.penalty_area(1) .contains((0.0, 7.0))
    assert g != MSL_22x14


def test_bad_geometry_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="length_m"):
        FieldGeometry(length_m=-1.0)
    with pytest.raises(ConfigError, match="narrower"):
        FieldGeometry(width_m=1.5)


def test_from_constants() -> None:
    g = FieldGeometry.from_constants({"FIELD_LENGTH": 18, "FIELD_WIDTH": 12, "GOAL_WIDTH": 2.4,
                                      "CIRCLERADIUS": Fraction(2), "OTHER": 5})
    assert (g.length_m, g.width_m, g.centre_circle_radius_m) == (18.0, 12.0, 2.0)
    assert FieldGeometry.from_constants({"FIELD_LENGTH": 22, "FIELD_WIDTH": 14}) == MSL_22x14
    with pytest.raises(ConfigError, match="FIELD_WIDTH"):
        FieldGeometry.from_constants({"FIELD_LENGTH": 22})
    with pytest.raises(ConfigError, match="number"):
        FieldGeometry.from_constants({"FIELD_LENGTH": "x", "FIELD_WIDTH": 14})
    with pytest.raises(ConfigError, match="contradicts"):
        FieldGeometry.from_constants({"FIELD_LENGTH": 22, "FIELD_WIDTH": 14,
                                      "CIRCLERADIUS": 2, "CENTER_CIRCLE_RADIUS": 3})


def test_to_dict_has_the_recording_keys() -> None:
    d = MSL_22x14.to_dict()
    for k in ("length_m", "width_m", "penalty_area_width_m", "penalty_area_depth_m",
              "goal_area_width_m", "goal_area_depth_m", "centre_circle_radius_m",
              "goal_width_m", "goal_depth_m", "runoff_m"):
        assert isinstance(d[k], float)


@pytest.mark.parametrize("prelude, preset", [("msl", MSL_22x14), ("msl18", MSL_18x12)])
def test_presets_equal_the_vocabulary(prelude: str, preset: FieldGeometry) -> None:
    """The simulator's field equals the numbers the MSL vocabulary states."""
    loader = pytest.importorskip("stp.lang.loader", reason="the language loader is not there yet")
    path = Path(loader.prelude_path(prelude))
    if not path.exists():
        pytest.skip(f"{path.name} is not written yet")
    consts = FieldGeometry.vocabulary_constants(path)
    got = FieldGeometry.from_constants(consts, base=preset)
    assert got == preset, {k: (v, preset.to_dict()[k]) for k, v in got.to_dict().items()
                           if v != preset.to_dict()[k]}
    covered = {CONSTANT_NAMES[k] for k in consts if k in CONSTANT_NAMES}
    assert covered >= {"length_m", "width_m", "penalty_area_width_m", "penalty_area_depth_m",
                       "goal_area_width_m", "goal_area_depth_m", "goal_width_m", "goal_depth_m",
                       "centre_circle_radius_m", "runoff_m"}, "the vocabulary states the field"
