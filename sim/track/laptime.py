"""The quasi-steady-state (QSS) minimum lap time of a friction-limited car on a path; pure, no engine.

The car is a point mass m [kg] on tyres of grip μ [-] (g = 9.81 m/s²) with the game car's
longitudinal limits (:mod:`sim.dynamics.car`): a drive force F_d ≤ F_max [N], F_d ≤ P/v
(power P [W]) and F_d ≤ F_trac (what the driven axle's friction circle carries, see
:func:`traction_limit`); a brake force ≤ B [N]. One friction circle for the whole car: the
longitudinal acceleration a_x and the lateral a_y = v²·κ share

    a_x² + a_y² ≤ (μ·g)²        [m/s²]

so at curvature κ [1/m] the steady cornering speed is v_max = √(μ·g/|κ|) (a_x = 0), and the
longitudinal acceleration left at speed v is √((μ·g)² − (v²·κ)²).

The profile on a path sampled at stations s_0 < … < s_n (segment i between s_i and s_{i+1},
curvature κ_i at its middle):

1. v_lim at each station: the smaller of its two segments' √(μ·g/|κ|) (inf on a straight);
2. forward pass: w = v², dw/ds = 2·a_drive(v, κ), a_drive = min(F_max, P/v, F_trac)/m and
   within the circle; Heun's rule per segment, capped at v_lim²;
3. backward pass from the end: dw/ds = −2·a_brake(v, κ), a_brake = min(B/m, circle);
4. v = min of the two; T = Σ ds_i / ((v_i + v_{i+1})/2) [s] (exact for uniform acceleration).

On a closed path the passes run over three laps from and to rest, and the middle lap is kept
(the flying lap: the first lap's slowest corner forgets the start, the last's the end). This
is the standard QSS estimate: a lower bound for the game car, which moreover has yaw
dynamics, load transfer and a brake balance.

:func:`racing_line` gives a minimum-curvature line inside the track's width: lateral offsets
n_i ∈ [−W/2 + margin, W/2 − margin] at centre-line stations, minimising Σ|p_{i−1} − 2p_i + p_{i+1}|²
(p_i = c_i + n_i·N_i; a bounded linear least-squares problem, scipy's ``lsq_linear``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.dynamics.tyre import G
from sim.track.centreline import Centreline
from sim.track.pieces import Bend
from sim.track.track import Track


@dataclass(frozen=True)
class LimitCar:
    """The limits the QSS profile uses (SI units).

    Attributes:
        mass: m [kg]. mu: μ [-]. drive_force: F_max [N]. power: P [W] (inf: none).
        brake_force: B [N], both axles. traction: the driven axle's largest drive force [N]
        (inf: the whole circle). g: gravity [m/s²].
    """

    mass: float
    mu: float
    drive_force: float
    power: float = math.inf
    brake_force: float = math.inf
    traction: float = math.inf
    g: float = G

    @property
    def grip(self) -> float:
        """μ·g [m/s²], the radius of the friction circle."""
        return self.mu * self.g


def traction_limit(mu: float, mass: float, wheelbase: float, cog: float, cog_height: float,
                   g: float = G) -> float:
    """Largest rear-axle drive force F [N] of the game car: F ≤ μ·N_r, N_r = m·g·a_f/L + F·h/L.

    So F = μ·m·g·a_f/(L − μ·h) (a_f = L − cog the centre of mass to the front axle [m]); inf when
    μ·h ≥ L (the transfer would always keep up).
    """
    a_f = wheelbase - cog
    room = wheelbase - mu * cog_height
    return mu * mass * g * a_f / room if room > 0 else math.inf


def braking_limit(mu: float, mass: float, wheelbase: float, cog: float, cog_height: float,
                  balance: float, g: float = G) -> float:
    """Largest brake force B [N] of the game car before an axle locks, with its fixed balance β.

    Braking at B moves load forward: N_f = (m·g·a_r + B·h)/L, N_r = (m·g·a_f − B·h)/L. The front
    carries β·B ≤ μ·N_f and the rear (1 − β)·B ≤ μ·N_r, so
    B ≤ μ·m·g·a_f/((1 − β)·L + μ·h) (rear) and B ≤ μ·m·g·a_r/(β·L − μ·h) (front, when β·L > μ·h).
    With the ideal balance β = (a_r + μ·h)/L both bounds are μ·m·g; any other β brakes less (no ABS:
    the locked axle slides, :mod:`sim.dynamics.car`).
    """
    a_f = wheelbase - cog
    bound = math.inf
    if balance < 1.0:
        bound = mu * mass * g * a_f / ((1.0 - balance) * wheelbase + mu * cog_height)
    room = balance * wheelbase - mu * cog_height
    if balance > 0.0 and room > 0.0:
        bound = min(bound, mu * mass * g * cog / room)
    return bound


def _circle(grip: float, w: float, kappa: float) -> float:
    """√((μg)² − (w·κ)²) [m/s²]: the longitudinal acceleration the circle leaves at v² = w."""
    lat = w * abs(kappa)
    left = grip * grip - lat * lat
    return math.sqrt(left) if left > 0.0 else 0.0


def _drive(car: LimitCar, w: float, kappa: float) -> float:
    v = math.sqrt(max(w, 0.0))
    force = min(car.drive_force, car.traction, car.power / v if v > 0.0 else math.inf)
    return min(force / car.mass, _circle(car.grip, w, kappa))


def _brake(car: LimitCar, w: float, kappa: float) -> float:
    return min(car.brake_force / car.mass, _circle(car.grip, w, kappa))


@dataclass(frozen=True)
class Profile:
    """A QSS speed profile: stations s [m], speed v [m/s], time t [s] at each, curvature per segment."""

    s: np.ndarray
    v: np.ndarray
    t: np.ndarray
    kappa: np.ndarray  # [1/m] per segment (len(s) − 1)
    v_lim: np.ndarray  # [m/s] the cornering limit at each station

    @property
    def time(self) -> float:
        """T = ∫ ds/v [s] over the path."""
        return float(self.t[-1])

    def accelerations(self) -> tuple[np.ndarray, np.ndarray]:
        """(a_x, a_y) [m/s²] per segment: dv²/(2·ds) and v̄²·κ (the g-g diagram's points)."""
        ds = np.diff(self.s)
        ax = np.diff(self.v ** 2) / (2 * ds)
        vm = 0.5 * (self.v[1:] + self.v[:-1])
        return ax, vm ** 2 * self.kappa


def _passes(car: LimitCar, ds: np.ndarray, kappa: np.ndarray, v0: float,
            v_end: float) -> tuple[np.ndarray, np.ndarray]:
    """(v, v_lim) at each station after the forward and backward passes (module docstring, steps 1–3)."""
    n = len(ds)
    with np.errstate(divide="ignore"):
        seg_lim = np.where(kappa != 0.0, car.grip / np.abs(kappa), np.inf)  # v² limit per segment
    w_lim = np.empty(n + 1)
    w_lim[0], w_lim[-1] = seg_lim[0], seg_lim[-1]
    w_lim[1:-1] = np.minimum(seg_lim[:-1], seg_lim[1:])
    fwd = np.empty(n + 1)
    fwd[0] = min(v0 * v0, w_lim[0])
    for i in range(n):
        w, k, h = fwd[i], kappa[i], ds[i]
        k1 = 2.0 * _drive(car, w, k)
        k2 = 2.0 * _drive(car, min(w + h * k1, w_lim[i + 1]), k)
        fwd[i + 1] = min(w + 0.5 * h * (k1 + k2), w_lim[i + 1])
    back = np.empty(n + 1)
    back[-1] = min(v_end * v_end, fwd[-1])
    for i in range(n - 1, -1, -1):
        w, k, h = back[i + 1], kappa[i], ds[i]
        k1 = 2.0 * _brake(car, w, k)
        k2 = 2.0 * _brake(car, min(w + h * k1, w_lim[i]), k)
        back[i] = min(w + 0.5 * h * (k1 + k2), fwd[i])
    return np.sqrt(np.minimum(fwd, back)), np.sqrt(w_lim)


def qss_profile(car: LimitCar, s: np.ndarray, kappa: np.ndarray, *, closed: bool = False,
                v0: float = 0.0, v_end: float = math.inf) -> Profile:
    """The QSS profile on stations ``s`` [m] with curvature ``kappa`` [1/m] per segment.

    Open path: from ``v0`` [m/s], ending at most at ``v_end``. Closed path: the flying lap
    (three laps solved, the middle one kept; ``v0`` and ``v_end`` unused).
    """
    s, kappa = np.asarray(s, dtype=float), np.asarray(kappa, dtype=float)
    if s.ndim != 1 or len(s) < 2 or len(kappa) != len(s) - 1 or np.any(np.diff(s) <= 0):
        raise ValueError("qss_profile needs increasing stations and one curvature per segment")
    ds = np.diff(s)
    if closed:
        n = len(ds)
        v3, lim3 = _passes(car, np.tile(ds, 3), np.tile(kappa, 3), 0.0, 0.0)  # laps 1 and 3 absorb these
        v, v_lim = v3[n:2 * n + 1], lim3[n:2 * n + 1]
    else:
        v, v_lim = _passes(car, ds, kappa, v0, v_end)
    mean = 0.5 * (v[1:] + v[:-1])
    with np.errstate(divide="ignore"):
        dt = np.where(mean > 0.0, ds / mean, np.inf)
    return Profile(s, v, np.concatenate([[0.0], np.cumsum(dt)]), kappa, v_lim)


def centre_curvature(track: Track, s: float) -> float:
    """Signed curvature [1/m] of the centre line at arc length s (positive turning left)."""
    i = track.piece_at(s)
    piece = track.pieces[i]
    if isinstance(piece, Centreline):
        return float(piece.curvature_at(s - track.offsets[i]))
    if isinstance(piece, Bend):
        return piece.sign / piece.radius
    return 0.0


def stations(track: Track, spacing: float) -> np.ndarray:
    """Centre-line stations at most ``spacing`` [m] apart, every piece boundary among them."""
    out: list[float] = []
    for a, b in zip(track.offsets[:-1], track.offsets[1:], strict=True):
        k = max(1, math.ceil((b - a) / spacing))
        out.extend(np.linspace(a, b, k + 1)[:-1].tolist())
    out.append(track.length)
    return np.array(out)


def centre_profile(track: Track, car: LimitCar, spacing: float, **kw: float) -> Profile:
    """The QSS profile on the centre line (flying lap on a closed track, else from ``v0``)."""
    s = stations(track, spacing)
    kappa = np.array([centre_curvature(track, m) for m in 0.5 * (s[1:] + s[:-1])])
    return qss_profile(car, s, kappa, closed=track.closed, **kw)


@dataclass(frozen=True)
class Line:
    """A path on the track: points (n, 2) [m], their centre-line stations s [m] and offsets n [m]."""

    points: np.ndarray
    s: np.ndarray
    offset: np.ndarray
    closed: bool = False  # the last point repeats the first

    def arc_and_curvature(self) -> tuple[np.ndarray, np.ndarray]:
        """(arc length at each point [m], curvature per segment [1/m]: the circle through 3 points)."""
        p = self.points
        seg = np.hypot(*np.diff(p, axis=0).T)
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        node = np.zeros(len(p))
        a, b, c = p[:-2], p[1:-1], p[2:]
        cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        node[1:-1] = 2 * cross / (seg[:-1] * seg[1:] * np.hypot(*(c - a).T))
        if self.closed:  # the first (and last) point's neighbours wrap round
            a, b, c = p[-2], p[0], p[1]
            cross0 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
            node[0] = node[-1] = 2 * cross0 / (seg[-1] * seg[0] * math.hypot(*(c - a)))
        else:
            node[0], node[-1] = node[1], node[-2]
        return arc, 0.5 * (node[1:] + node[:-1])


def racing_line(track: Track, spacing: float, margin: float) -> Line:
    """The minimum-curvature line with |n| ≤ W/2 − ``margin`` [m] (module docstring).

    Stations every ``spacing`` [m] or less; on a closed track the line closes on itself.
    """
    from scipy.optimize import lsq_linear
    from scipy.sparse import lil_matrix

    s = stations(track, spacing)
    if track.closed:
        s = s[:-1]
    c = np.array([track.position(v) for v in s])
    h = np.array([track.heading_at(v) for v in s])
    normal = np.stack([-np.sin(h), np.cos(h)], axis=1)  # left of travel
    n = len(s)
    rows = range(n) if track.closed else range(1, n - 1)
    a = lil_matrix((2 * len(rows), n))
    b = np.zeros(2 * len(rows))
    for r, i in enumerate(rows):
        for j, weight in ((i - 1, 1.0), (i, -2.0), (i + 1, 1.0)):
            j %= n
            a[2 * r, j] += weight * normal[j, 0]
            a[2 * r + 1, j] += weight * normal[j, 1]
            b[2 * r] -= weight * c[j, 0]
            b[2 * r + 1] -= weight * c[j, 1]
    bound = track.width / 2 - margin
    if bound <= 0:
        raise ValueError(f"racing line: margin {margin:g} m leaves no width on a {track.width:g} m track")
    fit = lsq_linear(a.tocsr(), b, bounds=(-bound, bound), tol=1e-12, max_iter=5000)
    offset = np.clip(fit.x, -bound, bound)
    points = c + offset[:, None] * normal
    if track.closed:
        points, s, offset = np.vstack([points, points[:1]]), np.append(s, track.length), np.append(offset,
                                                                                                   offset[0])
    return Line(points, s, offset, track.closed)


def line_profile(track: Track, car: LimitCar, spacing: float, margin: float,
                 **kw: float) -> tuple[Line, Profile]:
    """The racing line and its QSS profile (its own arc length; ``Line.s`` maps it to the centre line)."""
    line = racing_line(track, spacing, margin)
    arc, kappa = line.arc_and_curvature()
    return line, qss_profile(car, arc, kappa, closed=track.closed, **kw)
