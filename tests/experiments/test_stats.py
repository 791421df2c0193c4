"""The experiment's statistics against published or hand-computed values."""

from __future__ import annotations

import math

import pytest
from scipy import stats as sps

from stp.experiments import stats as st


def test_wilson_matches_newcombe_1998_example() -> None:
    # Newcombe (1998), Stat. Med. 17:857, Table I: 81/263 -> 0.2553 to 0.3662
    lo, hi = st.wilson(81, 263)
    assert lo == pytest.approx(0.2553, abs=5e-5)
    assert hi == pytest.approx(0.3662, abs=5e-5)
    # 0/10 -> 0 to 0.2775 (same table)
    lo, hi = st.wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=5e-5)


def test_exact_mcnemar_bentur_example() -> None:
    # Fagerland, Lydersen, Laake (2013), BMC Med Res Methodol 13:91: b = 1, c = 7
    # gives the exact McNemar p = 0.070 (= 2 * (1 + 8) / 2^8 by hand)
    r = st.mcnemar_exact(1, 7)
    assert r.p == pytest.approx(2 * 9 / 256)
    assert r.p == pytest.approx(0.0703, abs=1e-4)
    assert st.mcnemar_exact(0, 0).p == 1.0
    assert st.mcnemar_exact(5, 5).p == 1.0


def test_fisher_tea_tasting() -> None:
    # Fisher's lady tasting tea: [[3, 1], [1, 3]] -> two-sided p = 0.4857 (34/70)
    r = st.fisher_2x2(3, 4, 1, 4)
    assert r.p == pytest.approx(34 / 70)


def test_stuart_maxwell_on_stuarts_eye_data() -> None:
    # Stuart (1955), unaided distance vision of 7477 women: chi2 = 11.96 on 3 df
    t = [[1520, 266, 124, 66], [234, 1512, 432, 78], [117, 362, 1772, 205], [36, 82, 179, 492]]
    r = st.stuart_maxwell(t)
    assert r.statistic == pytest.approx(11.957, abs=2e-3)
    assert r.extra["df"] == 3
    assert r.p == pytest.approx(sps.chi2.sf(11.957, 3), rel=1e-3)


def test_stuart_maxwell_homogeneous_table_is_zero() -> None:
    r = st.stuart_maxwell([[5, 2, 0], [2, 7, 1], [0, 1, 3]])
    assert r.statistic == pytest.approx(0.0) and r.p == pytest.approx(1.0)


def test_holm_by_hand() -> None:
    assert st.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert st.holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])
    assert st.holm([]) == []


def test_tost_by_hand() -> None:
    # b = c = 5 of 60: difference 0, se = sqrt(10) / 60, z = 0.15 / se
    r = st.tost_paired(5, 5, 60, 0.15)
    z = 0.15 / (math.sqrt(10) / 60)
    assert r.statistic == pytest.approx(z)
    assert r.p == pytest.approx(sps.norm.sf(z))
    assert r.p < 0.05
    # a large difference is not equivalent
    assert st.tost_paired(20, 2, 60, 0.15).p > 0.5


def test_paired_difference_interval() -> None:
    d, lo, hi = st.paired_difference(10, 15, 5, 30)
    assert d == pytest.approx(10 / 60)
    assert lo < d < hi and lo >= -1 and hi <= 1
    # no discordant pairs: difference 0, interval around it
    d, lo, hi = st.paired_difference(10, 0, 0, 50)
    assert d == 0 and lo < 0 < hi
    # wider than nothing, narrower than the unpaired Newcombe when positively correlated
    d2, lo2, hi2 = st.paired_difference(20, 5, 0, 35)
    assert lo2 > 0  # 5 of 5 discordant pairs favour the first arm


def test_permutation_table_is_seeded_and_sane() -> None:
    x = [0] * 20 + [1] * 20 + [2] * 20
    y = [1] * 20 + [1] * 20 + [2] * 20
    a = st.permutation_table(x, y, 4, 999, seed=7)
    b = st.permutation_table(x, y, 4, 999, seed=7)
    assert a == b and a.p < 0.01 and a.resamples == 999 and a.seed == 7
    same = st.permutation_table(x, x, 4, 999, seed=7)
    assert same.p == 1.0


def test_detectable_difference_is_about_25_points_at_60() -> None:
    assert st.detectable_difference(60) == pytest.approx(0.246, abs=0.01)
    assert st.detectable_difference(1000) < 0.07
