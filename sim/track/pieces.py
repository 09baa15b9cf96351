"""Track pieces: straights and circular bends behind one geometry interface (STYLE.md item 5).

Free-form centre lines through points live in :mod:`sim.track.centreline`; the union of the
three is ``sim.track.track.Piece``.

Every piece has a centre line parametrised by arc length ``s`` ∈ [0, length] and a signed
``lateral`` offset, positive to the LEFT of the direction of travel. The left kerb is at
``lateral = +width/2``, the right kerb at ``-width/2``; the thesis's d (distance to the left
kerb, 5.2.4) is ``width/2 - lateral``. Angles are radians, counter-clockwise from +x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.angles import wrap

Point = tuple[float, float]


@dataclass(frozen=True)
class StartPose:
    """Where a piece starts: a centre-line point and the heading of travel."""

    x: float  # [m]
    y: float  # [m]
    heading: float  # [rad]


@dataclass(frozen=True)
class Straight:
    """A straight piece of constant width."""

    start: StartPose
    length: float  # [m] centre-line length
    width: float  # [m] kerb to kerb

    def heading_at(self, s: float) -> float:
        """Heading of travel [rad] at arc length s."""
        return self.start.heading

    def position(self, s: float, lateral: float = 0.0) -> Point:
        """World point at arc length s [m] and lateral offset [m] (positive left)."""
        c, n = math.cos(self.start.heading), math.sin(self.start.heading)
        return (self.start.x + s * c - lateral * n, self.start.y + s * n + lateral * c)

    def local_coordinates(self, point: Point) -> tuple[float, float]:
        """(s, lateral) of a world point; s may fall outside [0, length]."""
        dx, dy = point[0] - self.start.x, point[1] - self.start.y
        c, n = math.cos(self.start.heading), math.sin(self.start.heading)
        return dx * c + dy * n, -dx * n + dy * c

    def kerb_stations(self, lateral: float, tolerance: float) -> list[float]:
        """Arc lengths of the kerb polyline's vertices (the two ends)."""
        return [0.0, self.length]

    @property
    def end(self) -> StartPose:
        """Pose at the end of the piece (the next piece's start)."""
        x, y = self.position(self.length)
        return StartPose(x, y, self.start.heading)


def arc_chords(angle: float, radius: float, tolerance: float) -> int:
    """Chords of an arc of ``angle`` [rad] and ``radius`` [m] that keep within ``tolerance`` [m] of it.

    A chord of a circle of radius r spanning δ misses the arc by r(1 - cos(δ/2)) (the sagitta).
    """
    if radius <= tolerance:
        return 1
    half = math.acos(1.0 - tolerance / radius)
    return max(1, math.ceil(angle / (2.0 * half)))


@dataclass(frozen=True)
class Bend:
    """A circular bend: centre-line radius, turned angle, left (anticlockwise) or right."""

    start: StartPose
    radius: float  # [m] centre-line radius
    angle: float  # [rad] turned angle, > 0
    turn: str  # "left" | "right"
    width: float  # [m]

    @property
    def sign(self) -> float:
        """+1 for a left (anticlockwise) bend, -1 for a right one."""
        return 1.0 if self.turn == "left" else -1.0

    @property
    def length(self) -> float:
        """Centre-line length [m]."""
        return self.radius * self.angle

    @property
    def centre(self) -> Point:
        """Centre of the circle [m]."""
        h = self.start.heading
        return (self.start.x - self.sign * self.radius * math.sin(h),
                self.start.y + self.sign * self.radius * math.cos(h))

    def _phi(self, s: float) -> float:
        """Polar angle about the centre of the centre-line point at s."""
        return self.start.heading - self.sign * math.pi / 2 + self.sign * s / self.radius

    def heading_at(self, s: float) -> float:
        """Heading of travel [rad] at arc length s."""
        return self.start.heading + self.sign * s / self.radius

    def kerb_radius(self, lateral: float) -> float:
        """Radius [m] of the circle at lateral offset ``lateral``."""
        return self.radius - self.sign * lateral

    def position(self, s: float, lateral: float = 0.0) -> Point:
        """World point at arc length s [m] and lateral offset [m] (positive left)."""
        cx, cy = self.centre
        r, phi = self.kerb_radius(lateral), self._phi(s)
        return (cx + r * math.cos(phi), cy + r * math.sin(phi))

    def local_coordinates(self, point: Point) -> tuple[float, float]:
        """(s, lateral) of a world point, the angle measured from the middle of the arc."""
        cx, cy = self.centre
        r = math.hypot(point[0] - cx, point[1] - cy)
        phi = math.atan2(point[1] - cy, point[0] - cx)
        mid = self._phi(self.length / 2)
        s = self.length / 2 + self.sign * wrap(phi - mid) * self.radius
        return s, self.sign * (self.radius - r)

    def segments_for(self, lateral: float, tolerance: float) -> int:
        """Chords keeping the kerb at ``lateral`` within ``tolerance`` [m] of its arc (:func:`arc_chords`)."""
        return arc_chords(self.angle, self.kerb_radius(lateral), tolerance)

    def kerb_stations(self, lateral: float, tolerance: float) -> list[float]:
        """Arc lengths of the kerb polyline's vertices: chords with vertices on the arc."""
        n = self.segments_for(lateral, tolerance)
        return [self.length * i / n for i in range(n + 1)]

    @property
    def end(self) -> StartPose:
        """Pose at the end of the piece."""
        x, y = self.position(self.length)
        return StartPose(x, y, self.heading_at(self.length))

