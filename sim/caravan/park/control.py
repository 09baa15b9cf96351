"""Geometric control of the reversing rig: hold a hitch angle, and pure pursuit on the caravan's axle.

Kinematics (thesis A2.5.1, q < 0 reversing): the caravan's heading turns at
ψ' = (−u·sin Ψ − θ'·b·cos Ψ)/M with u = q·cos φ the rear axle's speed, so a reversing caravan
is a unicycle whose path curvature (its heading's rate per metre travelled) is about sin Ψ / M:
the hitch angle Ψ is its steering. Two loops, as in Jenkins and Yuhas (1993):

- :class:`HitchHolder` (inner): steers so that Ψ holds a set point Ψ*. The steady steering of
  Ψ* (Ψ' = 0 in A2.5.1) is φ_eq = atan(−L·sin Ψ* / (M + b·cos Ψ*)); around it the thesis's
  LQR gain (:func:`sim.caravan.baseline.lqr_gain`) on (φ − φ_eq, Ψ − Ψ*), rounded to the
  nearest nudge, as the thesis's baseline acts.
- :func:`pursuit_setpoint` (outer, the geometric baseline): the look-ahead point P lies ℓ
  further along the target line than the caravan's axle C; the arc through C tangent to the
  caravan's backward direction and through P has curvature κ = 2·(P − C)·n_m / |P − C|²
  (n_m the left normal of the direction of travel), and Ψ* = asin(M·κ), within ±Ψ_max.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from sim.caravan.baseline import lqr_gain
from sim.caravan.spec import RigSpec


def equilibrium_steer(rig: RigSpec, psi: float) -> float:
    """φ_eq [rad] that holds the hitch angle Ψ [rad] steady (Ψ' = 0 in A2.5.1), either direction."""
    return math.atan(-rig.wheelbase * math.sin(psi) / (rig.caravan_length + rig.hitch_offset * math.cos(psi)))


class HitchHolder:
    """The inner loop: the nudge that holds Ψ at Ψ* (LQR about the steady steering of Ψ*).

    Args:
        rig: the rig (its linearised model sets the gain).
        nudges: the nudges Δφ [°] it chooses among.
        psi_weight: Bryson's limit on Ψ − Ψ* [°] in the LQR weights (smaller: tighter).
    """

    def __init__(self, rig: RigSpec, nudges: Sequence[float], psi_weight: float = 5.0) -> None:
        self.rig, self.nudges = rig, tuple(float(n) for n in nudges)
        big = max(abs(n) for n in self.nudges)
        gain = lqr_gain(rig, big, (1 / rig.lock ** 2, 1 / psi_weight ** 2, 1 / big ** 2))
        self.k_phi, self.k_psi = float(gain[0, 0]), float(gain[0, 1])

    def nudge(self, phi: float, psi: float, target: float) -> int:
        """Index of the nudge for steering φ, hitch angle Ψ and set point Ψ* (all [°])."""
        eq = math.degrees(equilibrium_steer(self.rig, math.radians(target)))
        u = -(self.k_phi * (phi - eq) + self.k_psi * (psi - target))
        values = self.nudges
        return min(range(len(values)), key=lambda i: abs(values[i] - u))


def pursuit_setpoint(lateral: float, heading_error: float, length: float, lookahead: float,
                     psi_max: float) -> float:
    """Ψ* [°] that reverses the caravan's axle onto the target line (pure pursuit).

    Args:
        lateral: the axle's offset y from the target line, left positive [m].
        heading_error: caravan heading minus the target's, e [°].
        length: M, tow ball to axle [m].
        lookahead: ℓ [m].
        psi_max: the largest |Ψ*| [°].
    """
    e = math.radians(heading_error)
    side = -lookahead * math.sin(e) + lateral * math.cos(e)  # (P − C)·n_m, P − C = (−ℓ, −y) (target frame)
    kappa = 2.0 * side / (lookahead * lookahead + lateral * lateral)
    limit = math.sin(math.radians(psi_max))
    return math.degrees(math.asin(max(-limit, min(limit, length * kappa))))
