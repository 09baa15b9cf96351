"""Bandit figures: % optimal against plays (thesis Figure 2.7.1) and the parameter study."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sim.figures import new_figure, save

Series = tuple[str, np.ndarray]


def log_bins(values: np.ndarray, bins: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Means of ``values`` (T,) over log-spaced bins of plays: (bin centre plays, bin means).

    Early plays keep one point each; later ones are averaged, as a log axis shows them anyway.
    """
    y = np.asarray(values, dtype=float)
    edges = np.unique(np.round(np.geomspace(1, len(y) + 1, bins)).astype(np.intp)) - 1
    sums = np.add.reduceat(y, edges[:-1])
    widths = np.diff(edges)
    return (edges[:-1] + 1 + edges[1:]) / 2.0, sums / widths


def curves_over_plays(series: Sequence[Series], path: str | Path, *, title: str, ylabel: str) -> Path:
    """One line per rule of a per-play quantity in %, plays on a log axis (log-binned means).

    Args:
        series: (label, values (T,) in %) pairs.
        path: PNG to write.
        title: carries the thesis figure number.
        ylabel: with its unit.
    """
    fig, ax = new_figure()
    for label, values in series:
        x, y = log_bins(values)
        ax.plot(x, y, label=label, linewidth=1.2)
    ax.set_xscale("log")
    ax.set_xlabel("plays t [log scale; later plays averaged in log-spaced bins]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best")
    return save(fig, path)


def parameter_study(series: Sequence[tuple[str, str, Sequence[float], Sequence[float], Sequence[float]]],
                    path: str | Path, *, title: str, ylabel: str = "% optimal action, last 100 plays [%]"
                    ) -> Path:
    """Parameter study in the style of Sutton & Barto's Figure 2.6: one curve per rule.

    Args:
        series: (rule label, parameter symbol, parameter values, ours, thesis) per rule;
            values ≤ 0 are left off the log axis (they stay in the table).
        path: PNG to write.
        title: figure title.
        ylabel: y-axis label with unit.
    """
    fig, ax = new_figure()
    for i, (label, symbol, xs, ours, thesis) in enumerate(series):
        x = np.asarray(xs, dtype=float)
        keep = x > 0
        colour = f"C{i % 10}"
        ax.plot(x[keep], np.asarray(ours, dtype=float)[keep], "-o", color=colour, markersize=3,
                label=f"{label} ({symbol})")
        ax.plot(x[keep], np.asarray(thesis, dtype=float)[keep], "x", color=colour, markersize=6)
    ax.plot([], [], "x", color="0.3", label="thesis, Appendix 0")
    ax.set_xscale("log")
    ax.set_xlabel("parameter value (ε, τ, β or α) [log scale]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best", ncols=2)
    return save(fig, path)
