"""Runs of the PMSMMPM stopping rule (thesis 2.14–2.15) as chunk tasks of epochs on an executor.

:class:`StopRuns` keeps one run per setting for the thesis tables (tables share rows);
:func:`custom_stop` is the table for a setting of one's own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from sim.report import ComparisonTable
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from learners.convergence.stopping import StopRun

Key = tuple[tuple[float, ...], tuple[float, ...], int]  # (means, variances, RR)
Need = tuple[tuple[float, ...], tuple[float, ...], int, int]  # (means, variances, RR, epochs)
Job = tuple[tuple[float, ...], tuple[float, ...], int, int]  # (means, sds, RR, epochs)


class StopRuns:
    """Runs of the stopping rule keyed by setting (tables share rows), for one seed.

    Epochs run as chunk tasks (:mod:`learners.convergence.chunks`) on ``runner``'s executor;
    the results equal one lockstep run of all epochs.
    """

    def __init__(self, seed: int, delta: float, horizon: int, min_samples: int,
                 rr: int | None = None, runner: Runner | None = None) -> None:
        self.seed, self.delta, self.horizon, self.min_samples = seed, delta, horizon, min_samples
        self.rr = rr  # overrides the thesis's RR except where a table varies it
        self.runner = runner or Runner()
        self._runs: dict[Key, StopRun] = {}

    def prefetch(self, needs: Sequence[Need]) -> None:
        """Play every (means, variances, RR, epochs) needed at once: one batch of chunk tasks."""
        most: dict[Key, int] = {}
        for means, variances, rr, epochs in needs:
            most[(means, variances, rr)] = max(most.get((means, variances, rr), 0), epochs)
        todo = {k: e for k, e in most.items()
                if k not in self._runs or self._runs[k].t_x.size < e}
        jobs: list[Job] = [(means, tuple(math.sqrt(v) for v in variances), rr, epochs)
                           for (means, variances, rr), epochs in todo.items()]
        played = play_stopping(jobs, self.seed, self.delta, self.horizon, self.min_samples, self.runner)
        self._runs.update(zip(todo, played, strict=True))

    def get(self, means: tuple[float, ...], variances: tuple[float, ...], rr: int, epochs: int) -> StopRun:
        """The run for this setting with at least ``epochs`` epochs (the first ``epochs`` kept)."""
        from learners.convergence.stopping import StopRun

        self.prefetch([(means, variances, rr, epochs)])
        r = self._runs[(means, variances, rr)]
        return StopRun(r.t_x[:epochs], r.action_x[:epochs], r.t_break[:epochs], r.action_break[:epochs],
                       r.best, r.horizon)


def play_stopping(jobs: Sequence[Job], seed: int, delta: float, horizon: int, min_samples: int,
                  runner: Runner) -> list[StopRun]:
    """One StopRun per (means, sds, RR, epochs) job, every job's epochs as chunk tasks on ``runner``."""
    from learners.convergence.chunks import epoch_chunks, join_stop, stop_chunk
    from learners.convergence.lockstep import BanditSetting
    from learners.convergence.stopping import check_options

    args, seeds, owners = [], [], []
    for j, (means, sds, rr, epochs) in enumerate(jobs):
        BanditSetting.of(means, sds)
        check_options(rr, delta, horizon, min_samples, len(means))
        for chunk in epoch_chunks(seed, epochs):
            args.append((tuple(means), tuple(sds), rr, delta, horizon, min_samples))
            seeds.append(chunk)
            owners.append(j)
    results = runner.map(stop_chunk, args, seeds=seeds, desc="stopping rule (chunks of epochs)")
    parts = [[r for r, o in zip(results, owners, strict=True) if o == j] for j in range(len(jobs))]
    return [join_stop(part, BanditSetting.of(m, s), horizon)
            for part, (m, s, _, _) in zip(parts, jobs, strict=True)]


def custom_stop(means: Sequence[float], sds: Sequence[float] | None, rr: int | None, epochs: int,
                seed: int, delta: float, horizon: int, min_samples: int,
                runner: Runner | None = None) -> ComparisonTable:
    """The stopping-rule statistics for a setting of one's own (no thesis values; sds default 1, RR 5)."""
    from learners.convergence.lockstep import BanditSetting
    from learners.convergence.sampling import optimal_for_means
    from learners.convergence.stopping import summarise

    setting = BanditSetting.of(means, [1.0] * len(means) if sds is None else sds)
    rr = rr or 5
    run = play_stopping([(setting.means, setting.sds, rr, epochs)], seed, delta, horizon, min_samples,
                        runner or Runner())[0]
    s = summarise(run, seed=seed)
    table = ComparisonTable(f"PMSMMPM stopping rule: Q*={setting.means}, σ={setting.sds}, RR={rr}, "
                            f"X={epochs}, δ={delta:g}", digits=1, columns=("column", ""))
    k_star = optimal_for_means(list(setting.means), list(setting.variances), delta).k
    for name, value in (("optx [%]", s.optx), ("optT [%]", s.optT), ("μ(t_x)", s.mean_tx),
                        ("sdm(t_x)", s.sdm_tx), ("k* (2.19.8)", k_star), ("median(t_x)", s.median_tx),
                        ("std(median(t_x))", s.sd_median_tx), ("epochs not stopped by T", float(s.censored))):
        table.add(name, "", None, value)
    return table
