"""k* and the k paths of UCB and η-UCB (thesis 2.19–2.20): Figures 2.19.1, 2.20.1–2.20.2.

Also the many-epoch statistics of plays until P21 (2.20.1) ≥ 1 − δ, beyond the thesis's one path.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sim.report import ComparisonTable, markdown_grid
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from learners.convergence.lockstep import BanditSetting, Variances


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


def path_table(setting: BanditSetting, seed: int, rr: int, eta: int, delta: float, horizon: int,
               out: Path) -> tuple[ComparisonTable, list[Path]]:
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
    figures: tuple[tuple[str, Variances], ...] = (("2.20.1", "population"), ("2.20.2", "sample"))
    for fig, kind in figures:
        lines = []
        for label, e in (("UCB", 0), (f"{eta}-UCB", eta)):
            kp = k_path(setting, eta=e, seed=seed, rr=rr, delta=delta, horizon=horizon,
                        variances=kind)
            stop = kp.t_reach or horizon
            ref = thesis.FIG_2_20_PATHS[kind]["ucb" if e == 0 else "eta4"] if e in (0, 4) else None
            ours = kp.t_reach or f"not reached by T = {horizon}"
            table.add(label, f"{kind} ({fig})", sum(ref) if ref else None, ours,
                      note=f"ours at (k1, k2) = ({kp.k[stop - 1, a1]}, {kp.k[stop - 1, a2]})"
                      + (f", thesis {ref}" if ref else "") + "; one seeded path")
            when = f"at t = {kp.t_reach}" if kp.t_reach else f"not by T = {horizon}"
            lines.append((f"{label} (P21 ≥ {1 - delta:g} {when})",
                          kp.k[:stop, a1], kp.k[:stop, a2]))
        v = setting.variances
        paths.append(figs.p21_contour(setting.means[a1] - setting.means[a2], v[a1], v[a2],
                                      out / f"fig_{fig.replace('.', '_')}.png", optimum=(opt.k1, opt.k2),
                                      paths=lines,
                                      title=f"Figure {fig}: k paths, rule with {kind} variances"))
    return table, paths


def reach_runs(setting: BanditSetting, rules: list[int], seed: int, rr: int, epochs: int, delta: float,
               horizon: int, variances: Variances,
               runner: Runner | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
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


def epochs_table(setting: BanditSetting, seed: int, rr: int, etas: list[int], epochs: int, delta: float,
                 horizon: int, variances: Variances, out: Path,
                 runner: Runner | None = None) -> tuple[str, ComparisonTable, Path]:
    """Beyond the thesis: plays to P21 ≥ 1 − δ over many epochs, UCB against η-UCB."""
    from learners.convergence.sampling import optimal_for_means
    from sim.figures import convergence as figs

    k_star = optimal_for_means(list(setting.means), list(setting.variances), delta).k
    rules = [0, *[e for e in etas if e != 0]]
    labels = ["UCB" if e == 0 else f"{e}-UCB" for e in rules]
    runs = reach_runs(setting, rules, seed, rr, epochs, delta, horizon, variances, runner)
    plays = [r[0] for r in runs]
    cells = [[*_stats_cells(p, horizon), f"{100 * _nanmean(share):.0f} %",
              f"{_nanmean(np.where(p > 0, (1 - share) * p, np.nan)):.1f}"] for p, share in runs]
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
                              f"({variances} variances)", delta=delta)
    return grid, table, path


def _nanmean(x: np.ndarray) -> float:
    """Mean of the non-NaN values; NaN (without numpy's empty-slice warning) when there are none."""
    kept = x[~np.isnan(x)]
    return float(kept.mean()) if kept.size else float("nan")


def _capped_mean(p: np.ndarray, horizon: int) -> float:
    return float(np.where(p > 0, p, horizon).mean())


def _stats_cells(p: np.ndarray, horizon: int) -> list[str]:
    ok = p[p > 0].astype(float)
    if ok.size == 0:
        return ["—"] * 4 + [f"{p.size}", f"{horizon}"]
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



def fig_2_20_report(seed: int, epochs: int, out: Path) -> list[ComparisonTable]:
    """Figures 2.20.1–2.20.2 and the many-epoch verdicts for both variance readings (2.20.3, 2.20.4)."""
    from learners.convergence import thesis
    from learners.convergence.lockstep import BanditSetting

    g = thesis.FIG_2_20
    setting = BanditSetting.of(g.means, [math.sqrt(v) for v in g.variances])
    table, _ = path_table(setting, seed, 2, 4, 0.05, 1000, out)
    tables = [table]
    kinds: tuple[Variances, ...] = ("sample", "population")
    for kind in kinds:
        grid, verdicts, _ = epochs_table(setting, seed, 2, [2, 4, 8], epochs, 0.05, 10000, kind, out / kind)
        verdicts.title += f" ({kind} variances, 2.20.{4 if kind == 'sample' else 3})"
        verdicts.notes.append(grid)
        tables.append(verdicts)
    return tables
