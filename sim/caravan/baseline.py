"""A classic controller for reversing (thesis objective 2.2): LQR on the linearised ODE (A2.5.1).

Linearised about Ψ = φ = 0, (A2.5.1) is Ψ' = a·Ψ + c·φ with a = −q/M and c = −(q/L)(1 + b/M);
for reversing (q < 0) a > 0: the caravan angle is unstable. The env nudges φ first and then
drives Δt with φ held, so with the state x = (φ, Ψ) and the input u = Δφ:

    φ_{k+1} = φ_k + u_k,    Ψ_{k+1} = e·Ψ_k + g·c·(φ_k + u_k),    e = exp(aΔt), g = (e − 1)/a.

:func:`lqr_gain` solves the discrete algebraic Riccati equation (``scipy.linalg.solve_discrete_are``)
with Bryson's weights (1/lock² on φ, 1/limit² on Ψ, 1/max-nudge² on u); the controller
u = −K·x is then rounded to the nearest nudge of the action set, so it acts through exactly the
same env and validation protocol as the learnt policy.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from sim.caravan.spec import RigSpec


def linear_model(rig: RigSpec) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the discrete linearised rig, state (φ, Ψ), input Δφ (any one angle unit)."""
    q, big_l, b, m, dt = rig.speed, rig.wheelbase, rig.hitch_offset, rig.caravan_length, rig.dt
    a = -q / m
    c = -(q / big_l) * (1.0 + b / m)
    e = math.exp(a * dt)
    g = (e - 1.0) / a if abs(a) > 1e-12 else dt
    return np.array([[1.0, 0.0], [g * c, e]]), np.array([[1.0], [g * c]])


def lqr_gain(rig: RigSpec, max_nudge: float, weights: Sequence[float] | None = None) -> np.ndarray:
    """K (1 × 2) of the discrete LQR; ``weights`` = (w_φ, w_Ψ, w_u), Bryson's rule by default."""
    from scipy.linalg import solve_discrete_are

    big_a, big_b = linear_model(rig)
    w_phi, w_psi, w_u = weights or (1 / rig.lock**2, 1 / rig.jackknife**2, 1 / max_nudge**2)
    big_q, big_r = np.diag([w_phi, w_psi]), np.array([[w_u]])
    p = solve_discrete_are(big_a, big_b, big_q, big_r)
    return np.linalg.solve(big_r + big_b.T @ p @ big_b, big_b.T @ p @ big_a)


def lqr_policy(rig: RigSpec, nudges: Sequence[float]) -> tuple[Callable[[np.ndarray], int], np.ndarray]:
    """(observation [°] → nearest-nudge action index, K) for the LQR controller u = −K·x."""
    values = [float(v) for v in nudges]
    gain = lqr_gain(rig, max(abs(v) for v in values))
    k_phi, k_psi = float(gain[0, 0]), float(gain[0, 1])

    def act(obs: np.ndarray) -> int:
        u = -(k_phi * float(obs[0]) + k_psi * float(obs[1]))
        return min(range(len(values)), key=lambda i: abs(values[i] - u))
    return act, gain


def closed_loop_poles(rig: RigSpec, gain: np.ndarray) -> np.ndarray:
    """Eigenvalues of A − B·K (all inside the unit circle for a stabilising gain)."""
    big_a, big_b = linear_model(rig)
    return np.linalg.eigvals(big_a - big_b @ gain)
