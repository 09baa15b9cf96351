"""The thesis's reference models of the car and caravan: move-then-turn kinematics and the ODE.

- :class:`KinematicRig`, thesis (4.3.1)–(4.3.4): per decision step the car moves along an arc
  (Δθ = (q sin φ / L)·Δt, the rear axle A by the chord (4.3.2)), the tow ball B follows, and the
  caravan turns by Δψ = asin(v/M) (4.3.3), v the sideways part of BB'; ΔΨ = Δψ − Δθ (4.3.4).
  Same interface as :class:`sim.caravan.rig.CaravanRig`, no pymunk.
- :func:`psi_rate`, thesis (A2.5.1): Ψ' = −(bq/(LM))·sin φ·cos Ψ − (q/M)·cos φ·sin Ψ − (q/L)·sin φ,
  and :func:`integrate_psi`, a fine fourth-order Runge–Kutta solution of it.
"""

from __future__ import annotations

import math

from sim.caravan.rig import wrap
from sim.caravan.spec import RigSpec
from sim.snapshot import Pose


def psi_rate(psi: float, phi: float, q: float, wheelbase: float, hitch: float, length: float) -> float:
    """Ψ' [rad/s], thesis eq. (A2.5.1); angles [rad], q [m/s], lengths [m]."""
    return (-(hitch * q / wheelbase / length) * math.sin(phi) * math.cos(psi)
            - q / length * math.cos(phi) * math.sin(psi) - q / wheelbase * math.sin(phi))


def integrate_psi(spec: RigSpec, psi0: float, phi: float, duration: float, h: float = 1e-3) -> float:
    """Ψ(duration) [rad] at constant steering φ [rad] from Ψ(0) = ψ0, (A2.5.1) by RK4 with step h [s]."""
    args = (phi, spec.speed, spec.wheelbase, spec.hitch_offset, spec.caravan_length)
    n = max(1, round(duration / h))
    h = duration / n
    psi = psi0
    for _ in range(n):
        k1 = psi_rate(psi, *args)
        k2 = psi_rate(psi + 0.5 * h * k1, *args)
        k3 = psi_rate(psi + 0.5 * h * k2, *args)
        k4 = psi_rate(psi + h * k3, *args)
        psi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return psi


def chord_factor(half_turn: float) -> float:
    """sin(x)/x, the series 1 − x²/3! + … of (4.3.2), well conditioned near 0."""
    if abs(half_turn) < 1e-4:
        return 1.0 - half_turn * half_turn / 6.0
    return math.sin(half_turn) / half_turn


class KinematicRig:
    """Move-then-turn car and caravan, thesis (4.3.1)–(4.3.4); one move per decision step."""

    def __init__(self, spec: RigSpec) -> None:
        self.spec = spec
        self.reset(0.0, 0.0)

    def reset(self, phi: float, psi: float, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """Place the rig: rear axle A at (x, y), car heading, steering φ, angle Ψ [rad]."""
        self.ax, self.ay, self.theta = x, y, heading
        self.van = heading + psi  # caravan heading ψ_CB [rad]
        self.phi = self.clamp(phi)
        self.time = 0.0

    def clamp(self, phi: float) -> float:
        """Steering clamped to the lock [rad]."""
        lock = math.radians(self.spec.lock)
        return lock if phi > lock else -lock if phi < -lock else phi

    def step(self, phi: float) -> None:
        """Set steering φ [rad] (clamped), then move for Δt and turn the caravan."""
        s = self.spec
        self.phi = phi = self.clamp(phi)
        dt, q, b = s.dt, s.speed, s.hitch_offset
        turn = q * math.sin(phi) / s.wheelbase * dt  # (4.3.1)
        dist = q * math.cos(phi) * dt * chord_factor(turn / 2.0)  # (4.3.2)
        mid = self.theta + turn / 2.0
        bx0, by0 = self.ax - b * math.cos(self.theta), self.ay - b * math.sin(self.theta)
        self.ax += dist * math.cos(mid)
        self.ay += dist * math.sin(mid)
        self.theta += turn
        bx1, by1 = self.ax - b * math.cos(self.theta), self.ay - b * math.sin(self.theta)
        v = -(bx1 - bx0) * math.sin(self.van) + (by1 - by0) * math.cos(self.van)
        self.van += math.asin(max(-1.0, min(1.0, v / s.caravan_length)))  # (4.3.3)
        self.time += dt

    @property
    def psi(self) -> float:
        """Ψ = ψ_CB − θ_AF [rad], (4.3.4), in [−π, π)."""
        return wrap(self.van - self.theta)

    def poses(self) -> tuple[Pose, Pose]:
        """Car pose at the rear axle A, caravan pose at the tow ball B."""
        b = self.spec.hitch_offset
        bx, by = self.ax - b * math.cos(self.theta), self.ay - b * math.sin(self.theta)
        return Pose(self.ax, self.ay, self.theta), Pose(bx, by, self.van)

    def slip(self) -> float:
        """Sideways slip of the caravan axle [m/s]: 0 by construction."""
        return 0.0
