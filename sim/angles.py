"""The one angle wrap of the project (track headings, caravan angles Ψ, kinematic solutions)."""

from __future__ import annotations

import math


def wrap(angle: float) -> float:
    """``angle`` [rad] folded into (−π, π]: +π stays +π, −π becomes +π.

    Bit for bit ``(angle + π) − π`` inside (−π, π); outside, one ``fmod`` by 2π.
    """
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi
