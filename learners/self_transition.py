"""Probability that one step leaves the aggregated racing state unchanged, thesis 5.4 (5.4.5–5.4.7).

The racing state is (d, v): d ∈ [0, W] the distance to the left kerb in Nd equal cells, and
v = V·cos α ∈ [−V, V] the velocity away from it in Nv equal cells (α the heading against the
kerb direction, so a v cell [v_j, v_{j+1}] is the heading range [acos(v_{j+1}/V), acos(v_j/V)]).
With d and α uniform within a cell and independent (the thesis's assumptions):

- (5.4.5) P[D' = D | D, V_j] = 1 − Δt·(|v_j| + |v_{j+1}|)/2 / (W/Nd), the trapezium of critical
  area over the cell; exact for cells on one side of v = 0 while Δt·|v| ≤ W/Nd.
- (5.4.6) P[V' = V | V_j, Δα] = max(0, 1 − |Δα| / (α_j − α_{j+1})).
- (5.4.7) P[S' = S | S, Δα] = (5.4.5) · (5.4.6).

``model="exact"`` replaces (5.4.5) by the mean over the cell of min(1, Δt·|v| / (W/Nd)): it
differs from the thesis only for a cell straddling v = 0 (there the thesis's "two triangles"
give Δt·|v_{j+1}|/(W/Nd), twice the exact area) and past the formula's validity range.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from learners.errors import InputError

Model = Literal["thesis", "exact"]


def _check(dt: float, V: float, W: float, Nd: int, Nv: int) -> None:
    if not (dt > 0 and V > 0 and W > 0):
        raise InputError(f"self_transition: dt, V and W must be > 0, got {dt}, {V}, {W}")
    if int(Nd) != Nd or int(Nv) != Nv or Nd < 1 or Nv < 1:
        raise InputError(f"self_transition: Nd and Nv must be positive integers, got {Nd}, {Nv}")


def velocity_edges(V: float, Nv: int) -> np.ndarray:
    """Vval: the Nv + 1 equispaced boundaries of v over [−V, V] (5.3)."""
    return np.linspace(-V, V, int(Nv) + 1)


def heading_widths(V: float, Nv: int) -> np.ndarray:
    """α_j − α_{j+1} in degrees per v cell, with α = acos(v/V) (5.4.6)."""
    edges = np.degrees(np.arccos(np.clip(velocity_edges(V, Nv) / V, -1.0, 1.0)))
    return edges[:-1] - edges[1:]


def _mean_leave(lo: float, hi: float, c: float) -> float:
    """Mean over v ∈ [lo, hi] of min(1, c·|v|)."""
    def prim(v: float) -> float:  # odd antiderivative of min(1, c|v|)
        a = abs(v)
        f = c * a * a / 2 if a <= 1 / c else 1 / (2 * c) + (a - 1 / c)
        return math.copysign(f, v)
    return (prim(hi) - prim(lo)) / (hi - lo)


def p_distance_unchanged(dt: float, V: float, W: float, Nd: int, Nv: int,
                         model: Model = "thesis") -> np.ndarray:
    """P[D' = D | D, V_j] for every v cell j (5.4.5), the same for every d cell."""
    _check(dt, V, W, Nd, Nv)
    width, v = W / Nd, velocity_edges(V, Nv)
    if model == "thesis":
        leave = dt * 0.5 * (np.abs(v[:-1]) + np.abs(v[1:])) / width
    elif model == "exact":
        c = dt / width
        leave = np.array([_mean_leave(float(v[j]), float(v[j + 1]), c) for j in range(int(Nv))])
    else:
        raise InputError(f"self_transition: model must be 'thesis' or 'exact', got {model!r}")
    return np.clip(1.0 - leave, 0.0, 1.0)


def p_velocity_unchanged(delta_alpha: float, V: float, Nv: int) -> np.ndarray:
    """P[V' = V | V_j, Δα] for every v cell j (5.4.6); Δα in degrees."""
    if not math.isfinite(delta_alpha):
        raise InputError(f"self_transition: Δα must be finite, got {delta_alpha}")
    return np.clip(1.0 - abs(delta_alpha) / heading_widths(V, Nv), 0.0, 1.0)


def p_state_unchanged(dt: float, V: float, W: float, Nd: int, Nv: int, delta_alpha: float,
                      model: Model = "thesis") -> np.ndarray:
    """P[S' = S | S, Δα] per v cell (5.4.7) = (5.4.5)·(5.4.6); Δα in degrees."""
    return p_distance_unchanged(dt, V, W, Nd, Nv, model) * p_velocity_unchanged(delta_alpha, V, Nv)


def table(dt: float, V: float, W: float, Nd: int, Nv: int, delta_alphas: list[float],
          model: Model = "thesis") -> np.ndarray:
    """(Nv, len(delta_alphas)) table of (5.4.7), as Tables 5.4.1 and 5.5.3 lay it out."""
    return np.stack([p_state_unchanged(dt, V, W, Nd, Nv, a, model) for a in delta_alphas], axis=1)


def implied_delta_alpha(p: float, dt: float, V: float, W: float, Nd: int, Nv: int, j: int,
                        model: Model = "thesis") -> float:
    """The |Δα| (degrees) for which (5.4.7) in v cell ``j`` equals ``p`` (inverts 5.4.6)."""
    pd = float(p_distance_unchanged(dt, V, W, Nd, Nv, model)[j])
    if pd <= 0:
        raise InputError(f"self_transition: P[D' = D] is 0 in v cell {j}; Δα cannot be recovered")
    return float((1.0 - p / pd) * heading_widths(V, Nv)[j])
