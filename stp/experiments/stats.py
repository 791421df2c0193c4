"""The statistics of the attack experiment, fixed before any run (``docs/experiments.md``,
"Statistics"). Every test is a pure function of counts; the one resampling test
takes its random stream from a seed.

- :func:`wilson` — Wilson score interval of a share.
- :func:`mcnemar_exact` — exact McNemar test: a two-sided binomial test of the
  discordant pairs (``scipy.stats.binomtest``).
- :func:`paired_difference` — the paired difference of two shares with Newcombe's
  hybrid score interval (Newcombe 1998, Stat. Med. 17:2635, method 10).
- :func:`fisher_2x2` — Fisher's exact test of two independent samples.
- :func:`tost_paired` — equivalence of two paired shares within +-margin: two
  one-sided z-tests on the paired difference with its Wald standard error.
- :func:`stuart_maxwell` — marginal homogeneity of a k x k paired table.
- :func:`permutation_table` — within-pair permutation test of the same hypothesis
  (the arms swapped in each pair with probability 1/2), with the Stuart-Maxwell
  statistic, seeded.
- :func:`holm` — Holm's step-down adjustment.
- :func:`detectable_difference` — the difference 80 % power detects at a sample size.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import stats

__all__ = ["TestResult", "wilson", "mcnemar_exact", "paired_difference", "fisher_2x2",
           "tost_paired", "stuart_maxwell", "permutation_table", "holm",
           "detectable_difference", "discordant"]


@dataclass(frozen=True, slots=True)
class TestResult:
    """One test: its name, statistic, raw and adjusted p, and for resampling tests
    the number of resamples and the seed."""

    name: str
    statistic: float
    p: float
    p_adjusted: float | None = None
    resamples: int | None = None
    seed: int | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def with_adjusted(self, p_adj: float) -> TestResult:
        """A copy with the adjusted p."""
        return TestResult(self.name, self.statistic, self.p, p_adj, self.resamples, self.seed,
                          dict(self.extra))

    def to_json(self) -> dict[str, Any]:
        """JSON-ready, floats rounded to 12 significant digits."""
        return {"name": self.name, "statistic": _r(self.statistic), "p": _r(self.p),
                "p_adjusted": None if self.p_adjusted is None else _r(self.p_adjusted),
                "resamples": self.resamples, "seed": self.seed,
                **{k: _r(v) if isinstance(v, float) else v for k, v in self.extra.items()}}


def _r(x: float) -> float:
    return float(f"{x:.12g}")


def wilson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of ``k`` successes in ``n`` (``(0, 1)`` when n = 0)."""
    if n == 0:
        return 0.0, 1.0
    z = float(stats.norm.ppf(0.5 + level / 2))
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def discordant(x: Sequence[bool], y: Sequence[bool]) -> tuple[int, int, int, int]:
    """``(a, b, c, d)`` of paired booleans: both, x only, y only, neither."""
    if len(x) != len(y):
        raise ValueError("paired samples of different lengths")
    a = sum(1 for u, v in zip(x, y, strict=True) if u and v)
    b = sum(1 for u, v in zip(x, y, strict=True) if u and not v)
    c = sum(1 for u, v in zip(x, y, strict=True) if v and not u)
    return a, b, c, len(x) - a - b - c


def mcnemar_exact(b: int, c: int) -> TestResult:
    """Exact McNemar: two-sided binomial test of ``b`` against ``b + c`` at 1/2
    (p = 1 with no discordant pairs). The statistic is ``b``."""
    if b + c == 0:
        return TestResult("exact McNemar", float(b), 1.0, extra={"b": b, "c": c})
    p = float(stats.binomtest(b, b + c, 0.5, alternative="two-sided").pvalue)
    return TestResult("exact McNemar", float(b), min(1.0, p), extra={"b": b, "c": c})


def paired_difference(a: int, b: int, c: int, d: int, level: float = 0.95
                      ) -> tuple[float, float, float]:
    """``(difference, low, high)`` of the paired shares ``(a+b)/n - (a+c)/n``, with
    Newcombe's hybrid score interval (method 10)."""
    n = a + b + c + d
    if n == 0:
        return 0.0, -1.0, 1.0
    p1, p2 = (a + b) / n, (a + c) / n
    l1, u1 = wilson(a + b, n, level)
    l2, u2 = wilson(a + c, n, level)
    den = (a + b) * (c + d) * (a + c) * (b + d)
    phi = (a * d - b * c) / math.sqrt(den) if den > 0 else 0.0
    diff = p1 - p2
    dl = math.sqrt(max(0.0, (p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) ** 2))
    du = math.sqrt(max(0.0, (u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) ** 2))
    return diff, max(-1.0, diff - dl), min(1.0, diff + du)


def fisher_2x2(k1: int, n1: int, k2: int, n2: int) -> TestResult:
    """Fisher's exact test (two-sided) of ``k1/n1`` against ``k2/n2``; the statistic
    is the sample odds ratio."""
    res = stats.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]], alternative="two-sided")
    odds = float(res.statistic)
    return TestResult("Fisher exact (unpaired)", odds if math.isfinite(odds) else 1e300,
                      float(res.pvalue))


def tost_paired(b: int, c: int, n: int, margin: float) -> TestResult:
    """Two one-sided tests that the paired difference ``(b - c)/n`` lies within
    ``+-margin``: z = (margin -+ difference) / se with the Wald standard error
    ``sqrt(b + c - (b - c)^2 / n) / n``; p is the larger one-sided p. With no
    discordant pairs the difference is exactly 0 and p = 0."""
    if n == 0:
        return TestResult("TOST (paired, Wald)", 0.0, 1.0, extra={"margin": margin})
    diff = (b - c) / n
    var = b + c - (b - c) ** 2 / n
    if var <= 0:
        p = 0.0 if abs(diff) < margin else 1.0
        return TestResult("TOST (paired, Wald)", math.inf if p == 0 else 0.0, p,
                          extra={"margin": margin, "difference": diff})
    se = math.sqrt(var) / n
    z_lo = (diff + margin) / se
    z_hi = (margin - diff) / se
    z = min(z_lo, z_hi)
    p = float(stats.norm.sf(z))
    return TestResult("TOST (paired, Wald)", z, p, extra={"margin": margin, "difference": diff})


def _sm_parts(table: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rows, cols = table.sum(axis=1), table.sum(axis=0)
    d = (rows - cols).astype(float)
    s = -(table + table.T).astype(float)
    np.fill_diagonal(s, rows + cols - 2 * np.diag(table))
    return d, s


def _quad(d: np.ndarray, s_pinv: np.ndarray) -> np.ndarray:
    return np.einsum("...i,ij,...j->...", d, s_pinv, d)


def stuart_maxwell(table: Sequence[Sequence[int]]) -> TestResult:
    """Stuart-Maxwell test of marginal homogeneity of a square paired table (rows:
    the first arm's outcome, columns: the second's). Categories that never occur are
    dropped; the statistic uses the pseudo-inverse, df its rank."""
    t = np.asarray(table, dtype=np.int64)
    keep = (t.sum(axis=0) + t.sum(axis=1)) > 0
    t = t[np.ix_(keep, keep)]
    if t.shape[0] < 2:
        return TestResult("Stuart-Maxwell", 0.0, 1.0, extra={"df": 0})
    d, s = _sm_parts(t)
    d, s = d[:-1], s[:-1, :-1]
    rank = int(np.linalg.matrix_rank(s))
    if rank == 0:
        return TestResult("Stuart-Maxwell", 0.0, 1.0, extra={"df": 0})
    chi2 = float(_quad(d, np.linalg.pinv(s)))
    return TestResult("Stuart-Maxwell", chi2, float(stats.chi2.sf(chi2, rank)),
                      extra={"df": rank})


def permutation_table(x: Sequence[int], y: Sequence[int], k: int, resamples: int,
                      seed: int) -> TestResult:
    """Within-pair permutation test of marginal homogeneity for paired categories
    ``x[i]``, ``y[i]`` in ``range(k)``: in each resample every pair's arms are swapped
    with probability 1/2 (``numpy.random.default_rng(seed)``); the statistic is the
    Stuart-Maxwell quadratic form (its matrix does not change under swaps); p =
    (1 + resamples at least as large) / (1 + resamples)."""
    xs, ys = np.asarray(x, dtype=np.int64), np.asarray(y, dtype=np.int64)
    n = len(xs)
    if n == 0:
        return TestResult("within-pair permutation", 0.0, 1.0, resamples=resamples, seed=seed)
    diff = np.eye(k)[xs] - np.eye(k)[ys]  # (n, k)
    table = np.zeros((k, k), dtype=np.int64)
    np.add.at(table, (xs, ys), 1)
    _, s = _sm_parts(table)
    pinv = np.linalg.pinv(s[:-1, :-1])
    obs = float(_quad(diff.sum(axis=0)[:-1], pinv))
    rng = np.random.default_rng(seed)
    count = 0
    done = 0
    while done < resamples:
        m = min(4096, resamples - done)
        signs = rng.integers(0, 2, size=(m, n)) * 2 - 1
        ds = signs @ diff  # (m, k)
        st = _quad(ds[:, :-1], pinv)
        count += int(np.sum(st >= obs - 1e-9))
        done += m
    return TestResult("within-pair permutation", obs, (1 + count) / (1 + resamples),
                      resamples=resamples, seed=seed)


def holm(ps: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p values, in the input's order."""
    m = len(ps)
    order = sorted(range(m), key=lambda i: ps[i])
    out = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * ps[i]))
        out[i] = running
    return out


def detectable_difference(n: int, alpha: float = 0.05, power: float = 0.8,
                          base: float = 0.5) -> float:
    """The difference of two shares around ``base`` that a two-sided test at ``alpha``
    detects with ``power`` with ``n`` per arm (normal approximation on the arcsine
    scale, Cohen's h = (z_{1-alpha/2} + z_power) sqrt(2 / n)). With paired runs the
    exact McNemar test's power also depends on how many pairs are discordant; this
    is the unpaired design's figure, the paper's."""
    if n <= 0:
        return 1.0
    h = (float(stats.norm.ppf(1 - alpha / 2)) + float(stats.norm.ppf(power))) * math.sqrt(2 / n)
    phi = 2 * math.asin(math.sqrt(base)) + h
    return min(1.0, math.sin(min(phi, math.pi) / 2) ** 2) - base
