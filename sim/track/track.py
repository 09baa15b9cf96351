"""A track: pieces of one width chained from a start pose (thesis 5.1, Figure 5.2.1).

Pure geometry (no pymunk): total length, closed or open, kerb polylines, where a point is,
and the self-crossing check that the spec's ``problems()`` reports.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim.angles import wrap
from sim.track.centreline import Centreline
from sim.track.pieces import Bend, Point, StartPose, Straight

Piece = Straight | Bend | Centreline  # each piece spec of sim.track.spec builds one (``build(pose, width)``)


@dataclass(frozen=True)
class Location:
    """Where a point is on the track."""

    piece: int  # index of the piece
    s: float  # [m] arc length from the track start along the centre line
    lateral: float  # [m] offset from the centre line, positive left
    on_track: bool  # within [0, length] and |lateral| ≤ width/2


class Track:
    """A sequence of pieces of constant width W.

    Args:
        pieces: chained pieces (each starts where the previous ends).
        closed: the last piece ends at the first piece's start (a circuit).
        kerb_tolerance: largest distance [m] between a kerb polyline and its true arc.
        name: shown in scenes and reports.
    """

    def __init__(self, pieces: Sequence[Piece], *, closed: bool = False,
                 kerb_tolerance: float = 5e-4, name: str = "track") -> None:
        if not pieces:
            raise ValueError("a track needs at least one piece")
        self.pieces = tuple(pieces)
        self.closed = closed
        self.kerb_tolerance = kerb_tolerance
        self.name = name
        self.width = pieces[0].width
        self._hint = 0  # the piece the last located point was on (points come in driving order)
        self.offsets = tuple(np.concatenate([[0.0], np.cumsum([p.length for p in pieces])]).tolist())

    @property
    def length(self) -> float:
        """Centre-line length [m]."""
        return self.offsets[-1]

    @property
    def start(self) -> StartPose:
        """Start pose of the centre line."""
        return self.pieces[0].start

    @property
    def end(self) -> StartPose:
        """End pose of the centre line."""
        return self.pieces[-1].end

    def piece_at(self, s: float) -> int:
        """Index of the piece holding arc length s (clamped to the ends)."""
        i = int(np.searchsorted(self.offsets, s, side="right")) - 1
        return min(max(i, 0), len(self.pieces) - 1)

    def position(self, s: float, lateral: float = 0.0) -> Point:
        """World point at track arc length s [m] and lateral offset [m]."""
        i = self.piece_at(s)
        return self.pieces[i].position(s - self.offsets[i], lateral)

    def heading_at(self, s: float) -> float:
        """Heading of travel [rad] at track arc length s."""
        i = self.piece_at(s)
        return self.pieces[i].heading_at(s - self.offsets[i])

    def normal_at(self, s: float) -> float:
        """Direction θ [rad] of the inward normal of the left kerb (heading − 90°), as in (5.2.4)."""
        return self.heading_at(s) - math.pi / 2

    def locate(self, point: Point) -> Location:
        """The piece a point is on (the nearest centre line among pieces whose span holds it)."""
        best: tuple[float, int, float, float] | None = None
        hint = self._hint
        piece = self.pieces[hint]
        s, lat = piece.local_coordinates(point)
        if 0.0 <= s <= piece.length and abs(lat) <= self.width / 2 + 1e-12:
            return Location(hint, self.offsets[hint] + s, lat, True)
        for i, piece in enumerate(self.pieces):
            s, lat = piece.local_coordinates(point)
            outside = max(0.0, -s, s - piece.length)
            score = outside * 1e6 + abs(lat)
            if best is None or score < best[0]:
                best = (score, i, s, lat)
        assert best is not None
        _, i, s, lat = best
        self._hint = i
        piece = self.pieces[i]
        on = -1e-12 <= s <= piece.length + 1e-12 and abs(lat) <= self.width / 2 + 1e-12
        return Location(i, self.offsets[i] + s, lat, on)

    def kerb_stations(self, side: str) -> list[float]:
        """Track arc lengths of the kerb polyline's vertices (shared vertices once)."""
        lateral = self.width / 2 if side == "left" else -self.width / 2
        stations: list[float] = []
        for offset, piece in zip(self.offsets, self.pieces, strict=False):
            local = piece.kerb_stations(lateral, self.kerb_tolerance)
            stations.extend(offset + s for s in (local if not stations else local[1:]))
        return stations

    def kerb(self, side: str) -> list[Point]:
        """Polyline of the left or right kerb, piece after piece; bends as chords within tolerance."""
        lateral = self.width / 2 if side == "left" else -self.width / 2
        points = [self.position(s, lateral) for s in self.kerb_stations(side)]
        if self.closed:
            points[-1] = points[0]
        return points

    def kerb_normals(self, side: str) -> list[Point]:
        """Unit normals of the true kerb at the polyline's vertices, pointing into the track."""
        turn = -math.pi / 2 if side == "left" else math.pi / 2
        return [(math.cos(h), math.sin(h)) for h in
                (self.heading_at(s) + turn for s in self.kerb_stations(side))]

    def closure_gap(self) -> tuple[float, float]:
        """(distance [m], heading difference [rad]) between the end and the start pose."""
        a, b = self.end, self.start
        return math.hypot(a.x - b.x, a.y - b.y), abs(wrap(a.heading - b.heading))

    def centre_samples(self, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """Centre-line points every ``spacing`` [m] or less: (s (n,), xy (n, 2))."""
        n = max(2, math.ceil(self.length / spacing) + 1)
        s = np.linspace(0.0, self.length, n)
        return s, np.array([self.position(v) for v in s])

    def too_close(self) -> tuple[int, int, float] | None:
        """Two stretches of track whose kerbs touch or cross (the track crosses itself).

        Centre-line points more than 2W apart along the track must be at least W apart in
        the plane, else the two stretches' kerbs overlap. Returns (later piece, earlier piece,
        distance [m]) of the closest offending pair, or None. Neighbours come from a k-d tree,
        so long tracks cost O(n log n).
        """
        from scipy.spatial import cKDTree

        w = self.width
        s, xy = self.centre_samples(w / 8)
        pairs = cKDTree(xy).query_pairs(w * (1 - 1e-9), output_type="ndarray")
        if pairs.size == 0:
            return None
        i, j = pairs[:, 0], pairs[:, 1]
        along = np.abs(s[i] - s[j])
        if self.closed:
            along = np.minimum(along, self.length - along)
        bad = along > 2 * w
        if not bad.any():
            return None
        i, j = i[bad], j[bad]
        dist = np.hypot(*(xy[i] - xy[j]).T)
        k = int(np.argmin(dist))
        pi, pj = self.piece_at(float(s[i[k]])), self.piece_at(float(s[j[k]]))
        return max(pi, pj), min(pi, pj), float(dist[k])

    def bounds(self, margin: float = 0.0) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of both kerbs, grown by ``margin`` [m]."""
        pts = np.array(self.kerb("left") + self.kerb("right"))
        lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])
