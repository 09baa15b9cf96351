"""Optimal sampling for P21 > 1 − δ, thesis section 2.19, eqs. (2.19.2) and (2.19.6–2.19.8).

With ΔQ = Q(1) − Q(2) known, c = (Φ⁻¹(1 − δ)/ΔQ)⁻² (2.19.2) and the cheapest counts are

    k₁* = (V(1) + √(V(1)V(2)))/c          (2.19.6)
    k₂* = √(V(2)/V(1)) · k₁*               (2.19.7)
    k*  = (V(1) + 2√(V(1)V(2)) + V(2))/c   (2.19.8).

The thesis fixes δ = 0.05 (Φ⁻¹(.95)); here δ is a parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.special import ndtr, ndtri

from learners.errors import InputError


@dataclass(frozen=True)
class OptimalSample:
    """k₁*, k₂* and k* (real-valued), and c of (2.19.2)."""

    k1: float
    k2: float
    c: float

    @property
    def k(self) -> float:
        """k* = k₁* + k₂* (2.19.8)."""
        return self.k1 + self.k2


def check_delta(delta: float) -> float:
    """δ must lie in (0, 1); raise InputError otherwise."""
    if not 0.0 < float(delta) < 1.0:
        raise InputError(f"delta: must be in (0, 1), got {delta}")
    if 1.0 - float(delta) == 1.0:
        raise InputError(f"--delta: {delta:g} is too small: 1 − δ rounds to 1 in double precision "
                         "(use ≥ 1e-15)")
    return float(delta)


def c_value(delta_q: float, delta: float = 0.05) -> float:
    """The constant c = (Φ⁻¹(1 − δ)/ΔQ)⁻² of eq. (2.19.2)."""
    check_delta(delta)
    if not delta_q > 0:
        raise InputError(f"ΔQ = Q(1) − Q(2) must be > 0, got {delta_q}")
    z = float(ndtri(1.0 - delta))
    return (delta_q / z) ** 2 if z != 0.0 else math.inf  # δ = ½: z = 0


def optimal_sample(delta_q: float, v1: float, v2: float, delta: float = 0.05) -> OptimalSample:
    """k₁*, k₂*, k* of eqs. (2.19.6–2.19.8) for reward variances V(1), V(2) of the top two."""
    if not (v1 > 0 and v2 > 0):
        raise InputError(f"variances must be > 0, got V(1)={v1}, V(2)={v2}")
    c = c_value(delta_q, delta)
    if delta >= 0.5:  # 1 − δ ≤ ½ < P21 for any counts when ΔQ > 0: no sample is needed
        return OptimalSample(k1=0.0, k2=0.0, c=math.inf)
    k1 = (v1 + math.sqrt(v1) * math.sqrt(v2)) / c if c > 0 else math.inf
    k2 = math.sqrt(v2 / v1) * k1
    if not (math.isfinite(k1) and math.isfinite(k2)):
        raise InputError(f"k* (2.19.6): ΔQ = {delta_q:g} is too small for V(1) = {v1:g}, V(2) = {v2:g} "
                         f"and δ = {delta:g} (the optimal sample is not a finite number)")
    return OptimalSample(k1=k1, k2=k2, c=c)


def optimal_for_means(means: list[float], variances: list[float], delta: float = 0.05) -> OptimalSample:
    """:func:`optimal_sample` for the top two of population ``means`` (any order)."""
    order = sorted(range(len(means)), key=lambda a: -means[a])
    a1, a2 = order[0], order[1]
    return optimal_sample(means[a1] - means[a2], variances[a1], variances[a2], delta)


def p21_at(k1: float, k2: float, delta_q: float, v1: float, v2: float) -> float:
    """P21 of eq. (2.18.3) from population values and counts (used to check k* lies on 1 − δ)."""
    return float(ndtr(delta_q / math.sqrt(v1 / k1 + v2 / k2)))
