"""Reinforcement comparison, thesis Table 2.5.1, (2.5.1)–(2.5.2)."""

from __future__ import annotations

import numpy as np

from learners.bandits.rule import Rule, check_param
from learners.bandits.softmax import gibbs_weights
from learners.bandits.ties import sample_columns


class ReinforcementComparison(Rule):
    """Actor: preferences p with softmax selection (2.5.1); critic: reference reward r̄ (2.5.2).

    Thesis roles (the reverse of Sutton & Barto's letters): β is the preference step,
    α the reference-reward step. With r̄_0 = p_0(a) = 1/A, after play t with reward r_t:
    p(a_t) += β (r_t − r̄), then r̄ += α (r_t − r̄), both against the r̄ from before the play.
    ``tau`` is a temperature for the softmax: (2.5.1) as printed has none (τ = 1); the text
    says the preferences go through "a soft max expression (2.3.3)", which has one, and
    τ = 0.1 (the softmax rule's best) is the reading that reproduces Appendix 0's RC rows.
    One uniform deviate per play (the draw from π).
    """

    name = "rc"
    uniforms = 1

    def __init__(self, alpha: float = 0.2, beta: float = 0.01, tau: float = 1.0) -> None:
        self.alpha = check_param("alpha", alpha, low=0.0, high=1.0, low_open=True)
        self.beta = check_param("beta", beta, low=0.0, low_open=True)
        self.tau = check_param("tau", tau, low=0.0, low_open=True)

    def params(self) -> dict[str, float]:  # noqa: D102
        p = {"α": self.alpha, "β": self.beta}
        return p if self.tau == 1.0 else {**p, "τ": self.tau}

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.p = np.full((arms, epochs), 1.0 / arms)
        self._pf = self.p.reshape(-1)
        self.rbar = np.full(epochs, 1.0 / arms)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.p

    def select(self, t: int, u: np.ndarray) -> np.ndarray:
        """(2.5.1) π_t = softmax(p_t / τ), a_t ~ D[π_t]."""
        return sample_columns(gibbs_weights(self.p, self.tau), u[0])

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:
        """(2.5.2) p(a_t) += β (r_t − r̄); r̄ += α (r_t − r̄)."""
        delta = rewards - self.rbar
        self._pf[index] += self.beta * delta
        self.rbar += self.alpha * delta
