"""The robustness envelope as a heatmap: rows speed, columns grip, each cell the share of its feasible starts.

Cells where some start is infeasible (no steering can save it at that speed and grip) are
hatched; a cell without any feasible start is grey and hatched.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sim.figures import new_figure, plt, save


def envelope_heatmap(counts: np.ndarray, total: int, speeds: Sequence[float], grips: Sequence[float],
                     path: str | Path, *, title: str, what: str, home: tuple[float, float] | None = None,
                     boundary: float = 0.8, feasible: np.ndarray | None = None) -> Path:
    """Heatmap of ``counts`` [speed, grip] of each cell's ``feasible`` starts, the ``boundary`` outlined.

    Args:
        counts: starts kept per cell (rows: ``speeds``, columns: ``grips``).
        total: starts per cell.
        speeds: row values [m/s].
        grips: column values μ [-].
        path: PNG to write.
        title: figure title.
        what: what a kept start did ("finished", "kept from jack-knifing").
        home: (speed, grip) of the setting the policy was learnt at, marked with a ring.
        boundary: the share whose border is drawn (cells at or above it are inside).
        feasible: [speed, grip] starts some steering could save there (the denominator; default all).
    """
    from matplotlib.patches import Patch, Rectangle

    counts = np.asarray(counts)
    feasible = np.full(counts.shape, total) if feasible is None else np.asarray(feasible)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(feasible > 0, counts / np.maximum(feasible, 1), np.nan)
    fig, ax = new_figure(figsize=(6.4, 4.8))
    ax.grid(False)
    cmap = plt.get_cmap("viridis").with_extremes(bad="#bbbbbb")
    image = ax.imshow(np.ma.masked_invalid(share), cmap=cmap, vmin=0.0, vmax=1.0, origin="lower",
                      aspect="auto")
    for i in range(share.shape[0]):
        for j in range(share.shape[1]):
            short = total - int(feasible[i, j])
            label = f"{int(counts[i, j])}/{int(feasible[i, j])}"
            label += f"\n({short} infeasible)" if short else ""
            ax.text(j, i, label, ha="center", va="center", fontsize=8 if short else 9,
                    color="white" if not share[i, j] >= 0.6 else "black")
            if short:
                ax.add_patch(Rectangle((j - .5, i - .5), 1, 1, fill=False, hatch="///", edgecolor="#ffffff99",
                                       linewidth=0))
    inside = np.nan_to_num(share, nan=0.0) >= boundary
    for i in range(share.shape[0]):  # the border between inside and outside cells
        for j in range(share.shape[1]):
            if not inside[i, j]:
                continue
            sides = ((1, 0, (j - .5, j + .5), (i + .5, i + .5)), (-1, 0, (j - .5, j + .5), (i - .5, i - .5)),
                     (0, 1, (j + .5, j + .5), (i - .5, i + .5)), (0, -1, (j - .5, j - .5), (i - .5, i + .5)))
            for di, dj, xs, ys in sides:
                ni, nj = i + di, j + dj
                if not (0 <= ni < share.shape[0] and 0 <= nj < share.shape[1]) or not inside[ni, nj]:
                    ax.plot(xs, ys, color="#e8532a", linewidth=2.2)
    if home is not None and home[0] in speeds and home[1] in grips:
        ax.scatter([list(grips).index(home[1])], [list(speeds).index(home[0])], s=900, facecolors="none",
                   edgecolors="white", linewidths=2.0)
        ax.scatter([], [], s=80, facecolors="none", edgecolors="black", linewidths=1.5,
                   label="the thesis's setting")  # the legend's marker: white does not show on white
    ax.plot([], [], color="#e8532a", linewidth=2.2, label=f"{boundary:.0%} boundary")

    handles, labels = ax.get_legend_handles_labels()
    if np.any(feasible < total):
        handles.append(Patch(facecolor="#888888", hatch="///", edgecolor="white"))
        labels.append("hatched: has starts no steering can save there")
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.0, -0.14), frameon=False, fontsize=8,
              ncol=2)
    ax.set_xticks(range(len(grips)), [f"{g:g}" for g in grips])
    ax.set_yticks(range(len(speeds)), [f"{s:g}" for s in speeds])
    ax.set_xlabel("tyre grip μ (ice 0.1, snow 0.2, wet 0.5, dry asphalt 0.9)")
    ax.set_ylabel("speed [m/s]")
    ax.set_title(title, fontsize=10)
    bar = fig.colorbar(image, ax=ax)
    bar.set_label(f"share of the feasible starts {what}")
    fig.tight_layout()
    plt.setp(ax.spines.values(), visible=False)
    return save(fig, path)
