"""ParkEnv: worked answers for parking, crashing and jack-knifing; determinism; the Gymnasium checker."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sim.caravan.park.env import CRASH, JACKKNIFE, MISSED, PARKED, ParkEnv, car_pose
from sim.caravan.park.spec import load_pitch
from sim.caravan.spec import load_rig

ZERO = 3  # index of the 0° nudge in the default nudges (-8, -4, -1, 0, 1, 4, 8)


@pytest.fixture(scope="module")
def dock():
    return load_pitch("scenarios/pitches/dock.toml")


@pytest.fixture(scope="module")
def rig():
    return load_rig("scenarios/rigs/touring_caravan.toml")


def test_park_env__start_is_placed_at_the_caravan_axle(dock, rig):
    env = ParkEnv(dock, rig)
    obs, _ = env.reset(options={"start": (20.0, 2.0, 30.0, 10.0)})
    assert obs[1] == pytest.approx(10.0)  # Ψ
    lateral, error, along = env.relative()
    assert (lateral, error, along) == pytest.approx((2.0, 30.0, 16.5))
    x, y, car, psi = car_pose(rig, (20.0, 2.0, 30.0, 10.0))
    assert math.degrees(car) == pytest.approx(20.0) and math.degrees(psi) == pytest.approx(10.0)


@pytest.mark.parametrize("model", ["kinematic", "physics", "tyre"])
def test_park_env__straight_back_parks_after_the_distance_over_speed(dock, rig, model):
    # 10 m straight back at 1 m/s, Δt = 0.1 s: the target's depth at step 100, on the line, square
    env = ParkEnv(dock, rig, model=model)
    env.reset(options={"start": (13.5, 0.0, 0.0, 0.0)})
    info, steps = {}, 0
    while "outcome" not in info:
        *_, info = env.step(ZERO)
        steps += 1
    assert info["outcome"] == PARKED and steps == pytest.approx(100, abs=1)
    assert abs(env.final["lateral"]) < 1e-3 and abs(env.final["heading"]) < 0.05


def test_park_env__off_the_line_by_more_than_the_tolerance_is_missed(dock, rig):
    env = ParkEnv(dock, rig)
    env.reset(options={"start": (13.5, 0.6, 0.0, 0.0)})
    while True:
        _, reward, terminated, truncated, info = env.step(ZERO)
        if terminated or truncated:
            break
    assert info["outcome"] == MISSED and reward == -1.0 and env.final["lateral"] == pytest.approx(0.6)
    assert env.steps == pytest.approx(100, abs=1)


def test_park_env__crash_names_the_obstacle_and_the_step(rig):
    camp = load_pitch("scenarios/pitches/campsite.toml")
    env = ParkEnv(camp, rig)
    env.reset(options={"start": (6.0, 2.8, 0.0, 0.0)})  # straight back into the left hedge's end (x = 0)
    info = {}
    while "outcome" not in info:
        *_, info = env.step(ZERO)
    # the box's rear (2.4 m behind the axle) meets the hedge's end at x = 0 after 3.6 m: step 36
    assert info["outcome"] == CRASH and info["contacts"] == ["caravan: left hedge (obstacles[0])"]
    assert info["step"] == pytest.approx(36, abs=1)


def test_park_env__full_lock_jack_knifes(dock, rig):
    env = ParkEnv(dock, rig)
    env.reset(options={"start": (24.0, 0.0, 0.0, 0.0)})
    info = {}
    while "outcome" not in info:
        *_, info = env.step(6)  # +8° a step to the lock, held
    assert info["outcome"] == JACKKNIFE and abs(env.final["psi"]) > rig.jackknife


def test_park_env__same_actions_same_bytes_and_the_checker(dock, rig):
    def roll() -> list[np.ndarray]:
        env = ParkEnv(dock, rig, model="tyre")
        env.reset(options={"start": (20.0, 1.0, 5.0, 2.0)})
        return [env.step(k % 7)[0] for k in range(50)]
    assert all(np.array_equal(a, b) for a, b in zip(roll(), roll(), strict=True))
    check_env(ParkEnv(dock, rig), skip_render_check=True)
