"""Softmax (Gibbs) selection with temperature τ, thesis (2.3.3)–(2.3.4)."""

from __future__ import annotations

import numpy as np

from learners.bandits.rule import Rule, SampleAverage, check_param
from learners.bandits.ties import sample_columns


def gibbs_weights(values: np.ndarray, tau: float = 1.0, top: np.ndarray | None = None) -> np.ndarray:
    """Unnormalised e^{(v − max v)/τ} per column; proportional to π of thesis (2.3.3)."""
    if top is None:
        top = np.maximum.reduce(values, axis=0)
    with np.errstate(over="ignore"):  # (v − max v)/τ → −inf for a tiny τ: weight 0, the right limit
        return np.exp((values - top) / tau)


def gibbs_probabilities(values: np.ndarray, tau: float = 1.0) -> np.ndarray:
    """π_t(a) = e^{Q_t(a)/τ} / Σ_b e^{Q_t(b)/τ}, thesis (2.3.3), column-wise."""
    w = gibbs_weights(values, tau)
    return w / w.sum(axis=0)


class Softmax(SampleAverage, Rule):
    """a_t ~ D[π_t(1..A)] with π from (2.3.3) on sample-average Q (2.1.3); one deviate per play."""

    name = "softmax"
    uniforms = 1

    def __init__(self, tau: float = 0.1) -> None:
        self.tau = check_param("tau", tau, low=0.0, low_open=True)

    def params(self) -> dict[str, float]:  # noqa: D102
        return {"τ": self.tau}

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.start_values(arms, epochs)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.q

    def select(self, t: int, u: np.ndarray) -> np.ndarray:
        """(2.3.4): sample from the Gibbs distribution of Q."""
        self.top = np.maximum.reduce(self.q, axis=0)
        return sample_columns(gibbs_weights(self.q, self.tau, self.top), u[0])

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:  # noqa: D102
        self.learn(index, rewards)
