"""TD SARSA(0) with a Q-table, visit counts and running statistics of the TD targets (thesis 4.1–4.2, 5.6).

The table lives in numpy arrays (``q``, ``n``, ``targets``) so analysis code sees plain
(S, A) arrays; the per-step update goes through flat memoryviews of the same memory, which
costs a fraction of numpy scalar indexing (a step is a few microseconds in total).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from learners.convergence.stats import RunningStats
from learners.errors import InputError


def sarsa_error(q_tm1: Sequence[float], a_tm1: int, r_t: float, discount_t: float,
                q_t: Sequence[float], a_t: int) -> float:
    """TD error δ = r + γ·Q(s', a') − Q(s, a), thesis eq. (4.1.1) / the 5.6 listing.

    ``discount_t`` is γ for a non-terminal successor and 0 for a terminal one (so Q(s', a')
    is not bootstrapped); ``q_tm1`` and ``q_t`` are the action-value rows of s and s'.
    """
    return r_t + discount_t * q_t[a_t] - q_tm1[a_tm1]


class Rule(Protocol):
    """A selection rule (see :mod:`learners.selection`)."""

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """Return the action index to play in ``state``."""
        ...


class SarsaAgent:
    """Tabular SARSA(0) agent, thesis 4.2 and the 5.6 listing.

    Args:
        n_states: S, number of aggregated states.
        n_actions: A, number of actions.
        rule: selection rule (``learners.selection.make_rule``).
        gamma: discount γ (thesis: 0.9).
        alpha: constant step size, or None for α = 1/n(s, a) (Robbins–Monro, 2.7.1).
        q_init: initial action value.

    Attributes:
        q: Q(s, a), float64 (S, A), read-only (write with :meth:`set_q`).
        n: n(s, a), number of updates of each pair, int64 (S, A).
        targets: running mean/variance of the TD targets r + γ·Q(s', a') per pair (2.12.3);
            ``targets.count`` is the same array as ``n``. With α = 1/n, Q(s, a) is exactly the
            mean of its TD targets, so s²_μ = s²/n is the variance of Q itself. (The 5.6 listing
            puts the reward r in place of the target in its sum-of-squares line; with γ > 0 that
            is not the spread of the values Q averages, so the targets are used here.)
        updates: total number of updates u (the UCB clock of the 5.6 listing).
    """

    def __init__(self, n_states: int, n_actions: int, *, rule: Rule, gamma: float = 0.9,
                 alpha: float | None = None, q_init: float = 0.0) -> None:
        if n_states < 1 or n_actions < 1:
            raise InputError(f"agent: needs ≥ 1 state and action, got {n_states} × {n_actions}")
        if not 0.0 <= gamma <= 1.0:
            raise InputError(f"agent: gamma must be in [0, 1], got {gamma}")
        if alpha is not None and not 0.0 < alpha <= 1.0:
            raise InputError(f"agent: alpha must be in (0, 1], got {alpha}")
        self.n_states, self.n_actions = int(n_states), int(n_actions)
        self.rule, self.gamma, self.alpha = rule, float(gamma), alpha
        shape = (self.n_states, self.n_actions)
        self.q = np.full(shape, float(q_init), dtype=np.float64)
        self.n = np.zeros(shape, dtype=np.int64)
        self.targets = RunningStats(shape)
        self.targets.count = self.n  # one update = one TD target: the counts are the same array
        self.updates = 0
        self.pending: tuple[int, int] | None = None
        self._q = memoryview(self.q).cast("B").cast("d")  # type: ignore[arg-type]
        self.q.flags.writeable = False  # written only through update() / set_q(), which keep _rows in step
        self._rows: list[list[float]] = self.q.tolist()
        self._best: list[int] = [-1] * self.n_states  # unique argmax of each row, -1: tied or unknown
        self._mean_is_q = alpha is None and float(q_init) == 0.0
        if not getattr(rule, "uses_visits", True) and hasattr(rule, "bind"):
            # ε-greedy and greedy never read n(s, a): a closure over this agent saves two calls a step
            self.select_action = rule.bind(self)  # type: ignore[method-assign]
        self._n = memoryview(self.n).cast("B").cast("q")  # type: ignore[arg-type]
        self._tm = memoryview(self.targets.mean).cast("B").cast("d")  # type: ignore[arg-type]
        self._ts = memoryview(self.targets.ssd).cast("B").cast("d")  # type: ignore[arg-type]

    def q_row(self, state: int) -> list[float]:
        """Q(state, ·) as a new list of floats."""
        return list(self._rows[state])

    def set_q(self, values: np.ndarray | float) -> None:
        """Overwrite the whole table (``agent.q`` itself is read-only so the row cache stays exact)."""
        self.q.flags.writeable = True
        try:
            self.q[...] = values
        finally:
            self.q.flags.writeable = False
        self._rows[:] = self.q.tolist()  # in place: bound selection closures hold these lists
        self._best[:] = [-1] * self.n_states
        self._mean_is_q = False

    def visits(self, state: int) -> list[int]:
        """n(state, ·), counting the selected-but-not-yet-updated pair as visited.

        SARSA picks a' before it updates (s, a), so when s' = s (a self-transition, 5.4) the
        pending pair would otherwise look unplayed to UCB and round robin.
        """
        a = self.n_actions
        row = self._n[state * a:(state + 1) * a].tolist()
        if self.pending is not None and self.pending[0] == state:
            row[self.pending[1]] += 1
        return row

    def select_action(self, state: int, rng: np.random.Generator) -> int:
        """Choose the action for ``state`` with the agent's rule (and remember it as pending)."""
        action = self.rule.select(self, state, rng)
        self.pending = (state, action)
        return action

    def update(self, s: int, a: int, r: float, s_next: int, a_next: int, terminated: bool) -> float:
        """One SARSA(0) update of Q(s, a); returns the TD error δ.

        A terminal successor bootstraps 0; a truncated step is not terminal, so pass
        ``terminated=False`` and the successor's selected action.
        """
        rows = self._rows
        row = rows[s]
        i = s * self.n_actions + a
        q_sa = row[a]
        if terminated:
            target = r
            self.pending = None
        else:
            target = r + self.gamma * rows[s_next][a_next]
        delta = target - q_sa
        k = self._n[i] + 1
        self._n[i] = k
        alpha = self.alpha
        self._q[i] = row[a] = new_q = q_sa + (delta / k if alpha is None else delta * alpha)
        if self._mean_is_q:  # α = 1/n from Q = 0: Q(s, a) is the running mean of its targets
            self._tm[i] = new_q
            self._ts[i] += (target - new_q) * delta
        else:
            mean = self._tm
            old = mean[i]
            new = old + (target - old) / k
            mean[i] = new
            self._ts[i] += (target - new) * (target - old)
        self.updates += 1
        b = self._best[s]
        if b >= 0:  # keep the cached unique argmax exact without rescanning the row
            if a == b:
                if new_q < q_sa:
                    self._best[s] = -1
            else:
                top = self._rows[s][b]
                if new_q > top:
                    self._best[s] = a
                elif new_q == top:
                    self._best[s] = -1
        return delta

    def end_episode(self) -> None:
        """Forget the pending selection (an episode cut short leaves its last choice unplayed)."""
        self.pending = None
