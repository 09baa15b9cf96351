"""A free-form track piece: a smooth centre line through given points (issue 8, item 1).

The points are in the piece's own frame, in metres: the origin is the end of the previous
piece (the piece's start, implied, never listed), x points along the heading there and y to
its left. The centre line is a parametric cubic spline through the start and the points,
parametrised by chord length, leaving the start along +x (so it joins the previous piece with
no kink) and either arriving at the last point with a given heading or, by default, with zero
curvature there (scipy's ``CubicSpline``, clamped start, clamped or natural end).

The spline is sampled finely (sub-intervals of at most W/32, at least 8 per pair of points),
its arc length integrated by 6-point Gauss–Legendre quadrature on each sub-interval, and the
samples (point, unit tangent, curvature) kept as a table in arc length. Between samples the
centre line is the cubic Hermite curve through the two samples with their tangents: the same
curve to ~1e-9 m, arc-length parametrised, and evaluated in pure Python (no scipy per call).
It offers the interface of straights and bends (STYLE.md item 5): ``position(s, lateral)``,
``local_coordinates(point)``, ``heading_at(s)``, ``width``, ``length``, ``kerb_stations`` and
``end``; beyond its ends it continues as the tangent straight, as a straight piece would.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from sim.track.pieces import Point, StartPose

MIN_CHORD = 1e-6  # [m] consecutive points closer than this are "repeated"
MAX_SAMPLES = 200_000  # samples of one piece's table, at most
KERB_CHORD = 1 / 16  # longest kerb chord over W: keeps v from the blended vertex normals within 1e-3
MAX_KERB_CHORDS = 20_000  # the W/16 cap gives way on pieces longer than 1250 W (curvature still rules)
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)


def _frame(points: Sequence[Point]) -> np.ndarray:
    """The start (0, 0) and the points as an (n + 1, 2) array; ValueError if unusable."""
    pts = np.vstack([[0.0, 0.0], np.asarray(points, dtype=float).reshape(-1, 2)])
    if len(pts) < 3:
        raise ValueError("a centre line needs at least 2 points after its start")
    if not np.isfinite(pts).all():
        raise ValueError("centre-line points must be finite numbers")
    chords = np.hypot(*np.diff(pts, axis=0).T)
    if not np.isfinite(chords).all() or chords.min() < MIN_CHORD:
        raise ValueError(f"consecutive centre-line points must be at least {MIN_CHORD:g} m apart")
    return pts


@dataclass(frozen=True)
class Centreline:
    """A smooth free-form piece through ``points`` (metres, in the piece's frame; see the module).

    Attributes:
        start: pose of the piece's start (the previous piece's end).
        points: points after the start, (x along the start heading, y to its left) [m].
        width: W, kerb to kerb [m].
        end_heading: heading at the last point relative to the start heading [rad]; None: free
            (zero curvature at the last point).
    """

    start: StartPose
    points: tuple[Point, ...]
    width: float  # [m]
    end_heading: float | None = None  # [rad] relative to start.heading
    _table: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_table", _sample(self))

    @property
    def length(self) -> float:
        """Centre-line length [m]."""
        return self._table["s"][-1]

    def _at(self, s: float) -> tuple[float, float, float, float, int, float]:
        """(x, y, unit tangent x, y, sample interval k, fraction u) of the centre line at s."""
        t = self._table
        ss, xs, ys, tx, ty = t["s"], t["x"], t["y"], t["tx"], t["ty"]
        if s <= 0.0:
            return xs[0] + s * tx[0], ys[0] + s * ty[0], tx[0], ty[0], 0, 0.0
        if s >= ss[-1]:
            d = s - ss[-1]
            return xs[-1] + d * tx[-1], ys[-1] + d * ty[-1], tx[-1], ty[-1], len(ss) - 2, 1.0
        k = min(bisect_right(ss, s) - 1, len(ss) - 2)
        h = ss[k + 1] - ss[k]
        u = (s - ss[k]) / h
        u2, u3 = u * u, u * u * u
        a, b, c, e = 2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * h, -2 * u3 + 3 * u2, (u3 - u2) * h
        x = a * xs[k] + b * tx[k] + c * xs[k + 1] + e * tx[k + 1]
        y = a * ys[k] + b * ty[k] + c * ys[k + 1] + e * ty[k + 1]
        da, db, dc, de = (6 * u2 - 6 * u) / h, 3 * u2 - 4 * u + 1, (6 * u - 6 * u2) / h, 3 * u2 - 2 * u
        dx = da * xs[k] + db * tx[k] + dc * xs[k + 1] + de * tx[k + 1]
        dy = da * ys[k] + db * ty[k] + dc * ys[k + 1] + de * ty[k + 1]
        norm = math.hypot(dx, dy)
        return x, y, dx / norm, dy / norm, k, u

    def position(self, s: float, lateral: float = 0.0) -> Point:
        """World point at arc length s [m] and lateral offset [m] (positive left)."""
        x, y, tx, ty, _, _ = self._at(s)
        return (x - lateral * ty, y + lateral * tx)

    def heading_at(self, s: float) -> float:
        """Heading of travel [rad] at arc length s (continuous along the piece, not wrapped)."""
        _, _, tx, ty, k, u = self._at(s)
        ref = self._table["heading"][k] * (1 - u) + self._table["heading"][k + 1] * u
        a = math.atan2(ty, tx)
        return a + 2 * math.pi * round((ref - a) / (2 * math.pi))

    def curvature_at(self, s: float) -> float:
        """Signed curvature [1/m] at s (positive turning left), interpolated between samples."""
        if s <= 0.0 or s >= self.length:
            return 0.0
        _, _, _, _, k, u = self._at(s)
        kappa = self._table["kappa"]
        return kappa[k] * (1 - u) + kappa[k + 1] * u

    def local_coordinates(self, point: Point) -> tuple[float, float]:
        """(s, lateral) of a world point: its foot on the nearest stretch of the centre line.

        A first guess comes from the nearest sample chord, found by walking from the last answer
        (points come in driving order) and kept if the foot is on the piece within W/2 (on a
        valid track no other stretch can be nearer), else by a search over all chords; Newton
        steps on (point − C(s))·T(s) = 0 refine it. Beyond the ends s runs on along the tangent
        straights.
        """
        t = self._table
        s, lateral = self._foot(point, self._walk(point))
        if not (0.0 <= s <= t["s"][-1] and abs(lateral) <= self.width / 2):
            s, lateral = self._foot(point, self._search(point))
        return s, lateral

    def _chord(self, k: int, px: float, py: float) -> tuple[float, float]:
        """(squared distance, fraction along) from a point to sample chord k."""
        t = self._table
        dx, dy, ex, ey = px - t["x"][k], py - t["y"][k], t["dx"][k], t["dy"][k]
        u = min(1.0, max(0.0, (dx * ex + dy * ey) * t["inv_ee"][k]))
        rx, ry = dx - u * ex, dy - u * ey
        return rx * rx + ry * ry, u

    def _walk(self, point: Point) -> float:
        """Arc length at the locally nearest chord, walking downhill from the last answer's chord."""
        t = self._table
        px, py = point
        k, last = t["hint"][0], len(t["dx"]) - 1
        best = self._chord(k, px, py)
        for step in (1, -1):
            while 0 <= k + step <= last:
                trial = self._chord(k + step, px, py)
                if trial[0] >= best[0]:
                    break
                k, best = k + step, trial
        t["hint"][0] = k
        return t["s"][k] + best[1] * (t["s"][k + 1] - t["s"][k])

    def _search(self, point: Point) -> float:
        """Arc length at the nearest chord, over all chords."""
        t = self._table
        px, py = point
        dx, dy = px - t["ax"], py - t["ay"]
        u = (dx * t["ex"] + dy * t["ey"]) * t["iee"]
        np.clip(u, 0.0, 1.0, out=u)
        dx -= u * t["ex"]
        dy -= u * t["ey"]
        k = int(np.argmin(dx * dx + dy * dy))
        t["hint"][0] = k
        return t["s"][k] + float(u[k]) * (t["s"][k + 1] - t["s"][k])

    def _foot(self, point: Point, s: float) -> tuple[float, float]:
        """(s, lateral) of the foot of ``point``, by Newton steps from the guess s."""
        ss, kappa = self._table["s"], self._table["kappa"]
        px, py = point
        lateral = 0.0
        for _ in range(12):
            x, y, tx, ty, k, u = self._at(s)
            dx, dy = px - x, py - y
            along, lateral = dx * tx + dy * ty, dy * tx - dx * ty
            if abs(along) < 1e-11:
                break
            bend = kappa[k] * (1 - u) + kappa[k + 1] * u if 0.0 < s < ss[-1] else 0.0
            s += along / max(0.1, 1.0 - bend * lateral)
        return s, lateral

    def min_radius(self) -> tuple[float, int]:
        """(smallest radius of curvature [m] of the spline, index of the data point nearest it).

        The index counts the start as -1 and ``points[0]`` as 0. Checked at the samples and at
        the quadrature nodes between them (seven spline evaluations per sub-interval).
        """
        return self._table["min_radius"], self._table["min_radius_near"]

    def longest_turn_under(self, radius: float) -> float:
        """Degrees turned by the longest one-way stretch whose radius of curvature is under ``radius``."""
        ss, kappa = self._table["s"], self._table["kappa"]
        best = run = 0.0
        sign = 0.0
        for k in range(len(kappa) - 1):
            mid = (kappa[k] + kappa[k + 1]) / 2
            tight = abs(mid) * radius > 1.0
            same = tight and math.copysign(1.0, mid) == sign
            run = (run if same else 0.0) + (abs(mid) * (ss[k + 1] - ss[k]) if tight else 0.0)
            sign = math.copysign(1.0, mid) if tight else 0.0
            best = max(best, run)
        return math.degrees(best)

    def kerb_stations(self, lateral: float, tolerance: float) -> list[float]:
        """Arc lengths of the kerb polyline's vertices, each chord within ``tolerance`` [m] of the kerb.

        A chord spanning Δ of centre line on the kerb at ``lateral`` misses it by about
        Δ²·|κ|·|1 − κ·lateral|/8 (the sagitta of the offset curve, whose curvature is
        κ/(1 − κ·lateral)); each chord takes the largest curvature over its span, and is at most
        W/16 long (KERB_CHORD) so the normals blended between its vertices stay within 1e-3 rad.
        """
        t = self._table
        ss, kappa = t["s"], t["kappa"]
        f = [abs(k) * abs(1.0 - k * lateral) for k in kappa]
        total = ss[-1]
        cap = max(KERB_CHORD * self.width, total / MAX_KERB_CHORDS)
        stations, s = [0.0], 0.0
        while total - s > 1e-9:
            step = self._kerb_step(f, s, s + cap, cap, tolerance)
            left = total - s
            if left <= step:
                s = total
            elif left < 2 * step and left / 2 <= self._kerb_step(f, s, total, cap, tolerance):
                s += left / 2  # split the rest in two rather than leave a sliver at the end
            else:
                s += step
            stations.append(s)
        return stations

    def _kerb_step(self, f: list[float], a: float, b: float, cap: float, tolerance: float) -> float:
        """Longest chord [m] whose sagitta stays within tolerance over the samples in [a, b]."""
        ss = self._table["s"]
        lo, hi = max(0, bisect_right(ss, a) - 1), bisect_right(ss, b) + 1
        worst = max(f[lo:hi])
        return cap if worst <= 0.0 else min(cap, 0.95 * math.sqrt(8.0 * tolerance / worst))

    @property
    def end(self) -> StartPose:
        """Pose at the end of the piece (the next piece's start)."""
        t = self._table
        return StartPose(t["x"][-1], t["y"][-1], t["heading"][-1])


def _sample(piece: Centreline) -> dict:
    """The arc-length table of a centre line: samples in world coordinates, curvature, chords."""
    from scipy.interpolate import CubicSpline

    pts = _frame(piece.points)
    chords = np.hypot(*np.diff(pts, axis=0).T)
    knots = np.concatenate([[0.0], np.cumsum(chords)])
    end = ((2, [0.0, 0.0]) if piece.end_heading is None else
           (1, [math.cos(piece.end_heading), math.sin(piece.end_heading)]))
    spline = CubicSpline(knots, pts, bc_type=((1, [1.0, 0.0]), end))
    per = np.maximum(8, np.ceil(chords / (piece.width / 32)))
    if per.sum() > MAX_SAMPLES:  # a piece thousands of W long: coarser samples, bounded work
        per = np.maximum(8, np.floor(per * MAX_SAMPLES / per.sum()))
    per = per.astype(int)
    t = np.concatenate([np.linspace(a, b, n, endpoint=False) for a, b, n in zip(knots[:-1], knots[1:], per,
                                                                                 strict=True)] + [knots[-1:]])
    h = np.diff(t)
    nodes = t[:-1, None] + h[:, None] * (_GAUSS_X + 1) / 2
    speed_nodes = np.hypot(*spline(nodes, 1).transpose(2, 0, 1))
    s = np.concatenate([[0.0], np.cumsum(speed_nodes @ _GAUSS_W * h / 2)])
    d1, d2 = spline(t, 1), spline(t, 2)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    if not (np.isfinite(s).all() and speed.min() > 0):
        raise ValueError("the centre line's spline is degenerate (points too close or too far apart)")
    kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    radius, near = _min_radius(spline, nodes, kappa, t, knots)
    heading = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    h0 = piece.start.heading
    c, n = math.cos(h0), math.sin(h0)
    p = spline(t)
    x, y = piece.start.x + c * p[:, 0] - n * p[:, 1], piece.start.y + n * p[:, 0] + c * p[:, 1]
    tx, ty = (c * d1[:, 0] - n * d1[:, 1]) / speed, (n * d1[:, 0] + c * d1[:, 1]) / speed
    x[0], y[0] = piece.start.x, piece.start.y
    ex, ey = np.diff(x), np.diff(y)
    iee = 1.0 / np.maximum(ex * ex + ey * ey, 1e-300)
    return {"s": s.tolist(), "x": x.tolist(), "y": y.tolist(), "tx": tx.tolist(), "ty": ty.tolist(),
            "heading": (heading + h0).tolist(), "kappa": kappa.tolist(), "min_radius": radius,
            "min_radius_near": near, "ax": x[:-1], "ay": y[:-1], "ex": ex, "ey": ey, "iee": iee,
            "dx": ex.tolist(), "dy": ey.tolist(), "inv_ee": iee.tolist(), "hint": [0]}


def _min_radius(spline, nodes: np.ndarray, kappa: np.ndarray, t: np.ndarray,  # noqa: ANN001
                knots: np.ndarray) -> tuple[float, int]:
    """Smallest radius of curvature over samples and quadrature nodes, and the nearest data point."""
    flat = nodes.ravel()
    d1, d2 = spline(flat, 1), spline(flat, 2)
    k_nodes = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.hypot(d1[:, 0], d1[:, 1]) ** 3
    where = np.concatenate([t, flat])
    all_k = np.concatenate([np.abs(kappa), k_nodes])
    i = int(np.argmax(all_k))
    radius = math.inf if all_k[i] == 0 else float(1.0 / all_k[i])
    return radius, int(np.argmin(np.abs(knots - where[i]))) - 1
