"""The thesis's reference models of the car and caravan: move-then-turn kinematics and the ODE.

- :class:`KinematicRig`, thesis (4.3.1)–(4.3.4): per decision step the car moves along an arc
  (Δθ = (q sin φ / L)·Δt, the rear axle A by the chord (4.3.2)), the tow ball B follows, and the
  caravan turns by Δψ = asin(v/M) (4.3.3), v the sideways part of BB'; ΔΨ = Δψ − Δθ (4.3.4).
  Same interface as :class:`sim.caravan.physics.CaravanRig`, no pymunk.
- :func:`psi_rate`, thesis (A2.5.1): Ψ' = −(bq/(LM))·sin φ·cos Ψ − (q/M)·cos φ·sin Ψ − (q/L)·sin φ,
  :func:`integrate_psi`, a fine fourth-order Runge–Kutta solution of it, and :func:`exact_psi`,
  its closed form (A2.7.1), which checks the Runge–Kutta reference itself.
"""

from __future__ import annotations

import math

from sim.angles import wrap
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


def exact_psi(spec: RigSpec, psi0: float, phi: float, duration: float) -> float:
    """Ψ(duration) [rad] at constant steering φ [rad], the closed form of thesis (A2.7.1).

    (A2.6.2) is Ψ' = A·sin Ψ + B·cos Ψ + C with A = −(q/M)·cos φ, B = −(b/L)(q/M)·sin φ and
    C = −(q/L)·sin φ (the thesis prints C = −q·sin φ, dropping the 1/L); with D = √(A² + B²),
    γ = atan2(B, A) and u = Ψ + γ it reads u' = C + D·sin u. With τ = tan(u/2) this separates:
    for D² > C² (the reversing case here, two steady turns), (1/k)·ln((τ − τ₊)/(τ − τ₋)) = t + c,
    k = √(D² − C²), τ± = (−D ± k)/C; for C = 0, tan(u/2) = tan(u₀/2)·e^{Dt}; for C² > D²,
    (2/k)·atan((C·τ + D)/k) = t + c with k = √(C² − D²). Valid while |u| stays below π.
    """
    q, big_l, b, m = spec.speed, spec.wheelbase, spec.hitch_offset, spec.caravan_length
    a_ = -(q / m) * math.cos(phi)
    b_ = -(b / big_l) * (q / m) * math.sin(phi)
    c_ = -(q / big_l) * math.sin(phi)
    d_ = math.hypot(a_, b_)
    gamma = math.atan2(b_, a_)
    tau0 = math.tan((psi0 + gamma) / 2.0)
    if abs(c_) < 1e-15:
        return wrap(2.0 * math.atan(tau0 * math.exp(d_ * duration)) - gamma)
    if d_ * d_ > c_ * c_:
        k = math.sqrt(d_ * d_ - c_ * c_)
        hi, lo = (-d_ + k) / c_, (-d_ - k) / c_
        grow = (tau0 - hi) / (tau0 - lo) * math.exp(k * duration)
        return wrap(2.0 * math.atan((hi - grow * lo) / (1.0 - grow)) - gamma)
    k = math.sqrt(c_ * c_ - d_ * d_)
    angle = math.atan((c_ * tau0 + d_) / k) + k * duration / 2.0
    return wrap(2.0 * math.atan((k * math.tan(angle) - d_) / c_) - gamma)


def chord_factor(half_turn: float) -> float:
    """sin(x)/x, the series 1 − x²/3! + … of (4.3.2), well conditioned near 0."""
    if abs(half_turn) < 1e-4:
        return 1.0 - half_turn * half_turn / 6.0
    return math.sin(half_turn) / half_turn


class KinematicRig:
    """Move-then-turn car and caravan, thesis (4.3.1)–(4.3.4); one move per decision step."""

    diverged = False  # never: no-slip rigid bodies and kinematics stay finite (the tyre rig can)
    divergence = ""

    def __init__(self, spec: RigSpec) -> None:
        self.spec = spec
        self.reset(0.0, 0.0)

    def reset(self, phi: float, psi: float, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """Place the rig: rear axle A at (x, y), car heading, steering φ, angle Ψ [rad]."""
        self.ax, self.ay, self.theta = x, y, heading
        self.van = heading + psi  # caravan heading ψ_CB [rad]
        self.phi = self.spec.clamp_steering(phi)
        self.time = 0.0

    def step(self, phi: float) -> None:
        """Set steering φ [rad] (clamped), then move for Δt and turn the caravan."""
        s = self.spec
        self.phi = phi = self.spec.clamp_steering(phi)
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
