"""The lap policy's grip envelope: lap-time ratio to the limit and crashes against tyre grip μ."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sim.figures import new_figure, save

REASON_COLOURS = ("#c62828", "#6a1b9a", "#ef6c00", "#5d4037", "#455a64", "#9e9e9e")


def lap_envelope(grips: Sequence[float], centre_ratio: Sequence[float], racing_ratio: Sequence[float],
                 crashes: dict[str, Sequence[int]], starts: int, path: str | Path, *, title: str,
                 learnt: float | None = None, ratio: float = 1.2) -> Path:
    """Top: median lap / limit (centre line, racing line) against μ, ``ratio`` dashed; bottom: crashes.

    Args:
        grips: the cells' μ [-], in increasing or given order (drawn at their values).
        centre_ratio: median flying lap / centre-line limit per cell [-] (nan: no lap).
        racing_ratio: median flying lap / racing-line limit per cell [-].
        crashes: reason → starts that crashed that way, per cell (stacked bars).
        starts: validation starts per cell (the bars' full height).
        path: PNG to write.
        title: figure title.
        learnt: the μ the policy was learnt at (a vertical line).
        ratio: the acceptance ratio drawn as a horizontal line.
    """
    x = np.asarray(grips, dtype=float)
    fig, (top, bottom) = new_figure(nrows=2, sharex=True, figsize=(6.4, 5.6),
                                    gridspec_kw={"height_ratios": (3, 2)})
    top.plot(x, centre_ratio, "o-", color="#d84315", label="median lap / centre-line limit")
    top.plot(x, racing_ratio, "s--", color="#1565c0", label="median lap / racing-line limit")
    top.axhline(ratio, color="#616161", lw=1, ls=":", label=f"{ratio:.2f} × the limit")
    top.axhline(1.0, color="#bdbdbd", lw=1)
    finite = [v for v in (*centre_ratio, *racing_ratio) if np.isfinite(v)]
    top.set_ylim(0.9, max([ratio, *finite]) * 1.3)  # headroom for the legend
    for g, r in zip(x, centre_ratio, strict=True):
        if not np.isfinite(r):
            top.text(g, 1.05, "no lap", ha="center", fontsize=8, color="#616161")
    top.set_ylabel("lap time / QSS limit [-]")
    top.set_title(title)
    width = 0.6 * (float(np.min(np.diff(np.sort(x)))) if x.size > 1 else 0.2)
    base = np.zeros(x.size)
    for k, (why, counts) in enumerate(sorted(crashes.items())):
        values = np.asarray(counts, dtype=float)
        bottom.bar(x, values, width, bottom=base, color=REASON_COLOURS[k % len(REASON_COLOURS)], label=why)
        base += values
    bottom.set_ylim(0, max(starts, 1))
    bottom.set_ylabel(f"crashes (of {starts} starts)")
    bottom.set_xlabel("tyre–road grip μ [-]")
    bottom.set_xticks(x)
    bottom.set_xticklabels([f"{g:g}" + ("\n(learnt)" if g == learnt else "") for g in x])
    if learnt is not None:
        for ax in (top, bottom):
            ax.axvline(learnt, color="#2e7d32", lw=1, alpha=0.5, label="learnt μ" if ax is top else None)
    top.legend(loc="upper left", ncols=2)
    if crashes:
        bottom.legend(loc="upper left", ncols=len(crashes), bbox_to_anchor=(0, 1.18))
    return save(fig, path)
