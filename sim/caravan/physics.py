"""The car and caravan as pymunk rigid bodies: the only pymunk module of the caravan.

- The car is a kinematic body with its origin at the rear axle A, driven by the bicycle model
  (thesis A2.0.2, A2.1.1): θ' = (q/L)·sin φ and speed q·cos φ along the heading at A.
- The caravan is a dynamic body with its origin at the tow ball B, its axle C at (−M, 0) and
  its centre of mass at (−d, 0); a ``PivotJoint`` holds B to the car at (−b, 0).
- The caravan's wheels do not slip sideways: its moment of inertia is m·d·(M − d), which makes
  the axle the centre of percussion of the ball, so the joint's impulses leave the axle's
  sideways velocity unchanged; and before every substep an impulse at the axle, with the
  effective mass along the axle normal, cancels the sideways velocity that rotation left.
  Measured against (A2.5.1) over 150 reversing steps at φ ∈ {−15, −5, 0, 5, 15}°: worst
  0.08° at 2 substeps, 0.05° at 3, 0.03° at 5, 0.013° at 10 (error halves as substeps double).

The substep loop calls Chipmunk through pymunk's cffi ``lib`` (the same C functions the
``Body``/``Space`` properties call, without building a ``Vec2d`` per access): about 4 µs per
substep instead of 12; ``CaravanRig._substeps_public`` is the same loop on the public API,
and a test checks the two agree bit for bit. The space is built once per run;
:meth:`CaravanRig.reset` puts the bodies back per episode (a fresh joint, so no warm-start
impulse carries over). With a fixed dt and body order pymunk replays bit for bit.
"""

from __future__ import annotations

import math

import pymunk

from sim.angles import wrap
from sim.caravan.spec import RigSpec
from sim.dynamics._chipmunk import lib as _lib
from sim.snapshot import Pose


class RigReadings:
    """Ψ, the poses and the caravan axle's slip of a rig of two pymunk bodies, ``car`` and ``caravan``.

    Shared by :class:`CaravanRig` and :class:`sim.caravan.tyre_physics.TyreCaravanRig`: each has
    ``car`` (origin at the rear axle A), ``caravan`` (origin at the tow ball B), ``_arm`` (the
    caravan's centre of mass → axle [m]) and ``fast`` (read through cffi).
    """

    car: pymunk.Body
    caravan: pymunk.Body
    _arm: float
    fast: bool

    @property
    def psi(self) -> float:
        """Ψ: caravan heading minus car heading [rad], in (−π, π] (:func:`sim.angles.wrap`)."""
        if self.fast:
            return wrap(_lib.cpBodyGetAngle(self.caravan._body) - _lib.cpBodyGetAngle(self.car._body))
        return wrap(self.caravan.angle - self.car.angle)

    def poses(self) -> tuple[Pose, Pose]:
        """Car pose at the rear axle A, caravan pose at the tow ball B."""
        if self.fast:
            car, van = self.car._body, self.caravan._body
            a, b = _lib.cpBodyGetPosition(car), _lib.cpBodyGetPosition(van)
            return Pose(a.x, a.y, _lib.cpBodyGetAngle(car)), Pose(b.x, b.y, _lib.cpBodyGetAngle(van))
        a, b = self.car.position, self.caravan.position
        return Pose(a.x, a.y, self.car.angle), Pose(b.x, b.y, self.caravan.angle)

    def slip(self) -> float:
        """Sideways velocity of the caravan axle [m/s] (0 for wheels that do not slip)."""
        van = self.caravan
        psi = van.angle
        vx, vy = van.velocity
        return vx * -math.sin(psi) + vy * math.cos(psi) - van.angular_velocity * self._arm


class CaravanRig(RigReadings):
    """Car + caravan on pymunk; state φ (steering) and Ψ (caravan angle − car angle)."""

    diverged = False  # never: no-slip rigid bodies and kinematics stay finite (the tyre rig can)
    divergence = ""

    def __init__(self, spec: RigSpec) -> None:
        self.spec = spec
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.car = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.caravan = pymunk.Body(spec.caravan_mass, spec.caravan_moment)
        self.caravan.center_of_gravity = (-spec.caravan_cog, 0.0)
        self.space.add(self.car, self.caravan)
        self.joint: pymunk.PivotJoint | None = None
        arm = spec.caravan_length - spec.caravan_cog  # centre of mass → axle [m]
        self._arm = arm
        self._inv_mass = 1.0 / spec.caravan_mass
        self._arm_over_moment = arm / spec.caravan_moment
        self._eff_mass = 1.0 / (1.0 / spec.caravan_mass + arm * arm / spec.caravan_moment)
        self._h = spec.substep_dt
        self.fast = _lib is not None  # call Chipmunk through cffi in the substep loop
        self.phi = 0.0  # [rad] steering, within the lock
        self.time = 0.0  # [s]
        self.reset(0.0, 0.0)

    def reset(self, phi: float, psi: float, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """Place the rig: rear axle A at (x, y), car heading, steering φ, angle Ψ [rad]."""
        s = self.spec
        if self.joint is not None:
            self.space.remove(self.joint)
        car, van = self.car, self.caravan
        car.angle = heading
        car.position = (x, y)
        car.velocity = (0.0, 0.0)
        car.angular_velocity = 0.0
        bx, by = x - s.hitch_offset * math.cos(heading), y - s.hitch_offset * math.sin(heading)
        van.angle = heading + psi  # angle first: pymunk keeps the centre of mass when turning
        van.position = (bx, by)
        van.velocity = (0.0, 0.0)
        van.angular_velocity = 0.0
        self.joint = pymunk.PivotJoint(car, van, (-s.hitch_offset, 0.0), (0.0, 0.0))
        self.space.add(self.joint)
        self.space.step(0.0)  # flush pymunk's pending checks before the cffi substep loop
        self.phi = self.spec.clamp_steering(phi)
        self.time = 0.0

    def step(self, phi: float) -> None:
        """Set steering φ [rad] (clamped) and drive one decision step Δt in ``substeps`` substeps.

        Each substep moves the car's rear axle along the chord of its arc (heading at the
        substep's middle) and, before ``space.step``, cancels the caravan axle's sideways
        velocity along the axle normal at the middle of the substep (heading ψ + ω·h/2): the
        axle then travels along its mean direction, which cuts the error against (A2.5.1)
        about twentyfold compared with the normal at the start of the substep.
        """
        self.phi = phi = self.spec.clamp_steering(phi)
        q = self.spec.speed
        speed = q * math.cos(phi)
        omega = q * math.sin(phi) / self.spec.wheelbase
        car, van, space, h = self.car, self.caravan, self.space, self._h
        arm, inv_m, arm_i, eff = self._arm, self._inv_mass, self._arm_over_moment, self._eff_mass
        car.angular_velocity = omega
        theta = car.angle + 0.5 * omega * h
        turn, half = omega * h, 0.5 * h
        cos, sin = math.cos, math.sin
        if _lib is None or not self.fast:
            return self._substeps_public(speed, theta, turn, half)
        lib, cp_car, cp_van, cp_space = _lib, car._body, van._body, space._space
        set_v, get_v, get_a = lib.cpBodySetVelocity, lib.cpBodyGetVelocity, lib.cpBodyGetAngle
        get_w, set_w, step = lib.cpBodyGetAngularVelocity, lib.cpBodySetAngularVelocity, lib.cpSpaceStep
        for _ in range(self.spec.substeps):
            set_v(cp_car, (speed * cos(theta), speed * sin(theta)))
            theta += turn
            w = get_w(cp_van)
            psi = get_a(cp_van) + w * half
            nx, ny = -sin(psi), cos(psi)
            v = get_v(cp_van)
            vx, vy = v.x, v.y
            j = -eff * (vx * nx + vy * ny - w * arm)  # impulse along n cancelling slip at the axle
            set_v(cp_van, (vx + j * inv_m * nx, vy + j * inv_m * ny))
            set_w(cp_van, w - j * arm_i)
            step(cp_space, h)
        self.time += self.spec.dt

    def _substeps_public(self, speed: float, theta: float, turn: float, half: float) -> None:
        """The substep loop of :meth:`step` on pymunk's public API (reference for the fast path)."""
        car, van, space, h = self.car, self.caravan, self.space, self._h
        arm, inv_m, arm_i, eff = self._arm, self._inv_mass, self._arm_over_moment, self._eff_mass
        cos, sin = math.cos, math.sin
        for _ in range(self.spec.substeps):
            car.velocity = (speed * cos(theta), speed * sin(theta))
            theta += turn
            w = van.angular_velocity
            psi = van.angle + w * half
            nx, ny = -sin(psi), cos(psi)
            vx, vy = van.velocity
            j = -eff * (vx * nx + vy * ny - w * arm)
            van.velocity = (vx + j * inv_m * nx, vy + j * inv_m * ny)
            van.angular_velocity = w - j * arm_i
            space.step(h)
        self.time += self.spec.dt
