"""Many independent epochs of an A-armed normal bandit, played in lockstep (vectorised).

The play loop of thesis section 2.14: round robin for RR cycles, then UCB (2.6.5) with
Û_t(a) = √(2 log t / k(t, a)); optionally η-UCB (2.20): every η-th play the gradient rule
(2.20.3 population variances / 2.20.4 sample variances) picks between the top two by sample
mean. Rewards r_t = Q^σ(a_t)·R(t, a_t) + Q*(a_t) with R standard normal; epoch x draws R from
its own generator (``SeedSequence.spawn``), so an epoch's path does not depend on how many
epochs run beside it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from learners.convergence.eta_ucb import gradient_choices
from learners.convergence.p21 import top_two
from learners.convergence.stats import RunningStats
from learners.errors import InputError
from learners.seeding import SeedLike, generators

Variances = Literal["population", "sample"]
EpochSeeds = SeedLike | Sequence[np.random.SeedSequence]
_BLOCK = 256
MAX_HORIZON = 10_000_000  # plays per epoch: per-play arrays and the play loop stay within memory and hours
MAX_EPOCHS = 1_000_000  # epochs of one run: their seed sequences and per-epoch arrays stay in memory
_LIMIT = 1e50  # largest |mean| and standard deviation (and 1/smallest) accepted


def check_epochs(epochs: int) -> int:
    """X must be in [1, MAX_EPOCHS]; raise InputError otherwise."""
    if not 1 <= epochs <= MAX_EPOCHS:
        raise InputError(f"--epochs: must be in [1, {MAX_EPOCHS}], got {epochs}")
    return epochs


def check_round_robin(rr: int, horizon: int, n_actions: int, horizon_option: str = "--horizon") -> None:
    """RR ≥ 1 cycles must fit in T ≤ MAX_HORIZON plays; InputError naming ``horizon_option`` otherwise."""
    if rr < 1:
        raise InputError(f"--rr: round robin cycles must be ≥ 1, got {rr}")
    if horizon < rr * n_actions:
        raise InputError(f"{horizon_option}: must be ≥ RR·A = {rr * n_actions}, got {horizon}")
    if horizon > MAX_HORIZON:
        raise InputError(f"{horizon_option}: at most {MAX_HORIZON} plays (per-play arrays), got {horizon}")


@dataclass(frozen=True)
class BanditSetting:
    """Population means Q*(a) and reward standard deviations Q^σ(a) = √V(a)."""

    means: tuple[float, ...]
    sds: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.means) < 2:
            raise InputError(f"--means: need at least two actions, got {len(self.means)}")
        if len(self.sds) != len(self.means):
            raise InputError(f"--sds: {len(self.sds)} values for {len(self.means)} means")
        if not all(np.isfinite(self.means)):
            raise InputError(f"--means: must be finite, got {list(self.means)}")
        if not all(np.isfinite(s) and s > 0 for s in self.sds):
            raise InputError(f"--sds: every standard deviation must be > 0, got {list(self.sds)}")
        # squares and differences of these enter P21 (2.10.2) and k* (2.19.6): keep them finite
        if not all(abs(m) <= _LIMIT for m in self.means):
            raise InputError(f"--means: each |mean| must be ≤ {_LIMIT:g}, got {list(self.means)}")
        if not all(1 / _LIMIT <= s <= _LIMIT for s in self.sds):
            raise InputError(f"--sds: each standard deviation must be in [{1 / _LIMIT:g}, {_LIMIT:g}], "
                             f"got {list(self.sds)}")

    @classmethod
    def of(cls, means: Sequence[float], sds: Sequence[float]) -> BanditSetting:
        """Build from any sequences (validated)."""
        return cls(tuple(float(m) for m in means), tuple(float(s) for s in sds))

    @property
    def variances(self) -> np.ndarray:
        """V(a) = Q^σ(a)²."""
        return np.asarray(self.sds) ** 2

    @property
    def order(self) -> np.ndarray:
        """a*: actions by descending population mean (stable)."""
        return np.argsort(-np.asarray(self.means), kind="stable")

    @property
    def best(self) -> int:
        """The action of maximum population mean."""
        return int(self.order[0])


class EpochBandits:
    """X epochs of one bandit setting sharing the play counter t."""

    def __init__(self, setting: BanditSetting, epochs: int, seed: EpochSeeds) -> None:
        """``seed``: a root seed (epoch x gets its child x) or one seed sequence per epoch.

        Passing ``child_seeds(root, X)[a:b]`` for ``epochs = b − a`` plays exactly epochs a..b−1
        of the root seed's run, so epochs can be split into chunks without changing a result.
        """
        check_epochs(epochs)
        self.setting = setting
        self.n_actions = len(setting.means)
        self.epochs = epochs
        self.stats = RunningStats((epochs, self.n_actions))
        self.t = 0
        self._means = np.asarray(setting.means)
        self._sds = np.asarray(setting.sds)
        if not isinstance(seed, Sequence):
            self._rngs = generators(seed, epochs)
        else:
            if len(seed) != epochs:
                raise ValueError(f"{len(seed)} epoch seeds for {epochs} epochs")
            self._rngs = [np.random.default_rng(s) for s in seed]
        self._noise = np.empty((epochs, _BLOCK, self.n_actions))

    def select(self, rows: np.ndarray, rr: int, eta: int = 0,
               variances: Variances = "sample") -> np.ndarray:
        """Actions for play t + 1 of the epochs ``rows``: round robin, UCB or the η rule."""
        t = self.t + 1
        n = len(rows)
        if t <= rr * self.n_actions:
            return np.full(n, (t - 1) % self.n_actions, dtype=np.int64)
        k = self.stats.count[rows]
        q = self.stats.mean[rows]
        with np.errstate(divide="ignore"):
            ucb = q + np.sqrt(2.0 * np.log(max(t - 1, 1)) / k)
        ucb = np.where(k == 0, np.inf, ucb)
        actions = np.argmax(ucb, axis=1)
        if eta > 0 and (t - 1) % eta == 0:
            actions = self._gradient(rows, q, k, variances)
        return actions

    def _gradient(self, rows: np.ndarray, q: np.ndarray, k: np.ndarray, variances: Variances) -> np.ndarray:
        order = np.argsort(-q, axis=1, kind="stable")
        d1, d2 = order[:, 0], order[:, 1]
        idx = np.arange(len(rows))
        if variances == "population":
            var = np.broadcast_to(self.setting.variances, q.shape)
        else:
            var = self.stats.variance()[rows]
        choice = gradient_choices(var[idx, d1], k[idx, d1], var[idx, d2], k[idx, d2])
        return np.where(choice == 0, d1, d2)

    def play(self, rows: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Play ``actions`` in epochs ``rows`` (t advances by one for all epochs).

        Returns the rewards and ΔQ*_t = |r_t − Q_{t−1}(a_t)| / k(t, a_t) of eq. (2.14.1).
        """
        j = self.t % _BLOCK
        if j == 0:
            for x, rng in enumerate(self._rngs):
                self._noise[x] = rng.standard_normal((_BLOCK, self.n_actions))
        self.t += 1
        rewards = self._means[actions] + self._sds[actions] * self._noise[rows, j, actions]
        old = self.stats.mean[rows, actions]
        self.stats.push_many((rows, actions), rewards)
        return rewards, np.abs(rewards - old) / self.stats.count[rows, actions]

    def top_two(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """d_t(1), d_t(2): the actions of the largest and second largest sample mean."""
        return top_two(self.stats.mean[rows])
