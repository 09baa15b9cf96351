"""Driving aids of the lap task's assisted interface: what a racing game gives its AI drivers.

The learner picks a pace p (a share of the grip) and a steering trim; the aids turn them into the
game car's steering target δ* and longitudinal command c (:mod:`sim.dynamics.car`) each Δt:

- Steering: pure pursuit of the racing line (:func:`sim.track.laptime.racing_line`). The aim point
  lies ``lookahead`` = max(k·L, v·t_p) [m] further along the line; with α the angle from the
  car's heading to it and ℓ the distance, δ* = atan(2·L·sin α/ℓ) + trim (the bicycle's arc
  through the aim point).
- Speed: the target v* is the QSS limit profile (:func:`sim.track.laptime.qss_profile`) of the
  racing line at grip p·μ, read ``speed_lead`` [s] ahead (v·t_lead [m]); the command is
  proportional, c = (v* − v)/(b·v*), clipped to [−1, 1] (b the ``speed_band``).
- Grip aids (traction control and anti-lock in one): the command is held inside what the
  friction circle leaves after the cornering force. With a_y = |v·r| the lateral acceleration
  and k = m_g·μ·√(1 − (a_y/μg)²) the usable longitudinal friction (m_g the ``grip_margin``):
  drive c·D ≤ k·N_r with N_r = (m·g·a_f + c·D·h)/L, and braking at β·c·B ≤ k·N_f and
  (1 − β)·c·B ≤ k·N_r with N_f, N_r shifted by c·B·h/L (the same load transfer as the force
  model's and as :func:`sim.track.laptime.braking_limit`).

Without the aids the rear wheels spin under full throttle at 1.5 m/s on ``circuit`` and a brake
in a bend locks the rear and spins the car: a constant pace of 0.8 drove 0 of 20 random starts
with the throttle's 0.3 cap and a 0.6 brake, all 20 with the aids (measured with the pursuit above).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.dynamics.tyre import G, RaceTyres
from sim.track.laptime import LimitCar, Line, qss_profile


@dataclass(frozen=True)
class Assist:
    """The aids for one car on one racing line; :meth:`command` is the whole per-step rule.

    Attributes:
        x, y: the racing line's points [m], arc: their arc length [m] (the last repeats the first);
        stations: their centre-line stations s [m]; speeds: one limit profile v(arc) [m/s] per pace;
        tyres: the game car at μ; lookahead_min [m], pursuit_time [s], speed_lead [s],
        speed_band [-], grip_margin [-].
    """

    x: np.ndarray
    y: np.ndarray
    arc: np.ndarray
    stations: np.ndarray
    speeds: tuple[np.ndarray, ...]
    tyres: RaceTyres
    lookahead_min: float
    pursuit_time: float
    speed_lead: float
    speed_band: float
    grip_margin: float
    closed: bool = True  # an open line: nothing past its end (the aim point and the preview stop there)

    @property
    def lap(self) -> float:
        """The racing line's length [m]."""
        return float(self.arc[-1])

    def along(self, s: float) -> float:
        """The racing line's arc length [m] at centre-line station ``s`` [m]."""
        return float(np.interp(s, self.stations, self.arc))

    def ahead(self, a: float, distance: float) -> float:
        """The arc [m] ``distance`` past ``a``: round the lap, or at most the end of an open line."""
        return (a + distance) % self.lap if self.closed else min(a + distance, self.lap)

    def target_speed(self, pace: int, a: float, v: float) -> float:
        """v* [m/s]: pace ``pace``'s profile ``speed_lead``·v ahead of arc ``a`` [m].

        An open line's profile starts from rest: there it is read at least ``lookahead_min`` ahead,
        or a car at rest on the start line would be held there.
        """
        lead = v * self.speed_lead if self.closed else max(v * self.speed_lead, self.lookahead_min)
        return float(np.interp(self.ahead(a, lead), self.arc, self.speeds[pace]))

    def steering(self, a: float, x: float, y: float, heading: float, v: float) -> float:
        """δ* [rad] of pure pursuit towards the line's point ``lookahead`` past arc ``a`` [m]."""
        aim = self.ahead(a, max(self.lookahead_min, v * self.pursuit_time))
        dx = float(np.interp(aim, self.arc, self.x)) - x
        dy = float(np.interp(aim, self.arc, self.y)) - y
        alpha = math.remainder(math.atan2(dy, dx) - heading, math.tau)
        return math.atan2(2.0 * self.tyres.wheelbase * math.sin(alpha), math.hypot(dx, dy))

    def longitudinal(self, target: float, v: float, yaw_rate: float) -> float:
        """The command c in [−1, 1]: towards ``target`` [m/s], inside the grip left (module docstring)."""
        c = (target - v) / (self.speed_band * max(target, 1e-9))
        t = self.tyres
        mu = t.mu
        lateral = abs(v * yaw_rate) / (mu * G)
        k = self.grip_margin * mu * math.sqrt(max(0.0, 1.0 - lateral * lateral))
        weight, length, h = t.mass * G, t.wheelbase, t.cog_height
        a_r, a_f = t.cog, t.wheelbase - t.cog
        if c > 0.0:
            room = t.drive_force * (length - k * h)
            if room > 0.0:
                c = min(c, k * weight * a_f / room)
        elif c < 0.0 and t.brake_force > 0.0:
            beta, brake = t.brake_balance, t.brake_force
            most = math.inf
            if beta < 1.0:
                most = k * weight * a_f / (brake * ((1.0 - beta) * length + k * h))
            room = brake * (beta * length - k * h)
            if beta > 0.0 and room > 0.0:
                most = min(most, k * weight * a_r / room)
            c = max(c, -most)
        return max(-1.0, min(1.0, c))

    def command(self, s: float, x: float, y: float, heading: float, v: float, yaw_rate: float,
                pace: int, trim: float) -> tuple[float, float]:
        """(δ* [rad], c) for pace index ``pace`` and steering ``trim`` [rad] at station ``s`` [m]."""
        a = self.along(s)
        delta = self.steering(a, x, y, heading, v) + trim
        return delta, self.longitudinal(self.target_speed(pace, a, v), v, yaw_rate)


def make_assist(line: Line, limit_cars: list[LimitCar], tyres: RaceTyres, *, lookahead_min: float,
                pursuit_time: float, speed_lead: float, speed_band: float,
                grip_margin: float) -> Assist:
    """The aids on ``line`` with one QSS profile per limit car (the car at each pace's grip p·μ)."""
    arc, kappa = line.arc_and_curvature()
    speeds = tuple(
        np.asarray(qss_profile(c, arc, kappa, closed=line.closed).v, dtype=np.float64) for c in limit_cars
    )
    return Assist(
        np.ascontiguousarray(line.points[:, 0]),
        np.ascontiguousarray(line.points[:, 1]),
        arc,
        np.asarray(line.s, dtype=np.float64),
        speeds,
        tyres,
        lookahead_min,
        pursuit_time,
        speed_lead,
        speed_band,
        grip_margin,
        line.closed,
    )
