"""Aggregate statistics over runs: the interquartile mean (IQM) with a 95 % bootstrap interval.

As rliable (Agarwal et al. 2021, "Deep RL at the edge of the statistical precipice") computes
them, written with numpy: the IQM is the mean of the middle 50 % of the runs
(``scipy.stats.trim_mean(x, 0.25)``: ⌊n/4⌋ runs cut from each end), and its interval the 2.5 and
97.5 percentiles of the IQM over resamples of the runs with replacement (percentile bootstrap,
one task, so no stratification is needed).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

RESAMPLES = 2000


def iqm(values: Sequence[float]) -> float:
    """Interquartile mean: the mean after cutting ⌊n/4⌋ of the smallest and of the largest values."""
    x = np.sort(np.asarray(values, dtype=np.float64))
    cut = int(0.25 * x.size)
    return float(np.mean(x[cut:x.size - cut])) if x.size else float("nan")


def iqm_interval(values: Sequence[float], seed: int = 0, resamples: int = RESAMPLES) -> tuple[float, float]:
    """95 % percentile-bootstrap interval of the IQM (``seed`` fixes the resamples)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        return (float("nan"), float("nan"))
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, x.size, size=(resamples, x.size))
    samples = np.sort(x[picks], axis=1)
    cut = int(0.25 * x.size)
    stats = samples[:, cut:x.size - cut].mean(axis=1)
    lo, hi = np.percentile(stats, [2.5, 97.5])
    return (float(lo), float(hi))
