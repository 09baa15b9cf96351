"""Round-robin start (thesis (2.2.1)) in front of any selection rule."""

from __future__ import annotations

import numpy as np

from learners.bandits.rule import Rule
from learners.bandits.testbed import check_count


class RoundRobin(Rule):
    """Plays a_t = mod(t − 1, A) for the first ``cycles``·A plays, then defers to ``inner``.

    The inner rule learns from the forced plays too (its ``update`` sees every play).
    """

    def __init__(self, inner: Rule, cycles: int = 1) -> None:
        self.inner = inner
        self.cycles = check_count("round-robin cycles", cycles, 0)
        self.name = f"{inner.name}+rr"  # type: ignore[misc]
        self.uniforms = inner.uniforms  # type: ignore[misc]

    def params(self) -> dict[str, float]:  # noqa: D102
        return {**self.inner.params(), "RR": self.cycles}

    def start(self, arms: int, epochs: int) -> None:  # noqa: D102
        self.arms = arms
        self._epochs = epochs
        self.inner.start(arms, epochs)

    def prepare(self, deviates: np.ndarray):  # noqa: ANN201, D102
        return self.inner.prepare(deviates)

    def values(self) -> np.ndarray:  # noqa: D102
        return self.inner.values()

    def select(self, t: int, u: np.ndarray) -> np.ndarray:
        """(2.2.1): mod(t − 1, A) while t ≤ cycles·A, else the inner rule."""
        if t <= self.cycles * self.arms:
            return np.full(self._epochs, (t - 1) % self.arms, dtype=np.intp)
        return self.inner.select(t, u)

    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:  # noqa: D102
        self.inner.update(t, index, rewards)
