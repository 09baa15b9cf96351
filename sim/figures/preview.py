"""Preview pictures of scenario files (``steer scenario preview``): a track or a rig at rest."""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.figures import new_figure, save

KERB = ("#c62828", "#ffffff")


def _kerb_line(ax: Any, points: list[tuple[float, float]]) -> None:
    xy = np.asarray(points)
    ax.plot(xy[:, 0], xy[:, 1], color=KERB[0], lw=3.2, solid_capstyle="butt", zorder=3)
    ax.plot(xy[:, 0], xy[:, 1], color=KERB[1], lw=1.6, dashes=(2, 2), zorder=4)


def _across(ax: Any, track: Any, s: float, **line: Any) -> None:
    """The line across the track at arc length ``s`` [m] (start, finish, piece boundary)."""
    w = track.width / 2
    (x0, y0), (x1, y1) = track.position(s, w), track.position(s, -w)
    ax.plot([x0, x1], [y0, y1], **line)


PROBLEM = "#ff6f00"
_PIECE = re.compile(r"pieces\[(\d+)\]")


def track_preview(track: Any, path: str | Path, *, title: str = "",
                  problems: Sequence[tuple[str, str]] = ()) -> Path:
    """The track with kerbs, start and finish lines, piece numbers and the start heading arrow.

    ``track`` offers ``pieces``, ``offsets``, ``width``, ``length``, ``closed``,
    ``kerb(side)``, ``position(s, lateral)``, ``heading_at(s)`` and ``bounds(margin)``.
    ``problems``: (key, message) of a track that fails its checks; every piece a problem names
    (in its key or message) is drawn in orange with its problem number, a circuit that does not
    close gets its gap drawn, and the problems are listed under the picture.
    """
    fig, ax = new_figure(figsize=(7.0, 6.0 + 0.25 * len(problems)))
    left, right = track.kerb("left"), track.kerb("right")
    ring = np.asarray(left + right[::-1])
    ax.fill(ring[:, 0], ring[:, 1], color="#9e9e9e", alpha=0.35, lw=0, zorder=1)  # a ring when closed
    _kerb_line(ax, left)
    _kerb_line(ax, right)
    s = np.linspace(0.0, track.length, max(2, int(track.length / (track.width / 4)) + 1))
    centre = np.array([track.position(v) for v in s])
    ax.plot(centre[:, 0], centre[:, 1], color="#616161", lw=0.8, ls="--", zorder=2)
    for i, start in enumerate(track.offsets[:-1]):
        if i:
            _across(ax, track, start, color="#424242", lw=0.6, ls=":", zorder=2)
        mid = start + track.pieces[i].length / 2
        x, y = track.position(mid)
        ax.text(x, y, str(i), ha="center", va="center", fontsize=8, zorder=6,
                bbox={"boxstyle": "circle,pad=0.2", "fc": "white", "ec": "#424242", "lw": 0.6})
    _across(ax, track, 0.0, color="#2e7d32", lw=2.5, zorder=5,
            label="start/finish" if track.closed else "start")
    if not track.closed:
        _across(ax, track, track.length, color="#212121", lw=2.5, zorder=5, label="finish")
    _arrow(ax, track)
    if problems:
        _mark_problems(ax, track, problems)
    xmin, ymin, xmax, ymax = track.bounds(track.width)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best")
    ax.set_title(title or f"track {track.name}: {len(track.pieces)} pieces, {track.length:.4g} m, "
                 f"W = {track.width:g} m")
    return save(fig, path)


def _mark_problems(ax: Any, track: Any, problems: Sequence[tuple[str, str]]) -> None:
    """Orange pieces numbered by problem, the closing gap of a circuit, and the list under the axes."""
    marked: dict[int, list[int]] = {}
    for n, (key, message) in enumerate(problems, start=1):
        for i in sorted({int(m) for m in _PIECE.findall(f"{key} {message}")}):
            if i < len(track.pieces):
                marked.setdefault(i, []).append(n)
    for i, numbers in sorted(marked.items()):
        start, piece = track.offsets[i], track.pieces[i]
        s = np.linspace(start, start + piece.length, max(2, int(piece.length / (track.width / 8)) + 1))
        xy = np.array([track.position(v) for v in s])
        ax.plot(xy[:, 0], xy[:, 1], color=PROBLEM, lw=6, alpha=0.8, zorder=5, solid_capstyle="butt",
                label="problem" if i == min(marked) else None)
        x, y = track.position(start + piece.length / 2, -0.9 * track.width)
        ax.text(x, y, ",".join(f"!{k}" for k in numbers), color=PROBLEM, fontsize=9, fontweight="bold",
                ha="center", va="center", zorder=7)
    if track.closed and any("must end at its start" in m for _, m in problems):
        a, b = track.end, track.start
        ax.plot([a.x, b.x], [a.y, b.y], color=PROBLEM, lw=1.5, ls="--", zorder=7, label="closing gap")
    lines = "\n".join(textwrap.shorten(f"!{n} {key}: {message}" if key else f"!{n} {message}", 160)
                      for n, (key, message) in enumerate(problems, start=1))
    ax.text(0.0, -0.16, "\n".join(textwrap.fill(line, 100) for line in lines.split("\n")),
            transform=ax.transAxes, ha="left", va="top", fontsize=7, color="#bf360c")


def _arrow(ax: Any, track: Any) -> None:
    x, y = track.position(0.0)
    h = track.heading_at(0.0)
    size = max(track.width, 0.02 * max(track.length, track.width))
    ax.annotate("", xy=(x + size * math.cos(h), y + size * math.sin(h)), xytext=(x, y), zorder=7,
                arrowprops={"arrowstyle": "-|>", "color": "#1565c0", "lw": 2})


def _box(ax: Any, x0: float, x1: float, half: float, color: str, label: str) -> None:
    ax.fill([x0, x1, x1, x0], [-half, -half, half, half], color=color, alpha=0.35, lw=1.2, ec=color,
            label=label, zorder=2)


def _wheels(ax: Any, x: float, half: float, radius: float) -> None:
    for y in (-half, half):
        ax.fill([x - radius, x + radius, x + radius, x - radius], [y - 0.1, y - 0.1, y + 0.1, y + 0.1],
                color="#212121", zorder=3)
    ax.plot([x, x], [-half, half], color="#212121", lw=1, zorder=3)


def _dimension(ax: Any, x0: float, x1: float, y: float, text: str) -> None:
    ax.annotate("", xy=(x0, y), xytext=(x1, y), arrowprops={"arrowstyle": "<->", "lw": 0.9})
    ax.text((x0 + x1) / 2, y - 0.12, text, ha="center", va="top", fontsize=8)
    for x in (x0, x1):
        ax.plot([x, x], [y - 0.08, 0], color="#757575", lw=0.5, ls=":")


def rig_preview(rig: Any, path: str | Path, *, title: str = "") -> Path:
    """The car and caravan at rest, in line (Ψ = 0), with their dimensions (thesis Figure 4.3.1).

    The car faces +x; A (rear axle) is at the origin, F the front axle, B the tow ball, C the
    caravan axle.
    """
    fig, ax = new_figure(figsize=(8.0, 3.8))
    L, b, M = rig.wheelbase, rig.hitch_offset, rig.caravan_length
    car_back = -rig.car_rear_overhang
    _box(ax, car_back, car_back + rig.car_length, rig.car_width / 2, "#1565c0", "car")
    front = -b - rig.drawbar
    _box(ax, front - rig.caravan_body_length, front, rig.caravan_width / 2, "#ef6c00", "caravan")
    ax.plot([-b, front], [0, 0], color="#424242", lw=2, zorder=3)
    wheel = min(0.35, 0.08 * max(L, M))
    for x, half in ((0.0, rig.car_width / 2), (L, rig.car_width / 2), (-b - M, rig.caravan_width / 2)):
        _wheels(ax, x, half * 0.8, wheel)
    for x, name in ((L, "F"), (0.0, "A"), (-b, "B"), (-b - M, "C")):
        ax.plot([x], [0], "o", color="black", ms=4, zorder=5)
        ax.text(x, 0.12, name, ha="center", va="bottom", fontsize=9, zorder=6)
    low = -max(rig.car_width, rig.caravan_width) / 2 - 0.35
    _dimension(ax, 0.0, L, low, f"L = {L:g} m")
    _dimension(ax, -b, 0.0, low, f"b = {b:g} m")
    _dimension(ax, -b - M, -b, low, f"M = {M:g} m")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_ylim(low - 0.6, max(rig.car_width, rig.caravan_width) / 2 + 0.5)
    ax.legend(loc="lower left", ncol=2)
    ax.set_title(title or f"rig {rig.name} at rest (Figure 4.3.1): lock ±{rig.lock:g}°, "
                 f"jack-knife {rig.jackknife:g}°, speed {rig.speed:g} m/s")
    return save(fig, path)
