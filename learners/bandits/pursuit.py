"""Pursuit selection, thesis Table 2.4.1, (2.4.1)–(2.4.2)."""

from __future__ import annotations

import numpy as np

from learners.bandits.rule import Rule, SampleAverage, check_param
from learners.bandits.ties import argmax_random_ties, sample_columns


class Pursuit(SampleAverage, Rule):
    """a_t ~ D[π_t]; after each play π moves a fraction β towards the greedy arm of Q.

    (2.4.2) as printed updates π towards a_t, the arm just played; that reading reinforces
    whatever is played, whatever its reward, and cannot learn (its % optimal stays near 1/A).
    The pursuit method it cites (Sutton & Barto 1998, 2.9) pursues the greedy arm
    a*_t = arg max Q_t, which is what is implemented:
    π(a*_t) += β (1 − π(a*_t)), π(a) −= β π(a) for a ≠ a*_t. π starts uniform, 1/A.
    Uniform deviates per play: the draw from π, the tie-break of arg max Q.
    """

    name = "pursuit"
    uniforms = 2

    def __init__(self, beta: float = 0.01) -> None:
        self.beta = check_param("beta", beta, low=0.0, high=1.0)

    def params(self) -> dict[str, float]:  # noqa: D102
        return {"β": self.beta}

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.start_values(arms, epochs)
        self.pi = np.full((arms, epochs), 1.0 / arms)
        self._pif = self.pi.reshape(-1)
        self._columns = np.arange(epochs)
        self._tie = np.zeros(epochs)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.q

    def select(self, t: int, u: np.ndarray) -> np.ndarray:
        """(2.4.1) a_t ~ D[π_t(1), …, π_t(A)]."""
        self._tie = u[1]
        return sample_columns(self.pi, u[0])

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:
        """Sample average for Q (2.1.5), then π pursues arg max Q (2.4.2)."""
        self.learn(index, rewards)
        greedy = argmax_random_ties(self.q, self._tie)
        self.pi *= 1.0 - self.beta
        self._pif[greedy * self.pi.shape[1] + self._columns] += self.beta
