"""Greedy, ε-greedy (thesis Table 2.1.1, (2.1.4)–(2.1.5)) and constant-α ε-greedy (2.7.2)."""

from __future__ import annotations

import numpy as np

from learners.bandits.rule import Rule, SampleAverage, check_param
from learners.bandits.ties import argmax_float, argmax_random_ties


class SampleAverageRule(SampleAverage, Rule):
    """A rule over sample-average action values (2.1.3), learning by (2.1.5): greedy and ε-greedy."""

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.arms = arms
        self.start_values(arms, epochs)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.q

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:
        """Sample average, (2.1.5)."""
        self.learn(index, rewards)


class EpsilonGreedy(SampleAverageRule):
    """ε-greedy, thesis (2.1.4): with probability ε a uniform arm, else arg max Q with random ties.

    Uniform deviates per play: ρ (explore?), the random arm, the tie-break.
    """

    name = "egreedy"
    uniforms = 3

    def __init__(self, epsilon: float = 0.1) -> None:
        self.epsilon = check_param("epsilon", epsilon, low=0.0, high=1.0)

    def params(self) -> dict[str, float]:  # noqa: D102
        return {"ε": self.epsilon}

    def prepare(self, deviates: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Per play: (explore? ρ < ε, the random arm ⌊u·A⌋ as a float, the tie-break deviate)."""
        explore = deviates[:, 0] < self.epsilon
        arms = np.floor(deviates[:, 1] * self.arms)
        return list(zip(explore, arms, deviates[:, 2], strict=True))

    def select(self, t: int, u: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """(2.1.4): ``ρ < ε`` → a ~ U{1..A}; else maxWithRandomTieBreaks(Q) (ρ = ε has probability 0)."""
        explore, arms, tie = u
        self.top = np.maximum.reduce(self.q, axis=0)
        greedy = argmax_float(self.q, tie, self.top)
        np.copyto(greedy, arms, where=explore)
        return greedy.astype(np.intp)


class Greedy(SampleAverageRule):
    """Pure greedy: maxWithRandomTieBreaks(Q) every play (ε = 0), one deviate per play."""

    name = "greedy"
    uniforms = 1
    epsilon = 0.0  # never explores

    def params(self) -> dict[str, float]:  # noqa: D102
        return {}

    def prepare(self, deviates: np.ndarray) -> np.ndarray:  # noqa: D102
        return deviates

    def select(self, t: int, u: np.ndarray) -> np.ndarray:  # noqa: D102
        self.top = np.maximum.reduce(self.q, axis=0)
        return argmax_random_ties(self.q, u[0], self.top)


class ConstantAlpha(EpsilonGreedy):
    """ε-greedy selection with the constant step size of thesis (2.7.2): Q += α (r − Q)."""

    name = "constant-alpha"

    def __init__(self, alpha: float = 0.1, epsilon: float = 0.1) -> None:
        super().__init__(epsilon)
        self.alpha = check_param("alpha", alpha, low=0.0, high=1.0)

    def params(self) -> dict[str, float]:  # noqa: D102
        return {"α": self.alpha, "ε": self.epsilon}

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:
        """(2.7.2) Q_t(a) = Q_{t−1}(a) + α (r_t − Q_{t−1}(a)); counts kept for reference."""
        self._kf[index] += 1.0
        q = self._qf[index]
        self._qf[index] = q + self.alpha * (rewards - q)
