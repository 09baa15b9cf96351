"""Upper-confidence-bound selection, thesis (2.6.5), with the UCB1 bound √(2 ln t / k)."""

from __future__ import annotations

import math

import numpy as np

from learners.bandits.rule import Rule, SampleAverage, check_param
from learners.bandits.ties import argmax_random_ties


class UCB(SampleAverage, Rule):
    """a_t = arg max_a (Q_t(a) + √(c ln t / k(t, a))), random ties, +inf for unplayed arms.

    c = 2 is UCB1 (Auer et al. 2002), the bound the issue asks for; the thesis's (2.6.3)
    √(ln t / (2k)) is c = 1/2. Unplayed arms all tie at +inf, so every arm is played once
    (in random order) before any is repeated. One uniform deviate per play (the tie-break).
    """

    name = "ucb"
    uniforms = 1

    def __init__(self, c: float = 2.0) -> None:
        self.c = check_param("c", c, low=0.0)

    def params(self) -> dict[str, float]:  # noqa: D102
        return {"c": self.c}

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.start_values(arms, epochs)
        self.optimistic = np.full((arms, epochs), np.inf)  # Q, but +inf where k = 0
        self.inv_sqrt_k = np.ones((arms, epochs))
        self._of = self.optimistic.reshape(-1)
        self._sf = self.inv_sqrt_k.reshape(-1)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.q

    def bounds(self, t: int) -> np.ndarray:
        """(A, X) upper bounds Q + Û at play t (+inf for arms not yet played)."""
        return self.optimistic + math.sqrt(self.c * math.log(t)) * self.inv_sqrt_k

    def select(self, t: int, u: np.ndarray) -> np.ndarray:
        """(2.6.5) arg max of the bound, ties at random."""
        return argmax_random_ties(self.bounds(t), u[0])

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:  # noqa: D102
        k = self.learn(index, rewards)
        self._of[index] = self._qf[index]
        self._sf[index] = 1.0 / np.sqrt(k)
