"""The race's game car on the ``tyre`` model: a steering target and a longitudinal command per action.

The world is :class:`sim.race.physics.RaceWorld` (static sensor kerbs, start and finish lines,
the nearest-point query for d) with its disc replaced by a box car: a pymunk dynamic body of
mass m and moment I whose collision shape is the ``[tyre]`` table's length × width box,
centred between the axles; the box's centre P is the car's reference point (its position, d
and v). Action i is the pair (δ*_i, c_i) of :meth:`RaceExperimentSpec.controls`: per
substep h = Δt/n :class:`~sim.dynamics.car.GameCar` slews the steering towards δ*_i and
applies throttle, coast, brake or the *hold V* cruise control with the tyre forces inside
each axle's friction circle (:mod:`sim.dynamics.car` states the laws), then pymunk steps h
(one collision substep per force update). n is the table's ``car_substeps``, by default
the fewest with h ≤ m·V/C (:func:`~sim.dynamics.car.substeps_for`: 8 for the default car,
h = 12.5 ms against m·V/C = 13.3 ms), and at least enough that the box cannot pass a kerb
unseen; a speed past that guard, (width + kerb thickness)·n/Δt, ends the episode as
"physics diverged".

By default the steering targets are the thesis nudges' steady steering δ = atan(L·Δα/(V·Δt))
(±9.9° for ±20°) and every action holds V, so the thesis task stays comparable: the action
index is the nudge's. Unlike :mod:`sim.race.tyre_physics`, nothing here follows a commanded
heading: the observation (d, v) is read from the car's own state, v = v_P·n (P's velocity on
the left kerb's inward normal, the slide included), and the readings add the yaw rate and
the steering angle.
"""

from __future__ import annotations

import math

import pymunk

from sim.dynamics._chipmunk import lib as _lib
from sim.dynamics.car import GRIP, HOLD, NEAR, REAR, CarModel, GameCar, substeps_for
from sim.dynamics.tyre import DIVERGED, RaceTyres, health, slip_angle
from sim.race.physics import CAR, CAR_TYPE, LEFT, LINES, RIGHT, RaceWorld
from sim.race.spec import CarSettings
from sim.track.pieces import Point
from sim.track.track import Track

_sqrt, _atan2, _sin, _cos = math.sqrt, math.atan2, math.sin, math.cos
Control = tuple[float, float | str]  # (steering target δ* [rad], command c or "hold")


def car_model(tyre: RaceTyres) -> CarModel:
    """The ``[tyre]`` table as the force model's parameters (angles to radians)."""
    return CarModel(mass=tyre.mass, moment=tyre.moment, wheelbase=tyre.wheelbase, cog=tyre.cog,
                    cog_height=tyre.cog_height, front_stiffness=tyre.front_stiffness,
                    rear_stiffness=tyre.rear_stiffness, mu=tyre.mu, drive_force=tyre.drive_force,
                    power=tyre.power, brake_force=tyre.brake_force, brake_balance=tyre.brake_balance,
                    lock=math.radians(tyre.lock), steer_rate=math.radians(tyre.steer_rate))


def game_substeps(tyre: RaceTyres, car: CarSettings) -> int:
    """Force updates per decision step: the table's, else h ≤ m·V/C, and the box's tunnelling guard."""
    guard = math.floor(car.speed * car.dt / (tyre.width + car.kerb_thickness)) + 1
    if tyre.car_substeps:
        return tyre.car_substeps
    return substeps_for(car_model(tyre), car.speed, car.dt, at_least=guard)


class GameRaceWorld(RaceWorld):
    """The race world with the game car; :meth:`act` drives one decision step of action i.

    Args:
        track: the geometry.
        car: speed V (held by the *hold* command), Δt, kerb thickness (as for ``RaceWorld``).
        tyre: μ, the car's dimensions, mass, stiffness, drive, power, brakes, steering, box.
        controls: the actions, (δ* [rad], c or ``"hold"``) each.

    Raises:
        ValueError: bad tyre settings, or a car box that could pass a kerb between substeps.
    """

    def __init__(self, track: Track, car: CarSettings, tyre: RaceTyres,
                 controls: tuple[Control, ...]) -> None:
        tyre.check()
        super().__init__(track, car)
        self.tyre, self.controls = tyre, controls
        self.n = game_substeps(tyre, car)
        self.h = car.dt / self.n
        self.guard_speed = (tyre.width + car.kerb_thickness) * self.n / car.dt  # [m/s]
        if car.speed >= self.guard_speed:
            raise ValueError(f"car_substeps = {self.n}: the box travels {car.speed * self.h:.3g} m per "
                             "substep, "
                             f"not under its width plus the kerb thickness: raise car_substeps")
        body = self.body
        self.space.remove(self.shape)
        half_l, half_w = tyre.length / 2, tyre.width / 2
        corners = [(-half_l, -half_w), (half_l, -half_w), (half_l, half_w), (-half_l, half_w)]
        self.shape = pymunk.Poly(body, corners)  # type: ignore[assignment]  # RaceWorld types its disc
        self.shape.collision_type = CAR_TYPE
        self.shape.filter = pymunk.ShapeFilter(categories=CAR, mask=LEFT | RIGHT | LINES)
        self.space.add(self.shape)
        body.mass, body.moment = tyre.mass, tyre.moment
        self.cog_offset = tyre.cog - tyre.wheelbase / 2  # [m] the centre of mass ahead of P
        body.center_of_gravity = (self.cog_offset, 0.0)
        self.model = car_model(tyre)
        self.car_model = GameCar(self.model, self.h, car.speed, car.dt)
        self.fast = _lib is not None
        self.target = 0.0  # [rad] the last action's steering target
        self.command: float | str = "hold"
        self.diverged, self.divergence = False, ""
        self.skids = [False, False]
        self._motion = (0.0, 0.0, 0.0, 0.0)  # (vx, vy, ω, θ) of the body after the last substep

    def reset(self, position: Point, heading: float) -> None:
        """Put the box's centre P at ``position`` [m], heading [rad], wheels straight, rolling at V."""
        self.space.remove(self.body, self.shape)
        body, v = self.body, self.car.speed
        body.angle = heading
        body.position = position
        body.velocity, body.angular_velocity = (v * math.cos(heading), v * math.sin(heading)), 0.0
        self.space.add(self.body, self.shape)
        self.event, self.diverged, self.divergence = "", False, ""
        self.space.step(0.0)  # a box placed over a kerb is off track at once (the contact begins here)
        self.heading = heading
        self._motion = (v * math.cos(heading), v * math.sin(heading), 0.0, heading)
        self.target, self.command = 0.0, "hold"
        self.skids = [False, False]
        self.car_model.reset()

    def save(self) -> tuple:
        """The world's state between decision steps (for a search: :meth:`restore` returns to it)."""
        body = self.body
        return (tuple(body.position), body.angle, tuple(body.velocity), body.angular_velocity, self._motion,
                self.target, self.command, self.event, self.diverged, self.divergence,
                self.car_model.memory())

    def restore(self, state: tuple) -> None:
        """Back to a :meth:`save` of a step without contact: the body re-added (no contact carries over).

        Equal to continuing from the save to rounding (pymunk keeps the centre of mass's position,
        so the origin read back and set again may move by an ulp).
        """
        position, angle, velocity, spin, motion, target, command, event, diverged, divergence, memory = state
        self.space.remove(self.body, self.shape)
        body = self.body
        body.angle = angle
        body.position = position
        body.velocity, body.angular_velocity = velocity, spin
        self.space.add(self.body, self.shape)
        self.space.step(0.0)
        self._motion, self.heading, self.target, self.command = motion, motion[3], target, command
        self.event, self.diverged, self.divergence = event, diverged, divergence
        self.skids = [False, False]
        self.car_model.recall(memory)

    def advance(self, turn: float) -> str:
        """Not the game car's interface (it takes action indices): :meth:`act`."""
        raise TypeError("the game car takes an action index (GameRaceWorld.act), not a nudge")

    def act(self, action: int) -> str:
        """Drive one decision step of action ``action``; "", "off track", "finish" or "physics diverged"."""
        target, command = self.controls[action]
        return self.drive(target, command)

    def drive(self, target: float, command: float | str) -> str:
        """One decision step at steering target ``target`` [rad] and command ``command`` (:meth:`act`)."""
        if self.diverged:
            return DIVERGED
        self.skids = [False, False]
        self.target, self.command = target, command
        if self.event:  # placed over a kerb
            return self.event
        reason = self._loop_fast() if self.fast else self._loop_public()
        self.heading = self._motion[3]
        if reason:
            self.diverged, self.divergence, self.event = True, reason, DIVERGED
        return self.event

    def _update(self, vx: float, vy: float, r: float, theta: float) -> tuple[float, float, float] | None:
        """One substep's velocity; None past the tunnelling guard (or not finite)."""
        car = self.car_model
        out = car.substep(vx, vy, r, theta, self.target, self.command)
        sat = car.saturated
        if sat[0] or sat[1]:
            self.skids[0] = self.skids[0] or sat[0]
            self.skids[1] = self.skids[1] or sat[1]
        nx, ny, nr = out
        if not math.sqrt(nx * nx + ny * ny) + abs(nr) * self.tyre.length <= self.guard_speed:
            return None
        return out

    def _loop_public(self) -> str:
        """The substep loop on pymunk's public API (the reference for :meth:`_loop_fast`)."""
        body, space, h = self.body, self.space, self.h
        for _ in range(self.n):
            vx, vy = body.velocity
            out = self._update(vx, vy, body.angular_velocity, body.angle)
            if out is None:
                return self._why(vx, vy, body.angular_velocity)
            body.velocity, body.angular_velocity = (out[0], out[1]), out[2]
            space.step(h)
            self._motion = (out[0], out[1], out[2], body.angle)
            if self.event:
                return ""
        return ""

    def _loop_fast(self) -> str:
        """:meth:`_loop_public` through Chipmunk's C functions with the force model inline (bit-identical).

        Chipmunk leaves a body's velocity as set (no gravity, no damping, sensors only) and turns
        its angle by ω·h, so the loop keeps (v, ω, θ) itself and only writes them. Each substep
        is :meth:`GameCar.substep <sim.dynamics.car.GameCar.substep>`'s arithmetic in its order,
        with what is constant over the decision step read once and the car's state (δ, F_x,
        saturation, slips) kept in locals and written back at the end; the rare branches
        (braking, a saturated axle) call the car's own methods. The reference is
        :meth:`_loop_public` (``tests/sim/race/test_game_car_race.py``, random states).
        """
        lib, space, car = _lib, self.space, self.car_model
        cp, ptr = self.body._body, space._space
        set_v, set_w, step_space = lib.cpBodySetVelocity, lib.cpBodySetAngularVelocity, lib.cpSpaceStep
        v = lib.cpBodyGetVelocity(cp)
        vx, vy, r, theta = v.x, v.y, lib.cpBodyGetAngularVelocity(cp), lib.cpBodyGetAngle(cp)
        guard, arm = self.guard_speed, self.tyre.length
        (h, im, ii, a_r, a_f, mu, drive_max, power, brake_max, lock, step, gain, hold, k11_0, inv_rch,
         inv_fch, weight_f, weight_r, transfer, rear_grips, front_grips) = car._constants
        steer, cd, sd, k22_0, k12 = car.steer, car._cd, car._sd, car._k22, car._k12
        af_sd, af_cd = a_f * sd, a_f * cd  # a_f·sd·r is (a_f·sd)·r: the same bits from the product
        k12_sq = k12 * k12
        cos, sin, sqrt, near = _cos, _sin, _sqrt, NEAR
        force_x, sat, done = car.force_x, car.saturated, car._last
        skids = self.skids
        skid_f, skid_r = skids
        target, command = self.target, self.command
        clamped = lock if target > lock else -lock if target < -lock else target
        holding = command == HOLD
        drive_set = brake_set = 0.0
        if not holding:
            c_set = float(command)
            drive_set = c_set * drive_max if c_set > 0.0 else 0.0
            brake_set = -c_set * brake_max if c_set < 0.0 else 0.0
        space._locked = True  # as Space.step does: callbacks must not add or remove shapes
        try:
            for _ in range(self.n):
                # -- the force model: GameCar.substep(vx, vy, r, theta, target, command) --
                if target != steer:  # slew towards the target, within the lock
                    move = clamped - steer
                    moved = steer + (step if move > step else -step if move < -step else move)
                    if moved != steer:
                        car.steer = steer = moved
                        car._set_steer(steer)
                        cd, sd, k22_0, k12 = car._cd, car._sd, car._k22, car._k12
                        af_sd, af_cd, k12_sq = a_f * sd, a_f * cd, k12 * k12
                mid = theta + 0.5 * r * h
                c, s = cos(mid), sin(mid)
                u, w = vx * c + vy * s, -vx * s + vy * c
                if holding:
                    want = gain * (hold - u)  # [N]
                    if want >= 0.0:
                        drive, brake = (want if want < drive_max else drive_max), 0.0
                    else:
                        drive, brake = 0.0, (-want if -want < brake_max else brake_max)
                else:
                    drive, brake = drive_set, brake_set
                if brake > 0.0:
                    car.force_x = force_x
                    u, w, nr = car._braked(u, w, r, brake)
                    force_x, sat = car.force_x, car.saturated
                    skid_f, skid_r = skid_f or sat[0], skid_r or sat[1]
                else:
                    shift = force_x * transfer
                    n_f, n_r = weight_f - shift, weight_r + shift
                    if n_f < 0.0:  # as GameCar.loads
                        n_f, n_r = 0.0, n_r + n_f
                    elif n_r < 0.0:
                        n_f, n_r = n_f + n_r, 0.0
                    lim_f, lim_r = mu * n_f * h, mu * n_r * h
                    if drive > 0.0 and u > 0.0 and drive * u > power:
                        drive = power / u
                    jx = drive * h
                    if jx > lim_r:
                        jx = lim_r  # wheelspin
                    u += jx * im
                    left = lim_r * lim_r - jx * jx
                    lr = sqrt(left) if left > 0.0 and rear_grips else 0.0
                    lf = lim_f if front_grips else 0.0
                    u_f = u * cd + w * sd + af_sd * r
                    c_r = w - a_r * r
                    c_f = -u * sd + w * cd + af_cd * r
                    k11 = k11_0 + (u if u > 0.0 else -u) * inv_rch
                    k22 = k22_0 + (u_f if u_f > 0.0 else -u_f) * inv_fch
                    det = k11 * k22 - k12_sq
                    jr = (c_f * k12 - c_r * k22) / det
                    jf = (c_r * k12 - c_f * k11) / det
                    if jr > lr or jr < -lr or jf > lf or jf < -lf:
                        jr, jf = car._sweep2(k11, k22, k12, -c_r, -c_f, lr, lf, jr, jf)
                        jr, jf = car._dissipative2(jr, jf, c_r, c_f, k12)
                        sat = (lim_f > 0.0 and abs(jf) >= lim_f * near,
                               lim_r > 0.0 and jx * jx + jr * jr >= lim_r * lim_r * near)
                        skid_f, skid_r = skid_f or sat[0], skid_r or sat[1]
                    elif jx >= lim_r * near and lim_r > 0.0:
                        sat, skid_r = REAR, True
                    else:
                        sat = GRIP
                    jf_im = jf * im
                    force_x = (jx - sd * jf) / h
                    u, w, nr = u - sd * jf_im, w + jr * im + cd * jf_im, r + (af_cd * jf - a_r * jr) * ii
                done = (u, w, nr)
                nx, ny = u * c - w * s, u * s + w * c
                # -- the world: the tunnelling guard, then Chipmunk steps h --
                if not sqrt(nx * nx + ny * ny) + (nr if nr > 0.0 else -nr) * arm <= guard:  # |ω|: the same
                    return self._why(vx, vy, r)
                set_v(cp, (nx, ny))
                set_w(cp, nr)
                step_space(ptr, h)
                vx, vy, r, theta = nx, ny, nr, theta + nr * h
                if self.event:
                    break
        finally:
            space._locked = False
            car.force_x, car.saturated, car._last = force_x, sat, done
            skids[0], skids[1] = skid_f, skid_r
            self._motion = (vx, vy, r, theta)
        return ""

    def _why(self, vx: float, vy: float, r: float) -> str:
        reason = health((vx, vy, r), (math.hypot(vx, vy) + abs(r) * self.tyre.length,), self.guard_speed)
        return f"{reason or 'velocity update not finite or over the bounds'} (tunnelling guard)"

    # -- readings ----------------------------------------------------------------------------------
    def reference_velocity(self) -> tuple[float, float]:
        """Velocity [m/s] of the box's centre P, the car's reference point: v_G − ω·(G − P)·n(θ)."""
        vx, vy, r, theta = self._motion
        arm = self.cog_offset * r
        return vx + arm * math.sin(theta), vy - arm * math.cos(theta)

    def state(self) -> tuple[float, float]:
        """(d, v): P's distance to the left kerb (5.2.4) and P's own velocity on the kerb's inward normal."""
        d, (nx, ny) = self.kerb_d_normal()
        vx, vy, r, theta = self._motion  # reference_velocity, inline
        arm = self.cog_offset * r
        return d, (vx + arm * _sin(theta)) * nx + (vy - arm * _cos(theta)) * ny

    def slip_angles(self) -> dict[str, float]:
        """Slip angle α [rad] of each axle after the last substep."""
        u_r, w_r, u_f, w_f = self.car_model.slips
        return {"front": slip_angle(w_f, u_f), "rear": slip_angle(w_r, u_r)}

    def saturated(self) -> dict[str, bool]:
        """Whether each axle reached μ·N in some substep of the last decision step (skid marks)."""
        return {"front": self.skids[0], "rear": self.skids[1]}

    def readings(self) -> dict[str, float]:
        """Film readings as plain floats (for ``Snapshot.extra``).

        Keys: ``alpha_front``, ``alpha_rear`` [rad]; ``skid_front``, ``skid_rear`` (1.0 if the axle
        saturated in the last step); ``vx``, ``vy`` [m/s] P's velocity; ``heading`` [rad];
        ``yaw_rate`` [rad/s]; ``steer`` [rad] δ; ``target`` [rad] δ*; ``command`` c (0 while
        holding) and ``hold`` (1.0 if the action holds V); ``diverged`` (1.0 once the physics diverged).
        """
        car = self.car_model
        u, w, yaw = car._last  # the slips property and reference_velocity, inline (the same operations)
        cd, sd, a_f = car._cd, car._sd, car.a_f
        u_f, w_f = u * cd + w * sd + a_f * sd * yaw, -u * sd + w * cd + a_f * cd * yaw
        w_r = w - car.a_r * yaw
        vx, vy, r, theta = self._motion
        arm = self.cog_offset * r
        command, skids = self.command, self.skids
        hold = isinstance(command, str)
        return {"alpha_front": _atan2(w_f, abs(u_f)), "alpha_rear": _atan2(w_r, abs(u)),  # slip_angle
                "skid_front": 1.0 if skids[0] else 0.0, "skid_rear": 1.0 if skids[1] else 0.0,
                "vx": vx + arm * _sin(theta), "vy": vy - arm * _cos(theta),
                "heading": theta, "yaw_rate": r, "steer": car.steer, "target": self.target,
                "command": 0.0 if hold else float(command), "hold": 1.0 if hold else 0.0,
                "diverged": 1.0 if self.diverged else 0.0}
