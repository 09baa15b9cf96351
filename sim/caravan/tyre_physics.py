"""The ``tyre`` caravan: car and caravan both dynamic pymunk bodies on tyres of finite grip.

- The car is a dynamic body (mass from the rig, moment and centre of mass from
  :class:`~sim.dynamics.tyre.RigTyres`) with its origin at the rear axle A, steered by φ
  at its front axle F. Per substep :class:`~sim.dynamics.bicycle.Bicycle` applies the drive
  at A (holding A's ground speed at q·cos φ, the bicycle model's speed for a front-wheel
  speed q) and the front and rear tyre impulses (linear-then-saturated law, backward Euler,
  friction circle at the driven rear axle).
- The caravan is a dynamic body with its origin at the tow ball B, axle C at (−M, 0), and a
  real caravan's mass distribution (the rig's ``[tyre]`` table, :class:`~sim.caravan.spec.CaravanTyres`):
  its centre of mass d = M·(1 − share) behind the ball for a tongue load of ``share`` of its
  weight (shipped: 7 %, d = 3.255 m), its moment its box's (3009 kg·m²), so the axle is not
  the ball's centre of percussion (the ``physics`` rig's d = M/2, m·d·(M − d) is: a 50 %
  tongue load). A ``PivotJoint`` holds B to the car at (−b, 0). The axle's tyre impulse
  (backward Euler, capped at μ·N, along the axle normal at the middle of the substep) is
  solved with the joint's (:meth:`TyreCaravanRig._caravan`); nothing stops it sliding once
  μ·N is reached.
- Normal loads are static (:func:`~sim.dynamics.tyre.towing_loads`): the tongue load of the
  caravan moves weight from the car's front to its rear axle.
- Order in a substep (:meth:`TyreCaravanRig._substep`), on the velocities pymunk left: the
  car's drive and tyre impulses, a joint impulse that gives the caravan's tow ball the car's
  ball velocity together with the caravan axle's tyre impulse (repeated while soft or sliding
  tyres let the car yield to it), then ``space.step``: positions move with these velocities and
  pymunk's joint solve (one iteration) has next to nothing left. A residual gap of the joint
  is closed by half per decision step (pymunk's own drift correction would be overwritten).
  With μ and C very large this is the no-slip rig: Ψ within 0.015° of (A2.5.1) over 150
  reversing steps at the default 2 substeps (0.004° at 4); the physics rig: 0.037° at 4.
- Physics health: every substep's new velocities are checked before pymunk sees them (finite,
  speeds under 10·|q| + 1 m/s, ω·length likewise), and every decision step's end (finite
  poses, the joint's anchors under 5 cm apart). A diverged rig keeps the last healthy state
  (bad velocities are never written), sets :attr:`TyreCaravanRig.diverged` with the reason in
  :attr:`TyreCaravanRig.divergence`, and ignores further steps.

The substep loop reads and writes the bodies through pymunk's cffi ``lib`` when available
(:meth:`TyreCaravanRig._substeps_fast`, which also keeps the angles itself, a + ω·h as
Chipmunk turns them); :meth:`TyreCaravanRig._substeps_public` is the same loop on the public
API, and a test checks the two agree bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import pymunk

from sim.caravan.physics import RigReadings
from sim.caravan.spec import CaravanTyres, RigSpec
from sim.dynamics._chipmunk import lib as _lib
from sim.dynamics.bicycle import Bicycle
from sim.dynamics.tyre import (
    RigTyres,
    health,
    slip_angle,
    towing_loads,
    tyre_readings,
)

_CALLS: Any = None if _lib is None else (
    _lib.cpBodyGetVelocity, _lib.cpBodySetVelocity, _lib.cpBodyGetAngularVelocity,
    _lib.cpBodySetAngularVelocity, _lib.cpBodyGetAngle, _lib.cpSpaceStep)

MAX_GAP = 0.05  # [m] joint anchors further apart than this: the physics diverged
NO_SKID = (False, False)
ROUNDS = 4  # joint-matching rounds per substep, at most
ITERATIONS = 1  # pymunk's solver iterations: one joint, whose 2 × 2 solve is exact in one
MATCHED = 1e-4  # [m²/s²] (1 cm/s)²: the balls' velocities agree (gaps < 1 mm at 1 m/s, 6 mm on ice at 4 m/s)
CLOSE = 0.5  # share of the joint's gap closed within a decision step
_Velocities = tuple[float, float, float, float, float, float]  # car vx, vy, ω; caravan vx, vy, ω


def _gap(x: float, y: float, angle: float, bx: float, by: float, hitch: float) -> tuple[float, float]:
    """Caravan's ball (bx, by) minus the car's ball, for the car's rear axle at (x, y) heading ``angle``."""
    return bx - (x - hitch * math.cos(angle)), by - (y - hitch * math.sin(angle))


class TyreCaravanRig(RigReadings):
    """Car + caravan on tyres of finite grip; same interface as :class:`sim.caravan.physics.CaravanRig`.

    Args:
        spec: the rig (dimensions, masses, speed q, lock, Δt; substeps unless
            ``tyre.substeps`` sets them).
        tyre: friction, stiffness, the car's moment and centre of mass, drive limit.

    Raises:
        ValueError: bad tyre settings, a centre of mass outside the wheelbase, or a tongue
            load that lifts the front axle.
    """

    def __init__(self, spec: RigSpec, tyre: RigTyres) -> None:
        if not isinstance(tyre, CaravanTyres):  # a plain table: the realistic caravan's defaults
            tyre = CaravanTyres(**dataclasses.asdict(tyre))
        tyre.check()
        self.spec, self.tyre = spec, tyre
        rig = dataclasses.replace(spec, tyre=tyre)
        self.substeps = tyre.substeps or spec.substeps
        self._h = h = spec.dt / self.substeps
        a_r, length = tyre.car_cog, spec.caravan_length
        self.van_cog, self.van_moment = d, moment = rig.tyre_caravan_cog, rig.tyre_caravan_moment
        m = spec.caravan_mass
        if not a_r < spec.wheelbase:
            raise ValueError(f"RigTyres.car_cog = {a_r:g} m must lie inside (0, wheelbase = "
                             f"{spec.wheelbase:g} m)")
        n_f, n_r, n_c = towing_loads(spec.car_mass, a_r, spec.wheelbase, spec.hitch_offset, m, d, length)
        if n_f <= 0:
            raise ValueError(f"the caravan's tongue load lifts the car's front axle (load {n_f:.4g} N): "
                             "raise car_mass or move RigTyres.car_cog forward")
        self.loads = (n_f, n_r, n_c)  # [N] front, rear, caravan axle
        self.bike = Bicycle(mass=spec.car_mass, moment=tyre.car_moment, cog_from_rear=a_r,
                            wheelbase=spec.wheelbase, h=h, front_stiffness=tyre.front_stiffness,
                            rear_stiffness=tyre.rear_stiffness, front_load=n_f, rear_load=n_r,
                            mu=tyre.mu, drive_force=tyre.drive_force)
        self._arm = arm = length - d  # caravan: centre of mass → axle [m]
        self._van_stiffness_h = tyre.caravan_stiffness * h  # C·h [N·s/rad]
        self._inv_car_mass, self._inv_van_mass = 1.0 / spec.car_mass, 1.0 / m
        self._inv_van_moment = 1.0 / moment
        self._van_cap = tyre.mu * n_c * h  # [N·s] the axle's impulse at μ·N
        self._van_limit = self._van_cap * (1.0 - 1e-9)  # [N·s] at or past it: the axle skids
        # the caravan's mobilities [1/kg]: the axle along n, the ball along n, and across (0 when
        # the axle is the ball's centre of percussion, I = m·d·(M − d))
        self._axle_mob = 1.0 / m + arm * arm / moment
        self._cross_mob = 1.0 / m - d * arm / moment
        self._ball_from_car_cog = spec.hitch_offset + a_r  # [m] car centre of mass → tow ball
        self._car_ball_arm_i = self._ball_from_car_cog / tyre.car_moment
        self._car_ball_rot = self._ball_from_car_cog ** 2 / tyre.car_moment  # [1/kg]
        self._van_ball_rot = d * d / moment  # [1/kg]
        self._close_x = self._close_y = 0.0  # [m/s] ball velocity closing the joint's gap
        self._gap_x = self._gap_y = 0.0  # [m] the joint's gap at the end of the last step
        self._close_rate = -CLOSE / spec.dt  # [1/s]
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = ITERATIONS
        self.car = pymunk.Body(spec.car_mass, tyre.car_moment)
        self.car.center_of_gravity = (a_r, 0.0)
        self.caravan = pymunk.Body(m, moment)
        self.caravan.center_of_gravity = (-d, 0.0)
        self.space.add(self.car, self.caravan)
        self.joint: pymunk.PivotJoint | None = None
        self.max_speed = top = 10.0 * abs(spec.speed) + 1.0  # [m/s] health bound
        self._max_speed2 = top * top
        self._max_car_turn, self._max_van_turn = top / spec.wheelbase, top / length  # [rad/s]
        self.fast = _lib is not None
        self.phi = 0.0  # [rad]
        self.time = 0.0  # [s]
        self.diverged = False
        self.divergence = ""  # why, once diverged
        self.van_impulse = 0.0  # [N·s] caravan axle, last substep
        self.skids = [False, False, False]  # (front, rear, caravan) saturated in any substep of the step
        self.reset(0.0, 0.0)

    def reset(self, phi: float, psi: float, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """Place the rig (rear axle A at (x, y), heading, steering φ, Ψ [rad]), rolling as the no-slip rig."""
        s = self.spec
        if self.joint is not None:
            self.space.remove(self.joint)
        self.phi = phi = s.clamp_steering(phi)
        car, van = self.car, self.caravan
        car.angle, car.position = heading, (x, y)
        van.angle = heading + psi
        van.position = (x - s.hitch_offset * math.cos(heading), y - s.hitch_offset * math.sin(heading))
        for body, (vx, vy, w) in zip((car, van), self._rolling(phi, psi, heading), strict=True):
            body.velocity, body.angular_velocity = (vx, vy), w
        self.joint = pymunk.PivotJoint(car, van, (-s.hitch_offset, 0.0), (0.0, 0.0))
        self.space.add(self.joint)
        self.space.step(0.0)  # pymunk's pending checks before the cffi loop
        self.bike.reset()
        self.time, self.diverged, self.divergence, self.van_impulse = 0.0, False, "", 0.0
        self._gap_x = self._gap_y = 0.0
        self._van_slip = (0.0, 0.0)  # caravan axle (v_long, v_lat) [m/s] after the last substep
        self.skids = [False, False, False]

    def _rolling(self, phi: float, psi: float, heading: float) -> list[tuple[float, float, float]]:
        """Centre-of-mass velocities and yaw rates (car, caravan) of the no-slip rig at speed q."""
        s, a_r = self.spec, self.tyre.car_cog
        q = s.speed
        c, sn = math.cos(heading), math.sin(heading)
        u, w_car = q * math.cos(phi), q * math.sin(phi) / s.wheelbase  # (A2.0.2), (A2.1.1)
        car = (u * c - w_car * a_r * sn, u * sn + w_car * a_r * c, w_car)
        bx, by = u * c + w_car * s.hitch_offset * sn, u * sn - w_car * s.hitch_offset * c  # ball B
        van_angle = heading + psi
        nx, ny = -math.sin(van_angle), math.cos(van_angle)
        w_van = (bx * nx + by * ny) / s.caravan_length  # the axle C does not slip
        d = self.van_cog
        return [car, (bx - d * w_van * nx, by - d * w_van * ny, w_van)]

    def step(self, phi: float) -> None:
        """Set steering φ [rad] (clamped) and drive one decision step Δt; a diverged rig stays put."""
        self.phi = phi = self.spec.clamp_steering(phi)
        self.skids = [False, False, False]
        if not self.diverged:
            rate = self._close_rate
            self._close_x, self._close_y = self._gap_x * rate, self._gap_y * rate
            reason = self._substeps_fast(phi) if self.fast else self._substeps_public(phi)
            reason = reason or self._check_end()
            if reason:
                self.diverged, self.divergence = True, reason
        self.time += self.spec.dt

    def _substep(self, vx: float, vy: float, w: float, theta: float, ux: float, uy: float, wv: float,
                 psi: float, phi: float, speed: float, first: bool) -> _Velocities | None:
        """This substep's velocities (car vx, vy, ω, caravan vx, vy, ω) from each body's vx, vy, ω, angle.

        ``first``: the decision step's first substep, where the car's coupling and tyre
        compliance are made (:meth:`Bicycle.prepare`); the later substeps keep them.

        1. predict the car under its drive and tyres alone (:meth:`Bicycle.rigid`, the kinematic
           bicycle, while no tyre saturated in the last substep: what :meth:`Bicycle.apply` gives
           for gripping tyres up to their slip angles; else ``apply`` itself);
        2. the joint impulse P at the ball that gives the caravan's ball the predicted car's
           ball velocity (:meth:`_joint`), +P on the caravan, −P on the car;
        3. the car's drive and tyres again, now carrying −P: rigid tyres return the
           prediction, both ends of the joint move alike and pymunk's joint has nothing left
           to correct; soft or saturated tyres let the car yield to P, and steps 2–3 repeat
           (at most ``ROUNDS`` in all) until the car's ball stays within 1 cm/s of the
           caravan's, the later rounds counting the free car's mobility at the ball with the
           caravan's (the car yields somewhere between not at all and freely, so this
           under-relaxes and converges, by a factor ≤ W_car/(W_car + W_van) ≈ 0.45 a round);
        In step 2 the caravan's axle tyre is solved with the joint (:meth:`_caravan`): with a
        real caravan's moment the axle is not the ball's centre of percussion, so each impulse
        moves the other's velocity.
        All at the mid-substep pose. None if a velocity is not finite or over the health bounds.
        """
        bike, h = self.bike, self._h
        bike.prepare(vx, vy, w, theta, phi, refresh=first)
        if bike.saturated == NO_SKID:  # gripping: the kinematic bicycle predicts the car
            cx, cy, cw = bike.rigid(speed)
        else:
            cx, cy, cw = bike.apply(vx, vy, w, speed, commit=False)
        mid_c, mid_v = theta + 0.5 * w * h, psi + 0.5 * wv * h
        frames = (-math.sin(mid_c), math.cos(mid_c), math.cos(mid_v), math.sin(mid_v))  # n(θ), e(ψ)
        im_c, im_v, arm_c = self._inv_car_mass, self._inv_van_mass, self._car_ball_arm_i
        back = self._ball_from_car_cog
        px = py = pn = axle = 0.0  # the joint impulse so far, its part along the car's n; the axle's
        for rounds in range(ROUNDS):
            jx, jy, lever_n, turn, tyre = self._caravan(cx, cy, cw, ux, uy, wv, frames, rounds > 0, axle)
            nx, ny = -frames[3], frames[2]
            ux, uy, wv = ux + (jx + tyre * nx) * im_v, uy + (jy + tyre * ny) * im_v, wv + turn
            px, py, pn, axle = px + jx, py + jy, pn + lever_n, axle + tyre
            ex, ey, ew = bike.apply(vx - px * im_c, vy - py * im_c, w + pn * arm_c, speed)
            spin = (ew - cw) * back
            # how far the car's ball moved since it was matched: v_G − ω·(b + a_r)·n(θ)
            moved_x, moved_y = ex - cx - spin * frames[0], ey - cy - spin * frames[1]
            cx, cy, cw = ex, ey, ew
            if moved_x * moved_x + moved_y * moved_y < MATCHED:
                break
        self._axle_done(ux, uy, wv, frames, axle)
        if bike.saturated != NO_SKID:
            skids = self.skids
            skids[0], skids[1] = skids[0] or bike.saturated[0], skids[1] or bike.saturated[1]
        top = self._max_speed2
        if not (cx * cx + cy * cy <= top and ux * ux + uy * uy <= top and abs(cw) <= self._max_car_turn
                and abs(wv) <= self._max_van_turn):
            return None
        return cx, cy, cw, ux, uy, wv

    def _caravan(self, vx: float, vy: float, w: float, ux: float, uy: float, wv: float,
                 frames: tuple[float, float, float, float], both: bool,
                 axle: float) -> tuple[float, float, float, float, float]:
        """Joint impulse P [N·s] at the ball and the axle's tyre impulse J [N·s], solved together.

        Velocities (vx, vy, ω) of the car, (ux, uy, ωc) of the caravan; ``frames`` = (n(θ), e(ψ))
        at the mid-substep pose; ``axle``: the axle's impulse already applied this substep.
        Returns (P_x, P_y, P·n(θ), Δω_c, J): +P and J·n(ψ) act on the caravan, −P on the car.

        The joint: the caravan's ball v_G + ω_c·d·n(ψ) must reach the car's ball v_G − ω·(b +
        a_r)·n(θ) plus ``_close``, the velocity that closes half the joint's gap within the
        decision step (pymunk's own drift correction acts on velocities this overwrites). The
        tyre: the backward-Euler law of :mod:`sim.dynamics.tyre`, v_lat⁺ + ε·J_total = 0 with
        ε = |v_long|/(C·h), |J_total| ≤ μN·h. Coupled through the caravan's mobilities [1/kg]:

            [ W      k·n ] [P]     [c_B            ]
            [ k·nᵀ   a+ε ] [J] = − [c_a + ε·axle   ]

        W = 1/m + (d²/I)·n nᵀ at the ball (``both``: plus the free car's 1/m_c + ((b + a_r)²/I_c)·
        n(θ)n(θ)ᵀ, a car whose tyres yield), a = 1/m + (M − d)²/I at the axle, k = 1/m − d·(M − d)/I
        across (0 for I = m·d·(M − d), the centre of percussion); c_B the balls' velocity
        difference, c_a the axle's sideways velocity. The joint is an equality, so J comes from
        the Schur complement s = a + ε − k²·nᵀW⁻¹n: J = clamp(axle − (c_a + ε·axle − k·nᵀW⁻¹c_B)/s)
        − axle, then P = −W⁻¹(c_B + k·J·n). Clamped so, J still opposes the axle's slip after
        both impulses (its velocity then is s·J_clamped − (s + ε)·J_free, the free J's sign
        reversed), so the tyre never pushes along the slide. Δω_c = (d·P·n − (M − d)·J)/I.
        """
        back, d, arm = self._ball_from_car_cog, self.van_cog, self._arm
        cn_x, cn_y, en_x, en_y = frames  # the car's n(θ), the caravan's e(ψ) (its n is (−en_y, en_x))
        nx, ny = -en_y, en_x
        bx, by = vx - w * back * cn_x + self._close_x, vy - w * back * cn_y + self._close_y
        dx, dy = ux + wv * d * nx - bx, uy + wv * d * ny - by
        iso, kv = self._inv_van_mass, self._van_ball_rot
        a11, a12, a22 = iso + kv * nx * nx, kv * nx * ny, iso + kv * ny * ny
        if both:
            kc, iso_c = self._car_ball_rot, self._inv_car_mass
            a11, a12 = a11 + iso_c + kc * cn_x * cn_x, a12 + kc * cn_x * cn_y
            a22 += iso_c + kc * cn_y * cn_y
        det = a11 * a22 - a12 * a12
        i11, i12, i22 = a22 / det, -a12 / det, a11 / det  # W⁻¹
        tyre = 0.0
        if self._van_stiffness_h > 0.0:
            eps = abs(ux * en_x + uy * en_y) / self._van_stiffness_h
            k = self._cross_mob
            wn_x, wn_y = i11 * nx + i12 * ny, i12 * nx + i22 * ny  # W⁻¹n
            slip = ux * nx + uy * ny - wv * arm
            schur = self._axle_mob + eps - k * k * (nx * wn_x + ny * wn_y)
            total = axle - (slip + eps * axle - k * (wn_x * dx + wn_y * dy)) / schur
            cap = self._van_cap
            tyre = (cap if total > cap else -cap if total < -cap else total) - axle
            dx, dy = dx + k * tyre * nx, dy + k * tyre * ny
        jx, jy = -(i11 * dx + i12 * dy), -(i12 * dx + i22 * dy)
        turn = (d * (jx * nx + jy * ny) - arm * tyre) * self._inv_van_moment
        return jx, jy, jx * cn_x + jy * cn_y, turn, tyre

    def _axle_done(self, vx: float, vy: float, w: float, frames: tuple[float, float, float, float],
                   impulse: float) -> None:
        """Keep the caravan axle's substep impulse [N·s], its slip after it and whether it skidded."""
        en_x, en_y = frames[2], frames[3]
        self.van_impulse = impulse
        self._van_slip = (vx * en_x + vy * en_y, -vx * en_y + vy * en_x - w * self._arm)
        if abs(impulse) >= self._van_limit:
            self.skids[2] = True

    def _substeps_public(self, phi: float) -> str:
        """The substep loop on pymunk's public API (the reference for :meth:`_substeps_fast`)."""
        car, van, space, h = self.car, self.caravan, self.space, self._h
        speed = self.spec.speed * math.cos(phi)
        for i in range(self.substeps):
            new = self._substep(*car.velocity, car.angular_velocity, car.angle, *van.velocity,
                                van.angular_velocity, van.angle, phi, speed, i == 0)
            if new is None:
                return self._why((*car.velocity, car.angular_velocity), (*van.velocity, van.angular_velocity))
            car.velocity, car.angular_velocity = (new[0], new[1]), new[2]
            van.velocity, van.angular_velocity = (new[3], new[4]), new[5]
            space.step(h)
        return ""

    # -- private: the same loop through pymunk's cffi lib ------------------------------------------
    def _substeps_fast(self, phi: float) -> str:
        """:meth:`_substeps_public` calling Chipmunk's C functions directly (bit-identical)."""
        h, substep = self._h, self._substep
        cp_car, cp_van, cp_space = self.car._body, self.caravan._body, self.space._space
        get_v, set_v, get_w, set_w, get_a, step = _CALLS
        speed = self.spec.speed * math.cos(phi)
        theta, psi = get_a(cp_car), get_a(cp_van)
        for i in range(self.substeps):
            a, b = get_v(cp_car), get_v(cp_van)
            new = substep(a.x, a.y, get_w(cp_car), theta, b.x, b.y, get_w(cp_van), psi, phi, speed, i == 0)
            if new is None:
                return self._why((a.x, a.y, get_w(cp_car)), (b.x, b.y, get_w(cp_van)))
            set_v(cp_car, (new[0], new[1]))
            set_w(cp_car, new[2])
            set_v(cp_van, (new[3], new[4]))
            set_w(cp_van, new[5])
            step(cp_space, h)
            theta, psi = theta + new[2] * h, psi + new[5] * h  # as Chipmunk turns them: a + ω·h
        return ""

    # -- health ----------------------------------------------------------------------------------
    def _why(self, car: tuple[float, float, float], van: tuple[float, float, float]) -> str:
        """The health verdict of a substep that failed the inline check (velocities read before it)."""
        s = self.spec
        reason = health((*car, *van), (math.hypot(car[0], car[1]), math.hypot(van[0], van[1]),
                                       car[2] * s.wheelbase, van[2] * s.caravan_length), self.max_speed)
        return reason or "velocity update not finite or over the bounds"

    def joint_gap(self) -> float:
        """Distance [m] between the tow ball on the car and on the caravan (0 for a held joint)."""
        ball = self.car.local_to_world((-self.spec.hitch_offset, 0.0))
        return math.dist(ball, self.caravan.position)

    def _check_end(self) -> str:
        """Health at the end of a decision step (finite poses, a held joint); keeps the joint's gap."""
        if self.fast:  # the poses' numbers without building Pose objects (this runs every step)
            cp_car, cp_van = self.car._body, self.caravan._body
            a, b = _lib.cpBodyGetPosition(cp_car), _lib.cpBodyGetPosition(cp_van)
            x, y, angle, bx, by, van_angle = (a.x, a.y, _lib.cpBodyGetAngle(cp_car), b.x, b.y,
                                              _lib.cpBodyGetAngle(cp_van))
        else:
            car, van = self.poses()
            x, y, angle, bx, by, van_angle = car.x, car.y, car.angle, van.x, van.y, van.angle
        self._gap_x, self._gap_y = gx, gy = _gap(x, y, angle, bx, by, self.spec.hitch_offset)
        gap = math.hypot(gx, gy)
        if gap <= MAX_GAP and math.isfinite(van_angle):  # also False for NaN
            return ""
        return health((x, y, bx, by, angle, van_angle), (), self.max_speed, gap, MAX_GAP)

    # -- readings ----------------------------------------------------------------------------------
    def axle_velocities(self) -> dict[str, tuple[float, float]]:
        """(v_long, v_lat) [m/s] of each axle in its wheel frame, after the last substep's tyre impulses.

        Keys "front", "rear", "caravan"; frames at the mid-substep pose the tyres act in
        (:meth:`Bicycle.slip_velocities`).
        """
        u_r, w_r, u_f, w_f = self.bike.slip_velocities()
        return {"front": (u_f, w_f), "rear": (u_r, w_r), "caravan": self._van_slip}

    def slip_angles(self) -> dict[str, float]:
        """Slip angle α [rad] of each axle in the last substep (:func:`~sim.dynamics.tyre.slip_angle`)."""
        return {k: slip_angle(w, u) for k, (u, w) in self.axle_velocities().items()}

    def saturated(self) -> dict[str, bool]:
        """Whether each axle's tyre reached μ·N in some substep of the last decision step (skid marks)."""
        return dict(zip(("front", "rear", "caravan"), self.skids, strict=True))

    def velocities(self) -> dict[str, tuple[float, float]]:
        """World velocity [m/s] of the car's rear axle A and of the caravan's axle C."""
        car, van = self.car, self.caravan
        axle = van.local_to_world((-self.spec.caravan_length, 0.0))
        a, c = car.velocity_at_local_point((0.0, 0.0)), van.velocity_at_world_point(axle)
        return {"car": (a.x, a.y), "caravan": (c.x, c.y)}

    def readings(self) -> dict[str, float]:
        """Film readings as plain floats (for ``Snapshot.extra``).

        Keys: ``alpha_front``, ``alpha_rear``, ``alpha_caravan`` [rad]; ``skid_front``,
        ``skid_rear``, ``skid_caravan`` (1.0 if the tyre saturated during the last step);
        ``vx_car``, ``vy_car`` (rear axle A), ``vx_caravan``, ``vy_caravan`` (axle C) [m/s];
        ``diverged`` (1.0 once the physics diverged).
        """
        out = tyre_readings(self.slip_angles(), self.saturated())
        for k, (vx, vy) in self.velocities().items():
            out[f"vx_{k}"], out[f"vy_{k}"] = vx, vy
        out["diverged"] = float(self.diverged)
        return out
