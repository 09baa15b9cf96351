"""Figures of the lap task: speed against distance over the limits, the g-g diagram, the driven line."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from sim.figures import new_figure, plt, save

KMH = 3.6  # km/h per m/s


def speed_distance(driven: tuple[np.ndarray, np.ndarray], centre: tuple[np.ndarray, np.ndarray],
                   racing: tuple[np.ndarray, np.ndarray], path: str | Path, *, title: str) -> Path:
    """The learnt lap's speed [m/s] against centre-line distance [m], over both QSS limit profiles."""
    fig, ax = new_figure(figsize=(8.0, 4.2))
    ax.plot(*centre, color="#9e9e9e", lw=1.4, label="limit, centre line")
    ax.plot(*racing, color="#1565c0", lw=1.2, ls="--", label="limit, racing line")
    ax.plot(*driven, color="#d84315", lw=1.6, label="learnt lap")
    ax.set_xlabel("distance along the centre line [m]")
    ax.set_ylabel("speed [m/s]")
    top = max(float(np.nanmax(centre[1])), float(np.nanmax(racing[1])), float(np.nanmax(driven[1])))
    ax.set_ylim(0.0, top * 1.1)
    right = ax.secondary_yaxis("right", functions=(lambda v: v * KMH, lambda k: k / KMH))
    right.set_ylabel("[km/h]")
    ax.set_title(title)
    ax.legend(loc="lower right")
    return save(fig, path)


def gg_diagram(ax_long: np.ndarray, ax_lat: np.ndarray, grip: float, path: str | Path, *, title: str,
               limit: tuple[np.ndarray, np.ndarray] | None = None) -> Path:
    """Lateral against longitudinal acceleration [m/s²] of the lap, with the μ·g circle."""
    fig, ax = new_figure(figsize=(5.2, 5.0))
    t = np.linspace(0.0, 2 * math.pi, 361)
    ax.plot(grip * np.cos(t), grip * np.sin(t), color="#616161", lw=1.2, label=f"μ·g = {grip:.3g} m/s²")
    if limit is not None:
        ax.scatter(limit[1], limit[0], s=3, color="#1565c0", alpha=0.4, label="limit, centre line")
    ax.scatter(ax_lat, ax_long, s=5, color="#d84315", alpha=0.6, label="learnt lap (per decision)")
    reach = 1.3 * max(grip, float(np.nanmax(np.abs(ax_long), initial=0.0)),
                      float(np.nanmax(np.abs(ax_lat), initial=0.0)))
    reach = min(reach, 3 * grip)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.set_xlabel("lateral a_y [m/s²] (left +)")
    ax.set_ylabel("longitudinal a_x [m/s²]")
    ax.set_title(title)
    ax.legend(loc="lower left", fontsize=8)
    return save(fig, path)


def driven_line(track: Any, xy: np.ndarray, speed: np.ndarray, line: np.ndarray, path: str | Path, *,
                title: str) -> Path:
    """The track's kerbs, the racing line, and the driven line coloured by speed [km/h]."""
    fig, ax = new_figure(figsize=(8.0, 6.0))
    for side in ("left", "right"):
        k = np.asarray(track.kerb(side))
        ax.plot(k[:, 0], k[:, 1], color="#424242", lw=1.2)
    ax.plot(line[:, 0], line[:, 1], color="#1565c0", lw=1.0, ls="--", label="racing line (minimum curvature)")
    points = ax.scatter(xy[:, 0], xy[:, 1], c=speed * KMH, s=6, cmap="plasma", label="learnt lap", zorder=3)
    bar = fig.colorbar(points, ax=ax, shrink=0.8)
    bar.set_label("speed [km/h]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    return save(fig, path)


__all__ = ["speed_distance", "gg_diagram", "driven_line", "plt"]
