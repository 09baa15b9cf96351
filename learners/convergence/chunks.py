"""Epochs of the lockstep bandit runs as independent tasks (chunks of epochs).

Epoch x of a run with root seed s always plays with child seed x of s, whatever epochs run
beside it (see :class:`~learners.convergence.lockstep.EpochBandits`), so a run of X epochs can be
cut into chunks of :data:`CHUNK` epochs, each played on its own (any process, any machine) and
joined in epoch order, with results identical to one lockstep run. The chunk size is fixed,
never derived from the number of workers.

Task functions take ``(arg, seeds)``, ``seeds`` being the chunk's per-epoch seed sequences,
and return plain arrays.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from learners.convergence.kpath import reach_and_share
from learners.convergence.lockstep import BanditSetting, check_epochs
from learners.convergence.stopping import StopRun, run_stopping
from learners.seeding import SeedLike, child_seeds

CHUNK = 100  # [epochs] per task

StopArg = tuple[tuple[float, ...], tuple[float, ...], int, float, int, int]  # means, sds, rr, δ, T, min
ReachArg = tuple[tuple[float, ...], tuple[float, ...], int, int, float, int, str]  # +eta, variances


def epoch_chunks(seed: SeedLike, epochs: int, size: int = CHUNK) -> list[list[np.random.SeedSequence]]:
    """The per-epoch seeds of ``epochs`` epochs of ``seed``, cut into chunks of ``size``."""
    seeds = child_seeds(seed, check_epochs(epochs))
    return [seeds[a:a + size] for a in range(0, epochs, size)]


def stop_chunk(arg: StopArg, seeds: Sequence[np.random.SeedSequence]) -> dict[str, np.ndarray]:
    """Task: one chunk of epochs of the stopping rule (2.14–2.15)."""
    means, sds, rr, delta, horizon, min_samples = arg
    run = run_stopping(BanditSetting.of(means, sds), epochs=len(seeds), seed=list(seeds), rr=rr,
                       delta=delta, horizon=horizon, min_samples=min_samples)
    return {"t_x": run.t_x, "action_x": run.action_x, "t_break": run.t_break,
            "action_break": run.action_break}


def join_stop(parts: Sequence[dict[str, np.ndarray]], setting: BanditSetting, horizon: int) -> StopRun:
    """The chunks of one setting, in epoch order, as one :class:`StopRun`."""
    cat = {k: np.concatenate([p[k] for p in parts]) for k in ("t_x", "action_x", "t_break", "action_break")}
    return StopRun(cat["t_x"], cat["action_x"], cat["t_break"], cat["action_break"], setting.best, horizon)


def reach_chunk(arg: ReachArg, seeds: Sequence[np.random.SeedSequence]) -> dict[str, np.ndarray]:
    """Task: one chunk of epochs of plays until P21 (2.20.1) ≥ 1 − δ, and the share on a*."""
    means, sds, eta, rr, delta, horizon, variances = arg
    reach, share = reach_and_share(BanditSetting.of(means, sds), eta=eta, epochs=len(seeds), seed=list(seeds),
                                   rr=rr, delta=delta, horizon=horizon, variances=variances)  # type: ignore[arg-type]
    return {"reach": reach, "share": share}
