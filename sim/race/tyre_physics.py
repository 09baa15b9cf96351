"""The ``tyre`` racing car: a small dynamic bicycle on tyres of finite grip, steered to the point car.

The world is :class:`sim.race.physics.RaceWorld` (static sensor kerbs, start and finish lines,
the nearest-point query for d) with its disc replaced by a car: a pymunk dynamic body of
mass m and moment I, origin at the rear axle A (the car's reference point: its position, d,
v, the collision disc of the world's radius), centre of mass a_r ahead of A, front axle at
the wheelbase L. Per tyre substep h_t = Δt/``substeps``
:class:`~sim.dynamics.bicycle.Bicycle` applies the drive (holding A's ground speed at V) and
the front and rear tyre impulses (linear-then-saturated law, backward Euler, friction circle
at the driven rear axle); pymunk integrates in the world's collision substeps (by default
2 tyre substeps, one per half of the steering profile below, and 12 collision substeps), so
the tunnelling guard still holds; a speed past the guard's, V_guard = (2·radius + kerb
thickness)·substeps/Δt, ends the episode as "physics diverged".

The action Δα_k of step k — the point-vector car of 5.2 moves V·Δt along α_k, (5.2.1), then
turns to α_{k+1} = α_k + Δα_k, (5.2.2) — becomes a steering input, open loop, through a
reference heading θ*(τ), τ ∈ [0, Δt], piecewise linear with a knot at mid-step (profile
``"mean"``, the default)::

    θ*(0)    = α_k − Δα_{k−1}/2                  (the bisector of the point car's corner at p_k)
    θ*(Δt/2) = α_k + (Δα_{k−1} − Δα_k)/4
    θ*(Δt)   = α_k + Δα_k/2                      (= θ*(0) of step k + 1)

whose mean over the step is exactly α_k, (1/Δt)·∫θ* dτ = α_k. A rear axle moving at V along
θ* then covers V·Δt·e(α_k) to first order in the heading's swing, the point car's move (the
rest, V·Δt·(1 − mean cos(θ* − α_k)), is at most 0.5 % of a step for ±20° nudges and falls
along the track). Its yaw rates are, first and second half::

    ω₁ = (3·Δα_{k−1} − Δα_k)/(2Δt),   ω₂ = (3·Δα_k − Δα_{k−1})/(2Δt)

(Δα/Δt in a steady turn; 2·|Δα|/Δt where +Δα follows −Δα), and the steering of each half is
the kinematic bicycle inverted, θ' = V·tan δ/L::

    δ_i = clamp(atan(L·ω_i/V), ±lock)

With large μ and C the tyres do not slip, θ' = V·tan δ/L holds exactly and the rear axle
follows the point car's path (the test: within 1 cm through the thesis bend under the same
actions; 2.3 mm measured, 4.6 mm over the whole track). With less grip the same steering asks
for more lateral force than μ·N gives: the car yaws and curves less, slides, and the policy
sees it in (d, v). There is no heading feedback: with one (ω += (θ* − θ)/τ_c, τ_c = 25 ms)
the car oscillated at the friction limit, and at μ = 0.9 the reference policy's finishes fell
from 19 to 5 of 25 as the tyre substeps went from 4 to 48 (19 at every resolution without).

Resolution: the reference policy's finishes at μ = 0.9 do depend on the tyre substeps: 14,
11, 11, 12, 13, 13 of 25 at 2, 4, 6, 12, 24, 48 substeps (the heading profile's reversals ask
up to 2·V·|Δα|/Δt = 0.71 g, which the tyres meet or miss by the substep); at μ = 0.36 it
finishes 0–1 of 25 and at μ = 0.2 none, at any of them (measured after the energy-safe
friction solve; ``tests/sim/race/tyre_harness.py``'s ``reference_validation`` with
``RaceTyres(mu=μ, substeps=n)`` and the world's substeps max(12, n)). This interface stays for
``car_actions.interface = "thesis"``; the default on ``tyre`` is the game car
(:mod:`sim.race.game_physics`), whose finishes change by at most 1 at 4× its substeps.

Profile ``"bisector"``: θ* linear from θ*(0) to θ*(Δt), one yaw rate (Δα_{k−1} + Δα_k)/(2Δt)
per step, never above |Δα|/Δt. It asks no more lateral acceleration than the point car's
turn, V·Δα/Δt, but its mean heading is off by (Δα_k − Δα_{k−1})/4, so its path strays from the
point car's by about V·Δt·|ΔΔα|/4 per change of nudge (33 mm through the thesis bend).

What the car observes: its heading and velocity at a step's end are θ*(Δt) = α_{k+1} − Δα_k/2
(the tangent of a smooth path through the point car's corner), not α_{k+1}. Read raw, v would
lag the point car's by half a nudge, and the (d, v) cells would hide the last action: SARSA on
the thesis track then learnt nothing (1787 learning steps in 200 episodes, 0/25 validated, at
μ = 0.9 and in the no-slip limit alike, against 10 643 and 21/25 on ``physics``). So
:meth:`TyreRaceWorld.state` reads A's velocity on the commanded heading: the slide and the speed
are the car's, the heading the one it was told to take.
"""

from __future__ import annotations

import math

from sim.dynamics._chipmunk import lib as _lib
from sim.dynamics.bicycle import Bicycle
from sim.dynamics.tyre import DIVERGED, RaceTyres, axle_shares, health, normal_load, slip_angle, tyre_readings
from sim.race.physics import RaceWorld
from sim.race.spec import CarSettings
from sim.track.pieces import Point
from sim.track.track import Track

PROFILES = ("mean", "bisector")


def reference_heading(alpha: float, before: float, turn: float, tau: float, dt: float,
                      profile: str = "mean") -> float:
    """θ*(τ) [rad] of step k: α_k [rad], Δα_{k−1} = ``before``, Δα_k = ``turn`` [rad], τ ∈ [0, Δt] [s]."""
    start, end = alpha - 0.5 * before, alpha + 0.5 * turn
    mid = alpha + 0.25 * (before - turn) if profile == "mean" else 0.5 * (start + end)
    half = 0.5 * dt
    if tau <= half:
        return start + (mid - start) * tau / half
    return mid + (end - mid) * (tau - half) / half


def yaw_rates(before: float, turn: float, dt: float, profile: str = "mean") -> tuple[float, float]:
    """(ω₁, ω₂) [rad/s] of θ* in the first and second half of the step (module docstring)."""
    if profile == "mean":
        return (3.0 * before - turn) / (2.0 * dt), (3.0 * turn - before) / (2.0 * dt)
    rate = (before + turn) / (2.0 * dt)
    return rate, rate


class TyreRaceWorld(RaceWorld):
    """The race world with a dynamic bicycle car; same interface as :class:`RaceWorld`.

    Args:
        track: the geometry.
        car: speed V, Δt, collision substeps, radius, kerb thickness (as for ``RaceWorld``).
        tyre: μ, the car's dimensions, mass, moment, stiffness, drive, lock, tyre substeps.
        profile: the reference heading, ``"mean"`` (the point car's path) or ``"bisector"``.

    Raises:
        ValueError: bad tyre settings, an unknown profile, tyre substeps that do not divide
            the collision substeps, or the tunnelling guard (as ``RaceWorld``).
    """

    def __init__(self, track: Track, car: CarSettings, tyre: RaceTyres, profile: str = "mean") -> None:
        if profile not in PROFILES:
            raise ValueError(f"profile must be one of {PROFILES}, got {profile!r}")
        tyre.check()
        if car.substeps % tyre.substeps:
            raise ValueError(f"tyre substeps = {tyre.substeps} must divide the world's "
                             f"substeps = {car.substeps}")
        super().__init__(track, car)
        self.tyre, self.profile = tyre, profile
        body = self.body
        body.mass, body.moment = tyre.mass, tyre.moment
        body.center_of_gravity = (tyre.cog, 0.0)
        front, rear = axle_shares(tyre.cog, tyre.wheelbase)
        self.loads = (normal_load(tyre.mass, front), normal_load(tyre.mass, rear))  # [N]
        self._hc = car.dt / car.substeps  # [s] collision substep
        self._per = car.substeps // tyre.substeps  # collision substeps per tyre substep
        self.bike = Bicycle(mass=tyre.mass, moment=tyre.moment, cog_from_rear=tyre.cog,
                            wheelbase=tyre.wheelbase, h=car.dt / tyre.substeps,
                            front_stiffness=tyre.front_stiffness,
                            rear_stiffness=tyre.rear_stiffness,
                            front_load=self.loads[0], rear_load=self.loads[1], mu=tyre.mu,
                            drive_force=tyre.drive_force)
        self.guard_speed = car.tunnelling_speed  # [m/s] faster tunnels through a kerb
        self.fast = _lib is not None
        self.alpha = 0.0  # [rad] the point car's heading α_k
        self.before = 0.0  # [rad] Δα_{k−1}
        self.steer = 0.0  # [rad] δ of the last tyre substep
        self.diverged, self.divergence = False, ""
        self._moved = False  # no tyre substep since the last reset
        self.skids = [False, False]  # (front, rear) saturated in some tyre substep of the last step

    def reset(self, position: Point, heading: float) -> None:
        """Put the car's rear axle at ``position`` [m], heading [rad], rolling straight at V."""
        self.space.remove(self.body, self.shape)
        body, v = self.body, self.car.speed
        body.angle = heading  # angle first: pymunk keeps the centre of mass when turning
        body.position = position
        body.velocity, body.angular_velocity = (v * math.cos(heading), v * math.sin(heading)), 0.0
        self.space.add(self.body, self.shape)
        self.space.step(0.0)  # pymunk's bookkeeping before the fast loop
        self.heading = self.alpha = heading
        self.before = self.steer = 0.0
        self.event, self.diverged, self.divergence = "", False, ""
        self.skids = [False, False]
        self.bike.reset()
        self._moved = False

    def steering(self, turn: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """((δ₁, ω₁), (δ₂, ω₂)): each half step's steering [rad] and the yaw rate [rad/s] it asks for."""
        v, wheelbase, lock = self.car.speed, self.tyre.wheelbase, math.radians(self.tyre.lock)
        out = []
        for rate in yaw_rates(self.before, turn, self.car.dt, self.profile):
            steer = math.atan(wheelbase * rate / v)
            steer = lock if steer > lock else -lock if steer < -lock else steer
            out.append((steer, v * math.tan(steer) / wheelbase))
        return out[0], out[1]

    def advance(self, turn: float) -> str:
        """Drive one decision step towards the point car's move (5.2.1), then its turn ``turn`` [rad] (5.2.2).

        Stops at the first collision substep in which the car touches a kerb or the finish.
        Returns "", "off track", "finish" or "physics diverged".
        """
        if self.diverged:
            return DIVERGED
        self.skids = [False, False]
        self._moved = True
        halves = self.steering(turn)
        reason = self._loop_fast(halves) if self.fast else self._loop_public(halves)
        self.alpha += turn
        self.before = turn
        self.heading = self.body.angle
        if reason:
            self.diverged, self.divergence, self.event = True, reason, DIVERGED
        return self.event

    def _tyre_substep(self, steer: float, rate: float, vx: float, vy: float, r: float,
                      theta: float) -> tuple[float, float, float] | None:
        """Velocity after one tyre substep's drive and tyres; None if it fails the health check."""
        out = self.bike.solve(vx, vy, r, theta, steer, self.car.speed, mid_rate=rate)
        sat = self.bike.saturated
        self.skids[0] = self.skids[0] or sat[0]
        self.skids[1] = self.skids[1] or sat[1]
        nx, ny, nr = out
        if not math.sqrt(nx * nx + ny * ny) + abs(nr) * self.tyre.cog <= self.guard_speed:
            return None  # also for NaN
        return out

    def _loop_public(self, halves: tuple[tuple[float, float], tuple[float, float]]) -> str:
        """The substep loop on pymunk's public API (the reference for :meth:`_loop_fast`)."""
        body, space, hc, n = self.body, self.space, self._hc, self.tyre.substeps
        self.steer = halves[0][0]
        for j in range(n):
            self.steer, rate = halves[0] if 2 * j < n else halves[1]
            vx, vy = body.velocity
            out = self._tyre_substep(self.steer, rate, vx, vy, body.angular_velocity, body.angle)
            if out is None:
                return self._why(vx, vy, body.angular_velocity)
            body.velocity, body.angular_velocity = (out[0], out[1]), out[2]
            for _ in range(self._per):
                space.step(hc)
                if self.event:
                    return ""
        return ""

    # -- private: the same loop through pymunk's cffi lib ------------------------------------------
    def _loop_fast(self, halves: tuple[tuple[float, float], tuple[float, float]]) -> str:
        """:meth:`_loop_public` calling Chipmunk's C functions directly (bit-identical)."""
        lib, space, hc, per, n = _lib, self.space, self._hc, self._per, self.tyre.substeps
        cp, ptr = self.body._body, space._space
        get_v, set_v = lib.cpBodyGetVelocity, lib.cpBodySetVelocity
        get_w, set_w = lib.cpBodyGetAngularVelocity, lib.cpBodySetAngularVelocity
        get_a, step, substep = lib.cpBodyGetAngle, lib.cpSpaceStep, self._tyre_substep
        space._locked = True  # as Space.step does: callbacks must not add or remove shapes
        try:
            for j in range(n):
                self.steer, rate = halves[0] if 2 * j < n else halves[1]
                v = get_v(cp)
                out = substep(self.steer, rate, v.x, v.y, get_w(cp), get_a(cp))
                if out is None:
                    return self._why(v.x, v.y, get_w(cp))
                set_v(cp, (out[0], out[1]))
                set_w(cp, out[2])
                for _ in range(per):
                    step(ptr, hc)
                    if self.event:
                        return ""
        finally:
            space._locked = False
        return ""

    def _why(self, vx: float, vy: float, r: float) -> str:
        """The health verdict of a tyre substep that failed the inline check."""
        reason = health((vx, vy, r), (math.hypot(vx, vy) + abs(r) * self.tyre.cog,), self.guard_speed)
        return f"{reason or 'velocity update not finite or over the bounds'} (tunnelling guard)"

    # -- readings ----------------------------------------------------------------------------------
    def reference_velocity(self) -> tuple[float, float]:
        """Velocity [m/s] of the rear axle A, the car's reference point."""
        v = self.body.velocity_at_local_point((0.0, 0.0))
        return v.x, v.y

    def state(self) -> tuple[float, float]:
        """(d, v): A's distance to the left kerb (5.2.4); its velocity away from it, on the commanded heading.

        v = ‖u‖·(e(α_{k+1} + β)·n) (5.2.6 with the car's own motion): u = (u_r, w_r) is A's
        velocity in the rear wheel's frame after the last tyre substep
        (:meth:`Bicycle.slip_velocities`), β = atan2(w_r, u_r) its slide (the rear slip angle),
        α_{k+1} the point car's heading after the nudge and n the kerb's inward normal. The
        car's speed and slide are its own; its steering lag (module docstring) is not, so in
        the no-slip limit v is the point car's v and (d, v) tells the learner the nudge it gave.
        """
        d, (nx, ny) = self.kerb_d_normal()
        if self._moved:
            u_r, w_r, _, _ = self.bike.slip_velocities()
        else:  # just reset: rolling straight at V along the heading
            u_r, w_r = self.car.speed, 0.0
        angle = self.alpha + math.atan2(w_r, u_r)
        speed = math.hypot(u_r, w_r)
        return d, speed * (math.cos(angle) * nx + math.sin(angle) * ny)

    def slip_angles(self) -> dict[str, float]:
        """Slip angle α [rad] of each axle in the last tyre substep (:meth:`Bicycle.slip_velocities`)."""
        u_r, w_r, u_f, w_f = self.bike.slip_velocities()
        return {"front": slip_angle(w_f, u_f), "rear": slip_angle(w_r, u_r)}

    def saturated(self) -> dict[str, bool]:
        """Whether each tyre reached μ·N in some tyre substep of the last decision step (skid marks)."""
        return {"front": self.skids[0], "rear": self.skids[1]}

    def readings(self) -> dict[str, float]:
        """Film readings as plain floats (for ``Snapshot.extra``).

        Keys: ``alpha_front``, ``alpha_rear`` [rad] slip angles; ``skid_front``, ``skid_rear``
        (1.0 if the tyre saturated during the last step); ``vx``, ``vy`` [m/s] velocity of the
        reference point A (it leaves the heading when the car slides); ``heading`` [rad] the
        body's; ``target`` [rad] the point car's α; ``steer`` [rad] δ; ``diverged`` (1.0 once
        the physics diverged).
        """
        out = tyre_readings(self.slip_angles(), self.saturated())
        out["vx"], out["vy"] = self.reference_velocity()
        out.update(heading=self.body.angle, target=self.alpha, steer=self.steer,
                   diverged=float(self.diverged))
        return out
