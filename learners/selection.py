"""Action selection rules for a state's actions (thesis 3.9, 5.6; η-UCB of 2.20 applied per state).

Every rule is a small object with ``.select(agent, state, rng) -> int``; build one with
:func:`make_rule` (:func:`rule_for` from an experiment's ε and η). Ties are broken at random.
Uniform draws come from a buffer refilled from the given generator in blocks (one
``Generator.random()`` call costs about a microsecond, a buffered draw some tens of nanoseconds);
the same generator gives the same choices.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, Literal, get_args

import numpy as np

from learners.convergence.eta_ucb import gradient_choice
from learners.errors import InputError
from learners.sarsa import SarsaAgent

_BLOCK = 1024


class Uniforms:
    """Buffered U[0, 1) draws from a generator (restarted if a different generator is passed).

    ``buffer(rng)`` returns a list holding at least two draws; take them with ``.pop()``.
    """

    def __init__(self) -> None:
        self._rng: np.random.Generator | None = None
        self._buf: list[float] = []

    def buffer(self, rng: np.random.Generator) -> list[float]:
        """The draw buffer for ``rng`` (refilled in blocks when fewer than two remain)."""
        if rng is not self._rng:
            self._rng, self._buf = rng, []
        if len(self._buf) < 2:
            fresh = rng.random(_BLOCK).tolist()
            fresh.reverse()
            self._buf = fresh + self._buf
        return self._buf

    def draw(self, rng: np.random.Generator) -> float:
        """One uniform draw from ``rng``."""
        return self.buffer(rng).pop()


def greedy_action(agent: SarsaAgent, state: int, buf: list[float]) -> int:
    """argmax_a Q(state, a) with random tie-breaks, using the agent's cached unique argmax."""
    b = agent._best[state]
    if b >= 0:
        return b
    row = agent._rows[state]
    best = max(row)
    if row.count(best) == 1:
        agent._best[state] = i = row.index(best)
        return i
    return argmax_random(row, buf)


def argmax_random(row: list[float], buf: list[float]) -> int:
    """Index of the largest value, ties broken uniformly with one draw popped from ``buf``.

    The draw is taken only when there is a tie (maxWithRandomTieBreaks, thesis 2.1 / 3.9).
    """
    best = max(row)
    tied = row.count(best)
    i = row.index(best)
    if tied == 1:
        return i
    for _ in range(int(buf.pop() * tied)):  # the k-th of the tied indices, k uniform
        i = row.index(best, i + 1)
    return i


class Greedy:
    """argmax_a Q(s, a) with random tie-breaks (3.7.2)."""

    name = "greedy"
    uses_visits = False  # the rule never reads n(s, a), so the agent need not track the pending pair

    def __init__(self) -> None:
        self.uniforms = Uniforms()

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """Greedy action of ``state``."""
        return greedy_action(agent, state, self.uniforms.buffer(rng))


class EpsilonGreedy(Greedy):
    """ε-greedy (3.9.1): with probability ε a uniformly random action, else greedy with random ties."""

    name = "egreedy"

    def __init__(self, epsilon: float = 0.2) -> None:
        super().__init__()
        if not 0.0 <= epsilon <= 1.0:
            raise InputError(f"egreedy: epsilon must be in [0, 1], got {epsilon}")
        self.epsilon = float(epsilon)

    def bind(self, agent: SarsaAgent) -> Callable[[int, np.random.Generator], int]:
        """``select`` as a closure over ``agent`` (same draws and choices, fewer lookups per step)."""
        if type(self).select is not EpsilonGreedy.select:  # a subclass with its own select keeps it
            return functools.partial(self.select, agent)
        u, eps, n, best = self.uniforms, self.epsilon, agent.n_actions, agent._best

        def select(state: int, rng: np.random.Generator) -> int:
            buf = u._buf
            if rng is not u._rng or len(buf) < 2:
                buf = u.buffer(rng)
            if buf.pop() < eps:
                return min(int(buf.pop() * n), n - 1)
            b = best[state]
            return b if b >= 0 else greedy_action(agent, state, buf)
        return select

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """ε-greedy action of ``state``."""
        u = self.uniforms
        buf = u._buf
        if rng is not u._rng or len(buf) < 2:
            buf = u.buffer(rng)
        if buf.pop() < self.epsilon:
            n = agent.n_actions
            return min(int(buf.pop() * n), n - 1)
        b = agent._best[state]  # the cached unique argmax (inlined: this is the hot path)
        return b if b >= 0 else greedy_action(agent, state, buf)


class UCB(Greedy):
    """UCB over a state's actions: argmax Q(s, a) + √(2·ln(u + 1) / n(s, a)) (5.6 listing).

    Unplayed actions (n = 0) score +inf, so every action of a state is tried before any repeats.
    ``clock="global"`` uses the agent's total update count u, as the thesis's listing does;
    ``clock="state"`` uses the state's own visit count Σ_a n(s, a) (per-state UCB1). The bound
    is computed afresh at each choice (the listing stores it at update time). ``log`` is the
    logarithm used (``math.log``; :func:`learners.rng.log_int` for a trace that must replay bit for bit
    in other languages).
    """

    name = "ucb"
    uses_visits = True

    def __init__(self, c: float = 2.0, clock: str = "global") -> None:
        super().__init__()
        if clock not in ("global", "state"):
            raise InputError(f"ucb: clock must be 'global' or 'state', got {clock!r}")
        if not c >= 0.0:
            raise InputError(f"ucb: c must be ≥ 0, got {c}")
        self.c, self.clock = float(c), clock
        self.log: Callable[[int], float] = math.log

    def scores(self, agent: SarsaAgent, state: int) -> list[float]:
        """Q + bound per action (+inf for unplayed actions)."""
        counts = agent.visits(state)
        u = agent.updates if self.clock == "global" else sum(counts)
        log_term = self.c * self.log(u + 1)
        return [q + math.sqrt(log_term / k) if k else math.inf
                for q, k in zip(agent._rows[state], counts, strict=True)]

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """UCB action of ``state`` (unplayed actions first, at random among them)."""
        counts = agent.visits(state)
        buf = self.uniforms.buffer(rng)
        if 0 in counts:
            return argmax_random([k == 0 for k in counts], buf)
        log_term = self.c * self.log((agent.updates if self.clock == "global" else sum(counts)) + 1)
        sqrt = math.sqrt
        scores = [q + sqrt(log_term / k) for q, k in zip(agent._rows[state], counts, strict=True)]
        return argmax_random(scores, buf)


class EtaUCB(UCB):
    """η-UCB per state (2.20, applied per state beyond the thesis).

    Every η-th visit of a state the gradient rule (2.20.4) picks between its top two actions by
    Q, otherwise UCB. The statistics are those of the TD targets (with α = 1/n, Q is their sample mean).
    """

    name = "eta-ucb"

    def __init__(self, eta: int = 4, c: float = 2.0, clock: str = "global") -> None:
        super().__init__(c, clock)
        if int(eta) != eta or eta < 1:
            raise InputError(f"eta-ucb: eta must be a positive integer, got {eta}")
        self.eta = int(eta)

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """η-UCB action of ``state``."""
        counts = agent.visits(state)
        visit = sum(counts)
        if agent.n_actions < 2 or visit == 0 or visit % self.eta or min(counts) < 2:
            return super().select(agent, state, rng)
        row = agent._rows[state]
        order = sorted(range(agent.n_actions), key=lambda i: (-row[i], i))
        a1, a2 = order[0], order[1]
        t = agent.targets
        k1, k2 = int(t.count[state, a1]), int(t.count[state, a2])
        var1 = float(t.ssd[state, a1]) / (k1 - 1) if k1 > 1 else math.nan
        var2 = float(t.ssd[state, a2]) / (k2 - 1) if k2 > 1 else math.nan
        pick = gradient_choice(row[a1], var1, k1, row[a2], var2, k2)
        return a1 if pick == 0 else a2


class RoundRobin:
    """Round robin in front of another rule (the 5.6 listing's RR range).

    While some action of the state has fewer than ``rr`` visits, play the least-visited one
    (lowest index first).
    """

    uses_visits = True

    def __init__(self, inner: Any, rr: int) -> None:
        self.inner, self.rr = inner, int(rr)
        self.name = f"{inner.name}+rr{self.rr}"

    def select(self, agent: SarsaAgent, state: int, rng: np.random.Generator) -> int:
        """Round-robin action while the state is in its RR range, else the inner rule's."""
        counts = agent.visits(state)
        low = min(counts)
        if low < self.rr:
            return counts.index(low)
        return self.inner.select(agent, state, rng)


def round_robin_first(agent: SarsaAgent, state: int) -> int:
    """An episode's first action by round robin on the start state's counts (5.6 listing).

    ``Qsn = sum(k(s,:)) + 1; i = mod(Qsn − 1, Na) + 1``: with 0-based actions, Σₐ n(s₀, a) mod A,
    so the episodes that begin in s₀ cycle through its actions whatever the rule would pick.
    """
    return sum(agent.visits(state)) % agent.n_actions


RuleName = Literal["egreedy", "ucb", "eta-ucb"]  # the rules a scenario file or --rule may name
RULE_NAMES: tuple[str, ...] = get_args(RuleName)

_RULES: dict[str, type] = {"egreedy": EpsilonGreedy, "ucb": UCB, "eta-ucb": EtaUCB, "greedy": Greedy}


def make_rule(name: str, *, rr: int = 0, **params: Any) -> Any:
    """Build a selection rule by name.

    Names: "egreedy" (epsilon=0.2), "ucb" (c=2, clock="global"), "eta-ucb" (eta=4), "greedy";
    ``rr > 0`` puts round robin in front.

    Raises:
        InputError: unknown name or parameter, or a parameter out of range.
    """
    if name not in _RULES:
        raise InputError(f"selection rule: unknown name {name!r} (choose from {', '.join(_RULES)})")
    if int(rr) != rr or rr < 0:
        raise InputError(f"selection rule: rr must be an integer ≥ 0, got {rr}")
    try:
        rule = _RULES[name](**params)
    except TypeError:
        raise InputError(f"selection rule {name!r}: unknown parameter in {sorted(params)}") from None
    return RoundRobin(rule, int(rr)) if rr else rule


def rule_for(name: str, *, epsilon: float, eta: int) -> Any:
    """The rule ``name`` with an experiment's parameters: ε for ε-greedy (3.9.1), η for η-UCB (2.20).

    Other rules (UCB of the 5.6 listing, greedy) take neither and keep their defaults.

    Raises:
        InputError: unknown name, or ε / η out of range.
    """
    if name == "egreedy":
        return make_rule(name, epsilon=epsilon)
    if name == "eta-ucb":
        return make_rule(name, eta=eta)
    return make_rule(name)
