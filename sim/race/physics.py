"""The race's pymunk world: static kerbs, start line, finish sensor and the car (thesis 5.1–5.2).

The only pymunk module of the race. Kerbs are chains of static segments (bends as chords),
offset outwards by their half-thickness so their track-facing surface lies on the kerb line;
all static shapes are sensors, so touching them is reported by collision callbacks and never
deflects the car. The car is a dynamic circle with gravity off and its velocity set each
decision step (a kinematic body would never collide with static shapes). The distance to the
left kerb and its normal come from a nearest-point query filtered to the left-kerb category,
so the query never returns the car's own shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from sim.dynamics._chipmunk import lib as _lib
from sim.race.spec import CarSettings
from sim.track.pieces import Point
from sim.track.track import Track

LEFT, RIGHT, LINES, CAR = 1, 2, 4, 8
CAR_TYPE, KERB_TYPE, FINISH_TYPE, START_TYPE = 1, 2, 3, 4


@dataclass(frozen=True)
class KerbReading:
    """Distance to the left kerb and the kerb's inward unit normal at the nearest point."""

    d: float  # [m]
    normal: Point  # unit vector pointing from the kerb into the track
    point: Point  # nearest kerb point [m]


def offset_polyline(points: list[Point], by: float, side: str) -> list[tuple[Point, Point]]:
    """Each segment of a polyline shifted by ``by`` [m] to its left or right."""
    sign = 1.0 if side == "left" else -1.0
    segs = []
    for (ax, ay), (bx, by_) in zip(points[:-1], points[1:], strict=True):
        length = math.hypot(bx - ax, by_ - ay)
        nx, ny = -(by_ - ay) / length * sign * by, (bx - ax) / length * sign * by
        segs.append(((ax + nx, ay + ny), (bx + nx, by_ + ny)))
    return segs


class RaceWorld:
    """A pymunk space holding one track and one car; built once per run, reset per episode.

    Args:
        track: the geometry.
        car: car and stepping settings.

    Raises:
        ValueError: if the car could tunnel through a kerb between substeps.
    """

    def __init__(self, track: Track, car: CarSettings) -> None:
        if car.tunnelling_margin() >= 0:
            raise ValueError(
                f"car travels {car.speed * car.dt / car.substeps:.4g} m per substep, not under its "
                f"diameter plus the kerb thickness ({2 * car.radius + car.kerb_thickness:.4g} m): "
                "raise substeps")
        self.track, self.car = track, car
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self._build_static()
        self.body = pymunk.Body(1.0, math.inf)
        self.shape = pymunk.Circle(self.body, car.radius)
        self.shape.collision_type = CAR_TYPE
        self.shape.filter = pymunk.ShapeFilter(categories=CAR, mask=LEFT | RIGHT | LINES)
        self.space.add(self.body, self.shape)
        self.heading = 0.0
        self.event = ""
        self.space.on_collision(CAR_TYPE, KERB_TYPE, begin=self._hit_kerb)
        self.space.on_collision(CAR_TYPE, START_TYPE, begin=self._hit_kerb)
        self.space.on_collision(CAR_TYPE, FINISH_TYPE, begin=self._hit_finish)
        self._left = pymunk.ShapeFilter(mask=LEFT)
        self._reach = 4 * track.width + 1.0  # [m] the kerb query's range (beyond it: d = reach)
        if _lib is not None:  # the fast kerb query's own: a reused result struct, shapes by C pointer
            from pymunk._chipmunk_cffi import ffi

            self._query = ffi.new("cpPointQueryInfo *")
            self._where_cp = {seg._shape: i for seg, i in self._where.items()}

    def _segment(self, a: Point, b: Point, radius: float, category: int, ctype: int) -> pymunk.Segment:
        seg = pymunk.Segment(self.space.static_body, a, b, radius)
        seg.sensor = True
        seg.collision_type = ctype
        seg.filter = pymunk.ShapeFilter(categories=category, mask=CAR)
        self.space.add(seg)
        return seg

    def _build_static(self) -> None:
        k = self.car.kerb_thickness / 2
        self._where: dict[pymunk.Shape, int] = {}
        self._chords: list[tuple[Point, Point, Point, Point]] = []
        for side, category in (("left", LEFT), ("right", RIGHT)):
            normals, points = self.track.kerb_normals(side), self.track.kerb(side)
            for i, (a, b) in enumerate(offset_polyline(points, k, side)):
                seg = self._segment(a, b, k, category, KERB_TYPE)
                if side == "left":
                    self._where[seg] = i
                    self._chords.append((points[i], points[i + 1], normals[i], normals[i + 1]))
        for a, b, ctype in self.lines():
            self._segment(a, b, k, LINES, ctype)

    def lines(self) -> list[tuple[Point, Point, int]]:
        """Finish line across the end (a sensor); an open track also gets a start line behind the car.

        The lines are pushed back by the kerb half-thickness so their near surface is at s = 0
        and s = length.
        """
        t, k = self.track, self.car.kerb_thickness / 2
        w = t.width / 2 + 2 * k
        out = []
        for s, sign, ctype in ((t.length, 1.0, FINISH_TYPE), (0.0, -1.0, START_TYPE)):
            if t.closed and ctype == START_TYPE:
                continue
            h = t.heading_at(s)
            x, y = t.position(s)
            x, y = x + sign * k * math.cos(h), y + sign * k * math.sin(h)
            out.append(((x + w * math.sin(h), y - w * math.cos(h)),
                        (x - w * math.sin(h), y + w * math.cos(h)), ctype))
        return out

    def _hit_kerb(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        if self.event != "finish":
            self.event = "off track"

    def _hit_finish(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        h = self.track.heading_at(self.track.length)
        vx, vy = self.body.velocity
        forward = vx * math.cos(h) + vy * math.sin(h) > 0
        self.event = "finish" if forward else "off track"

    def reset(self, position: Point, heading: float) -> None:
        """Put the car at ``position`` [m] with ``heading`` [rad]; clears contacts from the last episode."""
        self.space.remove(self.body, self.shape)
        self.body.position = position
        self.body.angle = heading
        self.heading = heading
        self.body.velocity = self._velocity(heading)
        self.space.add(self.body, self.shape)
        self.space.step(0.0)  # pymunk's bookkeeping (body checks, pending adds) before the fast loop
        self.event = ""

    def _velocity(self, heading: float) -> tuple[float, float]:
        return (self.car.speed * math.cos(heading), self.car.speed * math.sin(heading))

    def advance(self, turn: float) -> str:
        """Move Δt along the heading (5.2.1), then turn by ``turn`` [rad] (5.2.2).

        Stops at the first substep in which the car touches a kerb or the finish line.
        Returns the event: "", "off track" or "finish".
        """
        h = self.car.dt / self.car.substeps
        if _lib is None:
            self.body.velocity = self._velocity(self.heading)
            for _ in range(self.car.substeps):
                self.space.step(h)
                if self.event:
                    break
            self.heading += turn
            self.body.angle = self.heading
            self.body.velocity = self._velocity(self.heading)
            return self.event
        # the same through the C functions the Body and Space properties call (no Vec2d, no __setattr__)
        step, ptr, space, body = _lib.cpSpaceStep, self.space._space, self.space, self.body._body
        _lib.cpBodySetVelocity(body, self._velocity(self.heading))
        space._locked = True  # as Space.step does: callbacks must not add or remove shapes
        try:
            for _ in range(self.car.substeps):
                step(ptr, h)
                if self.event:
                    break
        finally:
            space._locked = False
        self.heading += turn
        _lib.cpBodySetAngle(body, self.heading)
        _lib.cpBodySetVelocity(body, self._velocity(self.heading))
        return self.event

    @property
    def position(self) -> Point:
        """Car position [m]."""
        p = self.body.position
        return (p.x, p.y)

    def left_kerb(self) -> KerbReading:
        """Nearest point of the left kerb: distance d [m] and inward normal (5.2.4, 5.2.6)."""
        reach = self._reach
        p = self.body.position
        q = self.space.point_query_nearest(p, reach, self._left)
        if q is None:
            return KerbReading(reach, (0.0, 0.0), (math.nan, math.nan))
        return KerbReading(q.distance, self._normal(self._where[q.shape], p.x, p.y), (q.point.x, q.point.y))

    def kerb_d_normal(self) -> tuple[float, Point]:
        """(d [m], inward unit normal) of :meth:`left_kerb`, bit for bit, without building the reading.

        The per-step query of :meth:`state`: through the C functions pymunk's ``Body.position`` and
        ``Space.point_query_nearest`` call, with one reused result struct (no Vec2d, no
        PointQueryInfo, no shape lookup through pymunk); :meth:`left_kerb` when ``_lib`` is None.
        """
        if _lib is None:
            reading = self.left_kerb()
            return reading.d, reading.normal
        p = _lib.cpBodyGetPosition(self.body._body)
        px, py = p.x, p.y
        info = self._query
        shape = _lib.cpSpacePointQueryNearest(self.space._space, (px, py), self._reach, self._left, info)
        if not shape:  # NULL: no left kerb within reach
            return self._reach, (0.0, 0.0)
        return info.distance, self._normal(self._where_cp[shape], px, py)

    def _normal(self, i: int, px: float, py: float) -> Point:
        """Kerb normal at the nearest point, from the segment's vertex normals (those of the true arc).

        A chord's flat normal would bias v by up to half the chord angle; instead the normal is
        blended linearly between the chord's vertex normals (smooth-normal shading) at the
        parameter t where the blended normal's line passes through the car. For a chord of an
        arc that line passes through the arc's centre, so the normal is the exact radial of 5.2.6;
        on a straight the vertex normals agree and it is the straight's normal. (px, py): the
        car's position [m], read once by :meth:`left_kerb`; ``i``: the nearest chord's index.
        """
        t, n = _blend(self._chords[i], px, py)
        j = i + 1 if t >= 1.0 else i - 1 if t <= 0.0 else i  # the radial may cross a neighbour chord
        if j != i:
            if self.track.closed:
                j %= len(self._chords)
            if 0 <= j < len(self._chords):
                t2, n2 = _blend(self._chords[j], px, py)
                if 0.0 < t2 < 1.0:
                    return n2
        return n

    def state(self) -> tuple[float, float]:
        """(d, v): distance to the left kerb and velocity away from it (5.2.4–5.2.6)."""
        d, (nx, ny) = self.kerb_d_normal()
        if _lib is None:
            vx, vy = self.body.velocity
        else:
            v = _lib.cpBodyGetVelocity(self.body._body)
            vx, vy = v.x, v.y
        return d, vx * nx + vy * ny


def _blend(chord: tuple[Point, Point, Point, Point], px: float, py: float) -> tuple[float, Point]:
    """(t, unit normal) where the normal blended along the chord points at (px, py)."""
    a, b, na, nb = chord
    ax, ay, ex, ey = px - a[0], py - a[1], b[0] - a[0], b[1] - a[1]
    dnx, dny = nb[0] - na[0], nb[1] - na[1]
    c0 = ax * na[1] - ay * na[0]
    c1 = (ax * dny - ay * dnx) - (ex * na[1] - ey * na[0])
    c2 = -(ex * dny - ey * dnx)
    t = _root_in_unit(c2, c1, c0)
    nx, ny = na[0] + t * dnx, na[1] + t * dny
    norm = math.hypot(nx, ny)
    return t, (nx / norm, ny / norm)


def _root_in_unit(c2: float, c1: float, c0: float) -> float:
    """The root of c2·t² + c1·t + c0 in [0, 1] nearest the middle (clamped; 0.5 if none is real)."""
    if abs(c2) < 1e-12:
        t = -c0 / c1 if abs(c1) > 1e-15 else 0.5
    else:
        disc = c1 * c1 - 4 * c2 * c0
        if disc < 0:
            return 0.5
        root = math.sqrt(disc)
        q = -0.5 * (c1 + math.copysign(root, c1))
        r0, r1 = q / c2, c0 / q if q != 0 else q / c2
        t = r1 if abs(r1 - 0.5) < abs(r0 - 0.5) else r0  # min((r0, r1), key=|r − ½|): the first on a tie
    return min(1.0, max(0.0, t))
