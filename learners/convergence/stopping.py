"""The PMSMMPM stopping rule with round robin starts, thesis sections 2.14–2.17.

Each epoch plays round robin for RR cycles, then UCB; t_x is the first play t ≥ RR·A with
PMSMMPM (2.9.5), computed from sample means and s²_μ = s²/k, above 1 − δ (2.15.1). The action
chosen at t_x is the one of top sample mean. Epochs run in lockstep (vectorised); PMSMMPM, a
quadrature, is only evaluated where the closed-form P21 of the top two already exceeds 1 − δ,
because PMSMMPM ≤ P21 (a product of cdfs is at most one of them).

The thesis's code also breaks its play loop at the first t with P21 > 1 − δ (its ``PQs(2)``
test); the action of top sample mean there is what its optT column measures, so it is recorded
as ``action_break``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from learners.convergence.lockstep import BanditSetting, EpochBandits, EpochSeeds, check_round_robin
from learners.convergence.p21 import p21
from learners.convergence.pmsmmpm import pmsmmpm
from learners.convergence.sampling import check_delta
from learners.errors import InputError
from learners.seeding import SeedLike, generator


@dataclass(frozen=True)
class StopRun:
    """Per-epoch outcome of the stopping rule (arrays of length X).

    Attributes:
        t_x: plays to convergence (0 where the epoch did not converge by the horizon).
        action_x: action of top sample mean at t_x (-1 where not converged).
        t_break: first t ≥ RR·A with P21 > 1 − δ (the thesis loop's break), horizon if none.
        action_break: action of top sample mean at t_break.
        best: the true best action a*.
        horizon: T, the most plays an epoch may take.
    """

    t_x: np.ndarray
    action_x: np.ndarray
    t_break: np.ndarray
    action_break: np.ndarray
    best: int
    horizon: int

    @property
    def converged(self) -> np.ndarray:
        """Epochs that reached PMSMMPM > 1 − δ by the horizon."""
        return self.t_x > 0

    @property
    def correct(self) -> np.ndarray:
        """Epochs whose action at t_x is the true best."""
        return self.action_x == self.best


@dataclass(frozen=True)
class StopSummary:
    """The columns of Tables 2.15.1–2.17.3 (percentages in %, plays in plays)."""

    optx: float
    optT: float
    mean_tx: float
    sdm_tx: float
    median_tx: float
    sd_median_tx: float
    censored: int
    epochs: int


def check_options(rr: int, delta: float, horizon: int, min_samples: int, n_actions: int) -> None:
    """InputError (one line) for options the stopping rule cannot play with."""
    check_delta(delta)
    check_round_robin(rr, horizon, n_actions)
    if min_samples < 2:
        raise InputError(f"--min-samples: a sample variance needs ≥ 2 samples, got {min_samples}")


def run_stopping(setting: BanditSetting, *, epochs: int, seed: EpochSeeds, rr: int = 5,
                 delta: float = 0.05, horizon: int = 2000, min_samples: int = 2) -> StopRun:
    """Play ``epochs`` epochs of the section 2.14 algorithm until each stops (or reaches T).

    ``min_samples`` is the section 2.13 safeguard: no stop before every action has that many
    plays (2 is the least a sample variance allows; the thesis relies on RR instead).
    """
    n_actions = len(setting.means)
    check_options(rr, delta, horizon, min_samples, n_actions)
    game = EpochBandits(setting, epochs, seed)
    t_x = np.zeros(epochs, dtype=np.int64)
    action_x = np.full(epochs, -1, dtype=np.int64)
    t_break = np.zeros(epochs, dtype=np.int64)
    action_break = np.full(epochs, -1, dtype=np.int64)
    active = np.arange(epochs)
    for t in range(1, horizon + 1):
        game.play(active, game.select(active, rr))
        if t < rr * n_actions:
            continue
        d1, d2, p = _top_p21(game, active)
        fresh = (t_break[active] == 0) & (p > 1 - delta)
        t_break[active[fresh]], action_break[active[fresh]] = t, d1[fresh]
        done = _pmsmmpm_passes(game, active, p, delta, min_samples)
        t_x[active[done]], action_x[active[done]] = t, d1[done]
        active = active[~done]
        if active.size == 0:
            break
    if active.size:
        still = t_break[active] == 0
        last = game.stats.mean[active].argmax(axis=1)
        t_break[active[still]], action_break[active[still]] = horizon, last[still]
    return StopRun(t_x, action_x, t_break, action_break, setting.best, horizon)


def _top_p21(game: EpochBandits, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d1, d2 = game.top_two(rows)
    q, vm = game.stats.mean[rows], game.stats.variance_of_mean()[rows]
    idx = np.arange(len(rows))
    p = p21(q[idx, d1], vm[idx, d1], q[idx, d2], vm[idx, d2])
    return d1, d2, np.nan_to_num(p, nan=0.0)


def _pmsmmpm_passes(game: EpochBandits, rows: np.ndarray, p: np.ndarray, delta: float,
                    min_samples: int) -> np.ndarray:
    """Rows where PMSMMPM > 1 − δ; only rows with P21 > 1 − δ are integrated."""
    done = np.zeros(len(rows), dtype=bool)
    ready = (p > 1 - delta) & np.all(game.stats.count[rows] >= min_samples, axis=1)
    vm = game.stats.variance_of_mean()
    for i in np.flatnonzero(ready):
        x = rows[i]
        done[i] = pmsmmpm(game.stats.mean[x].tolist(), np.sqrt(vm[x]).tolist()) > 1 - delta
    return done


def summarise(run: StopRun, seed: SeedLike = 0, boot: int = 400) -> StopSummary:
    """Tables 2.15–2.17 columns from a run.

    optx: % epochs whose action at t_x is a* (unconverged epochs count as wrong); optT: % whose
    action where the thesis loop breaks is a*; μ(t_x), sdm = sd/√n and the median over
    converged epochs; std(median) by a seeded bootstrap (``boot`` resamples).
    """
    tx = run.t_x[run.converged].astype(np.float64)
    n = tx.size
    epochs = run.t_x.size
    mean = float(tx.mean()) if n else float("nan")
    sdm = float(tx.std(ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    median = float(np.median(tx)) if n else float("nan")
    if n > 1:
        picks = generator(seed).integers(0, n, size=(boot, n))
        sd_median = float(np.median(tx[picks], axis=1).std(ddof=1))
    else:
        sd_median = float("nan")
    return StopSummary(
        optx=100.0 * float(np.mean(run.correct)), optT=100.0 * float(np.mean(run.action_break == run.best)),
        mean_tx=mean, sdm_tx=sdm, median_tx=median, sd_median_tx=sd_median,
        censored=int(epochs - n), epochs=epochs)


@dataclass(frozen=True)
class Trace:
    """One epoch of the stopping rule played to the horizon (Figures 2.14.1 and 2.14.2).

    Attributes:
        pmsmmpm: PMSMMPM after each play t = 1..T (nan before RR·A).
        p21: P21 of the top two sample means after each play (nan before RR·A).
        dq_star: ΔQ*_t of eq. (2.14.1), the absolute successive difference.
        actions: the action played at each t.
        t_x: the first t ≥ RR·A with PMSMMPM > 1 − δ (0 if none).
    """

    pmsmmpm: np.ndarray
    p21: np.ndarray
    dq_star: np.ndarray
    actions: np.ndarray
    t_x: int


def trace_epoch(setting: BanditSetting, *, seed: SeedLike, rr: int = 5, delta: float = 0.05,
                horizon: int = 200, min_samples: int = 2) -> Trace:
    """Play one epoch to the horizon recording PMSMMPM, P21 and ΔQ*_t at every play.

    The epoch is epoch 0 of :func:`run_stopping` with the same seed, so its t_x agrees.
    """
    n_actions = len(setting.means)
    check_options(rr, delta, horizon, min_samples, n_actions)
    game = EpochBandits(setting, 1, seed)
    row = np.zeros(1, dtype=np.int64)
    pm, pp, dq = (np.full(horizon, np.nan) for _ in range(3))
    actions = np.zeros(horizon, dtype=np.int64)
    t_x = 0
    for t in range(1, horizon + 1):
        a = game.select(row, rr)
        _, diff = game.play(row, a)
        actions[t - 1], dq[t - 1] = a[0], diff[0]
        if t < rr * n_actions or np.any(game.stats.count[0] < min_samples):
            continue
        pp[t - 1] = _top_p21(game, row)[2][0]
        vm = game.stats.variance_of_mean()[0]
        pm[t - 1] = pmsmmpm(game.stats.mean[0].tolist(), np.sqrt(vm).tolist())
        if t_x == 0 and pm[t - 1] > 1 - delta:
            t_x = t
    return Trace(pm, pp, dq, actions, t_x)
