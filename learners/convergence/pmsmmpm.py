"""PMSMMPM, thesis eq. (2.9.5).

The probability that the action of maximum sample mean has the maximum population mean:

    P[max_{a≠1} Q^S(a) ≤ Q^S(1)] = ∫ f(z | Q^S(1), σ(1)) ∏_{a≥2} F(z | Q^S(a), σ(a)) dz,

with normal pdf f and cdf F of the sample means (σ = standard deviation of a sample mean,
s/√k). The integral is taken over the whole real line with ``scipy.integrate.quad`` after the
substitution z = Q^S(1) + σ(1)·u (so the integrand is φ(u)·∏Φ(...), well scaled for any σ).
The thesis integrated over z ∈ [-8, 8] only (Octave ``quadcc(f, -8, 8)``); pass ``bounds`` to
copy that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import integrate

from learners.convergence.p21 import p21
from learners.errors import InputError

_SQRT2 = math.sqrt(2.0)
_INV_SQRT2PI = 1.0 / math.sqrt(2.0 * math.pi)
_U_MAX = 40.0  # φ(40) ≈ 1e-348: zero in double precision


def _cdf(x: float) -> float:
    return 0.5 * math.erfc(-x / _SQRT2)


def _check(means: Sequence[float], sds: Sequence[float]) -> tuple[list[float], list[float]]:
    m = [float(x) for x in means]
    s = [float(x) for x in sds]
    if len(m) < 2:
        raise InputError(f"PMSMMPM needs at least two actions, got {len(m)} mean(s)")
    if len(s) != len(m):
        raise InputError(f"PMSMMPM: {len(m)} means but {len(s)} standard deviations")
    if any(x < 0 for x in s):
        raise InputError(f"PMSMMPM: standard deviations must be ≥ 0, got {s}")
    return m, s


def sort_descending(means: Sequence[float]) -> list[int]:
    """The order d_t(a) of eq. (2.9.1): action indices by descending mean (stable for ties)."""
    return sorted(range(len(means)), key=lambda a: -float(means[a]))


def pmsmmpm(means: Sequence[float], sds: Sequence[float], *,
            bounds: tuple[float, float] | None = None) -> float:
    """PMSMMPM (2.9.5) for any number ≥ 2 of actions.

    Args:
        means: sample (or population) means of the actions, any order.
        sds: standard deviations of those sample means (≥ 0), same order.
        bounds: integrate z over this finite range instead of the whole line (the thesis
            used (-8, 8)).

    Returns the probability for the action with the largest mean (nan if any input is nan).
    A zero σ makes that action's mean a point: its cdf becomes a step (a tie counts ½).
    """
    m, s = _check(means, sds)
    if any(math.isnan(x) for x in m + s):
        return float("nan")
    order = sort_descending(m)
    m1, s1 = m[order[0]], s[order[0]]
    rest = [(m[a], s[a]) for a in order[1:]]
    if s1 == 0.0:
        return _point_top(m1, rest)
    spread = [(ma, sa) for ma, sa in rest if sa > 0]
    lower = -math.inf
    for ma, sa in rest:
        if sa == 0.0:  # step cdf: only z ≥ ma counts
            lower = max(lower, (ma - m1) / s1)
    if bounds is not None:
        lo_z, hi_z = bounds
        # φ(u) underflows to 0 beyond |u| = _U_MAX: clip there, or quad misses the peak of a narrow σ(1)
        lower = max(lower, (lo_z - m1) / s1, -_U_MAX)
        upper = min((hi_z - m1) / s1, _U_MAX)
    else:
        upper = math.inf
    if lower >= upper:
        return 0.0

    integrand = _integrand(m1, s1, spread)
    return min(1.0, max(0.0, _integrate(integrand, lower, upper)))


def _integrand(m1: float, s1: float, spread: list[tuple[float, float]]):  # noqa: ANN202
    """φ(u)·∏ Φ((m1 + s1·u − ma)/sa) as a fast scalar function (erfc form, constants folded)."""
    exp, erfc = math.exp, math.erfc
    a = [(ma - m1) / (sa * _SQRT2) for ma, sa in spread]
    b = [s1 / (sa * _SQRT2) for _, sa in spread]
    k = _INV_SQRT2PI * 0.5 ** len(spread)
    if len(spread) == 1:
        a1, b1 = a[0], b[0]
        return lambda u: k * exp(-0.5 * u * u) * erfc(a1 - b1 * u)
    if len(spread) == 2:
        (a1, a2), (b1, b2) = a, b
        return lambda u: k * exp(-0.5 * u * u) * erfc(a1 - b1 * u) * erfc(a2 - b2 * u)

    def general(u: float) -> float:
        value = k * exp(-0.5 * u * u)
        for ai, bi in zip(a, b, strict=True):
            value *= erfc(ai - bi * u)
        return value

    return general


def _integrate(integrand, lower: float, upper: float) -> float:  # noqa: ANN001
    """∫ from ``lower`` to ``upper`` (either may be infinite), split at u = 0 where φ(u) peaks.

    Splitting keeps quad from missing the mass when an end is far out or infinite.
    """
    opts = {"epsabs": 1e-12, "epsrel": 1e-10, "limit": 200}
    if lower < 0.0 < upper:
        return (integrate.quad(integrand, lower, 0.0, **opts)[0]
                + integrate.quad(integrand, 0.0, upper, **opts)[0])
    return integrate.quad(integrand, lower, upper, **opts)[0]


def _point_top(m1: float, rest: list[tuple[float, float]]) -> float:
    """PMSMMPM when the top mean has σ = 0: ∏ F(Q^S(1) | Q^S(a), σ(a))."""
    value = 1.0
    for ma, sa in rest:
        if sa > 0:
            value *= _cdf((m1 - ma) / sa)
        elif ma == m1:
            value *= 0.5
        elif ma > m1:
            return 0.0
    return value


def pmsmmpm_many(means: np.ndarray, sds: np.ndarray) -> np.ndarray:
    """PMSMMPM for each row of (N, A) means and standard deviations of the means.

    Two actions use the closed form P21 (2.10.2), vectorised; more actions integrate row by row.
    """
    m = np.asarray(means, dtype=np.float64)
    s = np.asarray(sds, dtype=np.float64)
    if m.ndim != 2 or m.shape != s.shape:
        raise InputError(f"pmsmmpm_many: means {m.shape} and sds {s.shape} must be the same (N, A)")
    if m.shape[1] == 2:
        top = np.argmax(m, axis=1)
        rows = np.arange(m.shape[0])
        low = 1 - top
        return p21(m[rows, top], s[rows, top] ** 2, m[rows, low], s[rows, low] ** 2)
    return np.array([pmsmmpm(mi.tolist(), si.tolist()) for mi, si in zip(m, s, strict=True)])


def pmsmmpm_from_stats(means: np.ndarray, var_means: np.ndarray) -> float:
    """PMSMMPM from sample means and the variances of the sample means (s²/k), as in 2.14."""
    return pmsmmpm(np.asarray(means, dtype=np.float64).tolist(),
                   np.sqrt(np.asarray(var_means, dtype=np.float64)).tolist())
