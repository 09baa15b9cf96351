"""The n-armed bandit problem (thesis 2.1), X independent epochs side by side.

The problem is kept apart from the selection rules: it owns the true action values
Q*(a) ~ N(0, 1), the optimal arm a* of each epoch and the reward noise r ~ N(Q*(a), 1).
"""

from __future__ import annotations

import numpy as np

from learners.bandits.ties import argmax_random_ties
from learners.errors import InputError


def check_count(name: str, value: int, minimum: int = 1) -> int:
    """Return ``value`` if it is an integer ≥ ``minimum``; raise InputError otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise InputError(f"{name}: must be an integer ≥ {minimum}, got {value!r}")
    return int(value)


class Testbed:
    """X epochs of an A-armed stationary Gaussian bandit (thesis 2.1 pseudo code).

    Attributes:
        arms: A, the number of arms.
        epochs: X, the number of independent epochs (one column each).
        qstar: (A, X) true action values Q*(a) ~ N(0, 1), thesis (2.1.1).
        best: (X,) optimal arm a* per epoch (arg max with random tie-break).
    """

    def __init__(self, arms: int, epochs: int, rng: np.random.Generator) -> None:
        self.arms = check_count("--arms", arms, 2)
        self.epochs = check_count("epochs", epochs)
        self.rng = rng
        self.qstar = rng.standard_normal((self.arms, self.epochs))
        self.best = argmax_random_ties(self.qstar, rng.random(self.epochs))
        self._flat = self.qstar.reshape(-1)
        self.columns = np.arange(self.epochs)

    def flat_index(self, actions: np.ndarray) -> np.ndarray:
        """Flat indices into an (A, X) array of each epoch's chosen arm."""
        index = actions * self.epochs
        index += self.columns
        return index

    def noise(self, plays: int) -> np.ndarray:
        """(plays, X) standard normal reward noise for the next ``plays`` plays."""
        return self.rng.standard_normal((plays, self.epochs))

    def rewards(self, index: np.ndarray, noise: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """r_t ~ N(Q*(a_t), 1) for the flat indices of the chosen arms, given (X,) noise (into ``out``)."""
        return np.add(self._flat[index], noise, out=out)
