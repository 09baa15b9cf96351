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


def turning_radius(dt: float, speed: float, turn_deg: float) -> float:
    """R = (Δt·V/2) / sin(Δα/2) [m], thesis (5.7.1)."""
    return (dt * speed / 2) / math.sin(math.radians(abs(turn_deg)) / 2)


@dataclass(frozen=True)
class Feasibility:
    """Result of the turning-radius test for one start.

    Attributes:
        feasible: some policy can keep the car on the track past the first kerb.
        kerb: the kerb the car heads for ("left", "right" or "" when parallel).
        clearance: lowest distance [m] of the full-lock circle from that kerb, minus the car radius.
    """

    feasible: bool
    kerb: str
    clearance: float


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
