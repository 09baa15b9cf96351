"""The car as a rigid bicycle: drive and tyre impulses at its two axles for one substep (no pymunk).

The car is one rigid body (mass m, moment I about its centre of mass G), rear axle A at a_r
behind G, front axle F at a_f = L − a_r ahead, steered by δ. Per substep h three impulses act:

- the drive J_d along the heading at A, holding A's ground speed at the commanded speed
  (a rigid constraint, |J_d| ≤ h·min(F_drive, μN_r));
- the rear tyre J_r along the rear axle's normal, and the front tyre J_f along the front
  wheel's normal: the backward-Euler tyre law of :mod:`sim.dynamics.tyre`, i.e. soft
  constraints on the lateral velocity with compliance |v_long|/(C·h), |J_r| ≤ h·√((μN_r)² −
  F_d²) (friction circle, drive first: F_d the drive this substep asks, within its limit)
  and |J_f| ≤ h·μN_f. So the three never pass μ·(N_f + N_r) together.

The three are coupled through the body: with each impulse's direction d_i and its angular
lever g_i = (x_i − x_G) × d_i (g_d = 0, g_r = −a_r, g_f = a_f·cos δ), the velocity errors c
change by K·J with K_ij = d_i·d_j/m + g_i·g_j/I (d_d·d_r = 0, d_d·d_f = −sin δ,
d_r·d_f = cos δ). The solve is (K + diag(0, ε_r, ε_f))·J = −c; when an impulse passes its
bound, projected Gauss–Seidel (:func:`solve_bounded`) on the three, the rear held inside the
circle the drive leaves, until it converges: every impulse at its bound then opposes the slip
it leaves, so the tyres never inject energy (a coasting car's kinetic energy never rises:
``test_bicycle__coasting_never_gains_kinetic_energy``, 2000 random runs). With C → ∞ and
μ → ∞ the result is the kinematic bicycle: A moves along the heading at the commanded speed
and θ' = v_A·tan δ / L.

Directions and levers are taken at the middle of the substep, heading θ + ω·h/2 (ω the yaw
rate read before the substep): the axle velocities are then the substep's mean velocities,
so each axle moves along the chord of its arc (the device of :mod:`sim.caravan.physics`'s caravan
axle). At the start of the substep instead the error against (A2.5.1) is first order in h
with a larger constant.
"""

from __future__ import annotations

import math

from sim.dynamics.tyre import friction_circle

_sqrt, _copysign = math.sqrt, math.copysign
_NEAR = 1.0 - 1e-9  # an impulse this close to its bound counts as saturated


SWEEPS = 200  # the most projected Gauss–Seidel sweeps of one substep
_TOL = 1e-14  # a sweep that moves no impulse by more than this share of the largest one has converged


def solve_bounded(a: list[list[float]], b: list[float], limit: list[float], x: list[float],
                  circle: tuple[int, int, float] | None = None) -> list[float]:
    """Projected Gauss–Seidel: A·x = b with |x_i| ≤ limit_i (A symmetric positive definite).

    ``x`` is the start (the unbounded solution, say). Each sweep sets x_i, in order, to the
    solution of row i with the others held, clamped to ±limit_i; ``circle`` = (i, j, R) bounds
    x_j by √(R² − x_i²) instead (the friction circle that x_i, the drive, leaves). Sweeps repeat
    until no x_i moves by more than 1e-14 of the largest |x_i| (at most ``SWEEPS``).

    At the fixed point every x_i inside its bound solves its row, and every x_i at its bound
    has the row's residual r_i = b_i − (A·x)_i of the same sign (or zero): the velocity error
    left after the impulses, −r_i, opposes the impulse x_i. Hence Σ x_i·(A·x − b)_i ≤ 0, so with
    A = K + E (K the coupling, E ≥ 0 the tyre compliances) and b = −c the impulses change the
    kinetic energy by xᵀc + ½xᵀK·x ≤ −½xᵀK·x − xᵀE·x ≤ 0 when c is the constraint velocity (no
    drive target): friction never injects energy. The clamp-and-resolve it replaces fixed a
    saturated x_i at the sign of the unbounded solve, and the re-solve could reverse its slip.
    """
    n = len(b)
    for _ in range(SWEEPS):
        moved = 0.0
        for i in range(n):
            row = a[i]
            value = x[i] + (b[i] - sum(row[j] * x[j] for j in range(n))) / row[i]
            bound = limit[i]
            if circle is not None and i == circle[1]:
                bound = friction_circle(circle[2], x[circle[0]])
            value = bound if value > bound else -bound if value < -bound else value
            moved = max(moved, abs(value - x[i]))
            x[i] = value
        if moved <= _TOL * max(abs(v) for v in x):
            break
    return x


def _sweeps(k11: float, k22: float, k33: float, k13: float, k23: float, b1: float, b2: float, b3: float,
            ld: float, circle: float, lf: float, jd: float, jf: float) -> tuple[float, float, float]:
    """:func:`solve_bounded` for the bicycle's (drive, rear, front): k12 = 0, the rear in the drive's circle.

    ``jd``, ``jf``: the start (the unbounded solve); the rear's start is never read (row 2
    holds only the rear and the front).
    """
    jr = 0.0
    for _ in range(SWEEPS):
        nd = (b1 - k13 * jf) / k11
        nd = ld if nd > ld else -ld if nd < -ld else nd
        left = circle * circle - nd * nd
        lr = _sqrt(left) if left > 0.0 else 0.0
        nr = (b2 - k23 * jf) / k22
        nr = lr if nr > lr else -lr if nr < -lr else nr
        nf = (b3 - k13 * nd - k23 * nr) / k33
        nf = lf if nf > lf else -lf if nf < -lf else nf
        moved = max(abs(nd - jd), abs(nr - jr), abs(nf - jf))
        jd, jr, jf = nd, nr, nf
        if moved <= _TOL * max(abs(jd), abs(jr), abs(jf)):
            break
    return jd, jr, jf


class Bicycle:
    """Drive and tyre impulses of a two-axle car, one substep at a time.

    Args:
        mass: m [kg]. moment: I about the centre of mass [kg·m²].
        cog_from_rear: a_r, rear axle to the centre of mass [m], inside (0, L).
        wheelbase: L [m].
        h: substep [s].
        front_stiffness, rear_stiffness: C_f, C_r [N/rad] (0: no lateral grip).
        front_load, rear_load: N_f, N_r [N].
        mu: friction coefficient [-].
        drive_force: drive limit [N].

    After :meth:`solve` the attributes ``drive``, ``rear``, ``front`` hold the last impulses
    [N·s] and ``saturated`` (front, rear) whether each tyre sat at its friction limit.
    """

    def __init__(self, *, mass: float, moment: float, cog_from_rear: float, wheelbase: float, h: float,
                 front_stiffness: float, rear_stiffness: float, front_load: float, rear_load: float,
                 mu: float, drive_force: float) -> None:
        if not 0.0 < cog_from_rear < wheelbase:
            raise ValueError(f"the centre of mass must lie between the axles: 0 < {cog_from_rear:g} < "
                             f"{wheelbase:g} m")
        if front_load <= 0.0 or rear_load <= 0.0:
            raise ValueError(f"both axles need a positive normal load, got front {front_load:.4g} N, "
                             f"rear {rear_load:.4g} N")
        self.inv_mass, self.inv_moment = 1.0 / mass, 1.0 / moment
        self.a_r, self.a_f, self.wheelbase, self.h = cog_from_rear, wheelbase - cog_from_rear, wheelbase, h
        self.front_ch, self.rear_ch = front_stiffness * h, rear_stiffness * h  # C·h [N·s/rad]
        self.mu_nf, self.mu_nr = mu * front_load, mu * rear_load  # friction limits [N]
        self.drive_limit = min(drive_force, mu * rear_load) * h  # [N·s]
        self._mu_nr_h = self.mu_nr * h if rear_stiffness > 0.0 else 0.0  # [N·s] rear friction limit
        self.drive = self.rear = self.front = 0.0
        self.rear_slip = 0.0  # [m/s] rear axle's sideways velocity after the last committed substep
        self.saturated = (False, False)
        self.last = (0.0, 0.0, 0.0)  # (vx, vy, r) after the last committed substep
        self._steer = math.nan  # the steering K was made for
        self.prepare(0.0, 0.0, 0.0, 0.0, 0.0)

    def reset(self) -> None:
        """Forget the last impulses (the friction circle's drive force among them) and the rear slip."""
        self.drive = self.rear = self.front = self.rear_slip = 0.0
        self.saturated = (False, False)
        self.last = (0.0, 0.0, 0.0)
        self.prepare(0.0, 0.0, 0.0, 0.0, 0.0)

    def solve(self, vx: float, vy: float, r: float, theta: float, steer: float, speed: float,
              commit: bool = True, mid_rate: float | None = None) -> tuple[float, float, float]:
        """The centre of mass velocity (vx, vy) [m/s] and yaw rate r [rad/s] after this substep's impulses.

        :meth:`prepare` then :meth:`apply` at the same velocity.

        Args:
            vx: velocity of the centre of mass, x [m/s].
            vy: velocity of the centre of mass, y [m/s].
            r: yaw rate [rad/s].
            theta: heading [rad].
            steer: δ, front wheel angle to the heading [rad].
            speed: commanded ground speed of the rear axle [m/s] (negative: reversing); the
                drive holds the rear axle's longitudinal speed at sign·√(speed² − v_lat²), v_lat
                the rear axle's sideways velocity after the previous substep (0 while it grips).
            commit: keep the impulses (the next substep's friction circle and the readings);
                False for a prediction.
            mid_rate: see :meth:`prepare`.
        """
        self.prepare(vx, vy, r, theta, steer, mid_rate)
        return self.apply(vx, vy, r, speed, commit)

    def prepare(self, vx: float, vy: float, r: float, theta: float, steer: float,
                mid_rate: float | None = None, refresh: bool = True) -> None:
        """This substep's geometry, coupling K (+ compliance at this velocity) and bounds.

        Several :meth:`apply` calls of one substep (a prediction, then the solve carrying a
        joint impulse) share them; the compliance |v_long|/(C·h) is taken at the velocity given
        here, the substep's start. ``mid_rate`` [rad/s]: the yaw rate that sets the mid-substep
        pose θ + mid_rate·h/2 (default r; a caller whose steering just changed passes the rate
        the new steering asks for, v·tan δ/L, which rigid tyres then give exactly).
        ``refresh=False`` keeps K and its compliance from the last call if the steering is the
        same (K is a body-frame matrix: only the frames turn with the car), so a caller may
        take the compliance at the decision step's start.
        """
        mid = theta + 0.5 * (r if mid_rate is None else mid_rate) * self.h
        c, s = math.cos(mid), math.sin(mid)
        if refresh or steer != self._steer:
            self._couple(vx, vy, r, c, s, steer)
        cd, sd = self._cd, self._sd
        self._frame = (c, s, c * cd - s * sd, s * cd + c * sd)  # the rear's e, the front wheel's e

    def _couple(self, vx: float, vy: float, r: float, c: float, s: float, steer: float) -> None:
        """K + compliance, its inverse (cofactors) and the front bound, for steering δ and this velocity."""
        h, im, ii, a_r, a_f = self.h, self.inv_mass, self.inv_moment, self.a_r, self.a_f
        cd, sd = math.cos(steer), math.sin(steer)
        gf = a_f * cd  # angular lever of the front tyre; the drive's is 0, the rear tyre's −a_r
        k11, k22, k33 = im, im + a_r * a_r * ii, im + gf * gf * ii
        k13, k23 = -sd * im, cd * im - a_r * gf * ii  # k12 = 0: drive and rear tyre act at A, ⟂
        if self.rear_ch > 0.0:
            k22 += abs(vx * c + vy * s) / self.rear_ch
        if self.front_ch > 0.0:
            k33 += abs(vx * (c * cd - s * sd) + vy * (s * cd + c * sd) + r * a_f * sd) / self.front_ch
        c11, c13, c22 = k22 * k33 - k23 * k23, -k13 * k22, k11 * k33 - k13 * k13
        c12, c23, c33 = k13 * k23, -k11 * k23, k11 * k22
        det = k11 * c11 + k13 * c13
        lf = self.mu_nf * h if self.front_ch > 0.0 else 0.0
        self._k = (gf, k11, k22, k33, k13, k23, c11 / det, c12 / det, c13 / det, c22 / det, c23 / det,
                   c33 / det, lf, a_r, im, ii, self.drive_limit, self._mu_nr_h)
        self._steer, self._cd, self._sd = steer, cd, sd
        self._front_long = a_f * sd  # the front axle's longitudinal lever

    def apply(self, vx: float, vy: float, r: float, speed: float,
              commit: bool = True) -> tuple[float, float, float]:
        """The velocity (vx, vy, r) after the drive and tyre impulses of the substep set by :meth:`prepare`.

        Args:
            vx: velocity of the centre of mass, x [m/s].
            vy: velocity of the centre of mass, y [m/s].
            r: yaw rate [rad/s].
            speed: commanded ground speed of the rear axle [m/s] (see :meth:`solve`).
            commit: keep the impulses (see :meth:`solve`).
        """
        c, s, cf, sf = self._frame
        gf, k11, k22, k33, k13, k23, i11, i12, i13, i22, i23, i33, lf, a_r, im, ii, ld, mu_nr_h = self._k
        u_r = vx * c + vy * s  # rear axle: longitudinal, lateral [m/s]
        w_r = -vx * s + vy * c - r * a_r
        w_f = -vx * sf + vy * cf + r * gf  # front axle, lateral in its wheel frame
        b1, b2, b3 = self.drive_target(speed) - u_r, -w_r, -w_f
        jd = i11 * b1 + i12 * b2 + i13 * b3
        jr = i12 * b1 + i22 * b2 + i23 * b3
        jf = i13 * b1 + i23 * b2 + i33 * b3
        left = mu_nr_h * mu_nr_h - min(jd * jd, ld * ld)  # the friction circle, drive first
        lr = _sqrt(left) if left > 0.0 else 0.0
        if abs(jd) > ld or abs(jr) > lr or abs(jf) > lf:  # projected Gauss–Seidel (solve_bounded)
            jd, jr, jf = _sweeps(k11, k22, k33, k13, k23, b1, b2, b3, ld, mu_nr_h, lf, jd, jf)
            lr = friction_circle(mu_nr_h, jd) if mu_nr_h > 0.0 else 0.0  # the drive the solve settled on
        vx, vy, r = (vx + (jd * c - jr * s - jf * sf) * im, vy + (jd * s + jr * c + jf * cf) * im,
                     r + (gf * jf - a_r * jr) * ii)
        if commit:
            self.drive, self.rear, self.front = jd, jr, jf
            self.saturated = (lf > 0.0 and abs(jf) >= lf * _NEAR, lr > 0.0 and abs(jr) >= lr * _NEAR)
            self.rear_slip = -vx * s + vy * c - r * a_r
            self.last = (vx, vy, r)
        return vx, vy, r

    def drive_target(self, speed: float) -> float:
        """The rear axle's longitudinal speed [m/s] the drive holds: sign(q)·√(q² − v_lat²), 0 past a slide.

        ``speed`` q [m/s]; v_lat the rear axle's sideways velocity after the last committed substep.
        """
        lat, square = self.rear_slip * self.rear_slip, speed * speed
        return _copysign(_sqrt(square - lat) if square > lat else 0.0, speed)

    def rigid(self, speed: float) -> tuple[float, float, float]:
        """The velocity (vx, vy, r) :meth:`apply` gives for tyres that grip rigidly (C, μ → ∞), cheaply.

        The kinematic bicycle at the mid-substep pose of :meth:`prepare`: the rear axle at the
        drive's target speed along the heading, θ' = v·tan δ/L. A prediction, exact in the
        no-slip limit.
        """
        c, s = self._frame[:2]
        gf = self._k[0]
        target = self.drive_target(speed)
        r = target * self._front_long / (gf * self.wheelbase)  # v·tan δ/L
        spin = r * self.a_r
        return target * c - spin * s, target * s + spin * c, r

    def slip_velocities(self) -> tuple[float, float, float, float]:
        """(u_r, w_r, u_f, w_f) [m/s]: each axle's longitudinal and lateral velocity, last committed substep.

        Taken in the frames the tyres act in (the mid-substep pose, the front one turned by δ),
        after the impulses: what the tyre law saw, so 0 lateral while a rigid tyre grips. (The
        instantaneous velocity of a body point at the substep's end is turned by ω·h/2 from
        this, an artefact of the mid-substep frame, not a slip.)
        """
        c, s, cf, sf = self._frame
        gf = self._k[0]
        vx, vy, r = self.last
        return (vx * c + vy * s, -vx * s + vy * c - r * self.a_r, vx * cf + vy * sf + r * self._front_long,
                -vx * sf + vy * cf + r * gf)
