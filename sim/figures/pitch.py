"""A pitch drawn from above: yard, obstacles, start region, target, and runs' axle paths and ends."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sim.figures import new_figure, save

COLOURS = {"parked": "#2e7d32", "missed": "#ef6c00", "crash": "#c62828", "jack-knife": "#6a1b9a",
           "time limit": "#616161"}


def _obstacle(ax: Any, ob: Any) -> None:
    if ob.shape == "wall":
        ax.plot([ob.start[0], ob.end[0]], [ob.start[1], ob.end[1]], color="#5d4037",
                lw=max(2.0, 12 * ob.thickness), solid_capstyle="round", zorder=2)
    elif ob.shape == "post":
        ax.add_patch(_circle(ob.x, ob.y, ob.radius))
    else:
        xs, ys = zip(*ob.corners(), strict=True)
        ax.fill(xs, ys, color="#558b2f", alpha=0.8, zorder=2)
    if ob.shape == "wall":
        x, y = (ob.start[0] + ob.end[0]) / 2, (ob.start[1] + ob.end[1]) / 2
    else:
        x, y = ob.x, ob.y
    ax.text(x, y, ob.name, fontsize=7, ha="center", va="center", zorder=6, color="black")


def _circle(x: float, y: float, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((x, y), r, color="#37474f", zorder=3)


def pitch_figure(pitch: Any, path: str | Path, *, runs: Sequence[Any] = (), length: float = 3.5,
                 title: str = "") -> Path:
    """Draw ``pitch``; for each run (``.trace`` of (car, caravan) poses, ``.outcome``) its axle's path, end.

    ``length``: the rig's tow ball to axle M [m] (the caravan's pose is at the ball).
    """
    fig, ax = new_figure(figsize=(8.0, 6.0))
    x0, y0, x1, y1 = pitch.yard
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="#424242", lw=1.5)
    for ob in pitch.obstacles:
        _obstacle(ax, ob)
    xs, ys = zip(*pitch.start.corners(), strict=True)
    ax.fill(xs, ys, color="#1565c0", alpha=0.12, zorder=1, label="start region")
    t = pitch.target
    h = math.radians(t.heading)
    ax.add_patch(_ring(t.x, t.y, t.position_tolerance))
    ax.arrow(t.x, t.y, 1.5 * math.cos(h), 1.5 * math.sin(h), width=0.05, color="black", zorder=5)
    seen: set[str] = set()
    for run in runs:
        colour = COLOURS.get(run.outcome, "#000000")
        if run.trace:
            vans = [v for _, v, _ in run.trace]
            pts = [(v.x - length * math.cos(v.angle), v.y - length * math.sin(v.angle)) for v in vans]
            px, py = zip(*pts, strict=True)
            ax.plot(px, py, color=colour, lw=0.7, alpha=0.6, zorder=3,
                    label=None if run.outcome in seen else run.outcome)
            ax.plot([px[-1]], [py[-1]], "o", color=colour, ms=3, zorder=4)
            seen.add(run.outcome)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right")
    ax.set_title(title or f'pitch "{pitch.name}": target (arrow: caravan heading), start region (blue)')
    return save(fig, path)


def _ring(x: float, y: float, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((x, y), r, fill=False, color="black", lw=1.0, zorder=5)
