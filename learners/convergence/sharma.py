"""Sharma's (2008) bounds on a variance, thesis eq. (2.13.1–2.13.2) and Appendix 1.

Also the minimum-sample safeguard of section 2.13 (no variance-based stopping before five samples).

For positive numbers y₁…y_N with arithmetic mean A and harmonic mean H (2.13.1), the variance
σ² = (1/N) Σ (yᵢ − A)² obeys (2.13.2):

    y_min (A − H)(A − y_min)/(H − y_min) ≤ σ² ≤ y_max (A − H)(y_max − A)/(y_max − H).
"""

from __future__ import annotations

import numpy as np

from learners.errors import InputError

#: Samples per action before a variance-based stopping rule may fire (section 2.13, Appendix 1).
MIN_SAMPLES = 5


def _positive(y: np.ndarray | list[float]) -> np.ndarray:
    values = np.asarray(y, dtype=np.float64)
    if values.ndim != 1 or values.size < 1:
        raise InputError("Sharma bounds: need a non-empty 1-D sample")
    if not np.all(np.isfinite(values)) or np.any(values <= 0):
        raise InputError("Sharma bounds: every sample value must be finite and > 0")
    return values


def arithmetic_harmonic(y: np.ndarray | list[float]) -> tuple[float, float]:
    """A and H of eq. (2.13.1)."""
    values = _positive(y)
    return float(values.mean()), float(values.size / np.sum(1.0 / values))


def sharma_bounds(y: np.ndarray | list[float]) -> tuple[float, float]:
    """(lower, upper) bounds (2.13.2) on the (1/N) variance of the positive sample ``y``.

    Both are 0 when all values are equal (A = H). Where the values differ by less than rounding
    can resolve (H rounds onto min y or max y, so (2.13.2) would divide by zero), the bounds are
    0 and Popoviciu's (max y − min y)²/4, which hold for any sample.
    """
    values = _positive(y)
    a, h = arithmetic_harmonic(values)
    lo, hi = float(values.min()), float(values.max())
    if a - h <= 0 or hi == lo:
        return 0.0, 0.0
    if h <= lo or h >= hi:
        return 0.0, 0.25 * (hi - lo) ** 2
    lower = lo * (a - h) * (a - lo) / (h - lo)
    upper = hi * (a - h) * (hi - a) / (hi - h)
    return lower, upper


def averaged_lower_bound(samples: np.ndarray) -> np.ndarray:
    """Appendix 1 experiment: the lower bound on the first n values, averaged over rows.

    Args:
        samples: (X, N) positive values, X independent samples of size N.

    Returns (N,) mean over rows of the lower bound (2.13.2) computed on y[:n], n = 1..N
    (n = 1 gives 0). The curve rises sharply and levels out from n ≈ 5 (the thesis's reason
    for ``MIN_SAMPLES``).
    """
    y = np.asarray(samples, dtype=np.float64)
    if y.ndim != 2 or np.any(y <= 0):
        raise InputError("averaged_lower_bound: need a 2-D array of positive values")
    n = np.arange(1, y.shape[1] + 1)
    a = np.cumsum(y, axis=1) / n
    h = n / np.cumsum(1.0 / y, axis=1)
    lo = np.minimum.accumulate(y, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = lo * (a - h) * (a - lo) / (h - lo)
    bound = np.where((h - lo) > 0, bound, 0.0)
    return bound.mean(axis=0)


def enough_samples(counts: np.ndarray, min_samples: int = MIN_SAMPLES) -> np.ndarray | bool:
    """The safeguard of section 2.13: True where every action has ≥ ``min_samples`` plays.

    ``counts`` is (..., A); the result drops the last axis.
    """
    return np.all(np.asarray(counts) >= min_samples, axis=-1)
