"""The tyre law, its settings and the bicycle's axle impulses: worked answers, no pymunk."""

import math

import numpy as np
import pytest

from learners.errors import InputError
from sim.dynamics.bicycle import Bicycle, solve_bounded
from sim.dynamics.tyre import (
    G,
    RaceTyres,
    RigTyres,
    axle_shares,
    compliance,
    effective_mass,
    friction_circle,
    health,
    lateral_force,
    lateral_impulse,
    normal_load,
    slip_angle,
    surfaces,
    towing_loads,
)


def test_tyre__slip_angle_signs_forwards_and_reversing():
    assert slip_angle(0.1, 1.0) == pytest.approx(math.atan(0.1))
    assert slip_angle(0.1, -1.0) == slip_angle(0.1, 1.0)  # reversing: the side it slides to, not the travel
    assert slip_angle(-0.1, -1.0) < 0
    assert slip_angle(0.0, 0.0) == 0.0
    assert slip_angle(1.0, 0.0) == pytest.approx(math.pi / 2)  # sideways at standstill


def test_tyre__lateral_force_linear_then_saturated_and_opposing():
    c, mu_n = 80_000.0, 5_000.0
    assert lateral_force(0.01, c, mu_n) == pytest.approx(-800.0)  # −C·α below the limit
    assert lateral_force(-0.01, c, mu_n) == pytest.approx(800.0)
    assert lateral_force(0.2, c, mu_n) == -mu_n  # flat at μN beyond α = μN/C
    assert lateral_force(-0.2, c, mu_n) == mu_n


def test_tyre__loads_worked_answers():
    assert normal_load(1000.0, 0.5) == pytest.approx(4905.0)
    front, rear = axle_shares(1.5, 2.7)
    assert front + rear == pytest.approx(1.0) and front == pytest.approx(1.5 / 2.7)
    f, r, c = towing_loads(1500.0, 1.5, 2.7, 1.0, 1200.0, 1.75, 3.5)
    assert f + r + c == pytest.approx((1500.0 + 1200.0) * G)  # statics: all the weight is carried
    assert c == pytest.approx(1200.0 * G / 2)  # centre of mass halfway: half on the axle
    tongue = 1200.0 * G / 2
    assert r == pytest.approx(1500.0 * G * 1.2 / 2.7 + tongue * 3.7 / 2.7)  # moments about the front axle


def test_tyre__effective_mass_and_compliance():
    assert effective_mass(2.0, 3.0, 0.0) == pytest.approx(2.0)
    assert effective_mass(2.0, 3.0, 1.5) == pytest.approx(1.0 / (0.5 + 2.25 / 3.0))
    assert compliance(2.0, 1000.0, 0.01) == pytest.approx(0.2)
    assert compliance(-2.0, 1000.0, 0.01) == pytest.approx(0.2)
    assert compliance(1.0, 0.0, 0.01) == math.inf


def test_tyre__implicit_impulse_limits():
    m_eff, h = 600.0, 0.025
    # rigid tyre: cancels the slip within the substep
    assert lateral_impulse(0.1, 1.0, 1e12, m_eff, 1e9, h) == pytest.approx(-m_eff * 0.1, rel=1e-6)
    # soft tyre: the explicit law F = −C·v_lat/|v_long|
    assert lateral_impulse(0.1, 1.0, 10.0, m_eff, 1e9, h) == pytest.approx(-10.0 * 0.1 * h, rel=1e-3)
    # saturated: μN·h
    assert lateral_impulse(0.1, 1.0, 1e12, m_eff, 100.0, h) == pytest.approx(-100.0 * h)
    assert lateral_impulse(0.1, 1.0, 0.0, m_eff, 100.0, h) == 0.0
    # never more than the cancelling impulse, whatever C
    for c in (1.0, 1e3, 1e5, 1e9):
        assert abs(lateral_impulse(0.1, 1.0, c, m_eff, 1e9, h)) <= m_eff * 0.1


def test_tyre__friction_circle():
    assert friction_circle(5.0, 3.0) == pytest.approx(4.0)
    assert friction_circle(5.0, 6.0) == 0.0


def test_tyre__health_reasons():
    assert health((1.0, 2.0), (1.0,), 10.0) == ""
    assert "non-finite" in health((1.0, math.nan), (1.0,), 10.0)
    assert "non-finite" in health((math.inf,), (), 10.0)
    assert "speed" in health((1.0,), (11.0,), 10.0)
    assert "speed" in health((1.0,), (math.nan,), 10.0)
    assert "joint" in health((1.0,), (1.0,), 10.0, joint_gap=0.2, max_gap=0.05)
    assert health((1.0,), (1.0,), 10.0, joint_gap=0.01, max_gap=0.05) == ""


def test_tyre__surfaces_are_shipped_files_and_set_mu():
    assert surfaces() == {"dry": 0.9, "ice": 0.1, "snow": 0.2, "wet": 0.5}
    assert RigTyres.on("ice").mu == 0.1 and RaceTyres.on("snow").mu == 0.2
    assert RigTyres().mu == RaceTyres().mu == 0.9
    with pytest.raises(InputError, match="gravel: no such file, nor a shipped surface.*dry"):
        RigTyres.on("gravel")


@pytest.mark.parametrize("cls, field, value, words", [
    (RigTyres, "mu", 0.0, "mu must be >"), (RigTyres, "mu", -0.5, "mu must be >"),
    (RaceTyres, "mu", math.nan, "mu must be a finite"),
    (RigTyres, "front_stiffness", -1.0, "front_stiffness must be ≥"),
    (RaceTyres, "rear_stiffness", -1.0, "rear_stiffness must be ≥"),
    (RaceTyres, "mass", -0.1, "mass must be ≥"), (RaceTyres, "mass", 0.0, "mass must be ≥"),
    (RigTyres, "car_moment", -1.0, "car_moment must be ≥"),
    (RaceTyres, "drive_force", math.inf, "drive_force must be a finite"),
    (RaceTyres, "substeps", 4.0, "substeps must be an integer"), (RaceTyres, "lock", 95.0, "lock must be <"),
])
def test_tyre__bad_settings_raise_naming_the_field(cls, field, value, words):
    with pytest.raises(ValueError, match=f"{cls.__name__}.{words}"):
        cls(**{field: value})


@pytest.mark.parametrize("field, value, words", [("cog", 0.06, "cog must lie inside"),
                                                  ("substeps", 3, "substeps must be even")])
def test_tyre__cross_field_problems_raise_on_check(field, value, words):
    tyres = RaceTyres(**{field: value})  # bounds hold: the loader reports the rest with its line
    assert [k for k, _ in tyres.problems()] == [field]
    with pytest.raises(ValueError, match=words):
        tyres.check()


def test_bicycle__bounded_solve():
    a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]]
    b = [1.0, 2.0, 3.0]
    x = solve_bounded([row[:] for row in a], b, [10.0] * 3, list(np.linalg.solve(a, b)))
    assert [sum(a[i][j] * x[j] for j in range(3)) for i in range(3)] == pytest.approx(b)  # inside: unchanged
    bounded = solve_bounded(a, b, [10.0, 10.0, 1.0], list(x))
    assert bounded[2] == pytest.approx(1.0)  # x3 was 1.36: at its bound, the others solve their rows
    assert [sum(a[i][j] * bounded[j] for j in range(3)) for i in range(2)] == pytest.approx(b[:2])


def test_bicycle__bounded_solve_keeps_a_saturated_impulse_against_its_residual():
    # unbounded x = (−2.39, −1.39, −0.27); clamp-and-resolve fixed x1 = x2 = −1 (their signs) and
    # re-solved x3: row 2's residual is then +1, so the capped x2 = −1 pushed along the slip it left
    a = [[1.6, -1.0, -0.5], [-1.0, 1.0, 0.0], [-0.5, 0.0, 1.1]]
    b = [-2.3, 1.0, 0.9]
    x = solve_bounded([row[:] for row in a], b, [1.0, 1.0, 100.0], list(np.linalg.solve(a, b)))
    residual = [b[i] - sum(a[i][j] * x[j] for j in range(3)) for i in range(3)]
    for i in range(3):  # each x_i solves its row, or sits at its bound with the residual of its sign
        assert residual[i] == pytest.approx(0.0, abs=1e-12) or (abs(x[i]) == 1.0 and x[i] * residual[i] > 0)
    # the box QP's minimiser: x2 = b2 + x1, x3 = (b3 + x1/2)/1.1
    assert x == pytest.approx([-1.0, 0.0, 0.4 / 1.1])


def test_bicycle__bounded_solve_circle_bounds_the_second_by_what_the_first_leaves():
    a = [[2.0, 0.0], [0.0, 2.0]]
    x = solve_bounded(a, [6.0, 8.0], [3.0, 9.0], [3.0, 4.0], circle=(0, 1, 5.0))
    assert x == pytest.approx([3.0, 4.0])  # x1 at 3, x2 inside √(5² − 3²) = 4: the row asks 4, at the rim


def coasting_energy_gains(runs: int, substeps: int, seed: int = 2026) -> tuple[int, float]:
    """(runs whose kinetic energy rose by > 1e-9 relative in some substep, the worst rise) of the race car.

    Random in-range cars and states: μ ∈ [0.1, 2], C_f, C_r ∈ [0.3, 1000] N/rad, the centre
    of mass anywhere between the axles, I within ±0.5 decades of the default, h = Δt/{2, 4, 12},
    any heading, velocity direction (slides and reversing included) and yaw rate, δ within
    the lock; the drive limit 1e-12 N (coasting).
    """
    rng = np.random.default_rng(seed)
    gains, worst, m, wheelbase = 0, 0.0, 0.1, 0.05
    for _ in range(runs):
        mu = 10 ** rng.uniform(-1, 0.3)
        cf, cr = 10 ** rng.uniform(-0.5, 3, size=2)
        cog = rng.uniform(0.1, 0.9) * wheelbase
        moment = 6.25e-5 * 10 ** rng.uniform(-0.5, 0.5)
        h = 0.1 / rng.choice([2, 4, 12])
        b = Bicycle(mass=m, moment=moment, cog_from_rear=cog, wheelbase=wheelbase, h=h, front_stiffness=cf,
                    rear_stiffness=cr, front_load=m * G * cog / wheelbase,
                    rear_load=m * G * (1 - cog / wheelbase), mu=mu, drive_force=1e-12)
        speed, angle = rng.uniform(0.2, 2.0), rng.uniform(-math.pi, math.pi)
        vx, vy, r = speed * math.cos(angle), speed * math.sin(angle), rng.uniform(-20.0, 20.0)
        theta, steer = rng.uniform(-math.pi, math.pi), rng.uniform(-1.0, 1.0) * math.radians(40.0)
        grew = False
        for _ in range(substeps):
            before = m * (vx * vx + vy * vy) + moment * r * r
            vx, vy, r = b.solve(vx, vy, r, theta, steer, 1.0)
            theta += r * h
            rise = (m * (vx * vx + vy * vy) + moment * r * r) / before - 1.0
            if rise > 1e-9:
                grew, worst = True, max(worst, rise)
        gains += grew
    return gains, worst


def test_bicycle__coasting_never_gains_kinetic_energy():
    gains, worst = coasting_energy_gains(2000, 10)
    assert gains == 0, f"{gains} of 2000 coasting runs gained kinetic energy (worst +{worst:.3g})"


def bike(mu: float = 1e6, stiffness: float = 1e9, h: float = 0.01, drive: float = 1e9) -> Bicycle:
    """The default racing car of RaceTyres as a bare Bicycle."""
    m, load = 0.1, 0.1 * G / 2
    return Bicycle(mass=m, moment=6.25e-5, cog_from_rear=0.025, wheelbase=0.05, h=h,
                   front_stiffness=stiffness, rear_stiffness=stiffness, front_load=load, rear_load=load,
                   mu=mu, drive_force=drive)


def drive(b: Bicycle, steer: float, speed: float, seconds: float,
          rolling: bool = False) -> list[tuple[float, float, float, float, float, float]]:
    """Integrate the bicycle alone (x_G += v·h, θ += ω·h, as pymunk does), from rest or rolling at ``speed``.

    Returns per substep (x_G, y_G, θ, |v_A|, vx_G, vy_G).
    """
    x = y = theta = r = 0.0
    vx, vy = (speed, 0.0) if rolling else (0.0, 0.0)
    out = []
    for _ in range(round(seconds / b.h)):
        vx, vy, r = b.solve(vx, vy, r, theta, steer, speed)
        x, y, theta = x + vx * b.h, y + vy * b.h, theta + r * b.h
        va = (vx + r * b.a_r * math.sin(theta), vy - r * b.a_r * math.cos(theta))
        out.append((x, y, theta, math.hypot(*va), vx, vy))
    return out


def test_bicycle__drive_holds_the_speed_on_a_straight():
    path = drive(bike(drive=0.5), 0.0, 1.0, 3.0)
    assert path[-1][3] == pytest.approx(1.0, abs=1e-9)  # the drive reached and holds V
    assert abs(path[-1][1]) < 1e-12 and abs(path[-1][2]) < 1e-12
    # 0.5 N on 0.1 kg is 5 m/s²: from rest to 1 m/s in 0.2 s, then 1 m/s
    assert path[9][3] == pytest.approx(0.5, abs=0.06)
    assert path[-1][0] - path[-101][0] == pytest.approx(1.0, abs=1e-6)  # 1 m/s for the last 1 s is 1 m


def test_bicycle__high_grip_is_the_kinematic_bicycle():
    steer = math.radians(15)
    path = drive(bike(), steer, 1.0, 2.0)
    rate = (path[-1][2] - path[-101][2]) / 1.0
    assert rate == pytest.approx(1.0 * math.tan(steer) / 0.05, rel=1e-6)  # θ' = V·tan δ/L


def circle_radius(points: list[tuple[float, float]]) -> float:
    """Radius [m] of the circle through the first, middle and last of ``points``."""
    (x1, y1), (x2, y2), (x3, y3) = points[0], points[len(points) // 2], points[-1]
    d = 2 * (x1 * (y2 - y3) + x2 * (y3 - y1) + x3 * (y1 - y2))
    s1, s2, s3 = x1 ** 2 + y1 ** 2, x2 ** 2 + y2 ** 2, x3 ** 2 + y3 ** 2
    ux = (s1 * (y2 - y3) + s2 * (y3 - y1) + s3 * (y1 - y2)) / d
    uy = (s1 * (x3 - x2) + s2 * (x1 - x3) + s3 * (x2 - x1)) / d
    return math.hypot(x1 - ux, y1 - uy)


STEER_3_5 = math.atan(0.05 * 3.5)  # [rad] asks 3.5 m/s² at 1 m/s (the thesis's 20° per 0.1 s)


@pytest.mark.parametrize("mu", [0.1, 0.2, 0.5])
def test_bicycle__acceleration_never_exceeds_mu_g(mu):
    h = 0.004
    path = drive(bike(mu=mu, stiffness=7.5, h=h, drive=1.0), STEER_3_5, 1.0, 2.0, rolling=True)
    worst = max(math.hypot(b[4] - a[4], b[5] - a[5]) / h for a, b in zip(path, path[1:], strict=False))
    assert worst <= mu * G * (1 + 1e-9)  # Σ|F| ≤ μ·(N_f + N_r) = μ·m·g, exactly


def test_bicycle__steady_cornering_v2_over_r_at_high_grip():
    path = drive(bike(mu=0.9, stiffness=7.5, h=0.004, drive=1.0), STEER_3_5, 1.0, 3.0, rolling=True)
    radius = circle_radius([(p[0], p[1]) for p in path[-250:]])
    speed = math.hypot(path[-1][4], path[-1][5])
    assert speed ** 2 / radius == pytest.approx(3.5, rel=0.05)  # 0.36 g is within μ = 0.9: it holds the turn
    assert speed ** 2 / radius <= 0.9 * G


def test_bicycle__cannot_hold_a_radius_below_v2_over_mu_g():
    mu = 0.1
    path = drive(bike(mu=mu, stiffness=7.5, h=0.004, drive=1.0), STEER_3_5, 1.0, 3.0, rolling=True)
    radius = circle_radius([(p[0], p[1]) for p in path[-250:]])
    speed = math.hypot(path[-1][4], path[-1][5])
    assert radius >= speed ** 2 / (mu * G) * 0.999  # the steering asks for 0.29 m; μ = 0.1 allows ≥ 1.02 m


def test_bicycle__deterministic():
    def run() -> list:
        return drive(bike(mu=0.2, stiffness=7.5), 0.3, 1.0, 1.0)
    assert run() == run()


def test_bicycle__rejects_bad_geometry():
    with pytest.raises(ValueError, match="between the axles"):
        Bicycle(mass=1.0, moment=1.0, cog_from_rear=2.0, wheelbase=1.0, h=0.01, front_stiffness=1.0,
                rear_stiffness=1.0, front_load=1.0, rear_load=1.0, mu=1.0, drive_force=1.0)
    with pytest.raises(ValueError, match="normal load"):
        Bicycle(mass=1.0, moment=1.0, cog_from_rear=0.5, wheelbase=1.0, h=0.01, front_stiffness=1.0,
                rear_stiffness=1.0, front_load=-1.0, rear_load=1.0, mu=1.0, drive_force=1.0)
