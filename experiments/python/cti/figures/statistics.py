"""What a figure's points and bars are: a group's centre and its 95 % confidence interval
(Student t, Student t on log values, or a seeded percentile bootstrap), or its smallest and
largest value where the group is too small for an interval to mean anything."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np
from scipy import stats as _scipy_stats

CONFIDENCE = 0.95
# Groups of fewer values get no confidence interval: with 2 to 4 values a t-interval's factor is
# 12.7 to 3.2 standard errors (on log values, decades wide), which says nothing. Their bars are
# the smallest and the largest value instead, and the figure's note says so.
MIN_INTERVAL_N = 5
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 20020901  # fixed: the same results give the same figures


@dataclass(frozen=True)
class Interval:
    """A point estimate with a confidence interval (lo, hi); NaN bounds when n < 2."""

    centre: float
    lo: float
    hi: float
    n: int


def t_interval(values: Iterable[float], confidence: float = CONFIDENCE) -> Interval:
    """Mean and two-sided Student-t interval: mean ± t_{(1+c)/2, n-1} · s / √n (s: sample sd)."""
    x = _finite(values)
    n = len(x)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    mean = float(np.mean(x))
    if n == 1:
        return Interval(mean, math.nan, math.nan, 1)
    half = float(_scipy_stats.t.ppf(0.5 + confidence / 2.0, n - 1)) * float(np.std(x, ddof=1)) / math.sqrt(n)
    return Interval(mean, mean - half, mean + half, n)


def log_t_interval(values: Iterable[float], confidence: float = CONFIDENCE) -> Interval:
    """Geometric mean and the t-interval of the mean of log(x), transformed back (x > 0 only)."""
    x = _finite(values)
    x = x[x > 0]
    if len(x) == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    t = t_interval(np.log(x), confidence)
    return Interval(math.exp(t.centre), math.exp(t.lo), math.exp(t.hi), t.n)


def bootstrap_interval(
    values: Iterable[float],
    statistic: Callable[[np.ndarray], float] | None = None,
    confidence: float = CONFIDENCE,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> Interval:
    """A statistic (default: the median) and its percentile-bootstrap interval, seeded."""
    stat = statistic or np.median
    x = _finite(values)
    n = len(x)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    centre = float(stat(x))
    if n == 1:
        return Interval(centre, math.nan, math.nan, 1)
    rng = np.random.default_rng(seed)
    samples = x[rng.integers(0, n, size=(resamples, n))]
    boot = np.apply_along_axis(stat, 1, samples) if stat is not np.median else np.median(samples, axis=1)
    lo, hi = np.quantile(boot, [0.5 - confidence / 2.0, 0.5 + confidence / 2.0])
    return Interval(centre, float(lo), float(hi), n)


def min_max_interval(values: Iterable[float], centre: float) -> Interval:
    """The given centre with the smallest and largest finite value as bounds."""
    x = _finite(values)
    if len(x) == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    return Interval(centre, float(np.min(x)), float(np.max(x)), len(x))


def _finite(values: Iterable[float]) -> np.ndarray:
    x = np.asarray([v for v in values if v is not None], dtype=float)
    return x[np.isfinite(x)]


@dataclass(frozen=True)
class Estimator:
    """How a figure summarises a group: the interval function and the words for its note."""

    name: str
    compute: Callable[[Iterable[float]], Interval]
    centre_words: str
    interval_words: str


def estimator_for(statistic: str, log_axis: bool) -> Estimator:
    pct = f"{CONFIDENCE * 100:g} %"
    if statistic == "median_iqr":
        return Estimator("bootstrap", bootstrap_interval, "median",
                         f"{pct} CI, percentile bootstrap ({BOOTSTRAP_RESAMPLES:,} resamples)")
    if log_axis:
        return Estimator("log-t", log_t_interval, "geometric mean",
                         f"{pct} CI, Student t on log values")
    return Estimator("t", t_interval, "mean", f"{pct} CI, Student t")
