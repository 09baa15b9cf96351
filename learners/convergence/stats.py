"""Running statistics per action or per (state, action), vectorised over a table.

Count k, mean Q and the sum of squared deviations S updated by the well-conditioned
recurrence of thesis eq. (2.12.3): S_t − S_{t−1} = (r − Q_t)(r − Q_{t−1}).
"""

from __future__ import annotations

import numpy as np


class RunningStats:
    """Count, mean and sum of squared deviations for every cell of an array of ``shape``.

    Attributes:
        count: k, samples seen per cell.
        mean: Q, the sample mean per cell (0 where k = 0).
        ssd: S, the sum of squared deviations from the mean, eq. (2.12.3).
    """

    def __init__(self, shape: int | tuple[int, ...]) -> None:
        self.count = np.zeros(shape, dtype=np.int64)
        self.mean = np.zeros(shape, dtype=np.float64)
        self.ssd = np.zeros(shape, dtype=np.float64)

    def push(self, index: int | tuple[int, ...], value: float) -> None:
        """Add one sample ``value`` to cell ``index`` (eq. 2.1.3 and 2.12.3)."""
        self.push_many(index, value)

    def push_many(self, index: int | tuple[int, ...] | tuple[np.ndarray, ...] | np.ndarray,
                  values: float | np.ndarray) -> None:
        """Add one sample per listed cell (cells must be distinct), vectorised (eq. 2.1.3 and 2.12.3)."""
        k = self.count[index] + 1
        old = self.mean[index]
        new = old + (values - old) / k
        self.count[index] = k
        self.mean[index] = new
        self.ssd[index] += (values - new) * (values - old)

    def variance(self) -> np.ndarray:
        """Unbiased sample variance s² = S / (k − 1) (eq. 2.12.1); nan where k < 2."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.count >= 2, self.ssd / np.maximum(self.count - 1, 1), np.nan)

    def variance_of_mean(self) -> np.ndarray:
        """Estimated variance of the sample mean, s² / k; nan where k < 2."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.variance() / np.maximum(self.count, 1)
