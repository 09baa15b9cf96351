"""η-UCB selection, thesis section 2.20.

Every η-th play the gradient rule picks between the top two actions by sample mean, otherwise
UCB (2.6.5).

The gradient rule (2.20.2) plays the action along whose count P21 (2.18.3) rises fastest.
Both partial derivatives share the factor φ(y)·ΔQ/(S₁/k₁ + S₂/k₂)^{3/2}, so the rule reduces to
comparing V/k² (2.20.3, population variances V) or s²_μ/k = s²/k² (2.20.4, sample variances).
The thesis prints the right-hand side of (2.20.3) as V(d(1))/k(d(2))²; the derivation gives
V(d(2))/k(d(2))², which is what is implemented here.
"""

from __future__ import annotations

import math

import numpy as np

from learners.errors import InputError


def gradient_choice(mean1: float, var1: float, k1: int, mean2: float, var2: float, k2: int) -> int:
    """The gradient rule (2.20.3)/(2.20.4) for the top two actions: 0 → play the top, 1 → the second.

    Args:
        mean1: sample (or population) mean of the top action d(1).
        var1: variance of one reward of d(1): population V (2.20.3) or sample s² (2.20.4).
        k1: plays of d(1) so far.
        mean2: mean of the second action d(2).
        var2: reward variance of d(2).
        k2: plays of d(2).

    Returns 0 when V₁/k₁² > V₂/k₂² (∂P21/∂k₁ larger), else 1 (ties go to d(2), as in the
    thesis's "otherwise d(2)"). The means fix the common positive factor ΔQ·φ(y) only, so the
    choice does not depend on them. An action with fewer than two plays or an unknown (nan)
    variance has no usable gradient: then the less-played action is chosen (ties → 0).
    """
    if k1 < 0 or k2 < 0:
        raise InputError(f"gradient_choice: counts must be ≥ 0, got k1={k1}, k2={k2}")
    if k1 < 2 or k2 < 2 or not (math.isfinite(var1) and math.isfinite(var2)):
        return 0 if k1 <= k2 else 1
    return 0 if var1 / (k1 * k1) > var2 / (k2 * k2) else 1


def gradient_choices(var1: np.ndarray, k1: np.ndarray, var2: np.ndarray, k2: np.ndarray) -> np.ndarray:
    """Vectorised :func:`gradient_choice` over many states or epochs (int array of 0/1)."""
    v1, v2 = np.asarray(var1, dtype=np.float64), np.asarray(var2, dtype=np.float64)
    c1, c2 = np.asarray(k1, dtype=np.float64), np.asarray(k2, dtype=np.float64)
    usable = (c1 >= 2) & (c2 >= 2) & np.isfinite(v1) & np.isfinite(v2)
    with np.errstate(divide="ignore", invalid="ignore"):
        by_gradient = np.where(v1 / (c1 * c1) > v2 / (c2 * c2), 0, 1)
    by_count = np.where(c1 <= c2, 0, 1)
    return np.where(usable, by_gradient, by_count).astype(np.int64)

