"""The game car: a steering angle and throttle/brake on two axles of finite grip, one substep at a time.

Pure and engine-free (no pymunk): :meth:`GameCar.substep` maps the centre of mass velocity
(v_x, v_y) [m/s], yaw rate r [rad/s] and heading θ [rad] before a substep h [s] to those after
it, for an action (steering target δ* [rad], longitudinal command). The inputs are those of a
game engine's car (Godot VehicleBody, Unity WheelCollider, Box2D's top-down car): no rigid
speed constraint anywhere.

Steering: δ moves towards δ* by at most ω_δ·h per substep (slew rate ω_δ [rad/s]), and stays
within ±lock.

Longitudinal command c ∈ [−1, 1] (or *hold*):

- throttle, c > 0: a drive force at the rear (driven) axle along the heading,
  F_d = min(c·F_max, P/u) [N] (u [m/s] the forward speed, P [W] the power limit; P/u counts
  only for u > 0), then at most μ·N_r (the wheels spin at the friction limit);
- coast, c = 0: both axles roll freely (no rolling resistance, no drag: the car has no top
  speed; under the power limit alone its kinetic energy rises at P);
- brake, c < 0: at each axle a constraint on its rolling speed, u_axle → 0, bounded by
  |F_b| ≤ |c|·B·β (front) or |c|·B·(1 − β) (rear) [N] (B the brake force limit, β the brake
  balance, the front share): below the bound the wheel stops (a car at rest stays); an axle
  whose bound reaches μ·N locks (below);
- hold V: a cruise control choosing throttle, coast or brake each substep with the force
  that would restore V within τ [s], F = m·(V − u)/τ, as throttle (F > 0, within F_max and P/u)
  or brake (F < 0, within B).

Per axle the longitudinal force F_x and the lateral force F_y share one friction circle (the
friction ellipse with equal semi-axes μ·N): √(F_x² + F_y²) ≤ μ·N [N]. The law is
*longitudinal priority*: F_x takes what it asks up to μ·N, the lateral force is held to
√((μ·N)² − F_x²); the drive at its limit (wheelspin) leaves the rear no lateral force. No
ABS: an axle braked with B_axle ≥ μ·N locks, and a locked wheel is a Coulomb slider, its
force (≤ μ·N) opposing its contact's sliding velocity whatever the wheel's angle. A car whose
both axles lock slides straight on, steering does nothing, and it decelerates at μ·g (stop
distance V²/(2·μ·g), the test); a brake under μ·N keeps some lateral grip.

Lateral force: the tyre law of :mod:`sim.dynamics.tyre`, F_y = −C·α, α ≈ v_lat/|u_axle|,
backward Euler, i.e. a soft constraint on the axle's lateral velocity with compliance
|u_axle|/(C·h) [1/kg] (C [N/rad] the axle's cornering stiffness; 0: no lateral force).

Normal loads, static plus longitudinal transfer from the centre of mass height h_cg [m]::

    N_f = (m·g·a_r − F_x·h_cg)/L,   N_r = (m·g·a_f + F_x·h_cg)/L   [N], each ≥ 0

with a_r, a_f the centre of mass to the rear and front axle [m], L = a_r + a_f, and F_x the
total longitudinal tyre force of the previous substep (body frame) [N] (one substep's lag
keeps the solve linear; braking moves load forwards).

The solve: the impulses J (rear x, rear y, front x, front y, in each wheel's frame, taken at
the mid-substep heading θ + r·h/2 as in :mod:`sim.dynamics.bicycle`) change the constraint
velocities c by K·J, K_ij = d_i·d_j/m + g_i·g_j/I (d_i the impulse's direction, g_i its
lever about the centre of mass). The prescribed impulses (drive, a free-rolling axle's zero)
act first; the others solve (K + E)·J = −c (E the lateral compliances) by projected
Gauss–Seidel within the circles above, to convergence. At its fixed point every impulse at
its bound opposes the velocity it leaves, so the brake and tyre impulses change the kinetic
energy by Jᵀc + ½JᵀKJ ≤ −½JᵀKJ − JᵀEJ ≤ 0; a guard scales J back to that if the sweeps ran
out. Only the drive adds energy: a coasting or braking car never gains kinetic energy.

Resolution: the tyre's time constant is m·V/C [s] (the lateral slip relaxes as
m·dv_lat/dt = −C·v_lat/V); :func:`substeps_for` gives the fewest substeps per decision step
with h ≤ m·V/C for the stiffer axle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.dynamics.tyre import G

SWEEPS = 100  # the most projected Gauss–Seidel sweeps of one substep
_TOL = 1e-13  # converged: no impulse moved by more than this share of the largest
NEAR = 1.0 - 1e-9  # an axle this close to μ·N counts as saturated (skid marks)
HOLD = "hold"  # the longitudinal command that holds the speed V
GRIP = (False, False)  # saturated: neither axle (one object, so a loop may test identity)
REAR = (False, True)  # saturated: the rear alone (the drive at the friction limit)
_sqrt, _cos, _sin = math.sqrt, math.cos, math.sin


@dataclass(frozen=True)
class CarModel:
    """The game car's parameters (SI units; angles in radians).

    Attributes:
        mass: m [kg]. moment: I about the centre of mass [kg·m²].
        wheelbase: L [m]. cog: a_r, rear axle to the centre of mass [m], inside (0, L).
        cog_height: h_cg [m] (0: no load transfer).
        front_stiffness, rear_stiffness: C_f, C_r [N/rad].
        mu: friction coefficient [-].
        drive_force: F_max at the rear axle [N]. power: P [W] (inf: none).
        brake_force: B, both axles together [N]. brake_balance: β, the front's share [-].
        lock: the steering lock [rad]. steer_rate: ω_δ [rad/s].
    """

    mass: float
    moment: float
    wheelbase: float
    cog: float
    cog_height: float
    front_stiffness: float
    rear_stiffness: float
    mu: float
    drive_force: float
    power: float
    brake_force: float
    brake_balance: float
    lock: float
    steer_rate: float

    def __post_init__(self) -> None:
        if not 0.0 < self.cog < self.wheelbase:
            raise ValueError(f"the centre of mass must lie between the axles: 0 < {self.cog:g} < "
                             f"{self.wheelbase:g} m")
        if not 0.0 <= self.brake_balance <= 1.0:
            raise ValueError(f"brake_balance must lie in [0, 1], got {self.brake_balance:g}")

    def understeer_gradient(self) -> float:
        """K = m·(a_r/C_f − a_f/C_r)/L [rad·s²/m]: > 0 understeers; r = u·δ/(L + K·u²) (linear bicycle)."""
        a_f = self.wheelbase - self.cog
        return self.mass * (self.cog / self.front_stiffness - a_f / self.rear_stiffness) / self.wheelbase


MAX_SUBSTEPS = 1000  # the most substeps substeps_for gives (then h > m·V/C: stable, the transient unresolved)


def substeps_for(model: CarModel, speed: float, dt: float, at_least: int = 1) -> int:
    """The fewest substeps n ≥ ``at_least`` of a decision step Δt [s] with h = Δt/n ≤ m·V/C_max.

    At most ``MAX_SUBSTEPS`` (a very stiff or very light car: the backward-Euler tyre stays
    stable at any h, only its transient is then not resolved).
    """
    stiff = max(model.front_stiffness, model.rear_stiffness)
    tau = model.mass * abs(speed) / stiff if stiff > 0.0 else math.inf  # [s] the tyre's time constant
    need = math.ceil(min(dt / tau, MAX_SUBSTEPS) - 1e-12) if tau > 0.0 else MAX_SUBSTEPS
    return max(at_least, min(need, MAX_SUBSTEPS))


class GameCar:
    """One game car's state between substeps (steering δ, last longitudinal force) and its solve.

    Args:
        model: the parameters. h: the substep [s]. hold_speed: V of the *hold* command [m/s].
        hold_time: τ of the *hold* command [s].

    After :meth:`substep`: ``steer`` δ [rad], ``saturated`` (front, rear), ``force_x`` [N] the
    longitudinal tyre force, and ``slips`` (u_r, w_r, u_f, w_f) [m/s], each axle's velocity in
    its wheel frame after the substep.
    """

    def __init__(self, model: CarModel, h: float, hold_speed: float, hold_time: float) -> None:
        self.model, self.h = model, h
        self.hold_speed, self.hold_time = hold_speed, hold_time
        m = model
        self.im, self.ii = 1.0 / m.mass, 1.0 / m.moment
        self.a_r, self.a_f = m.cog, m.wheelbase - m.cog
        self.rear_ch, self.front_ch = m.rear_stiffness * h, m.front_stiffness * h
        self.weight_r, self.weight_f = m.mass * G * self.a_f / m.wheelbase, m.mass * G * m.cog / m.wheelbase
        self.transfer = m.cog_height / m.wheelbase
        self._hold_gain = m.mass / hold_time  # [N·s/m]
        self._step = m.steer_rate * h  # [rad] the most δ moves in a substep
        self._k11 = self.im + self.a_r * self.a_r * self.ii  # the rear lateral's own K entry
        self._inv_rear_ch = 1.0 / self.rear_ch if self.rear_ch > 0.0 else 0.0
        self._inv_front_ch = 1.0 / self.front_ch if self.front_ch > 0.0 else 0.0
        self._constants = (h, self.im, self.ii, self.a_r, self.a_f, m.mu, m.drive_force, m.power,
                           m.brake_force, m.lock, self._step, self._hold_gain, hold_speed, self._k11,
                           self._inv_rear_ch, self._inv_front_ch, self.weight_f, self.weight_r,
                           self.transfer, self.rear_ch > 0.0, self.front_ch > 0.0)
        self.reset()

    def reset(self, steer: float = 0.0) -> None:
        """Wheels at δ [rad], no longitudinal force remembered."""
        self.steer = steer
        self._set_steer(steer)
        self.force_x = 0.0  # [N] last substep's longitudinal tyre force (load transfer)
        self.saturated = (False, False)
        self._last = (0.0, 0.0, 0.0)  # body-frame (u, w, r) after the last substep

    def memory(self) -> tuple[float, float, tuple[bool, bool], tuple[float, float, float]]:
        """What the next substep depends on besides the velocity: (δ, F_x, saturated, last (u, w, r))."""
        return self.steer, self.force_x, self.saturated, self._last

    def recall(self, memory: tuple[float, float, tuple[bool, bool], tuple[float, float, float]]) -> None:
        """Back to a :meth:`memory` (the same substeps then follow bit for bit)."""
        self.steer, self.force_x, self.saturated, self._last = memory
        self._set_steer(self.steer)

    def _set_steer(self, steer: float) -> None:
        cd, sd = math.cos(steer), math.sin(steer)
        self._cd, self._sd = cd, sd
        ii, a_f = self.ii, self.a_f
        self._k22 = self.im + a_f * a_f * cd * cd * ii  # the front lateral's own K entry
        self._k12 = cd * (self.im - self.a_r * a_f * ii)

    @property
    def slips(self) -> tuple[float, float, float, float]:
        """(u_r, w_r, u_f, w_f) [m/s]: each axle's velocity in its wheel frame after the last substep."""
        u, w, r = self._last
        cd, sd, a_r, a_f = self._cd, self._sd, self.a_r, self.a_f
        return u, w - a_r * r, u * cd + w * sd + a_f * sd * r, -u * sd + w * cd + a_f * cd * r

    def loads(self) -> tuple[float, float]:
        """(N_f, N_r) [N] of this substep: static plus the transfer F_x·h_cg/L (module docstring)."""
        shift = self.force_x * self.transfer
        front, rear = self.weight_f - shift, self.weight_r + shift
        if front < 0.0:
            front, rear = 0.0, rear + front
        elif rear < 0.0:
            front, rear = front + rear, 0.0
        return front, rear

    def substep(self, vx: float, vy: float, r: float, theta: float, target: float,
                command: float | str) -> tuple[float, float, float]:
        """(v_x, v_y, r) after one substep under steering target δ* [rad] and ``command`` (c or ``HOLD``)."""
        (h, im, ii, a_r, a_f, mu, drive_max, power, brake_max, lock, step, gain, hold, k11_0, inv_rch,
         inv_fch, weight_f, weight_r, transfer, rear_grips, front_grips) = self._constants
        steer = self.steer
        if target != steer:  # slew towards the target, within the lock
            target = lock if target > lock else -lock if target < -lock else target
            move = target - steer
            steer += step if move > step else -step if move < -step else move
            if steer != self.steer:
                self.steer = steer
                self._set_steer(steer)
        mid = theta + 0.5 * r * h
        c, s = _cos(mid), _sin(mid)
        u, w = vx * c + vy * s, -vx * s + vy * c
        if command == HOLD:
            want = gain * (hold - u)  # [N]
            if want >= 0.0:
                drive, brake = (want if want < drive_max else drive_max), 0.0
            else:
                drive, brake = 0.0, (-want if -want < brake_max else brake_max)
        else:
            command = float(command)
            drive = command * drive_max if command > 0.0 else 0.0
            brake = -command * brake_max if command < 0.0 else 0.0
        if brake > 0.0:
            u, w, r = self._braked(u, w, r, brake)
            self._last = (u, w, r)
            return u * c - w * s, u * s + w * c, r
        # rolling: the prescribed drive at the rear, then the two lateral impulses
        cd, sd = self._cd, self._sd
        shift = self.force_x * transfer
        n_f, n_r = weight_f - shift, weight_r + shift
        if n_f < 0.0 or n_r < 0.0:
            n_f, n_r = self.loads()
        lim_f, lim_r = mu * n_f * h, mu * n_r * h
        if drive > 0.0 and u > 0.0 and drive * u > power:
            drive = power / u
        jx = drive * h
        if jx > lim_r:
            jx = lim_r  # wheelspin: the whole circle goes to the drive
        u += jx * im
        left = lim_r * lim_r - jx * jx
        lr = _sqrt(left) if left > 0.0 and rear_grips else 0.0
        lf = lim_f if front_grips else 0.0
        u_f = u * cd + w * sd + a_f * sd * r
        c_r = w - a_r * r
        c_f = -u * sd + w * cd + a_f * cd * r
        k11 = k11_0 + (u if u > 0.0 else -u) * inv_rch
        k22 = self._k22 + (u_f if u_f > 0.0 else -u_f) * inv_fch
        k12 = self._k12
        det = k11 * k22 - k12 * k12
        jr = (c_f * k12 - c_r * k22) / det
        jf = (c_r * k12 - c_f * k11) / det
        if jr > lr or jr < -lr or jf > lf or jf < -lf:
            jr, jf = self._sweep2(k11, k22, k12, -c_r, -c_f, lr, lf, jr, jf)
            jr, jf = self._dissipative2(jr, jf, c_r, c_f, k12)
            self.saturated = (lim_f > 0.0 and abs(jf) >= lim_f * NEAR,
                              lim_r > 0.0 and jx * jx + jr * jr >= lim_r * lim_r * NEAR)
        elif jx >= lim_r * NEAR and lim_r > 0.0:
            self.saturated = REAR
        else:
            self.saturated = GRIP
        jf_im = jf * im
        self.force_x = (jx - sd * jf) / h
        u, w, r = u - sd * jf_im, w + jr * im + cd * jf_im, r + (a_f * cd * jf - a_r * jr) * ii
        self._last = (u, w, r)
        return u * c - w * s, u * s + w * c, r

    @staticmethod
    def _sweep2(k11: float, k22: float, k12: float, b1: float, b2: float, l1: float, l2: float,
                x1: float, x2: float) -> tuple[float, float]:
        """Projected Gauss–Seidel on a 2 × 2 system with |x_i| ≤ l_i (started from the unbounded x)."""
        x1 = l1 if x1 > l1 else -l1 if x1 < -l1 else x1
        for _ in range(SWEEPS):
            n2 = (b2 - k12 * x1) / k22
            n2 = l2 if n2 > l2 else -l2 if n2 < -l2 else n2
            n1 = (b1 - k12 * n2) / k11
            n1 = l1 if n1 > l1 else -l1 if n1 < -l1 else n1
            moved = max(abs(n1 - x1), abs(n2 - x2))
            x1, x2 = n1, n2
            if moved <= _TOL * max(abs(x1), abs(x2)):
                break
        return x1, x2

    def _dissipative2(self, jr: float, jf: float, c_r: float, c_f: float, k12: float) -> tuple[float, float]:
        """(J_r, J_f) scaled back so their work J·c + ½JᵀKJ ≤ 0 (a guard; the converged solve meets it)."""
        im, ii, a_r, a_f, cd = self.im, self.ii, self.a_r, self.a_f, self._cd
        linear = jr * c_r + jf * c_f
        quad = ((im + a_r * a_r * ii) * jr * jr + 2.0 * k12 * jr * jf
                + (im + a_f * a_f * cd * cd * ii) * jf * jf)
        if linear + 0.5 * quad <= 0.0:
            return jr, jf
        t = max(0.0, -2.0 * linear / quad) if quad > 0.0 else 0.0
        return jr * t, jf * t

    # -- braking: four impulses, each axle's rolling speed and lateral velocity ------------------------
    def _braked(self, u: float, w: float, r: float, brake: float) -> tuple[float, float, float]:
        m, h, im, ii, a_r, a_f = self.model, self.h, self.im, self.ii, self.a_r, self.a_f
        cd, sd = self._cd, self._sd
        n_f, n_r = self.loads()
        circle = (m.mu * n_r * h, m.mu * n_r * h if m.rear_stiffness > 0.0 else 0.0,
                  m.mu * n_f * h, m.mu * n_f * h if m.front_stiffness > 0.0 else 0.0)
        caps = (brake * (1.0 - m.brake_balance) * h, brake * m.brake_balance * h)  # rear, front [N·s]
        # directions (body frame) and levers: rear x, rear y, front x, front y
        dirs = ((1.0, 0.0), (0.0, 1.0), (cd, sd), (-sd, cd))
        levers = (0.0, -a_r, a_f * sd, a_f * cd)
        vel = [dx * u + dy * w + g * r for (dx, dy), g in zip(dirs, levers, strict=True)]
        pairs = list(zip(dirs, levers, strict=True))
        k = [[(di[0] * dj[0] + di[1] * dj[1]) * im + gi * gj * ii for dj, gj in pairs] for di, gi in pairs]
        locked = (caps[0] >= circle[0] > 0.0, caps[1] >= circle[2] > 0.0)  # rear, front
        a = [row[:] for row in k]
        if self.rear_ch > 0.0 and not locked[0]:
            a[1][1] += abs(vel[0]) / self.rear_ch
        if self.front_ch > 0.0 and not locked[1]:
            a[3][3] += abs(vel[2]) / self.front_ch
        j = [0.0, 0.0, 0.0, 0.0]
        for _ in range(SWEEPS):
            moved = 0.0
            for axle in (0, 1):
                x, y = 2 * axle, 2 * axle + 1
                if locked[axle]:
                    moved = max(moved, _slide(a, vel, j, x, circle[x]))
                    continue
                for i in (x, y):
                    row = a[i]
                    value = j[i] - (vel[i] + row[0] * j[0] + row[1] * j[1] + row[2] * j[2]
                                    + row[3] * j[3]) / row[i]
                    if i == x:  # rolling speed: the brake, within the circle
                        bound = min(caps[axle], circle[i])
                    else:  # lateral: what the brake leaves of the circle
                        left = circle[i] * circle[i] - j[x] * j[x]
                        bound = math.sqrt(left) if left > 0.0 and circle[i] > 0.0 else 0.0
                    value = bound if value > bound else -bound if value < -bound else value
                    moved = max(moved, abs(value - j[i]))
                    j[i] = value
            if moved <= _TOL * max(abs(x) for x in j):
                break
        linear = sum(ji * ci for ji, ci in zip(j, vel, strict=True))
        quad = sum(j[p] * k[p][q] * j[q] for p in range(4) for q in range(4))
        if linear + 0.5 * quad > 0.0:  # the guard of the module docstring
            t = max(0.0, -2.0 * linear / quad) if quad > 0.0 else 0.0
            j = [x * t for x in j]
        px = sum(ji * d[0] for ji, d in zip(j, dirs, strict=True))
        py = sum(ji * d[1] for ji, d in zip(j, dirs, strict=True))
        u, w = u + px * im, w + py * im
        r += sum(ji * g for ji, g in zip(j, levers, strict=True)) * ii
        self.force_x = px / h
        self.saturated = (circle[2] > 0.0 and math.hypot(j[2], j[3]) >= circle[2] * NEAR,
                          circle[0] > 0.0 and math.hypot(j[0], j[1]) >= circle[0] * NEAR)
        return u, w, r


def _slide(a: list[list[float]], vel: list[float], j: list[float], x: int, radius: float) -> float:
    """A locked axle's block update: its impulses (x, x + 1) stop its contact, radially within ``radius``.

    The locked wheel is a Coulomb slider: the block's 2 × 2 solve (rigid both ways), scaled
    back onto the circle if it passes it, so the impulse opposes the sliding it leaves. Returns
    how far the block moved [N·s].
    """
    y = x + 1
    rx = -(vel[x] + sum(a[x][q] * j[q] for q in range(4)))
    ry = -(vel[y] + sum(a[y][q] * j[q] for q in range(4)))
    axx, axy, ayy = a[x][x], a[x][y], a[y][y]
    det = axx * ayy - axy * axy
    nx, ny = j[x] + (ayy * rx - axy * ry) / det, j[y] + (axx * ry - axy * rx) / det
    size = math.hypot(nx, ny)
    if size > radius:
        nx, ny = nx * radius / size, ny * radius / size
    moved = max(abs(nx - j[x]), abs(ny - j[y]))
    j[x], j[y] = nx, ny
    return moved
