"""Tables 2.15.1–2.17.3, the trends of sections 2.16–2.17 and Figure 2.15.1: thesis beside ours."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sim.bandit_reports.stopping import StopRuns
from sim.report import Comparison, ComparisonTable
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from learners.convergence.stopping import StopSummary
    from learners.convergence.thesis import StopRow


def _row_plan(key: str, row: StopRow, runs: StopRuns, epochs: int) -> tuple[int, int]:
    """X and RR of one table row (Table 2.15.1 scales its X by epochs / 500)."""
    x = max(2, round(row.epochs * epochs / 500)) if key == "2.15.1" else epochs
    return x, row.rr if runs.rr is None or key == "2.16.1" else runs.rr


def _noise_tol(a: float, b: float, floor: float = 1.0) -> float:
    """Three standard errors of a difference of two independent estimates (at least ``floor``)."""
    return max(floor, 3.0 * math.hypot(a, b)) if math.isfinite(a) and math.isfinite(b) else floor


def _share_tol(percent: float, epochs: int, thesis_epochs: int) -> float:
    """5 points (the acceptance at the thesis's X); below its X, three binomial standard errors."""
    if epochs >= thesis_epochs:
        return 5.0
    p = min(max(percent / 100.0, 0.01), 0.99)
    return max(5.0, 300.0 * math.sqrt(p * (1 - p) * (1 / epochs + 1 / thesis_epochs)))


def stop_table(key: str, runs: StopRuns, epochs: int) -> tuple[ComparisonTable, list[StopSummary]]:
    """One of Tables 2.15.1–2.17.3, thesis beside ours; also returns our summaries per row."""
    from learners.convergence import thesis
    from learners.convergence.sampling import optimal_for_means
    from learners.convergence.stopping import summarise

    table = ComparisonTable(f"Table {key}: PMSMMPM stopping rule, δ = {runs.delta:g}", digits=1,
                            columns=("row", "column"))
    sums = []
    for row in thesis.STOP_TABLES[key]:
        x, rr = _row_plan(key, row, runs, epochs)
        s = summarise(runs.get(row.means, row.variances, rr, x), seed=runs.seed)
        sums.append(s)
        params = f"Q*={row.means}, V={row.variances}, RR={rr}, X={x}"
        k_star = optimal_for_means(list(row.means), list(row.variances), runs.delta).k
        table.add(row.label, f"optx [%] ({params})", row.optx, s.optx, _share_tol(row.optx, x, row.epochs),
                  note="tolerance: 5 points, wider for small X (3 binomial standard errors)")
        table.add(row.label, "optT [%]", row.optT, s.optT, _share_tol(row.optT, x, row.epochs),
                  note="top action where P21 > 1 − δ first (the thesis loop's break)")
        table.add(row.label, "μ(t_x)", row.mean_tx, s.mean_tx, _noise_tol(row.sdm_tx, s.sdm_tx),
                  note="tolerance: 3 standard errors of the difference")
        table.add(row.label, "sdm(t_x)", row.sdm_tx, s.sdm_tx)
        table.add(row.label, "k* (2.19.8)", row.k_star, round(k_star, 1), 0.5,
                  note="formula at this δ" + ("" if abs(k_star - row.k_star) <= 0.5
                                             else "; the thesis column does not follow (2.19.8)"))
        table.add(row.label, "median(t_x)", row.median_tx, s.median_tx,
                  _noise_tol(row.sd_median_tx, s.sd_median_tx))
        table.add(row.label, "std(median(t_x))", row.sd_median_tx, s.sd_median_tx,
                  note="ours by bootstrap")
        if s.censored:
            table.notes.append(f"{row.label}: {s.censored} of {s.epochs} epochs did not stop by "
                               f"T = {runs.horizon} (left out of μ and the median, counted wrong in optx)")
    table.notes.append("Epochs: round robin for RR cycles, then UCB; t_x = first t ≥ RR·A with "
                       "PMSMMPM > 1 − δ. Thesis rows are single stochastic runs; μ(t_x) is heavy-tailed "
                       f"(our T = {runs.horizon}; the thesis does not state its T).")
    table.notes.append("k*: the thesis column does not follow (2.19.8) at one δ: thesis/formula is "
                       "26/10.8 for ΔQ = 1 but 38/43.3 for ΔQ = 0.5 and 44/173.2 for ΔQ = 0.25.")
    return table, sums


def _trend(name: str, thesis_text: str, values: list[float], ok: bool, unit: str = "",
           note: str = "") -> Comparison:
    shown = " → ".join(f"{v:.1f}" for v in values)
    return Comparison(name, "", thesis_text, shown + unit, verdict=ok, note=note)


def trend_table(sums: dict[str, list[StopSummary]]) -> ComparisonTable:
    """The trends sections 2.16–2.17 report, judged on our numbers."""
    table = ComparisonTable("Sections 2.16–2.17: trends of the stopping rule", columns=("trend", ""))
    if "2.16.1" in sums:
        v = [s.optx for s in sums["2.16.1"]]
        table.rows.append(_trend("optx rises with RR = 2..5", "rises (88 → 97)", v,
                                 v[-1] > v[0] and all(b >= a - 1 for a, b in zip(v, v[1:], strict=False))))
    for key, what, thesis_text, sign in (("2.17.1", "μ(t_x) grows as ΔQ shrinks", "28.6 → 58.1 → 97.6", 1),
                                         ("2.17.2", "μ(t_x) falls as V(1) falls", "28.6 → 27.6 → 26.9", -1),
                                         ("2.17.3", "μ(t_x) falls as V(2) falls", "28.6 → 21.9 → 19.6", -1)):
        if key in sums:
            v = [s.mean_tx for s in sums[key]]
            sdm = max(s.sdm_tx for s in sums[key])
            ok = all(sign * (b - a) > 0 for a, b in zip(v, v[1:], strict=False))
            note = f"our sdm ≈ {sdm:.1f}" + ("" if ok else "; the change is within noise here")
            table.rows.append(_trend(what, thesis_text, v, ok, note=note))
    every = [s.optx for ss in sums.values() for s in ss]
    table.rows.append(_trend("optx over 90 % in all rows", "over 90 %", [min(every)], min(every) > 90,
                             " (lowest)"))
    return table


def fig_2_15_1(runs: StopRuns, epochs: int, out: Path) -> tuple[ComparisonTable, Path]:
    """Figure 2.15.1: histogram of t_x with RR = 3."""
    from learners.convergence import thesis
    from sim.figures import convergence as figs

    rr = thesis.FIG_2_15_1.rr
    run = runs.get((4.0, 3.5, 2.0), (1.0, 1.0, 1.0), rr, epochs)
    first = int(np.sum(run.t_x == rr * 3))
    beyond = int(np.sum((run.t_x > 200) | (run.t_x == 0)))
    scale = epochs / 500
    table = ComparisonTable(f"Figure 2.15.1: plays to convergence, RR = {rr}, X = {epochs}", digits=0,
                            columns=("count", ""))
    table.add(f"epochs stopping at t = {rr * 3} = RR·A", "", thesis.FIG_2_15_1.at_first * scale, first,
              3 * math.sqrt(max(first, 1)), note="thesis scaled to X; tolerance 3√n")
    table.add("epochs beyond t = 200 (or never)", "", thesis.FIG_2_15_1.beyond_200 * scale, beyond,
              3 * math.sqrt(20 * scale), note="thesis: 'over 20' (scaled to X); heavy tail")
    path = figs.tx_histogram(run.t_x, out / "fig_2_15_1.png",
                             title=f"Figure 2.15.1: t_x, RR = {rr}, X = {epochs}")
    return table, path


def stop_report(seed: int, out: Path, epochs: int, delta: float = 0.05, horizon: int = 2000,
                min_samples: int = 2, keys: tuple[str, ...] | None = None,
                rr: int | None = None,
                runner: Runner | None = None) -> tuple[list[ComparisonTable], list[Path]]:
    """Tables 2.15.1–2.17.3, the trend checks and Figure 2.15.1 (epochs as tasks on ``runner``)."""
    from learners.convergence import thesis

    runs = StopRuns(seed, delta, horizon, min_samples, rr, runner)
    keys = keys or tuple(thesis.STOP_TABLES)
    plans = [(row, *_row_plan(key, row, runs, epochs)) for key in keys for row in thesis.STOP_TABLES[key]]
    needs = [(row.means, row.variances, rr, x) for row, x, rr in plans]
    runs.prefetch([*needs, ((4.0, 3.5, 2.0), (1.0, 1.0, 1.0), thesis.FIG_2_15_1.rr, epochs)])
    tables: list[ComparisonTable] = []
    sums: dict[str, list[StopSummary]] = {}
    for key in keys:
        table, sums[key] = stop_table(key, runs, epochs)
        tables.append(table)
    tables.append(trend_table(sums))
    fig_table, path = fig_2_15_1(runs, epochs, out)
    tables.append(fig_table)
    return tables, [path]
