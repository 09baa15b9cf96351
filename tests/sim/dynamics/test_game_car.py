"""The game car's force model against closed forms: linear bicycle, μg, braking distance, power, energy."""

import math
from dataclasses import replace

import numpy as np
import pytest

from sim.dynamics.car import HOLD, CarModel, GameCar, substeps_for
from sim.dynamics.tyre import G

CAR = CarModel(mass=0.1, moment=6.25e-5, wheelbase=0.05, cog=0.025, cog_height=0.0, front_stiffness=7.5,
               rear_stiffness=7.5, mu=0.9, drive_force=1.0, power=math.inf, brake_force=2.0,
               brake_balance=0.5, lock=math.radians(40), steer_rate=math.radians(1000))


def run(car: GameCar, seconds: float, target: float, command: float | str, speed: float = 1.0,
        yaw: float = 0.0) -> list[tuple[float, float, float, float, float, float]]:
    """Integrate the car alone (x += v·h, θ += r·h, as pymunk does); per substep (x, y, θ, vx, vy, r)."""
    x = y = theta = 0.0
    vx, vy, r = speed, 0.0, yaw
    out = []
    for _ in range(round(seconds / car.h)):
        vx, vy, r = car.substep(vx, vy, r, theta, target, command)
        x, y, theta = x + vx * car.h, y + vy * car.h, theta + r * car.h
        out.append((x, y, theta, vx, vy, r))
    return out


@pytest.mark.parametrize("name, front, rear", [("neutral", 7.5, 7.5), ("understeering", 3.0, 10.0),
                                               ("oversteering", 10.0, 3.0)])
@pytest.mark.parametrize("speed", [0.5, 1.0, 1.5])
def test_car__steady_yaw_rate_is_the_linear_bicycle(name, front, rear, speed):
    model = replace(CAR, front_stiffness=front, rear_stiffness=rear, cog_height=0.01)
    k = model.understeer_gradient()
    assert (k == 0.0) if name == "neutral" else (k > 0) == (name == "understeering")
    steer = 0.01
    car = GameCar(model, 0.001, speed, 0.05)
    path = run(car, 3.0, steer, HOLD, speed=speed)
    *_, vx, vy, r = path[-1]
    u = math.hypot(vx, vy)  # the cruise control holds u a little under V against the front's drag
    ay = u * r
    assert ay <= 0.4 * model.mu * G  # the linear range
    assert r == pytest.approx(u * steer / (model.wheelbase + k * u * u), rel=0.02)
    assert abs(path[-1][5] - path[-200][5]) < 1e-6 * abs(r)  # steady


def test_car__lateral_acceleration_saturates_at_most_mu_g():
    mu = 0.5
    model = replace(CAR, mu=mu, cog_height=0.01)
    steady = []
    for steer_deg in (2, 5, 10, 20, 40):
        car = GameCar(model, 0.001, 1.0, 0.05)
        path = run(car, 2.0, math.radians(steer_deg), HOLD)
        accel = [math.hypot(b[3] - a[3], b[4] - a[4]) / car.h for a, b in zip(path, path[1:], strict=False)]
        assert max(accel) <= mu * G * (1 + 1e-9)  # Σ|F| ≤ μ·(N_f + N_r) = μ·m·g in every substep
        *_, vx, vy, r = path[-1]
        steady.append(math.hypot(vx, vy) * abs(r))
    assert steady[0] < steady[1] < steady[2]  # linear at first
    assert max(steady) <= mu * G * (1 + 1e-9) and max(steady) >= 0.8 * mu * G  # then at the friction limit


@pytest.mark.parametrize("speed", [0.5, 1.0, 2.0])
def test_car__locked_braking_stops_in_v2_over_2_mu_g(speed):
    mu, height = 0.7, 0.01
    balanced = (CAR.cog + mu * height) / CAR.wheelbase  # the front's share of the load at μg
    model = replace(CAR, mu=mu, cog_height=height, brake_balance=balanced, brake_force=2 * mu * CAR.mass * G)
    car = GameCar(model, 0.0005, speed, 0.05)
    path = run(car, 2 * speed / (mu * G), math.radians(30), -1.0, speed=speed)  # full lock: ignored
    assert path[-1][0] == pytest.approx(speed ** 2 / (2 * mu * G), rel=0.05)
    assert math.hypot(path[-1][3], path[-1][4]) < 1e-12  # stopped, and stays
    # ABS-free lock-up: both axles locked transmit μN along the wheels, nothing sideways, so the
    # steered car slides straight on
    assert max(abs(p[2]) for p in path) < 1e-9 and max(abs(p[1]) for p in path) < 1e-9


def test_car__brake_below_the_grip_stops_in_v2_over_2_b_over_m():
    model = replace(CAR, brake_force=0.3)  # 3 m/s² < μg: no lock-up, steering still acts
    car = GameCar(model, 0.0005, 1.0, 0.05)
    path = run(car, 1.0, 0.0, -1.0)
    assert path[-1][0] == pytest.approx(1.0 / (2 * 0.3 / 0.1), rel=0.01)


def test_car__load_transfer():
    model = replace(CAR, cog_height=0.01)
    car = GameCar(model, 0.001, 1.0, 0.05)
    front, rear = car.loads()
    assert front == pytest.approx(0.1 * G / 2) and rear == pytest.approx(0.1 * G / 2)
    run(car, 0.05, 0.0, -0.2)  # braking at 0.4 N: 0.4·0.01/0.05 = 0.08 N moves forwards
    front, rear = car.loads()
    assert front - rear == pytest.approx(2 * 0.4 * 0.01 / 0.05, rel=1e-6)
    assert front + rear == pytest.approx(0.1 * G)


def test_car__power_limit_raises_kinetic_energy_at_p_and_there_is_no_drag():
    power = 0.2  # [W]: F = P/u ≤ 0.4 N < μ·N_r = 0.44 N above 0.5 m/s
    model = replace(CAR, power=power, drive_force=10.0)
    car = GameCar(model, 0.0005, 1.0, 0.05)
    path = run(car, 2.0, 0.0, 1.0, speed=0.5)
    # no drag term: no top speed; ½m·v² rises at P, v(t)² = v0² + 2·P·t/m
    assert path[-1][3] == pytest.approx(math.sqrt(0.25 + 2 * power * 2.0 / 0.1), rel=0.005)


def test_car__steering_slews_to_the_lock():
    model = replace(CAR, steer_rate=math.radians(100))
    car = GameCar(model, 0.01, 1.0, 0.05)
    car.substep(1.0, 0.0, 0.0, 0.0, math.radians(60), 0.0)
    assert car.steer == pytest.approx(math.radians(1))  # 100 °/s for 10 ms
    for _ in range(100):
        car.substep(1.0, 0.0, 0.0, 0.0, math.radians(60), 0.0)
    assert car.steer == pytest.approx(math.radians(40))  # held at the lock


def test_car__substeps_resolve_the_tyre_time_constant():
    assert substeps_for(CAR, 1.0, 0.1) == 8  # m·V/C = 13.3 ms: 8 substeps of 12.5 ms
    assert 0.1 / substeps_for(CAR, 2.0, 0.1) <= 0.1 * 2.0 / 7.5
    assert substeps_for(replace(CAR, front_stiffness=1e10), 1.0, 0.1) == 1000  # capped
    assert substeps_for(replace(CAR, front_stiffness=0.0, rear_stiffness=0.0), 1.0, 0.1, at_least=3) == 3


@pytest.mark.parametrize("command", [0.0, -0.5, -1.0])
def test_car__coasting_and_braking_never_gain_kinetic_energy(command):
    rng = np.random.default_rng(7)
    gains = 0
    for _ in range(300):
        model = replace(CAR, mu=10 ** rng.uniform(-1, 0.3), front_stiffness=10 ** rng.uniform(-0.5, 3),
                        rear_stiffness=10 ** rng.uniform(-0.5, 3), cog=rng.uniform(0.1, 0.9) * 0.05,
                        moment=6.25e-5 * 10 ** rng.uniform(-0.5, 0.5), cog_height=rng.uniform(0, 0.02),
                        brake_balance=rng.uniform(0, 1))
        car = GameCar(model, 0.1 / rng.choice([2, 8, 12]), 1.0, 0.1)
        angle, speed = rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 2.0)
        vx, vy, r = speed * math.cos(angle), speed * math.sin(angle), rng.uniform(-20, 20)
        theta, target = rng.uniform(-math.pi, math.pi), rng.uniform(-1, 1)
        for _ in range(10):
            before = model.mass * (vx * vx + vy * vy) + model.moment * r * r
            vx, vy, r = car.substep(vx, vy, r, theta, target, command)
            theta += r * car.h
            gains += (model.mass * (vx * vx + vy * vy) + model.moment * r * r) > before * (1 + 1e-9)
    assert gains == 0


@pytest.mark.parametrize("balance", [0.3, 0.5, 0.65, 0.8])
def test_car__braking_limit_is_where_an_axle_locks(balance):
    """sim.track.laptime.braking_limit: just under it no axle saturates; just over it one locks."""
    from sim.track.laptime import braking_limit

    mu, height = 0.9, 0.01
    model = replace(CAR, mu=mu, cog_height=height, brake_balance=balance, brake_force=5.0)
    most = braking_limit(mu, model.mass, model.wheelbase, model.cog, height, balance)
    assert most < mu * model.mass * G  # a fixed balance off the ideal brakes short of μ·m·g
    for share, locks in ((0.98, False), (1.03, True)):
        car = GameCar(model, 0.0005, 2.0, 0.05)
        saturated = []
        for _ in range(200):  # 0.1 s: the load transfer settles within a few substeps
            car.substep(2.0, 0.0, 0.0, 0.0, 0.0, -share * most / model.brake_force)
            saturated.append(any(car.saturated))
        assert any(saturated[20:]) is locks, (share, balance)
