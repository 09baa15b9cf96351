"""The race's ``kinematic`` model: the thesis's point-vector car on the exact track geometry, no engine.

The car is a point at P moving V·Δt along its heading α each decision step (5.2.1), then
turning by the nudge Δα (5.2.2), as on ``physics``; what differs is how the world is read:

- Position on the track: the car's (s, lateral) comes from the track's own pieces
  (:meth:`sim.track.track.Track.locate`: exact arcs and splines), not from kerb chords.
- d = W/2 − lateral [m], the distance to the left kerb (5.2.4); v = V·sin(θ(s) − α) [m/s],
  the velocity along the left kerb's inward normal, θ(s) the track heading at s (5.2.6:
  the inward normal of the left kerb points to the right of the travel direction).
- Contacts, checked after each of the experiment's substeps: the car touches a kerb when
  |lateral| ≥ W/2 − r (r the car's radius, as the physics disc touches the kerb's surface);
  it finishes when the distance run along the track reaches the length minus r, moving
  forwards; it leaves backwards (the start line, or the finish line's back on a closed
  track) when s ≤ r (open) or s ≤ r − kerb thickness (closed), as the sensor lines sit.

So ``kinematic`` differs from ``physics`` only by the chords of the kerb polylines and the
substep at which a contact is seen; it needs no pymunk.
"""

from __future__ import annotations

import math

from sim.race.spec import CarSettings
from sim.track.pieces import Point
from sim.track.track import Track


class KinematicRaceWorld:
    """The point car on the analytic track; the interface of :class:`sim.race.physics.RaceWorld`.

    Args:
        track: the geometry.
        car: speed V, Δt, substeps (contact checks per step), radius, kerb thickness.
    """

    diverged = False  # kinematics stays finite
    divergence = ""

    def __init__(self, track: Track, car: CarSettings) -> None:
        self.track, self.car = track, car
        self.heading = 0.0
        self.event = ""
        self._x = self._y = 0.0
        self._s = 0.0  # [m] distance run along the track since the start line, unwrapped on a closed track
        self._lateral = 0.0  # [m]

    def reset(self, position: Point, heading: float) -> None:
        """Put the car at ``position`` [m] with ``heading`` [rad]."""
        self._x, self._y = position
        self.heading = heading
        where = self.track.locate(position)
        self._s, self._lateral = where.s, where.lateral
        self.event = ""

    def advance(self, turn: float) -> str:
        """Move Δt along the heading (5.2.1), then turn by ``turn`` [rad] (5.2.2).

        Stops at the first substep whose end touches a kerb or a line. Returns "", "off track"
        or "finish".
        """
        car, track = self.car, self.track
        n = car.substeps
        step = car.speed * car.dt / n
        dx, dy = step * math.cos(self.heading), step * math.sin(self.heading)
        half, r, length = track.width / 2 - car.radius, car.radius, track.length
        back = r - car.kerb_thickness if track.closed else r
        for _ in range(n):
            self._x += dx
            self._y += dy
            where = track.locate((self._x, self._y))
            s = where.s
            if track.closed:  # unwrap: the nearest lap to the last position
                s += length * round((self._s - s) / length)
            self._s, self._lateral = s, where.lateral
            if abs(where.lateral) >= half:
                self.event = "off track"
            elif s >= length - r:
                end = track.heading_at(length)
                forward = dx * math.cos(end) + dy * math.sin(end) > 0
                self.event = "finish" if forward else "off track"
            elif s <= back:
                self.event = "off track"
            if self.event:
                break
        self.heading += turn
        return self.event

    @property
    def position(self) -> Point:
        """Car position [m]."""
        return (self._x, self._y)

    def state(self) -> tuple[float, float]:
        """(d, v): distance to the left kerb and velocity away from it (5.2.4–5.2.6)."""
        s = self._s % self.track.length if self.track.closed else min(max(self._s, 0.0), self.track.length)
        theta = self.track.heading_at(s)
        return self.track.width / 2 - self._lateral, self.car.speed * math.sin(theta - self.heading)
