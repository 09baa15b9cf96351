"""The static layer: ground grid, track surface, kerbs and lines, drawn once per animation."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sim.render import style
from sim.render.camera import Camera
from sim.snapshot import Line, Scene


def _closed(points: np.ndarray) -> bool:
    return len(points) > 2 and bool(np.allclose(points[0], points[-1], atol=1e-6))


def _area(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))))


def grid_step(span: float) -> float:
    """A 1-2-5 grid spacing giving about 10–25 lines over ``span`` [m]."""
    raw = max(span, 1e-9) / 15
    base = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 5, 10):
        if base * m >= raw:
            return base * m
    return base * 10


def draw_ground(pg: Any, surf: Any, cam: Camera, fine: bool = True) -> None:
    """Fill the background and a metre grid (every 5th line darker)."""
    surf.fill(style.BACKGROUND)
    if not fine:
        return
    w, h = surf.get_size()
    x_lo, x_hi = cam.x0, cam.x0 + w / cam.scale
    y_hi, y_lo = cam.y0, cam.y0 - h / cam.scale
    step = grid_step(max(x_hi - x_lo, y_hi - y_lo))
    if step * cam.scale < 6:
        return
    for axis, lo, hi in ((0, x_lo, x_hi), (1, y_lo, y_hi)):
        for k in range(math.floor(lo / step), math.ceil(hi / step) + 1):
            colour = style.GRID_MAJOR if k % 5 == 0 else style.GRID_MINOR
            if axis == 0:
                px = round(cam.px(k * step, 0)[0])
                pg.draw.line(surf, colour, (px, 0), (px, h))
            else:
                py = round(cam.px(0, k * step)[1])
                pg.draw.line(surf, colour, (0, py), (w, py))


def draw_track_surface(pg: Any, surf: Any, cam: Camera, kerbs: list[np.ndarray]) -> None:
    """Fill the road between the left and the right kerb (open or closed track)."""
    if len(kerbs) != 2 or min(len(k) for k in kerbs) < 2:
        return
    left, right = kerbs
    if _closed(left) and _closed(right):
        outer, inner = (left, right) if _area(left) >= _area(right) else (right, left)
        pg.draw.polygon(surf, style.TRACK, cam.many(outer).tolist())
        pg.draw.polygon(surf, style.BACKGROUND, cam.many(inner).tolist())
    else:
        ring = np.vstack((left, right[::-1]))
        pg.draw.polygon(surf, style.TRACK, cam.many(ring).tolist())


def _dashes(px: np.ndarray, dash: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """Cut a pixel polyline into alternate pieces of length ``dash`` (the odd ones)."""
    seg = np.diff(px, axis=0)
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    total = float(lengths.sum())
    cum = np.concatenate(([0.0], np.cumsum(lengths)))
    out = []
    for k in range(1, int(total / dash), 2):
        a, b = k * dash, min((k + 1) * dash, total)
        out.append((_at(px, cum, a), _at(px, cum, b)))
    return out


def _at(px: np.ndarray, cum: np.ndarray, s: float) -> np.ndarray:
    i = int(np.clip(np.searchsorted(cum, s) - 1, 0, len(px) - 2))
    span = cum[i + 1] - cum[i]
    f = 0.0 if span <= 0 else (s - cum[i]) / span
    return px[i] + (px[i + 1] - px[i]) * f


def draw_kerb(pg: Any, surf: Any, cam: Camera, kerb: np.ndarray, width: int) -> None:
    """A kerb: dark edge, red band with white stripes (racing kerb look)."""
    if len(kerb) < 2:
        return
    px = cam.many(kerb)
    pts = px.tolist()
    pg.draw.lines(surf, style.KERB, False, pts, width + 2 if width >= 2 else 1)
    if width < 2:
        return
    pg.draw.lines(surf, style.KERB_RED, False, pts, width)
    for a, b in _dashes(px, max(3.0 * width, 6.0)):
        pg.draw.line(surf, style.KERB_WHITE, a.tolist(), b.tolist(), width)


def draw_line(pg: Any, surf: Any, cam: Camera, line: Line, width: int) -> None:
    """Start (green), finish (chequered), centre (dashed white) or grid line."""
    a, b = np.array(cam.px(*line.a)), np.array(cam.px(*line.b))
    if line.kind == "finish":
        _chequer(pg, surf, a, b, max(width, 3))
    elif line.kind == "start":
        pg.draw.line(surf, style.START, a.tolist(), b.tolist(), max(width, 2))
    elif line.kind == "centre":
        for p, q in _dashes(np.vstack((a, b)), 8.0):
            pg.draw.line(surf, style.CENTRE, p.tolist(), q.tolist(), 1)
    else:
        pg.draw.line(surf, style.GRID_MAJOR, a.tolist(), b.tolist(), 1)


def _chequer(pg: Any, surf: Any, a: np.ndarray, b: np.ndarray, square: int) -> None:
    d = b - a
    n_len = float(np.hypot(*d))
    if n_len == 0:
        return
    u = d / n_len
    v = np.array([-u[1], u[0]]) * square
    count = max(int(n_len / square), 1)
    step = d / count
    for i in range(count):
        for row in (0, 1):
            colour = style.INK if (i + row) % 2 == 0 else style.KERB_WHITE
            p = a + step * i + v * (row - 1)
            quad = [p, p + step, p + step + v, p + v]
            pg.draw.polygon(surf, colour, [q.tolist() for q in quad])


def draw_static(pg: Any, surf: Any, cam: Camera, scene: Scene, factor: float) -> None:
    """Everything that does not move, onto ``surf`` through ``cam``."""
    kerbs = [np.asarray(k, dtype=float).reshape(-1, 2) for k in scene.kerbs]
    own_grid = any(line.kind == "grid" for line in scene.lines)
    draw_ground(pg, surf, cam, fine=factor > 0.5 and not own_grid)
    draw_track_surface(pg, surf, cam, kerbs)
    for line in scene.lines:
        if line.kind in ("centre", "grid"):
            draw_line(pg, surf, cam, line, 1)
    kerb_w = max(1, round(4 * factor))
    for kerb in kerbs:
        draw_kerb(pg, surf, cam, kerb, kerb_w)
    for line in scene.lines:
        if line.kind not in ("centre", "grid"):
            draw_line(pg, surf, cam, line, max(2, round(5 * factor)))
