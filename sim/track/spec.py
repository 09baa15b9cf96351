"""Track scenario files: frozen specs loaded from ``scenarios/tracks/*.toml`` (thesis 5.1).

A track file is plain TOML::

    kind = "track"                # file kind marker (required value "track")
    name = "thesis"
    width = 0.5                   # W [m], kerb to kerb
    closed = false                # true: a circuit whose last piece ends at the start
    kerb_tolerance = 0.0005       # [m] largest gap between a kerb chord and its arc

    [start]                       # centre-line start pose
    x = 6.25                      # [m]
    y = 0.0                       # [m]
    heading = 90.0                # [°] direction of travel, anticlockwise from +x

    [[pieces]]                    # pieces in driving order
    kind = "straight"
    length = 5.0                  # [m]

    [[pieces]]
    kind = "bend"
    radius = 1.0                  # [m] centre-line radius, at least W/2
    angle = 90.0                  # [°] turned angle, in (0, 360)
    turn = "right"                # "left" (anticlockwise) or "right"

    [[pieces]]                    # a free-form stretch: a smooth curve through points
    kind = "centreline"
    points = [[1.0, 0.3], [2.0, -0.3], [3.0, 0.0]]  # [m] x along the piece's start heading, y to its left
    end_heading = 0.0             # [°] optional heading at the last point, relative to the start's

A centre line's points are relative to the end of the previous piece and its heading (the
start itself is implied); the curve leaves the start along that heading, so it never kinks
(see :mod:`sim.track.centreline`). Its radius of curvature must stay at least W/2.

Geometry errors name the piece: ``pieces[1].radius: bend radius 0.2 m is under W/2 = 0.25 m``,
``pieces[3]: the track crosses itself or its kerbs touch (comes within 0.1 m of pieces[0])``,
an unknown ``kind`` lists the known ones, a non-positive length or width gives the range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from sim.scenario.schema import from_mapping, param, read_toml
from sim.track.centreline import MIN_CHORD, Centreline
from sim.track.pieces import Bend, StartPose, Straight, arc_chords
from sim.track.track import Piece, Track

MAX_PIECES = 500  # pieces of one track
LENGTH_PER_WIDTH = 2000  # most centre-line length per metre of width (the self-crossing check samples at W/8)
MAX_KERB_SEGMENTS = 20_000  # kerb chords of all bends together (each is a physics segment)


@dataclass(frozen=True)
class StartSpec:
    """Start pose of the centre line."""

    x: float = param("x of the centre-line start point", "m", default=0.0, ge=-1e5, le=1e5)
    y: float = param("y of the centre-line start point", "m", default=0.0, ge=-1e5, le=1e5)
    heading: float = param("direction of travel at the start, anticlockwise from +x", "°", default=0.0,
                           ge=-360, le=360)


@dataclass(frozen=True)
class StraightSpec:
    """A straight piece."""

    kind: Literal["straight"] = param("piece kind")
    length: float = param("centre-line length", "m", ge=0.001, le=1000)

    def build(self, pose: StartPose, width: float) -> Straight:
        """The straight starting at ``pose``."""
        return Straight(pose, float(self.length), width)


@dataclass(frozen=True)
class BendSpec:
    """A circular bend."""

    kind: Literal["bend"] = param("piece kind")
    radius: float = param("centre-line radius (at least W/2)", "m", gt=0, le=1000)
    angle: float = param("angle turned", "°", gt=0, lt=360)
    turn: Literal["left", "right"] = param("left = anticlockwise, right = clockwise")

    def build(self, pose: StartPose, width: float) -> Bend:
        """The bend starting at ``pose`` (its angle in radians)."""
        return Bend(pose, float(self.radius), math.radians(self.angle), str(self.turn), width)


@dataclass(frozen=True)
class CentrelineSpec:
    """A free-form stretch for tracks that are not arcs and straights: a smooth curve through points.

    Points are in the piece's frame: from the end of the previous piece (the start, implied),
    x along its heading, y to its left. The curve leaves the start along that heading.
    """

    kind: Literal["centreline"] = param("piece kind")
    points: tuple[tuple[float, float], ...] = param(
        "[x, y] points the smooth centre line passes through, relative to the piece's start (the previous "
        "piece's end, implied, not listed): x along its heading, y to its left; the radius of curvature "
        "must stay at least W/2", "m", min_items=2, max_items=1000, ge=-1e4, le=1e4)
    end_heading: float | None = param("heading at the last point relative to the start heading (absent: "
                                      "free, with zero curvature there)", "°", default=None, gt=-360, lt=360)

    def build(self, pose: StartPose, width: float) -> Centreline:
        """The centre line starting at ``pose`` (its end heading in radians)."""
        end = None if self.end_heading is None else math.radians(self.end_heading)
        return Centreline(pose, tuple((float(x), float(y)) for x, y in self.points), width, end)

    def problems(self) -> list[tuple[str, str]]:
        """Repeated points: each must be at least MIN_CHORD from the one before it (or the start)."""
        found = []
        previous = (0.0, 0.0)
        for i, point in enumerate(self.points):
            if math.hypot(point[0] - previous[0], point[1] - previous[1]) < MIN_CHORD:
                before = "the piece's start [0, 0] (implied: list only the points after it)" if i == 0 \
                    else f"points[{i - 1}]"
                found.append((f"points[{i}]", f"repeats {before}: consecutive points must be at least "
                              f"{MIN_CHORD:g} m apart"))
            previous = point
        return found


PieceSpec = StraightSpec | BendSpec | CentrelineSpec


@dataclass(frozen=True)
class TrackSpec:
    """A track: pieces of one width chained from a start pose (thesis 5.1, Figure 5.2.1)."""

    kind: Literal["track"] = param("file kind marker")
    pieces: tuple[PieceSpec, ...] = param("pieces in driving order", min_items=1, max_items=MAX_PIECES)
    name: str = param("track name shown in titles", default="track")
    width: float = param("W: track width, kerb to kerb", "m", default=0.5, ge=0.01, le=100)
    closed: bool = param("a circuit: the last piece must end at the start pose", default=False)
    kerb_tolerance: float = param("largest distance between a kerb chord and its true arc", "m",
                                  default=5e-4, ge=1e-6, le=1)
    start: StartSpec = param("centre-line start pose", default=StartSpec())

    def problems(self) -> list[tuple[str, str]]:
        """Geometry checks naming the piece: bend radius under W/2, closure, self-crossing."""
        found: list[tuple[str, str]] = []
        for i, p in enumerate(self.pieces):
            if isinstance(p, BendSpec) and p.radius < self.width / 2:
                found.append((f"pieces[{i}].radius", f"bend radius {p.radius:g} m is under "
                              f"W/2 = {self.width / 2:g} m (the inner kerb would fold over)"))
        if self.kerb_tolerance >= 0.01 * self.width:
            found.append(("kerb_tolerance", f"must be under 1 % of W ({0.01 * self.width:g} m)"))
        found += self.size_problems()
        if found:
            return found
        track = self.build()
        found = self.curvature_problems(track)
        if found:
            return found
        if self.closed:
            gap, turn = track.closure_gap()
            if gap > 1e-6 * max(1.0, track.length) or turn > 1e-6:
                found.append((f"pieces[{len(self.pieces) - 1}]", "a closed track must end at its start: "
                              + closure_advice(track)))
        clash = track.too_close()
        if clash is not None:
            later, earlier, dist = clash
            found.append((f"pieces[{later}]", f"the track crosses itself or its kerbs touch "
                          f"(centre line within {dist:.3g} m < W of pieces[{earlier}])"))
        return found

    def size_problems(self) -> list[tuple[str, str]]:
        """Tracks too long for their width, or bends needing too many kerb chords (slow to check and run)."""
        length, chords = 0.0, 0
        for p in self.pieces:
            if isinstance(p, StraightSpec):
                length += p.length
            elif isinstance(p, BendSpec):
                length += p.radius * math.radians(p.angle)
                chords += sum(arc_chords(math.radians(p.angle), r, self.kerb_tolerance)
                              for r in (p.radius - self.width / 2, p.radius + self.width / 2))
            else:
                points = [(0.0, 0.0), *p.points]
                length += sum(math.dist(a, b) for a, b in zip(points, points[1:], strict=False))
        found = []
        if length > LENGTH_PER_WIDTH * self.width:
            found.append(("pieces", f"centre line of about {length:.4g} m is over {LENGTH_PER_WIDTH} × W "
                          f"= {LENGTH_PER_WIDTH * self.width:g} m: shorten the pieces or widen the track"))
        if chords > MAX_KERB_SEGMENTS:
            found.append(("kerb_tolerance", f"the bends' kerbs need {chords} chords at this tolerance "
                          f"(at most {MAX_KERB_SEGMENTS}): raise kerb_tolerance or shorten the bends"))
        return found

    def curvature_problems(self, track: Track) -> list[tuple[str, str]]:
        """Centre-line pieces whose radius of curvature falls under W/2, naming the nearest point."""
        found = []
        for i, piece in enumerate(track.pieces):
            if not isinstance(piece, Centreline):
                continue
            radius, near = piece.min_radius()
            if radius < self.width / 2:
                where = "points" if near < 0 else f"points[{near}]"
                found.append((f"pieces[{i}].{where}", f"centre line radius of curvature {radius:.3g} m "
                              f"{'at the start' if near < 0 else 'near this point'} is under "
                              f"W/2 = {self.width / 2:g} m (the inner kerb would fold over)"))
        return found

    def summary(self, refs: Mapping[str, Any] | None = None, experiment: Any = None) -> list[str]:
        """Pieces, length, min radius and closure of the track: its geometry only.

        The race car's start feasibility on it is the race's (:func:`sim.race.starts.feasibility_lines`).

        ``refs`` (the scenarios a file names) and ``experiment`` are unused: a track names none.
        """
        track = self.build()
        bends = [p for p in self.pieces if isinstance(p, BendSpec)]
        free = [p for p in track.pieces if isinstance(p, Centreline)]  # centre lines through points
        left = sum(1 for p in bends if p.turn == "left")
        radii = [(p.radius, f"{p.radius:g} m") for p in bends]
        radii += [(r, f"{r:.3g} m") for r in (p.min_radius()[0] for p in free)]
        radius = min(radii)[1] if radii else "none (no bends)"
        right = len(bends) - left
        straight = len(self.pieces) - len(bends) - len(free)
        lines = [
            f'track "{self.name}": {len(self.pieces)} pieces ({straight} straight, '
            f"{left} left bend{'s' * (left != 1)}, {right} right bend{'s' * (right != 1)}"
            + (f", {len(free)} centre line{'s' * (len(free) != 1)} through points)" if free else ")"),
            f"length {track.length:.4g} m, width W = {self.width:g} m, min radius {radius}",
        ]
        if self.closed:
            gap, turn = track.closure_gap()
            lines.append(f"closed: the end meets the start (gap {gap:.2g} m, {math.degrees(turn):.2g}°)")
        else:
            end = track.end
            lines.append(f"open: start ({self.start.x:g}, {self.start.y:g}) heading {self.start.heading:g}°, "
                         f"finish ({end.x:.4g}, {end.y:.4g}) heading {math.degrees(end.heading):.4g}°")
        return lines

    def build(self) -> Track:
        """The track geometry, built once per spec (the checks and every later caller share it).

        Each piece spec builds its piece where the one before it ends.
        """
        built = self.__dict__.get("_track")
        if built is None:
            pose = StartPose(self.start.x, self.start.y, math.radians(self.start.heading))
            pieces: list[Piece] = []
            for spec in self.pieces:
                pieces.append(spec.build(pose, self.width))
                pose = pieces[-1].end
            built = Track(pieces, closed=self.closed, kerb_tolerance=self.kerb_tolerance, name=self.name)
            object.__setattr__(self, "_track", built)  # a cache, not a field: ==, replace() ignore it
        return built


def closure_advice(track: Track) -> str:
    """Where a circuit's end misses its start, in the start's frame, and the edit that closes it.

    A turn that is not a whole number of turns is named first (no straight can fix it); else the
    miss along and across the start heading, each with a straight that runs that way to lengthen
    or shorten (moving one straight by δ moves the end by δ along that straight), or "add a straight".
    """
    start, end = track.start, track.end
    h0 = start.heading
    turned = math.degrees(end.heading - h0)
    whole = 360.0 * round(turned / 360.0) or math.copysign(360.0, turned)  # a circuit turns ≥ one whole turn
    if abs(turned - whole) > 1e-4:
        away = math.hypot(end.x - start.x, end.y - start.y)
        return (f"its turns add up to {turned:.4g}°, not {whole:.0f}°: change the bends by "
                f"{whole - turned:+.4g}° in all (ends {away:.3g} m away)")
    dx, dy = start.x - end.x, start.y - end.y  # what the end still has to travel
    along, left = dx * math.cos(h0) + dy * math.sin(h0), -dx * math.sin(h0) + dy * math.cos(h0)
    parts, fixes = [], []
    for miss, word, offset in ((along, "along", 0.0), (left, "across", math.pi / 2)):
        if abs(miss) <= 1e-6 * max(1.0, track.length):
            continue
        if word == "along":
            parts.append(f"ends {abs(miss):.3g} m {'short' if miss > 0 else 'past the start'} along the "
                         "start heading")
        else:
            parts.append(f"ends {abs(miss):.3g} m to the {'right' if miss > 0 else 'left'} of the start")
        fixes.append(_straight_fix(track, miss, h0 + offset))
    return "; ".join(f"{p}: {f}" for p, f in zip(parts, fixes, strict=True))


def _straight_fix(track: Track, miss: float, direction: float) -> str:
    """The first straight running along ``direction`` (either way) that can absorb ``miss`` [m]."""
    for i, piece in enumerate(track.pieces):
        if not isinstance(piece, Straight):
            continue
        rel = math.remainder(piece.start.heading - direction, 2 * math.pi)
        for sign in (1.0, -1.0):
            if abs(math.remainder(rel - (0.0 if sign > 0 else math.pi), 2 * math.pi)) < 1e-6:
                delta = sign * miss
                if delta > 0:
                    return f"lengthen pieces[{i}] by {delta:.3g} m or add a straight"
                if piece.length + delta > 1e-9:
                    return f"shorten pieces[{i}] by {-delta:.3g} m"
    if abs(math.remainder(direction - track.start.heading, 2 * math.pi)) < 1e-9:
        return f"add a straight of {abs(miss):.3g} m along the start heading"
    return "no straight runs across the start heading: change a bend's radius or add such a straight"


_LOADED: dict[tuple[str, str, bool], TrackSpec] = {}  # (real path, text, quote) → the spec loaded
_KEEP = 64  # tracks kept loaded at most


def load_track(path: str | Path, *, quote: bool = True) -> TrackSpec:
    """Load and check a track file (ScenarioError, one line per problem).

    ``quote=False``: a track an experiment names; the messages leave its values out. The same
    file with the same bytes gives the same (frozen) spec within a process, so its track is
    built once however many parts of a command load it (the run page's playground among them).
    """
    text, data = read_toml(path)  # read once (ScenarioError for a missing, binary or malformed file)
    key = (str(Path(path).resolve()), text, quote)
    if key not in _LOADED:
        if len(_LOADED) >= _KEEP:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = from_mapping(TrackSpec, data, source=str(path), text=text, base=Path(path).parent,
                                    quote=quote)
    return _LOADED[key]
