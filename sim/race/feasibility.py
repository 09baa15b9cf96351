"""Which starts no policy can save: the turning-radius test (thesis 5.7.1–5.7.2).

A car that advances V·Δt and then turns Δα each step drives a polygon inscribed in a circle
of radius R = (Δt·V/2) / sin(Δα/2) (5.7.1); R = 0.288 m for Δt = 0.1 s, V = 1 m/s, Δα = 20°.

The thesis's condition (5.7.2), d + R·cos α ≥ R, is written for a car that turns at once.
Here the dynamics are move-then-turn (5.2.1–5.2.2): the first chord is driven along the start
heading before any turn, so the circle passes through the start point p0 and p1 = p0 + V·Δt
along α0. The test below uses that circle: the lowest point of the circle, towards the kerb
the car is heading for, must stay at least the car's radius off that kerb. For the thesis's
grid it calls exactly s = 1, 2, 24, 25 infeasible (the thesis's failures); the printed (5.7.2)
with α = 143° gives 0.05 + 0.288·cos 143° = −0.18, which the thesis reads the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


def turning_radius(dt: float, speed: float, turn_deg: float) -> float:
    """R = (Δt·V/2) / sin(Δα/2) [m], thesis (5.7.1)."""
    return (dt * speed / 2) / math.sin(math.radians(abs(turn_deg)) / 2)


@dataclass(frozen=True)
class Feasibility:
    """Result of the turning-radius test for one start.

    Attributes:
        feasible: some policy can keep the car on the track past the first kerb.
        kerb: the kerb the car heads for ("left", "right" or "" when parallel).
        clearance: lowest distance [m] of the full-lock circle from that kerb, minus the car radius
            (nan for the tyre model's action search, :mod:`sim.race.reachable`).
        reason: why, in words (the action search's; "" for the turning-radius test).
        test: the test that decided, ``RADIUS`` or ``SEARCH``.
    """

    feasible: bool
    kerb: str
    clearance: float
    reason: str = ""
    test: str = "radius"


RADIUS, SEARCH = "radius", "search"
TESTS = {RADIUS: ("turning-radius test (5.7.1–5.7.2)", "turning radius"),
         SEARCH: ("tyre model's action search (sim.race.reachable)", "tyre action search")}


def feasibility(d: float, v: float, *, width: float, speed: float, dt: float, turn_deg: float,
                car_radius: float = 0.0) -> Feasibility:
    """Turning-radius test (5.7.1–5.7.2) for a start at distance d [m] and kerb velocity v [m/s].

    Args:
        d: distance to the left kerb [m].
        v: velocity away from the left kerb [m/s] (negative: heading for the left kerb).
        width: track width W [m].
        speed: V [m/s].
        dt: Δt [s].
        turn_deg: the largest nudge Δα [°].
        car_radius: the car touches a kerb when its centre comes within this distance [m].
    """
    u = max(-1.0, min(1.0, v / speed))
    if u == 0.0:
        return Feasibility(True, "", min(d, width - d) - car_radius)
    kerb, gap, towards = ("left", d, -u) if u < 0 else ("right", width - d, u)
    r = turning_radius(dt, speed, turn_deg)
    step = speed * dt
    along = math.sqrt(1.0 - towards * towards)
    mid = gap - towards * step / 2  # chord p0→p1, then the circle's centre off the chord's middle
    centre = mid + r * math.cos(math.radians(abs(turn_deg)) / 2) * along
    clearance = centre - r - car_radius
    return Feasibility(clearance >= 0.0, kerb, clearance)


def widest_line(radius: float, angle_deg: float, width: float, car_radius: float = 0.0) -> float:
    """Radius [m] of the widest circular line through a bend: outer kerb, apex, outer kerb.

    A bend of centre-line radius r turning θ between straights: the circle that leaves the
    outer kerb tangent to the straight before, touches the inner kerb at the bend's apex and
    returns to the outer kerb on the straight after has radius r + h·(1 + cos(θ/2))/(1 − cos(θ/2)),
    h = W/2 − car radius (the lateral room each side of the centre line); from θ = 180° on, no
    circle wider than the outer kerb itself (r + h) gets round. The neighbouring pieces are taken
    to be long enough straights, so this is the most a car could ever use: a car whose turning
    radius (5.7.1) exceeds it cannot get round that bend by any policy.
    """
    room = width / 2 - car_radius
    if angle_deg >= 180.0:
        return radius + room
    c = math.cos(math.radians(angle_deg) / 2)
    return radius + room * (1 + c) / (1 - c)


@dataclass(frozen=True)
class TightPiece:
    """A piece whose curve is tighter than the car's turning radius R (5.7.1).

    Attributes:
        piece: index of the piece in the track's ``pieces``.
        key: the track-file key to point at (``pieces[1].radius`` or ``pieces[3].points[2]``).
        radius: the piece's centre-line radius [m] (a centre line's smallest radius of curvature).
        angle: degrees turned while tighter than R (a bend: its whole angle).
        widest: the widest line through it [m] (:func:`widest_line`).
        turning: the car's turning radius R [m].
        impossible: even the widest line is tighter than R: no policy can get round.
        message: the author-facing line (what is wrong and what would pass).
    """

    piece: int
    key: str
    radius: float
    angle: float
    widest: float
    turning: float
    impossible: bool
    message: str


def tight_pieces(track: Any, *, speed: float, dt: float, turn_deg: float,
                 car_radius: float = 0.0) -> list[TightPiece]:
    """Every piece of ``track`` whose centre line turns tighter than the car's turning radius (5.7.1).

    Bends use their radius and angle; a centre line through points uses its smallest radius of
    curvature and the heading it turns while its radius stays under R. Each entry says whether
    the widest line through the piece (:func:`widest_line`) still fails, and what would pass: a
    radius, or a speed V ≤ 2·widest·sin(Δα/2)/Δt (5.7.1 solved for V).
    """
    from sim.track.centreline import Centreline
    from sim.track.pieces import Bend

    big = turning_radius(dt, speed, turn_deg)
    car = f"V = {speed:g} m/s, Δt = {dt:g} s, Δα = {abs(turn_deg):g}°"
    out = []
    for i, piece in enumerate(track.pieces):
        if isinstance(piece, Bend):
            radius, angle, key = piece.radius, math.degrees(piece.angle), f"pieces[{i}].radius"
            what = f"a {angle:g}° {piece.turn} bend of radius {radius:g} m"
        elif isinstance(piece, Centreline):
            radius, near = piece.min_radius()
            if radius >= big:
                continue
            angle = piece.longest_turn_under(big)
            key = f"pieces[{i}].points" + ("" if near < 0 else f"[{near}]")
            where = "at its start" if near < 0 else "near here"
            what = f"the centre line (radius of curvature {radius:.3g} m {where})"
        else:
            continue
        if radius >= big:
            continue
        widest = widest_line(radius, angle, track.width, car_radius)
        room = track.width / 2 - car_radius
        c = math.cos(math.radians(min(angle, 180.0)) / 2)
        need = big - (room if angle >= 180.0 else room * (1 + c) / (1 - c))
        need = max(need, track.width / 2)
        vmax = 2 * widest * math.sin(math.radians(abs(turn_deg)) / 2) / dt
        vcentre = 2 * radius * math.sin(math.radians(abs(turn_deg)) / 2) / dt
        head = f"{what} is tighter than the car's turning radius R = {big:.3g} m ({car}, thesis 5.7.1)"
        if widest < big:
            line = "along the outer kerb" if angle >= 180.0 else "outer kerb, apex, outer kerb"
            message = (f"{head}: even the widest line through it ({line}: radius "
                       f"{widest:.3g} m) is tighter, so no policy gets round; a radius of at least "
                       f"{need:.3g} m, or V ≤ {vmax:.3g} m/s (the option --speed), would pass")
        else:
            message = (f"{head}: only a line that uses the width (out to the outer kerb, in to the apex: "
                       f"radius up to {widest:.3g} m) gets round; radius ≥ {big:.3g} m, or "
                       f"V ≤ {vcentre:.3g} m/s, lets the car follow the centre line")
        out.append(TightPiece(i, key, radius, angle, widest, big, widest < big, message))
    return out
