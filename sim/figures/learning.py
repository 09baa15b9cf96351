"""Figures of learning and validation (thesis Figures 4.3.2–4.3.4, 5.7.1–5.7.4 and Tables as grids).

Every function writes one PNG through :func:`sim.figures.save` and returns its path. Callers
put the thesis figure number in ``title`` (e.g. ``"Fig. 4.3.2 — average trajectory length"``).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.figures import new_figure, plt, save
from sim.snapshot import Scene

BAND = "#4c72b0"
Series = Sequence[tuple[str, Sequence[float], Sequence[float]]]


def _rows(values: object) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    return a.reshape(1, -1) if a.ndim == 1 else a


def _band_plot(values: object, path: str | Path, *, title: str, ylabel: str, xlabel: str,
               scale: float = 1.0, ylim: tuple[float, float] | None = None) -> Path:
    """Mean over epochs (rows) as a line, ±1 standard deviation and min–max as bands."""
    data = _rows(values) * scale
    episodes = np.arange(1, data.shape[1] + 1)
    fig, ax = new_figure()
    mean = np.nanmean(data, axis=0)
    if data.shape[0] > 1:
        with warnings.catch_warnings():  # an episode only one epoch reached (validated rounds): no s.d.
            warnings.simplefilter("ignore", RuntimeWarning)
            sd = np.nanstd(data, axis=0, ddof=1)
        lo, hi = np.nanmin(data, axis=0), np.nanmax(data, axis=0)
        ax.fill_between(episodes, lo, hi, color=BAND, alpha=0.12, linewidth=0,
                        label="min–max over epochs")
        ax.fill_between(episodes, np.maximum(mean - sd, lo), np.minimum(mean + sd, hi), color=BAND,
                        alpha=0.28, linewidth=0, label="±1 s.d. (within min–max)")
    ax.plot(episodes, mean, color=BAND, linewidth=1.6,
            label=f"mean of {data.shape[0]} epochs" if data.shape[0] > 1 else "one run")
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel, xlim=(1, max(episodes[-1], 2)))
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.legend(loc="best")
    return save(fig, path)


def learning_curve(lengths: object, path: str | Path, *, title: str,
                   ylabel: str = "episode length [steps]", xlabel: str = "episode") -> Path:
    """Episode length against episode, mean line and bands over epochs (thesis Fig. 4.3.2, 5.7.2).

    Args:
        lengths: (epochs, episodes) array (or one run as a 1-D array).
        path: PNG to write.
        title: with the thesis figure number.
        ylabel: y-axis label with unit.
        xlabel: x-axis label.
    """
    return _band_plot(lengths, path, title=title, ylabel=ylabel, xlabel=xlabel)


def share_curve(values: object, path: str | Path, *, title: str, ylabel: str,
                xlabel: str = "episode", percent: bool = True) -> Path:
    """A share against episode (e.g. Q entries still zero, thesis Fig. 4.3.3); shares × 100 as %."""
    return _band_plot(values, path, title=title, ylabel=ylabel, xlabel=xlabel,
                      scale=100.0 if percent else 1.0, ylim=(0, 100) if percent else None)


def _cell_grid(ax: object, shape: tuple[int, int], row_labels: Sequence[str],
               col_labels: Sequence[str]) -> None:
    cols = [str(c) for c in col_labels]
    long = max((len(c) for c in cols), default=0) > 6
    ax.set_xticks(range(shape[1]), cols, rotation=30 if long else 0,  # type: ignore[attr-defined]
                  ha="right" if long else "center")
    ax.set_yticks(range(shape[0]), [str(r) for r in row_labels])  # type: ignore[attr-defined]
    ax.grid(False)  # type: ignore[attr-defined]
    for spine in ax.spines.values():  # type: ignore[attr-defined]
        spine.set_visible(False)


def grid_heatmap(values: object, path: str | Path, *, row_labels: Sequence[str],
                 col_labels: Sequence[str], title: str, fmt: str = "{:.2f}", cmap: str = "viridis",
                 vmin: float | None = 0.0, vmax: float | None = 1.0, xlabel: str = "",
                 ylabel: str = "", legend: str = "") -> Path:
    """A value per aggregation cell, annotated (e.g. P21 per state, thesis Table 5.7.1); NaN → "—".

    ``legend`` names the colour bar (what a cell's number is, with its unit).
    """
    data = np.asarray(values, dtype=float)
    fig, ax = new_figure(figsize=(max(4.0, 0.75 * data.shape[1] + 2), max(3.0, 0.5 * data.shape[0] + 1.5)))
    masked = np.ma.masked_invalid(data)
    colours = plt.get_cmap(cmap).with_extremes(bad="#dddddd")
    image = ax.imshow(masked, cmap=colours, vmin=vmin, vmax=vmax, aspect="auto")
    lo, hi = image.get_clim()
    for (r, c), v in np.ndenumerate(data):
        dark = np.isfinite(v) and (v - lo) / max(hi - lo, 1e-12) < 0.6
        ax.text(c, r, "—" if not np.isfinite(v) else fmt.format(v), ha="center", va="center",
                fontsize=8, color="white" if dark else "black")
    _cell_grid(ax, data.shape, row_labels, col_labels)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    bar = fig.colorbar(image, ax=ax, shrink=0.85)
    if legend:
        bar.set_label(legend)
    return save(fig, path)


def policy_table(labels: Sequence[Sequence[str]], path: str | Path, *, row_labels: Sequence[str],
                 col_labels: Sequence[str], title: str, xlabel: str = "", ylabel: str = "",
                 legend: str = "") -> Path:
    """The greedy action per aggregation cell as a coloured table (thesis Tables 4.3.2, 5.7.2).

    ``legend``: a line under the table saying what a cell is (default: the colours' order).
    """
    grid = [[str(x) for x in row] for row in labels]
    shape = (len(grid), max((len(r) for r in grid), default=0))
    kinds = sorted({x for row in grid for x in row}, key=_label_order)
    index = np.array([[kinds.index(x) for x in row] for row in grid], dtype=float)
    fig, ax = new_figure(figsize=(max(4.0, 0.75 * shape[1] + 1.5), max(3.0, 0.5 * shape[0] + 1.5)))
    ax.imshow(index, cmap="coolwarm", vmin=-0.5, vmax=max(len(kinds) - 0.5, 0.5), aspect="auto",
              alpha=0.55)
    for r, row in enumerate(grid):
        for c, text in enumerate(row):
            ax.text(c, r, text, ha="center", va="center", fontsize=9)
    _cell_grid(ax, shape, row_labels, col_labels)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    note = legend or (f"colour: blue {kinds[0]} … red {kinds[-1]}" if len(kinds) > 1 else "")
    if note:
        under(ax, note)
    return save(fig, path)


def under(ax: Any, note: str, width: int = 90) -> None:
    """A key in small type under the x axis's label (placed when drawn), wrapped at ``width`` characters."""
    import textwrap

    ax.annotate("\n".join(textwrap.wrap(note, width)), xy=(0.5, 0.0), xycoords=ax.xaxis.label,
                xytext=(0, -6), textcoords="offset points", ha="center", va="top", fontsize=8,
                color="#444444")


def _label_order(label: str) -> tuple[float, str]:
    """Sort action labels by their leading number ("-4°" < "+1°" < "+20R"), else by text last."""
    import re

    m = re.match(r"\s*([-+]?\d+(?:\.\d*)?)", label.replace("−", "-"))
    return (float(m.group(1)), label) if m else (float("inf"), label)


def phase_plot(series: Series, path: str | Path, *, xlabel: str, ylabel: str, title: str) -> Path:
    """Successive state pairs joined in order, start ○ and end × marked (thesis Fig. 4.3.4)."""
    fig, ax = new_figure()
    for k, (label, xs, ys) in enumerate(series):
        colour = f"C{k % 10}"
        ax.plot(xs, ys, "-", color=colour, linewidth=0.9, marker=".", markersize=3, label=label)
        if len(xs):
            ax.plot(xs[0], ys[0], "o", color=colour, markerfacecolor="none", markersize=7)
            ax.plot(xs[-1], ys[-1], "x", color=colour, markersize=7)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    ax.plot([], [], "o", color="#555555", markerfacecolor="none", label="where it starts")
    ax.plot([], [], "x", color="#555555", label="where it ends")
    ax.legend(loc="best")
    return save(fig, path)


def trajectories_plot(scene: Scene, paths: Series, path: str | Path, *, title: str) -> Path:
    """Paths over the scene's kerbs and lines, coloured in order (thesis Figs. 5.7.1, 5.7.3)."""
    fig, ax = new_figure(figsize=(7.0, 5.5))
    for kerb in scene.kerbs:
        pts = np.asarray(kerb, dtype=float).reshape(-1, 2)
        ax.plot(pts[:, 0], pts[:, 1], color="#333333", linewidth=1.6)
    styles = {"start": ("#2e8c57", "-"), "finish": ("black", "-"), "centre": ("#999999", "--")}
    named = {"start": "start line", "finish": "finish line", "centre": "centre line"}
    for line in scene.lines:
        colour, dash = styles.get(line.kind, ("#cccccc", ":"))
        ax.plot([line.a[0], line.b[0]], [line.a[1], line.b[1]], dash, color=colour, linewidth=1.2,
                label=named.pop(line.kind, None))
    marks = ax.get_legend_handles_labels()
    if scene.kerbs:
        ax.plot([], [], color="#333333", linewidth=1.6, label="kerbs")
    cmap = plt.get_cmap("plasma")  # over [0, 0.82], as the animations (sim.render.style.ramp)
    last = max(len(paths) - 1, 1)
    for k, (label, xs, ys) in enumerate(paths):
        ax.plot(xs, ys, color=cmap(0.82 * k / last), linewidth=1.0, alpha=0.9,
                label=label if len(paths) <= 8 else None)
    xmin, ymin, xmax, ymax = scene.bounds
    ax.set(title=title, xlabel="x [m]", ylabel="y [m]", xlim=(xmin, xmax), ylim=(ymin, ymax))
    ax.set_aspect("equal")
    if 0 < len(paths) <= 8 or marks[0] or scene.kerbs:  # the paths when few, the track's lines always
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=8, frameon=False)
    if len(paths) > 8:
        part = plt.matplotlib.colors.ListedColormap(cmap(np.linspace(0, 0.82, 256)))
        scalar = plt.cm.ScalarMappable(cmap=part, norm=plt.Normalize(1, len(paths)))
        fig.colorbar(scalar, ax=ax, shrink=0.5, label="path (in order)")
    return save(fig, path)
