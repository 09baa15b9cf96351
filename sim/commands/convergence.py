"""``steer bandit pmsmmpm|stop|trace|kpath``: the convergence statistics of thesis 2.8–2.20.

Each command prints thesis beside ours (the shared report form), writes the Markdown table and
PNG figures under ``--out``. Heavy imports (scipy, matplotlib) happen inside functions.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from sim.commands import common
from sim.executors import add_executor_options
from sim.registry import Benchmark, BenchRow, DemoStep, Reproduction, RunContext
from sim.report import Comparison, ComparisonTable, markdown_grid
from sim.task_store import Runner, command_runner

# ---------------------------------------------------------------- pmsmmpm (2.9.5, Table 2.11.1)


def table_2_11_1() -> ComparisonTable:
    """Table 2.11.1 over the whole line and over the thesis's [-8, 8]."""
    from learners.convergence import thesis
    from learners.convergence.pmsmmpm import pmsmmpm

    m1, m2 = thesis.TABLE_2_11_1_TOP
    sd = thesis.TABLE_2_11_1_SD
    table = ComparisonTable("Table 2.11.1: PMSMMPM (2.9.5) with a third action", digits=8,
                            columns=("Q*(3)", "integration range"))
    for m3, printed in thesis.TABLE_2_11_1:
        means = [m1, m2] if m3 is None else [m1, m2, m3]
        label = "absent" if m3 is None else f"{m3:g}"
        whole = pmsmmpm(means, [sd] * len(means))
        if m3 is None:
            table.add(label, "whole line", printed, whole, 1e-4,
                      note="the thesis printed the closed form Φ(1/√2) (2.10.2) here")
            continue
        cut = pmsmmpm(means, [sd] * len(means), bounds=(-8.0, 8.0))
        table.add(label, "whole line", printed, whole, 1e-4,
                  note="thesis integrated over [-8, 8]: its values are ≈3·10⁻⁵ low")
        table.add(label, "[-8, 8] as the thesis", printed, cut, 5e-6, note="thesis rounded to 5 decimals")
    table.notes = ["Q*(1) = 4, Q*(2) = 3, every σ of a sample mean = 1; scipy.integrate.quad over "
                   "(-∞, ∞). Exact whole-line values: 0.63370205, 0.72875102, 0.75562698, "
                   "0.76024994, 0.76024994 (row 5 = Φ(1/√2), eq. 2.10.2)."]
    return table


def _setting(args: argparse.Namespace):  # noqa: ANN202
    from learners.convergence.engine import BanditSetting

    return BanditSetting.of(args.means, args.sds)


def cmd_pmsmmpm(args: argparse.Namespace) -> int:
    """PMSMMPM and P21 for given means (or Table 2.11.1)."""
    from learners.convergence.p21 import p21
    from learners.convergence.pmsmmpm import pmsmmpm, sort_descending
    from sim.figures import convergence as figs

    out = Path(args.out)
    if args.table_2_11_1:
        table = table_2_11_1()
        common.say(table.markdown())
        common.wrote([table.write(out / "table_2_11_1.md"),
                      figs.components([4, 3, 3], [1, 1, 1], out / "fig_2_11_1_2.png")])
        return 0
    setting = _setting(args)
    order = sort_descending(setting.means)
    m, s = list(setting.means), list(setting.sds)
    table = ComparisonTable("PMSMMPM (2.9.5) and P21 (2.10.2)", digits=8, columns=("quantity", "range"))
    table.add("PMSMMPM", "whole line", None, pmsmmpm(m, s))
    table.add("PMSMMPM", "[-8, 8] as the thesis", None, pmsmmpm(m, s, bounds=(-8.0, 8.0)))
    a1, a2 = order[0], order[1]
    table.add(f"P21 of actions {a1 + 1} and {a2 + 1}", "closed form", None,
              float(p21(m[a1], s[a1] ** 2, m[a2], s[a2] ** 2)))
    table.notes = [f"means {m}, standard deviations of the sample means {s}"]
    common.say(table.markdown())
    common.wrote([table.write(out / "pmsmmpm.md"), figs.components(m, s, out / "fig_2_11_1_2.png")])
    return 0


# ---------------------------------------------------------------- stop (2.14–2.17)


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
        self._runs: dict[tuple, object] = {}

    def prefetch(self, needs: list[tuple[tuple[float, ...], tuple[float, ...], int, int]]) -> None:
        """Play every (means, variances, RR, epochs) needed at once: one batch of chunk tasks."""
        most: dict[tuple, int] = {}
        for means, variances, rr, epochs in needs:
            most[(means, variances, rr)] = max(most.get((means, variances, rr), 0), epochs)
        todo = {k: e for k, e in most.items()
                if k not in self._runs or self._runs[k].t_x.size < e}  # type: ignore[attr-defined]
        jobs = [(means, tuple(math.sqrt(v) for v in variances), rr, epochs)
                for (means, variances, rr), epochs in todo.items()]
        played = play_stopping(jobs, self.seed, self.delta, self.horizon, self.min_samples, self.runner)
        self._runs.update(zip(todo, played, strict=True))

    def get(self, means: tuple[float, ...], variances: tuple[float, ...], rr: int, epochs: int):  # noqa: ANN201
        """The run for this setting with at least ``epochs`` epochs (the first ``epochs`` kept)."""
        from learners.convergence.stopping import StopRun

        self.prefetch([(means, variances, rr, epochs)])
        r = self._runs[(means, variances, rr)]
        return StopRun(r.t_x[:epochs], r.action_x[:epochs], r.t_break[:epochs],  # type: ignore[attr-defined]
                       r.action_break[:epochs], r.best, r.horizon)  # type: ignore[attr-defined]


def play_stopping(jobs: list[tuple[tuple[float, ...], tuple[float, ...], int, int]], seed: int, delta: float,
                  horizon: int, min_samples: int, runner: Runner) -> list:
    """One StopRun per (means, sds, RR, epochs) job, every job's epochs as chunk tasks on ``runner``."""
    from learners.convergence.chunks import epoch_chunks, join_stop, stop_chunk
    from learners.convergence.engine import BanditSetting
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


def _row_plan(key: str, row, runs: StopRuns, epochs: int) -> tuple[int, int]:  # noqa: ANN001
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


def stop_table(key: str, runs: StopRuns, epochs: int) -> tuple[ComparisonTable, list]:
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


def _trend(name: str, thesis_text: str, values: list[float], ok: bool, unit: str = "") -> Comparison:
    shown = " → ".join(f"{v:.1f}" for v in values)
    return Comparison(name, "", thesis_text, shown + unit, verdict=ok)


def trend_table(sums: dict[str, list]) -> ComparisonTable:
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
            row = _trend(what, thesis_text, v, ok)
            table.rows.append(Comparison(row.item, "", row.thesis, row.ours, verdict=ok,
                                         note=f"our sdm ≈ {sdm:.1f}" + ("" if ok else "; the change is "
                                                                        "within noise here")))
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
    tables, sums = [], {}
    for key in keys:
        table, sums[key] = stop_table(key, runs, epochs)
        tables.append(table)
    tables.append(trend_table(sums))
    fig_table, path = fig_2_15_1(runs, epochs, out)
    tables.append(fig_table)
    return tables, [path]


def custom_stop(args: argparse.Namespace, runner: Runner | None = None) -> ComparisonTable:
    """The stopping-rule statistics for a setting of one's own (no thesis values)."""
    from learners.convergence.engine import BanditSetting
    from learners.convergence.sampling import optimal_for_means
    from learners.convergence.stopping import summarise

    sds = [1.0] * len(args.means) if args.sds is None else args.sds
    setting = BanditSetting.of(args.means, sds)
    rr = args.rr or 5
    run = play_stopping([(setting.means, setting.sds, rr, args.epochs)], args.seed, args.delta, args.horizon,
                        args.min_samples, runner or Runner())[0]
    s = summarise(run, seed=args.seed)
    table = ComparisonTable(f"PMSMMPM stopping rule: Q*={setting.means}, σ={setting.sds}, RR={rr}, "
                            f"X={args.epochs}, δ={args.delta:g}", digits=1, columns=("column", ""))
    k_star = optimal_for_means(list(setting.means), list(setting.variances), args.delta).k
    for name, value in (("optx [%]", s.optx), ("optT [%]", s.optT), ("μ(t_x)", s.mean_tx),
                        ("sdm(t_x)", s.sdm_tx), ("k* (2.19.8)", k_star), ("median(t_x)", s.median_tx),
                        ("std(median(t_x))", s.sd_median_tx), ("epochs not stopped by T", float(s.censored))):
        table.add(name, "", None, value)
    return table


def cmd_stop(args: argparse.Namespace) -> int:
    """Reproduce Tables 2.15.1–2.17.3 and Figure 2.15.1."""
    out = Path(args.out)
    with command_runner(args, "bandit stop") as runner:
        if args.means is not None:
            tables, paths = [custom_stop(args, runner)], list[Path]()
        else:
            keys = None if args.table == "all" else (args.table,)
            tables, paths = stop_report(args.seed, out, args.epochs, args.delta, args.horizon,
                                        args.min_samples, keys, args.rr, runner)
        files = []
        for i, table in enumerate(tables):
            common.say(table.markdown())
            files.append(table.write(out / f"stop_{i + 1}.md"))
    common.wrote(files + paths + [out / "run.json"])
    return 0


# ---------------------------------------------------------------- trace (Figures 2.14.1–2.14.2)


def trace_report(setting, seed: int, out: Path, rr: int, delta: float, horizon: int):  # noqa: ANN001, ANN201
    """Figures 2.14.1 and 2.14.2 for one seeded epoch, with the thesis's single-path numbers."""
    from learners.convergence import thesis
    from learners.convergence.stopping import run_stopping, trace_epoch
    from sim.figures import convergence as figs

    tr = trace_epoch(setting, seed=seed, rr=rr, delta=delta, horizon=horizon)
    at = float(tr.pmsmmpm[tr.t_x - 1]) if tr.t_x else float("nan")
    table = ComparisonTable("Figures 2.14.1–2.14.2: PMSMMPM on one epoch", digits=3,
                            columns=("quantity", "figure"))
    params = f"Q*={setting.means}, σ={setting.sds}, RR={rr}"
    table.add("t_x [plays]", f"2.14.1 ({params})", thesis.FIG_2_14_1.t_x, tr.t_x,
              note="one seeded path; the thesis does not state this figure's Q*")
    table.add("PMSMMPM at t_x", "2.14.1", thesis.FIG_2_14_1.pmsmmpm, at)
    spread = run_stopping(setting, epochs=200, seed=seed, rr=rr, delta=delta, horizon=2000).t_x
    lo, med, hi = np.percentile(spread[spread > 0], [5, 50, 95])
    table.add("thesis t_x inside our 5–95 % range of t_x", "2.14.1, 200 epochs", thesis.FIG_2_14_1.t_x,
              f"[{lo:.0f}, {hi:.0f}], median {med:.0f}", verdict=bool(lo <= thesis.FIG_2_14_1.t_x <= hi),
              note="where one path falls is luck; the range is what reproduces")
    table.add("ΔQ*_t at t_x", "2.14.2", None, float(tr.dq_star[tr.t_x - 1]) if tr.t_x else float("nan"),
              note="successive differences stay noisy, no use as a stop test (thesis)")
    paths = [figs.trace(tr.pmsmmpm, out / "fig_2_14_1.png", t_x=tr.t_x, delta=delta,
                        title=f"Figure 2.14.1: PMSMMPM against plays ({params})"),
             figs.trace(tr.pmsmmpm, out / "fig_2_14_2.png", t_x=tr.t_x, delta=delta, dq_star=tr.dq_star,
                        title="Figure 2.14.2: |ΔQ*_t| (2.14.1) and PMSMMPM against plays")]
    return table, paths


def cmd_trace(args: argparse.Namespace) -> int:
    """Draw Figures 2.14.1 and 2.14.2."""
    out = Path(args.out)
    table, paths = trace_report(_setting(args), args.seed, out, args.rr, args.delta, args.horizon)
    common.say(table.markdown())
    common.wrote([table.write(out / "trace.md"), *paths])
    return 0


# ---------------------------------------------------------------- kpath (2.19–2.20)


def kstar_table(delta: float) -> ComparisonTable:
    """k* of (2.19.6–2.19.8) at the optimum points of Figures 2.19.1 and 2.20.1."""
    from learners.convergence import thesis
    from learners.convergence.sampling import optimal_sample

    table = ComparisonTable(f"Figures 2.19.1 and 2.20.1: optimal sample k* (2.19.6–2.19.8), δ = {delta:g}",
                            digits=2, columns=("quantity", "setting"))
    f = thesis.FIG_2_19_1
    o = optimal_sample(f.delta_q, *f.variances, delta)
    params = f"ΔQ={f.delta_q:g}, V={f.variances}"
    table.add("k1*", f"2.19.1 ({params})", f.k1, o.k1, 0.5, note="thesis reads the rounded point")
    table.add("k2*", "2.19.1", f.k2, o.k2, 0.5)
    g = thesis.FIG_2_20
    o2 = optimal_sample(g.delta_q, *g.variances, delta)
    table.add("k1*", f"2.20.1 (ΔQ={g.delta_q:.2f}, V={g.variances})", g.k1, o2.k1, 0.5)
    table.add("k2*", "2.20.1", g.k2, o2.k2, 0.5, note="equal variances give k1* = k2*")
    return table


def path_table(setting, seed: int, rr: int, eta: int, delta: float, horizon: int, out: Path):  # noqa: ANN001, ANN201
    """Figures 2.20.1 (population rule) and 2.20.2 (sample rule): one seeded path each."""
    from learners.convergence import thesis
    from learners.convergence.kpath import k_path
    from learners.convergence.sampling import optimal_for_means
    from sim.figures import convergence as figs

    opt = optimal_for_means(list(setting.means), list(setting.variances), delta)
    a1, a2 = setting.order[0], setting.order[1]
    table = ComparisonTable(f"Figures 2.20.1–2.20.2: plays until P21 (2.20.1) ≥ {1 - delta:g}, one path",
                            digits=0, columns=("rule", "variances"))
    paths = []
    for fig, kind in (("2.20.1", "population"), ("2.20.2", "sample")):
        lines = []
        for label, e in (("UCB", 0), (f"{eta}-UCB", eta)):
            kp = k_path(setting, eta=e, seed=seed, rr=rr, delta=delta, horizon=horizon,
                        variances=kind)  # type: ignore[arg-type]
            stop = kp.t_reach or horizon
            ref = thesis.FIG_2_20_PATHS[kind]["ucb" if e == 0 else "eta4"] if e in (0, 4) else None
            table.add(label, f"{kind} ({fig})", sum(ref) if ref else None, kp.t_reach,
                      note=f"ours at (k1, k2) = ({kp.k[stop - 1, a1]}, {kp.k[stop - 1, a2]})"
                      + (f", thesis {ref}" if ref else "") + "; one seeded path")
            lines.append((f"{label} (P21 ≥ {1 - delta:g} at t = {kp.t_reach})",
                          kp.k[:stop, a1], kp.k[:stop, a2]))
        v = setting.variances
        paths.append(figs.p21_contour(setting.means[a1] - setting.means[a2], v[a1], v[a2],
                                      out / f"fig_{fig.replace('.', '_')}.png", optimum=(opt.k1, opt.k2),
                                      paths=lines,
                                      title=f"Figure {fig}: k paths, rule with {kind} variances"))
    return table, paths


def reach_runs(setting, rules: list[int], seed: int, rr: int, epochs: int, delta: float, horizon: int,
               variances: str, runner: Runner | None = None) -> list[tuple[np.ndarray, np.ndarray]]:  # noqa: ANN001
    """(plays to reach, share on a*) per rule; every rule's epochs as chunk tasks on ``runner``."""
    from learners.convergence.chunks import epoch_chunks, reach_chunk
    from learners.convergence.kpath import check_eta_options

    chunks = epoch_chunks(seed, epochs)
    for e in rules:
        check_eta_options(e, rr, delta, horizon, len(setting.means))
    args = [(setting.means, setting.sds, e, rr, delta, horizon, variances) for e in rules for _ in chunks]
    results = (runner or Runner()).map(reach_chunk, args, seeds=chunks * len(rules),
                                       desc=f"plays to P21 ({variances} variances, chunks of epochs)")
    per_rule = [results[i * len(chunks):(i + 1) * len(chunks)] for i in range(len(rules))]
    return [(np.concatenate([p["reach"] for p in parts]), np.concatenate([p["share"] for p in parts]))
            for parts in per_rule]


def epochs_table(setting, seed: int, rr: int, etas: list[int], epochs: int, delta: float, horizon: int,
                 variances: str, out: Path, runner: Runner | None = None):  # noqa: ANN001, ANN201
    """Beyond the thesis: plays to P21 ≥ 1 − δ over many epochs, UCB against η-UCB."""
    from learners.convergence.sampling import optimal_for_means
    from sim.figures import convergence as figs

    k_star = optimal_for_means(list(setting.means), list(setting.variances), delta).k
    rules = [0, *[e for e in etas if e != 0]]
    labels = ["UCB" if e == 0 else f"{e}-UCB" for e in rules]
    runs = reach_runs(setting, rules, seed, rr, epochs, delta, horizon, variances, runner)
    plays = [r[0] for r in runs]
    cells = [[*_stats_cells(p, horizon), f"{100 * np.nanmean(share):.0f} %",
              f"{np.nanmean(np.where(p > 0, (1 - share) * p, np.nan)):.1f}"] for p, share in runs]
    head = ["mean", "95 % CI of the mean", "2.5–97.5 % of epochs", "median", "not reached by T",
            "mean with unreached = T", "share on the best action", "mean plays of the others"]
    grid = markdown_grid(f"Plays until P21 (2.20.1) ≥ {1 - delta:g} over {epochs} epochs "
                         f"({variances} variances in the rule, Q*={setting.means}, σ={setting.sds}, "
                         f"RR={rr}, T={horizon}; k* = {k_star:.1f})", labels, head, cells, corner="rule")
    table = ComparisonTable("Section 2.20: does η-UCB need fewer plays than UCB on average?", digits=1,
                            columns=("rule", ""))
    base = plays[0]
    for label, p in zip(labels[1:], plays[1:], strict=True):
        ours, ucb = _capped_mean(p, horizon), _capped_mean(base, horizon)
        table.add(label, f"vs UCB, {epochs} epochs", "fewer (one path: 147 vs 216)",
                  f"{ours:.1f} vs {ucb:.1f}", verdict=ours < ucb,
                  note="means with unreached epochs counted as T (a lower bound for UCB); η-UCB "
                  "reaches it by playing the second action more: see the last two columns of the grid (more "
                  "plays of the worse action = more regret on the way)")
    path = figs.plays_summary(labels, plays, out / "fig_2_20_epochs.png", optimum=k_star,
                              title=f"Plays to P21 ≥ {1 - delta:g} over {epochs} epochs "
                              f"({variances} variances)")
    return grid, table, path


def _capped_mean(p: np.ndarray, horizon: int) -> float:
    return float(np.where(p > 0, p, horizon).mean())


def _stats_cells(p: np.ndarray, horizon: int) -> list[str]:
    ok = p[p > 0].astype(float)
    if ok.size == 0:
        return ["—"] * 5 + [f"{horizon}"]
    half = 1.96 * ok.std(ddof=1) / math.sqrt(ok.size) if ok.size > 1 else float("nan")
    lo, hi = np.percentile(ok, [2.5, 97.5])
    return [f"{ok.mean():.1f}", f"[{ok.mean() - half:.1f}, {ok.mean() + half:.1f}]", f"[{lo:.0f}, {hi:.0f}]",
            f"{np.median(ok):.0f}", f"{int(np.sum(p == 0))}", f"{_capped_mean(p, horizon):.1f}"]


def contour_2_19_1(v: tuple[float, float], dq: float, delta: float, out: Path) -> Path:
    """Figure 2.19.1: contours of P21 over (k1, k2) with the optimum (k1*, k2*)."""
    from learners.convergence.sampling import optimal_sample
    from sim.figures import convergence as figs

    o = optimal_sample(dq, v[0], v[1], delta)
    return figs.p21_contour(dq, v[0], v[1], out / "fig_2_19_1.png", optimum=(o.k1, o.k2), k_max=40,
                            title=f"Figure 2.19.1: P21 over (k1, k2), ΔQ = {dq:g}, V = {v}")


def cmd_kpath(args: argparse.Namespace) -> int:
    """Figures 2.19.1, 2.20.1, 2.20.2 and (with --epochs) the many-epoch statistics."""
    from learners.convergence.sampling import check_delta
    from learners.errors import InputError
    from sim import atomic

    check_delta(args.delta)
    if any(v <= 0 for v in args.contour_variances):
        raise InputError("--contour-variances: both variances must be > 0")
    out = Path(args.out)
    setting = _setting(args)
    with command_runner(args, "bandit kpath") as runner:
        tables = [kstar_table(args.delta)]
        paths = [contour_2_19_1(tuple(args.contour_variances), args.contour_dq, args.delta, out)]
        table, more = path_table(setting, args.seed, args.rr, args.eta, args.delta, args.horizon, out)
        tables.append(table)
        paths += more
        texts = [t.markdown() for t in tables]
        if args.epochs:
            grid, verdicts, path = epochs_table(setting, args.seed, args.rr, args.etas, args.epochs,
                                                args.delta, args.stat_horizon, args.variances, out, runner)
            texts += [grid, verdicts.markdown()]
            paths.append(path)
        for text in texts:
            common.say(text)
        paths.insert(0, atomic.write_text(out / "kpath.md", "\n".join(texts)))
    common.wrote([*paths, out / "run.json"])
    return 0


# ---------------------------------------------------------------- registration


def _means_options(p: argparse.ArgumentParser, means: list[float], sds: list[float], what: str) -> None:
    p.add_argument("--means", nargs="+", type=common.finite_float, default=means,
                   help=f"{what} means, one per action [reward units]")
    p.add_argument("--sds", nargs="+", type=common.finite_float, default=sds,
                   help="standard deviations, one per action, > 0 [reward units]"
                   + (" (of the sample means)" if what == "sample" else " (of one reward, √V)"))


def _play_options(p: argparse.ArgumentParser, rr: int, horizon: int) -> None:
    p.add_argument("--rr", type=common.positive_int, default=rr,
                   help="round robin cycles before UCB [cycles]")
    p.add_argument("--delta", type=common.open_unit_interval, default=0.05,
                   help="δ: stop when the probability exceeds 1 − δ [probability]")
    p.add_argument("--horizon", type=common.positive_int, default=horizon,
                   help="T, most plays per epoch [plays]")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``steer bandit pmsmmpm|stop|trace|kpath``."""
    g = common.group(sub, "bandit", "the n-armed bandit workbench (thesis chapter 2)")
    p = common.subcommand(g, "pmsmmpm", "PMSMMPM (2.9.5) and P21 (2.10.2); Table 2.11.1", cmd_pmsmmpm)
    _means_options(p, [4.0, 3.0, 3.0], [1.0, 1.0, 1.0], "sample")
    p.add_argument("--table-2-11-1", action="store_true", help="reproduce Table 2.11.1 instead")
    common.add_run_options(p, "bandit-pmsmmpm")
    p = common.subcommand(g, "stop", "PMSMMPM stopping rule: Tables 2.15.1–2.17.3, Figure 2.15.1", cmd_stop)
    p.add_argument("--table", choices=["all", "2.15.1", "2.16.1", "2.17.1", "2.17.2", "2.17.3"],
                   default="all", help="which thesis table")
    p.add_argument("--epochs", type=common.positive_int, default=500,
                   help="X, epochs per row (Table 2.15.1 scales its X = 100..500 by X/500) [epochs]")
    p.add_argument("--min-samples", type=common.positive_int, default=2,
                   help="2.13 safeguard: plays of every action before a stop may fire [plays]")
    p.add_argument("--rr", type=common.positive_int, default=None,
                   help="round robin cycles before UCB, for every row but Table 2.16.1's (default: the "
                   "thesis's RR; 5 for --means) [cycles]")
    p.add_argument("--means", nargs="+", type=common.finite_float, default=None,
                   help="instead of the thesis tables, one setting of your own: population means "
                   "[reward units]")
    p.add_argument("--sds", nargs="+", type=common.finite_float, default=None,
                   help="with --means: reward standard deviations √V, > 0 (default all 1) [reward units]")
    p.add_argument("--delta", type=common.open_unit_interval, default=0.05,
                   help="δ: stop when PMSMMPM exceeds 1 − δ [probability]")
    p.add_argument("--horizon", type=common.positive_int, default=2000,
                   help="T, most plays per epoch [plays]")
    common.add_run_options(p, "bandit-stop")
    add_executor_options(p)
    p = common.subcommand(g, "trace", "PMSMMPM and |ΔQ*| on one epoch: Figures 2.14.1–2.14.2", cmd_trace)
    _means_options(p, [4.0, 3.0, 2.0], [1.0, 1.0, 1.0], "population")
    _play_options(p, 6, 200)
    common.add_run_options(p, "bandit-trace")
    p = common.subcommand(g, "kpath", "k* and the k paths of UCB and η-UCB: Figures 2.19.1, 2.20.1–2.20.2",
                          cmd_kpath)
    _means_options(p, [1.0, 0.7], [1.0, 1.0], "population")
    _play_options(p, 2, 1000)
    p.add_argument("--eta", type=common.positive_int, default=4, help="η of the η-UCB path [plays]")
    p.add_argument("--epochs", type=common.nonnegative_int, default=0,
                   help="also run this many epochs per rule for plays-to-P21 statistics (0: off) [epochs]")
    p.add_argument("--etas", nargs="+", type=common.positive_int, default=[2, 4, 8],
                   help="η values compared with UCB in the --epochs statistics")
    p.add_argument("--variances", choices=["sample", "population"], default="sample",
                   help="variances in the gradient rule of the statistics: 2.20.4 or 2.20.3")
    p.add_argument("--stat-horizon", type=common.positive_int, default=10000,
                   help="T for the --epochs statistics [plays]")
    p.add_argument("--contour-variances", nargs=2, type=common.finite_float, default=[1.0, 4.0],
                   help="V(1) V(2) of Figure 2.19.1 [reward units²]")
    p.add_argument("--contour-dq", type=common.positive_float, default=1.0,
                   help="ΔQ of Figure 2.19.1 [reward units]")
    common.add_run_options(p, "bandit-kpath")
    add_executor_options(p)


# ---------------------------------------------------------------- reproduce, bench, demo


def _rep_2_11(ctx: RunContext) -> list[ComparisonTable]:
    from sim.figures import convergence as figs

    figs.components([4, 3, 3], [1, 1, 1], ctx.out / "bandit" / "fig_2_11_1_2.png")
    return [table_2_11_1()]


def _rep_2_14(ctx: RunContext) -> list[ComparisonTable]:
    from learners.convergence.engine import BanditSetting

    setting = BanditSetting.of((4, 3, 2), (1, 1, 1))
    table, _ = trace_report(setting, ctx.seed, ctx.out / "bandit", 6, 0.05, 200)
    return [table]


def _rep_2_15(ctx: RunContext) -> list[ComparisonTable]:
    return stop_report(ctx.seed, ctx.out / "bandit", 100 if ctx.quick else 500)[0]


def _rep_2_19(ctx: RunContext) -> list[ComparisonTable]:
    contour_2_19_1((1.0, 4.0), 1.0, 0.05, ctx.out / "bandit")
    return [kstar_table(0.05)]


def _rep_2_20(ctx: RunContext) -> list[ComparisonTable]:
    from learners.convergence import thesis
    from learners.convergence.engine import BanditSetting

    g = thesis.FIG_2_20
    setting = BanditSetting.of(g.means, [math.sqrt(v) for v in g.variances])
    out = ctx.out / "bandit"
    table, _ = path_table(setting, ctx.seed, 2, 4, 0.05, 1000, out)
    tables = [table]
    for kind in ("sample", "population"):
        grid, verdicts, _ = epochs_table(setting, ctx.seed, 2, [2, 4, 8], 100 if ctx.quick else 1000, 0.05,
                                         10000, kind, out / kind)
        verdicts.title += f" ({kind} variances, 2.20.{4 if kind == 'sample' else 3})"
        verdicts.notes.append(grid)
        tables.append(verdicts)
    return tables


def _rep_app1(ctx: RunContext) -> list[ComparisonTable]:
    from learners.convergence.sharma import averaged_lower_bound
    from learners.seeding import generator
    from sim.figures import convergence as figs

    y = generator(ctx.seed).uniform(3.0, 4.0, size=(200 if ctx.quick else 1000, 30))
    bound = averaged_lower_bound(y)
    figs.sharma_curve(bound, ctx.out / "bandit" / "fig_app1_sharma.png",
                      title="Appendix 1: averaged Sharma lower bound (2.13.2), y ~ U(3, 4)")
    rise = bound[4] / bound[-1]
    table = ComparisonTable("Appendix 1: Sharma lower bound levels out from n = 5", digits=2,
                            columns=("quantity", ""))
    table.add("bound at n = 5 / bound at n = 30", "y ~ U(3, 4)", "plateau from n = 5", f"{rise:.2f}",
              verdict=0.8 <= rise <= 1.25, note="a ratio near 1 means the curve has levelled out")
    return [table]


REPRODUCTIONS = [
    Reproduction("Table 2.11.1 PMSMMPM with a third action", _rep_2_11, 211),
    Reproduction("Figures 2.14.1-2.14.2 PMSMMPM trace", _rep_2_14, 214),
    Reproduction("Tables 2.15.1-2.17.3 and Figure 2.15.1 stopping rule", _rep_2_15, 215),
    Reproduction("Figure 2.19.1 optimal sample k*", _rep_2_19, 219),
    Reproduction("Figures 2.20.1-2.20.2 eta-UCB k paths", _rep_2_20, 220),
    Reproduction("Appendix 1 Sharma variance bound", _rep_app1, 2195),
]


def _best_of(func, repeats: int) -> float:  # noqa: ANN001
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best


def _bench(quick: bool) -> list[BenchRow]:
    from scipy.special import ndtr

    from learners.convergence.p21 import p21
    from learners.convergence.pmsmmpm import pmsmmpm

    rng = np.random.default_rng(0)
    m1, m2 = rng.normal(1, 1, 100_000), rng.normal(0, 1, 100_000)
    v1, v2 = rng.uniform(0.01, 1, 100_000), rng.uniform(0.01, 1, 100_000)
    repeats = 3 if quick else 10
    t_p21 = _best_of(lambda: p21(m1, v1, m2, v2), repeats)
    t_ndtr = _best_of(lambda: ndtr(m1), repeats)
    calls = 100 if quick else 1000
    t_pm = _best_of(lambda: [pmsmmpm([4.0, 3.5, 2.0], [0.3, 0.4, 0.5]) for _ in range(calls)], 3) / calls
    t_one = _best_of(lambda: [p21(4.0, 0.09, 3.5, 0.16) for _ in range(calls)], 3) / calls
    return [
        BenchRow("P21 (2.10.2) for 10^5 states at once", t_p21 * 1e3, "ms", "one ndtr call on 10^5 values",
                 t_ndtr * 1e3, "< 50 ms", t_p21 < 0.050),
        BenchRow("PMSMMPM (2.9.5), 3 actions, quad over the whole line", t_pm * 1e3, "ms/call",
                 "one scalar P21 call", t_one * 1e3, "< 1 ms per call", t_pm < 0.001),
    ]


BENCHMARKS = [Benchmark("convergence statistics (2.10, 2.9.5)", _bench)]


def _demo(ctx: RunContext) -> list[Path]:
    from learners.convergence.engine import BanditSetting

    out = ctx.out / "bandit"
    table = table_2_11_1()
    common.say(table.markdown())
    trace, paths = trace_report(BanditSetting.of((4, 3.5, 2), (1, 1, 1)), ctx.seed, out, 5, 0.05, 200)
    common.say(trace.markdown())
    return [table.write(out / "table_2_11_1.md"), *paths]


DEMO = [DemoStep(20, "Bandit convergence: Table 2.11.1 and a PMSMMPM trace (Figures 2.14.1-2.14.2)", _demo)]
