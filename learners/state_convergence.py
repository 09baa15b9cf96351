"""Per-state convergence (5.6 listing, 3.2.1, 5.8).

P21(s) of the top two actions (5.6 listing), the visit distribution d(s) as the estimate of
the stationary distribution (3.2.1), and the aggregate P̄21 = Σ d(s)·P21(s) (5.8.3).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from learners.convergence.p21 import p21, top_two
from learners.sarsa import SarsaAgent

THRESHOLD = 0.95


def p21_table(q: np.ndarray, count: np.ndarray, var_mean: np.ndarray) -> np.ndarray:
    """P21(s) = Φ((Q(s, a1) − Q(s, a2)) / √(s²_μ(a1) + s²_μ(a2))) per state (5.6 listing, 2.10.2).

    ``count`` and ``var_mean`` are the per-pair sample counts and variances of the sample means.
    A state whose top two actions have fewer than two samples each has no estimate and gets 0,
    as the thesis gives unvisited states (5.8); a state with one action gets 1 once visited.
    """
    q = np.asarray(q, dtype=np.float64)
    states = np.arange(q.shape[0])
    if q.shape[1] < 2:
        return np.where(count[:, 0] > 0, 1.0, 0.0)
    a1, a2 = top_two(q)
    k1, k2 = count[states, a1], count[states, a2]
    out = p21(q[states, a1], var_mean[states, a1], q[states, a2], var_mean[states, a2])
    return np.where((k1 >= 2) & (k2 >= 2), np.nan_to_num(out, nan=0.0), 0.0)


def p21_per_state(agent: SarsaAgent) -> np.ndarray:
    """P21(s) for every state of ``agent`` from its Q and the running statistics of its TD targets."""
    return p21_table(agent.q, agent.targets.count, agent.targets.variance_of_mean())


def visit_distribution(counts: np.ndarray) -> np.ndarray:
    """d(s): share of visits per state, the estimate of the stationary distribution (3.2.1).

    ``counts`` is (S,) visits or (S, A) n(s, a) (summed over actions). All zero → all zero.
    """
    c = np.asarray(counts, dtype=np.float64)
    if c.ndim == 2:
        c = c.sum(axis=1)
    total = c.sum()
    return c / total if total > 0 else np.zeros_like(c)


def aggregate_p21(p21_s: np.ndarray, d: np.ndarray) -> float:
    """P̄21 = Σ_s d(s)·P21(s), eq. (5.8.3)."""
    return float(np.dot(np.asarray(d, dtype=np.float64), np.asarray(p21_s, dtype=np.float64)))


@dataclass(frozen=True)
class ConvergenceSummary:
    """Table 5.8.3's columns for one learnt table.

    Attributes:
        share_above: proportion of all states with P21(s) > threshold.
        p21_bar: Σ d(s)·P21(s) (5.8.3).
        mean_p21: unweighted mean of P21 over all states (Σ P21 / S).
        converged: number of states with P21(s) > threshold.
        visited: number of states visited at least once.
        n_states: S.
        threshold: the per-state criterion (0.95).
    """

    share_above: float
    p21_bar: float
    mean_p21: float
    converged: int
    visited: int
    n_states: int
    threshold: float = THRESHOLD

    @classmethod
    def of(cls, p21_s: np.ndarray, d: np.ndarray, threshold: float = THRESHOLD) -> ConvergenceSummary:
        """Summary from P21(s) and d(s)."""
        p, dd = np.asarray(p21_s, dtype=np.float64), np.asarray(d, dtype=np.float64)
        above = int(np.count_nonzero(p > threshold))
        return cls(share_above=above / p.size, p21_bar=aggregate_p21(p, dd), mean_p21=float(p.mean()),
                   converged=above, visited=int(np.count_nonzero(dd > 0)), n_states=int(p.size),
                   threshold=float(threshold))

    @classmethod
    def of_agent(cls, agent: SarsaAgent, visits: np.ndarray | None = None,
                 threshold: float = THRESHOLD) -> ConvergenceSummary:
        """Summary of ``agent``; d from ``visits`` (S,) if given, else from n(s, a)."""
        d = visit_distribution(agent.n if visits is None else visits)
        return cls.of(p21_per_state(agent), d, threshold)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict."""
        return asdict(self)
