"""k paths of UCB and η-UCB, thesis section 2.20 (Figures 2.20.1–2.20.2), and their statistics.

The thesis judges η-UCB on one seeded path; :func:`plays_to_reach` gives the distribution over
many epochs of the plays needed until P21 with population values (2.20.1) reaches 1 − δ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from learners.convergence.lockstep import (
    BanditSetting,
    EpochBandits,
    EpochSeeds,
    Variances,
    check_round_robin,
)
from learners.convergence.p21 import p21
from learners.convergence.sampling import check_delta
from learners.errors import InputError
from learners.seeding import SeedLike


@dataclass(frozen=True)
class KPath:
    """One epoch's counts under (η-)UCB (Figures 2.20.1 and 2.20.2).

    Attributes:
        k: (T, A) counts after each play.
        p21_population: P21 (2.20.1) with population ΔQ and V of the true top two, after each play.
        p21_sample: P21 of the top two sample means with sample variances (nan where k < 2).
        t_reach: first t with p21_population ≥ 1 − δ (0 if none by the horizon).
    """

    k: np.ndarray
    p21_population: np.ndarray
    p21_sample: np.ndarray
    t_reach: int


def _population_p21(setting: BanditSetting, counts: np.ndarray) -> np.ndarray:
    """P21 of eq. (2.20.1): Φ(ΔQ / √(V(a*(1))/k₁ + V(a*(2))/k₂)) for (..., A) counts."""
    a1, a2 = setting.order[0], setting.order[1]
    v = setting.variances
    dq = setting.means[a1] - setting.means[a2]
    with np.errstate(divide="ignore"):
        sd = np.sqrt(v[a1] / counts[..., a1] + v[a2] / counts[..., a2])
        return ndtr(dq / sd)


def k_path(setting: BanditSetting, *, eta: int, seed: SeedLike, rr: int = 2, delta: float = 0.05,
           horizon: int = 1000, variances: Variances = "sample") -> KPath:
    """Play one epoch of η-UCB (η = 0: plain UCB) to the horizon, recording the k path."""
    check_eta_options(eta, rr, delta, horizon, len(setting.means))
    game = EpochBandits(setting, 1, seed)
    row = np.zeros(1, dtype=np.int64)
    ks = np.zeros((horizon, len(setting.means)), dtype=np.int64)
    ps = np.full(horizon, np.nan)
    for t in range(horizon):
        game.play(row, game.select(row, rr, eta, variances))
        ks[t] = game.stats.count[0]
        d1, d2 = game.top_two(row)
        vm = game.stats.variance_of_mean()[0]
        ps[t] = p21(game.stats.mean[0, d1[0]], vm[d1[0]], game.stats.mean[0, d2[0]], vm[d2[0]])
    pp = _population_p21(setting, ks)
    reached = np.flatnonzero(pp >= 1 - delta)
    return KPath(ks, pp, ps, int(reached[0] + 1) if reached.size else 0)


def plays_to_reach(setting: BanditSetting, *, eta: int, epochs: int, seed: SeedLike, rr: int = 2,
                   delta: float = 0.05, horizon: int = 5000,
                   variances: Variances = "sample") -> np.ndarray:
    """Plays each of ``epochs`` epochs needs until P21 (2.20.1) ≥ 1 − δ (0: not by the horizon)."""
    return reach_and_share(setting, eta=eta, epochs=epochs, seed=seed, rr=rr, delta=delta,
                           horizon=horizon, variances=variances)[0]


def reach_and_share(setting: BanditSetting, *, eta: int, epochs: int, seed: EpochSeeds, rr: int = 2,
                    delta: float = 0.05, horizon: int = 5000,
                    variances: Variances = "sample") -> tuple[np.ndarray, np.ndarray]:
    """:func:`plays_to_reach` and the share of those plays spent on the true best action.

    The share shows the price of confidence: a rule that reaches P21 sooner by sampling the
    second action more earns less reward on the way.
    """
    check_eta_options(eta, rr, delta, horizon, len(setting.means))
    game = EpochBandits(setting, epochs, seed)
    reach = np.zeros(epochs, dtype=np.int64)
    share = np.full(epochs, np.nan)
    best = setting.best
    active = np.arange(epochs)
    for t in range(1, horizon + 1):
        game.play(active, game.select(active, rr, eta, variances))
        counts = game.stats.count[active]
        done = _population_p21(setting, counts) >= 1 - delta
        reach[active[done]] = t
        share[active[done]] = counts[done, best] / t
        active = active[~done]
        if active.size == 0:
            break
    return reach, share


def check_eta_options(eta: int, rr: int, delta: float, horizon: int, n_actions: int,
                      horizon_option: str = "--horizon") -> None:
    """InputError (one line) for options η-UCB cannot play with (``horizon_option`` names T's option)."""
    check_delta(delta)
    if eta < 0:
        raise InputError(f"--eta: must be ≥ 0 (0 is plain UCB), got {eta}")
    check_round_robin(rr, horizon, n_actions, horizon_option)
