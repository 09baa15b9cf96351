"""The interface every selection rule implements, and the sample-average estimate (2.1.3).

A rule sees all X epochs at once. Per play the runner calls ``select`` (one action per epoch),
draws the rewards, then calls ``update``. Each rule says how many uniform deviates per epoch
it needs per play (``uniforms``); the runner draws them in blocks, so the random-number cost
of a run is known apart from the rule's arithmetic.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np

from learners.errors import InputError


def check_param(name: str, value: float, *, low: float = -math.inf, high: float = math.inf,
                low_open: bool = False, high_open: bool = False) -> float:
    """Return ``value`` as a float if it lies in the interval; raise InputError otherwise."""
    v = float(value)
    lo_ok = v > low if low_open else v >= low
    hi_ok = v < high if high_open else v <= high
    if math.isnan(v) or not (lo_ok and hi_ok):
        left, right = "(" if low_open else "[", ")" if high_open else "]"
        raise InputError(f"{name}: must be in {left}{low:g}, {high:g}{right}, got {value}")
    return v


class Rule(ABC):
    """A selection rule over X epochs in lockstep.

    Attributes:
        name: short name, e.g. ``"egreedy"``.
        uniforms: U[0, 1) deviates per epoch per play that ``select`` consumes.
    """

    name: ClassVar[str] = "rule"
    uniforms: ClassVar[int] = 0

    @abstractmethod
    def start(self, arms: int, epochs: int) -> None:
        """Reset the rule's estimates for a new run of ``epochs`` epochs of ``arms`` arms."""

    def prepare(self, deviates: np.ndarray) -> Sequence[Any] | np.ndarray:
        """Turn a block of deviates (plays, uniforms, X) into what ``select`` takes per play.

        The default hands ``select`` each play's (uniforms, X) slice; a rule may precompute
        per block (e.g. ε-greedy's explore flags and random arms) to save per-play work.
        """
        return deviates

    @abstractmethod
    def select(self, t: int, u: Any) -> np.ndarray:
        """Actions (X,) for play ``t`` (1-based), given its entry of ``prepare``'s block."""

    @abstractmethod
    def update(self, t: int, index: np.ndarray, rewards: np.ndarray) -> None:
        """Learn from the rewards (X,) of the chosen arms at flat (A, X) ``index``."""

    @abstractmethod
    def values(self) -> np.ndarray:
        """(A, X) values whose maximum is the greedy choice (action values or preferences)."""

    def greedy(self, index: np.ndarray) -> np.ndarray:
        """(X,) True where the chosen arms (flat ``index``) are greedy: value equal to the maximum.

        Called after ``select`` and before ``update``; rules that know the maxima override it.
        """
        values = self.values()
        return values.reshape(-1)[index] >= np.maximum.reduce(values, axis=0)

    def params(self) -> dict[str, float]:
        """The rule's parameters, for tables and file names."""
        return {}

    def label(self) -> str:
        """``name`` with its parameters, e.g. ``"egreedy ε=0.1"``."""
        p = ", ".join(f"{k}={v:g}" for k, v in self.params().items())
        return f"{self.name} {p}".strip()


class SampleAverage:
    """Action values by the incremental sample average, thesis (2.1.3)/(2.1.5), Q_0 = 0.

    A rule that computes max_a Q in ``select`` stores it in ``top`` so ``greedy`` reuses it.
    """

    top: np.ndarray | None = None

    def start_values(self, arms: int, epochs: int) -> None:
        """Q = 0 and k = 0 for every arm of every epoch."""
        self.q = np.zeros((arms, epochs))
        self.k = np.zeros((arms, epochs))
        self._qf = self.q.reshape(-1)
        self._kf = self.k.reshape(-1)
        self.top = None

    def greedy(self, index: np.ndarray) -> np.ndarray:
        """(X,) True where the chosen arm's Q equals max Q (uses ``top`` from ``select`` if set)."""
        top = np.maximum.reduce(self.q, axis=0) if self.top is None else self.top
        return self._qf[index] >= top

    def learn(self, index: np.ndarray, rewards: np.ndarray) -> np.ndarray:
        """Sample-average step at ``index``: k += 1, Q += (r − Q)/k; return the new k there."""
        k = self._kf[index]
        k += 1.0
        self._kf[index] = k
        q = self._qf[index]
        step = rewards - q
        step /= k
        step += q
        self._qf[index] = step
        return k
