"""The standard errors of sheardem's Python tools, in one place (the C++ twin is src/core/stats.hpp).

    sys.path.insert(0, "<repo>/tools"); import sheardem_stats as st

  mean_se(x)                  independent values: std (ddof = 1) / sqrt(n)
  block_se(v, blocks=10)      a time series: std (ddof = 1) of `blocks` consecutive block means of
                              len(v) // blocks rows each, / sqrt(blocks) (NaN for fewer rows than blocks)
  blocking_se(x, min_blocks)  Flyvbjerg-Petersen: halve repeatedly, the largest mean_se over the levels
                              that keep >= min_blocks blocks; returns (se, level)
  seed_ensemble(means, ses)   a mean over independent runs (seeds) and its error: the larger of the
                              scatter over seeds, mean_se(means) (n >= 2), and the runs' own errors
                              propagated to their mean, sqrt(sum se^2) / n; a few seeds can agree by
                              chance far better than their time-correlated errors allow (the rule of
                              src/sweep/ensemble.cpp, core/stats.hpp seed_ensemble_se)

block_se takes the deviations about the mean of the block means; the C++ run summary's block_mean
(core/stats.hpp) about the mean of all rows. They agree when len(v) is a multiple of `blocks`.
"""
import math

import numpy as np


def mean_se(x):
    """Standard error of the mean of independent values, std (ddof = 1) / sqrt(n)."""
    x = np.asarray(x, dtype=float)
    return x.std(ddof=1) / math.sqrt(len(x))


def block_se(v, blocks=10):
    """Standard error of the mean of a correlated series from `blocks` consecutive block means."""
    v = np.asarray(v, dtype=float)
    n = len(v) // blocks
    if n == 0:
        return float("nan")
    m = np.array([v[i * n:(i + 1) * n].mean() for i in range(blocks)])
    return m.std(ddof=1) / math.sqrt(blocks)


def blocking_se(x, min_blocks):
    """Flyvbjerg-Petersen blocking: (largest SE over the levels with >= min_blocks blocks, its level)."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return float("nan"), 0
    best = mean_se(x)
    level = best_level = 0
    while len(x) >= 2 * min_blocks:
        x = 0.5 * (x[0:len(x) // 2 * 2:2] + x[1:len(x) // 2 * 2:2])
        level += 1
        se = mean_se(x)
        if se > best:
            best, best_level = se, level
    return float(best), best_level


def within_se(ses, n=None):
    """The runs' own errors propagated to the mean of n runs (default len(ses)): sqrt(sum se^2) / n,
    summed in run order."""
    return math.sqrt(sum(float(s) ** 2 for s in ses)) / (len(ses) if n is None else n)


def quoted_se(se_seeds, se_within):
    """The larger of the seed scatter (None for one seed) and the within-run error; a NaN se_within
    leaves the scatter (as std::max(scatter, within) does)."""
    return se_within if se_seeds is None else max(se_seeds, se_within)


def seed_ensemble(means, ses):
    """Mean over seeds and its errors: dict(mean, se, se_within, se_seeds, seeds); se_seeds is None
    for one seed (then se = se_within)."""
    means = np.asarray(means, dtype=float)
    se_within = within_se(ses)
    se_seeds = float(mean_se(means)) if len(means) > 1 else None
    return {"mean": float(means.mean()), "se": quoted_se(se_seeds, se_within), "se_within": se_within,
            "se_seeds": se_seeds, "seeds": len(means)}
