"""P21 in closed form, thesis eq. (2.10.2), vectorised over any number of states or epochs."""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr


def p21(mean1: np.ndarray | float, var_mean1: np.ndarray | float,
        mean2: np.ndarray | float, var_mean2: np.ndarray | float) -> np.ndarray:
    """P[Q(2) ≤ Q(1)] = Φ((Q(1) − Q(2)) / √(σ²(1) + σ²(2))), eq. (2.10.2).

    ``var_mean*`` are the variances of the two sample means (s²/k). Where both variances are
    zero the result is 1 if mean1 > mean2, 0.5 if equal, 0 otherwise; nan inputs give nan.
    """
    m1, v1, m2, v2 = (np.asarray(x, dtype=np.float64) for x in (mean1, var_mean1, mean2, var_mean2))
    diff = m1 - m2
    sd = np.sqrt(v1 + v2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(sd > 0, diff / np.where(sd > 0, sd, 1.0), np.sign(diff) * np.inf)
    z = np.where(np.isnan(sd), np.nan, z)  # an unknown variance (k < 2) leaves P21 unknown
    out = np.asarray(ndtr(z))
    return np.where((sd == 0) & (diff == 0), 0.5, out)


def top_two(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pair P21 compares: indices of the largest and second largest value per row (ties: lower first)."""
    order = np.argsort(-values, axis=1, kind="stable")
    return order[:, 0], order[:, 1]
