"""PMSMMPM (2.9.5) and P21 (2.10.2) reports: Table 2.11.1, a trace and the Sharma bound.

Also PMSMMPM for one's own means, the one-epoch trace of Figures 2.14.1–2.14.2 and Appendix 1.
Heavy imports (scipy, matplotlib) happen inside functions.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sim.report import ComparisonTable

if TYPE_CHECKING:
    from learners.convergence.lockstep import BanditSetting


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


def pmsmmpm_table(means: Sequence[float], sds: Sequence[float]) -> ComparisonTable:
    """PMSMMPM (2.9.5) over the whole line and [-8, 8], and P21 (2.10.2) of the top two actions."""
    from learners.convergence.p21 import p21
    from learners.convergence.pmsmmpm import pmsmmpm, sort_descending

    order = sort_descending(means)
    m, s = list(means), list(sds)
    table = ComparisonTable("PMSMMPM (2.9.5) and P21 (2.10.2)", digits=8, columns=("quantity", "range"))
    table.add("PMSMMPM", "whole line", None, pmsmmpm(m, s))
    table.add("PMSMMPM", "[-8, 8] as the thesis", None, pmsmmpm(m, s, bounds=(-8.0, 8.0)))
    a1, a2 = order[0], order[1]
    table.add(f"P21 of actions {a1 + 1} and {a2 + 1}", "closed form", None,
              float(p21(m[a1], s[a1] ** 2, m[a2], s[a2] ** 2)))
    table.notes = [f"means {m}, standard deviations of the sample means {s}"]
    return table


def trace_report(setting: BanditSetting, seed: int, out: Path, rr: int, delta: float,
                 horizon: int) -> tuple[ComparisonTable, list[Path]]:
    """Figures 2.14.1 and 2.14.2 for one seeded epoch, with the thesis's single-path numbers."""
    from learners.convergence import thesis
    from learners.convergence.stopping import run_stopping, trace_epoch
    from sim.figures import convergence as figs

    tr = trace_epoch(setting, seed=seed, rr=rr, delta=delta, horizon=horizon)
    never = f"no stop by T = {horizon}"  # t_x = 0: the path never passed 1 − δ
    at = float(tr.pmsmmpm[tr.t_x - 1]) if tr.t_x else never
    table = ComparisonTable("Figures 2.14.1–2.14.2: PMSMMPM on one epoch", digits=3,
                            columns=("quantity", "figure"))
    params = f"Q*={setting.means}, σ={setting.sds}, RR={rr}"
    table.add("t_x [plays]", f"2.14.1 ({params})", thesis.FIG_2_14_1.t_x, tr.t_x or never,
              note="one seeded path; the thesis does not state this figure's Q*")
    table.add("PMSMMPM at t_x", "2.14.1", thesis.FIG_2_14_1.pmsmmpm, at)
    spread = run_stopping(setting, epochs=200, seed=seed, rr=rr, delta=delta, horizon=2000).t_x
    stopped = spread[spread > 0]
    if stopped.size:
        lo, med, hi = np.percentile(stopped, [5, 50, 95])
        ours, inside = f"[{lo:.0f}, {hi:.0f}], median {med:.0f}", bool(lo <= thesis.FIG_2_14_1.t_x <= hi)
    else:
        ours, inside = "no epoch stopped by T = 2000", False
    table.add("thesis t_x inside our 5–95 % range of t_x", "2.14.1, 200 epochs, T = 2000",
              thesis.FIG_2_14_1.t_x, ours, verdict=inside,
              note="where one path falls is luck; the range is what reproduces")
    table.add("ΔQ*_t at t_x", "2.14.2", None, float(tr.dq_star[tr.t_x - 1]) if tr.t_x else never,
              note="successive differences stay noisy, no use as a stop test (thesis)")
    paths = [figs.trace(tr.pmsmmpm, out / "fig_2_14_1.png", t_x=tr.t_x, delta=delta,
                        title=f"Figure 2.14.1: PMSMMPM against plays ({params})"),
             figs.trace(tr.pmsmmpm, out / "fig_2_14_2.png", t_x=tr.t_x, delta=delta, dq_star=tr.dq_star,
                        title="Figure 2.14.2: |ΔQ*_t| (2.14.1) and PMSMMPM against plays")]
    return table, paths


def sharma_table(seed: int, epochs: int, out: Path) -> ComparisonTable:
    """Appendix 1: the averaged Sharma lower bound (2.13.2) levels out from n = 5; writes its figure."""
    from learners.convergence.sharma import averaged_lower_bound
    from learners.seeding import generator
    from sim.figures import convergence as figs

    y = generator(seed).uniform(3.0, 4.0, size=(epochs, 30))
    bound = averaged_lower_bound(y)
    figs.sharma_curve(bound, out / "fig_app1_sharma.png",
                      title="Appendix 1: averaged Sharma lower bound (2.13.2), y ~ U(3, 4)")
    rise = bound[4] / bound[-1]
    table = ComparisonTable("Appendix 1: Sharma lower bound levels out from n = 5", digits=2,
                            columns=("quantity", ""))
    table.add("bound at n = 5 / bound at n = 30", "y ~ U(3, 4)", "plateau from n = 5", f"{rise:.2f}",
              verdict=0.8 <= rise <= 1.25, note="a ratio near 1 means the curve has levelled out")
    return table

