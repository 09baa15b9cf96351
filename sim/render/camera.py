"""Cameras: world metres (y up) → frame pixels (y down), fitted to the scene or following a body."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim.snapshot import BodyOutline, Scene, Snapshot

Bounds = tuple[float, float, float, float]


@dataclass(frozen=True)
class Camera:
    """A uniform-scale view: pixel = (x − x0, y0 − y) · scale.

    Attributes:
        scale: pixels per metre.
        x0: world x at the left edge of the view [m].
        y0: world y at the top edge of the view [m].
        size: (width, height) of the view [px].
    """

    scale: float
    x0: float
    y0: float
    size: tuple[int, int]

    def px(self, x: float, y: float) -> tuple[float, float]:
        """One world point → pixel coordinates."""
        return ((x - self.x0) * self.scale, (self.y0 - y) * self.scale)

    def many(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) world points → (N, 2) pixel coordinates."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.column_stack(((p[:, 0] - self.x0) * self.scale, (self.y0 - p[:, 1]) * self.scale))

    def pts(self, points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
        """A few world points → pixel coordinates (plain Python: faster than numpy for few)."""
        s, x0, y0 = self.scale, self.x0, self.y0
        return [((x - x0) * s, (y0 - y) * s) for x, y in points]

    def metres(self, length: float) -> float:
        """A world length in pixels."""
        return length * self.scale

    def shifted(self, dx_px: float, dy_px: float, size: tuple[int, int]) -> Camera:
        """The same scale, origin moved by (dx, dy) pixels, with a new view size."""
        return Camera(self.scale, self.x0 + dx_px / self.scale, self.y0 - dy_px / self.scale, size)


def fit(bounds: Bounds, size: tuple[int, int], margin: float = 0.05) -> Camera:
    """The camera showing ``bounds`` whole and centred in a ``size`` view, with a margin share."""
    xmin, ymin, xmax, ymax = bounds
    w, h = max(xmax - xmin, 1e-9), max(ymax - ymin, 1e-9)
    usable = (size[0] * (1 - 2 * margin), size[1] * (1 - 2 * margin))
    scale = min(usable[0] / w, usable[1] / h)
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    return Camera(scale, cx - size[0] / 2 / scale, cy + size[1] / 2 / scale, size)


def vehicle_extent(scene: Scene) -> float:
    """Overall length of the vehicle ensemble [m] (bodies' lengths, or disc diameters)."""
    total = sum(b.length if b.length > 0 else 2 * b.radius for b in scene.bodies)
    return total if total > 0 else 1.0


def track_width(scene: Scene) -> float:
    """Distance from the left kerb's first point to the right kerb's nearest vertex [m] (0 if none)."""
    if len(scene.kerbs) < 2 or not scene.kerbs[0] or not scene.kerbs[1]:
        return 0.0
    right = np.asarray(scene.kerbs[1], dtype=float)
    return float(np.min(np.hypot(*(right - np.asarray(scene.kerbs[0][0])).T)))


def follow_scale(scene: Scene, size: tuple[int, int], max_layer_px: int = 3000) -> float:
    """Pixels per metre of a follow camera: the vehicle spans about a quarter of the view width.

    At least three track widths stay in view. Never zooms out past fit-to-scene, and never
    so far in that the pre-drawn scene layer exceeds ``max_layer_px`` on a side.
    """
    xmin, ymin, xmax, ymax = scene.bounds
    fit_scale = fit(scene.bounds, size).scale
    want = size[0] / max(4 * vehicle_extent(scene), 3 * track_width(scene), 1e-9)
    cap = max_layer_px / max(xmax - xmin, ymax - ymin, 1e-9)
    return max(fit_scale, min(want, cap))


def content_bounds(scene: Scene, runs: Sequence[Sequence[Snapshot]]) -> Bounds:
    """What a fit camera should show: the scene's bounds if it has kerbs, else where the runs go.

    A scene without kerbs (the caravan's open yard) is mostly empty ground; fitting the bodies'
    paths (padded by the vehicle's length) shows the vehicles larger.
    """
    points = [(p.x, p.y) for snaps in runs for s in snaps for p in s.poses]
    if scene.kerbs or not points:
        return scene.bounds
    xs, ys = [x for x, _ in points], [y for _, y in points]
    pad = 0.6 * vehicle_extent(scene)
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    hw = max((max(xs) - min(xs)) / 2 + pad, pad * 2)
    hh = max((max(ys) - min(ys)) / 2 + pad, pad * 1.5)
    return (cx - hw, cy - hh, cx + hw, cy + hh)


def focus(snapshot: Snapshot, bodies: Sequence[BodyOutline] = ()) -> tuple[float, float]:
    """The point a follow camera centres on [m]: the mean of the bodies' outline centres.

    Without outlines, the mean of the poses' reference points.
    """
    points = [rotate((b.centre,), p.angle, p.x, p.y)[0] for b, p in zip(bodies, snapshot.poses, strict=False)]
    points = points or [(p.x, p.y) for p in snapshot.poses]
    n = max(len(points), 1)
    return (sum(x for x, _ in points) / n, sum(y for _, y in points) / n)


def follow(centre: tuple[float, float], scale: float, size: tuple[int, int]) -> Camera:
    """A camera of ``scale`` centred on ``centre``."""
    return Camera(scale, centre[0] - size[0] / 2 / scale, centre[1] + size[1] / 2 / scale, size)


def rotate(points: tuple[tuple[float, float], ...], angle: float, x: float,
           y: float) -> list[tuple[float, float]]:
    """Body-frame points → world points for a body at (x, y) heading ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in points]
