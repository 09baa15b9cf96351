r"""The race env's observation options, each scaled to [−1, 1] by bounds stated here.

| option | variables |
|---|---|
| ``"raw"`` | (d [m], v [m/s]) unscaled: the thesis's state, what the tabular learners aggregate |
| ``"thesis"`` | (d, v) scaled |
| ``"state"`` | d, v, u, r, δ, speed, α_f, α_r scaled (the car's own state) |
| ``"lookahead"`` | ``"state"`` then the centre line's curvature κ at ``LOOKAHEAD`` points ahead |

Scales (x_scaled = x / scale, clipped to [−1, 1]; d maps [0, W] onto [−1, 1]):

| variable | scale | why it is a bound |
|---|---|---|
| d, distance to the left kerb | 2·d/W − 1 | on the track 0 < d < W; a kerb ends the episode |
| v, velocity off the left kerb | V_max (thesis), 2·V_max (state) | point car \|v\| ≤ V; game car ≈ V |
| u, velocity along the track | 2·V_max | as v |
| r, yaw rate | point car max\|Δα\|/Δt; game car 2·V_max·tan(lock)/L | nudge rate; 2× bicycle at lock |
| δ, steering | point car: last nudge / max\|Δα\|; game car: δ / lock | the lock bounds δ |
| speed | 2·V_max | as v |
| α_f, α_r, slip angles | π/2 | \|α\| ≤ π/2 (atan2 of the lateral over \|forward\| velocity) |
| κ, curvature ahead | 2/W | a bend's inner kerb radius R − W/2 > 0 |

V_max is the speed V (the top of its range when randomised). Only values past a bound clip:
a slide beyond the scales, or the last step of an episode that crossed a kerb (d).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from sim.track.track import Track

KINDS: tuple[str, ...] = ("raw", "thesis", "state", "lookahead")
STATE_NAMES: tuple[str, ...] = ("d", "v", "u", "yaw_rate", "steer", "speed", "alpha_front", "alpha_rear")
LOOKAHEAD: int = 5  # curvature samples ahead, at 1, 2, … LOOKAHEAD track widths past the car


def curvature(track: Track, s: float) -> float:
    """Signed curvature κ [1/m] of the centre line at arc length ``s`` (left > 0; 0 past an open end)."""
    if track.closed:
        s %= track.length
    elif not 0.0 <= s <= track.length:
        return 0.0
    piece = track.pieces[track.piece_at(s)]
    radius, sign = getattr(piece, "radius", None), getattr(piece, "sign", 0.0)  # a Bend has both
    return sign / radius if radius else 0.0


@dataclass(frozen=True)
class Scales:
    """The bounds the scaled observation divides by (see the module's table)."""

    width: float  # W [m]
    speed: float  # V_max [m/s]
    yaw_rate: float  # r_max [rad/s]
    steer: float  # [rad] the lock, or the largest nudge [rad] for the point car


def space(kind: str, raw_low: Sequence[float], raw_high: Sequence[float]) -> gym.spaces.Box:
    """The Box of an observation option (``raw``: the given bounds)."""
    if kind == "raw":
        return gym.spaces.Box(np.array(raw_low, dtype=np.float64), np.array(raw_high, dtype=np.float64),
                              dtype=np.float64)
    n = {"thesis": 2, "state": len(STATE_NAMES), "lookahead": len(STATE_NAMES) + LOOKAHEAD}[kind]
    return gym.spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float64)


def scaled(kind: str, values: Sequence[float], scales: Scales, kappas: Sequence[float] = ()) -> np.ndarray:
    """``values`` (:data:`STATE_NAMES` unscaled, or (d, v) for ``thesis``) scaled, clipped to [−1, 1]."""
    w, fast = scales.width, 2.0 * scales.speed
    if kind == "thesis":
        d, v = values[0], values[1]
        out = [2.0 * d / w - 1.0, v / scales.speed]
    else:
        d, v, u, r, steer, speed, a_f, a_r = values
        half_pi = math.pi / 2
        out = [2.0 * d / w - 1.0, v / fast, u / fast, r / scales.yaw_rate, steer / scales.steer, speed / fast,
               a_f / half_pi, a_r / half_pi]
        if kind == "lookahead":
            out += [k * w / 2.0 for k in kappas]
    return np.clip(np.array(out, dtype=np.float64), -1.0, 1.0)
