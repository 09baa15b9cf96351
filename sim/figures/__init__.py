"""Figures: the one home of matplotlib (Agg backend, no display), with a shared style.

Area modules (``sim.figures.bandit``, ``sim.figures.learning``, …) import ``plt`` from here
and save through :func:`save`, which writes atomically.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

from sim.atomic import atomic_path  # noqa: E402

STYLE: dict[str, Any] = {
    "figure.figsize": (7.0, 4.5),
    "figure.dpi": 110,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "font.size": 10,
    "axes.titlesize": 11,
    "legend.fontsize": 9,
    "legend.frameon": False,
    "savefig.bbox": "tight",
    # Stable bytes for the same data: no timestamps or software tags in the PNG.
    "svg.hashsalt": "steer",
}
plt.rcParams.update(STYLE)  # type: ignore[arg-type]

__all__ = ["plt", "save", "new_figure"]


def new_figure(**kwargs: Any) -> tuple[Any, Any]:
    """A new (figure, axes) pair in the shared style."""
    return plt.subplots(**kwargs)


def save(fig: Any, path: str | Path) -> Path:
    """Save ``fig`` as PNG atomically (no metadata, so bytes are reproducible); close it."""
    target = Path(path)
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None})
    plt.close(fig)
    return target
