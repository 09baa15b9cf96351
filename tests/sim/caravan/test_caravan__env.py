"""The caravan env: Gymnasium API, rewards, episode ends, snapshots; both backends."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sim.caravan.env import CaravanEnv, scene
from sim.caravan.spec import load_rig
from sim.scenario.files import resolve
from sim.snapshot import Scene, Snapshot


@pytest.fixture(scope="module")
def rig():
    return load_rig(resolve("thesis_caravan", "rigs"))


@pytest.mark.parametrize("model", ["physics", "kinematic"])
def test_caravan__env_passes_check_env(rig, model):
    check_env(CaravanEnv(rig, model=model), skip_render_check=True)


@pytest.mark.parametrize("model", ["physics", "kinematic"])
def test_caravan__start_state_and_snapshot(rig, model):
    env = CaravanEnv(rig, model=model)
    obs, info = env.reset(options={"start": {"phi": 4.0, "psi": -2.0}})
    assert obs == pytest.approx([4.0, -2.0])
    assert isinstance(info["snapshot"], Snapshot) and len(info["snapshot"].poses) == 2
    obs, reward, terminated, truncated, info = env.step(3)  # +4°
    assert obs[0] == pytest.approx(8.0)
    assert reward == 0.0 and not terminated and not truncated
    snap = info["snapshot"]
    assert snap.action == "+4°" and snap.step == 1 and snap.time == pytest.approx(rig.dt)
    assert dict((n, v) for n, v, _ in snap.state)["Ψ"] == pytest.approx(obs[1])
    assert info["reward_terms"] == {"jack-knife": 0.0, "diverged": 0.0}
    car, van = info["poses"]
    assert car.x < 0  # reversing


def test_caravan__jack_knife_terminates_with_minus_one(rig):
    env = CaravanEnv(rig)
    env.reset(options={"start": (10.0, 5.0)})
    for _ in range(150):
        obs, reward, terminated, truncated, info = env.step(3)  # keep steering the wrong way
        if terminated:
            break
    assert terminated and not truncated and reward == -1.0
    assert abs(obs[1]) > rig.jackknife and info["outcome"] == "jack-knife"
    assert info["reward_terms"]["jack-knife"] == -1.0
    assert obs[0] == pytest.approx(rig.lock)  # clamped to the lock, never past it


def test_caravan__step_limit_truncates(rig):
    env = CaravanEnv(rig, model="kinematic", max_steps=5)
    env.reset(options={"start": (0.0, 0.0)})
    ends = [env.step(i % 2 + 1)[2:4] for i in range(5)]  # -1°, +1° alternately
    assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def test_caravan__record_off_skips_snapshots(rig):
    env = CaravanEnv(rig)
    _, info = env.reset(options={"record": False})
    assert "snapshot" not in info
    info = env.step(0)[4]
    assert "snapshot" not in info and "reward_terms" in info


def test_caravan__backends_agree_near_the_learning_range(rig):
    phys, kin = CaravanEnv(rig), CaravanEnv(rig, model="kinematic")
    a, b = phys.reset()[0], kin.reset()[0]
    for k in range(30):
        action = [0, 1, 2, 3, 2, 1][k % 6]
        a, b = phys.step(action)[0], kin.step(action)[0]
    assert np.allclose(a, b, atol=0.2)


def test_caravan__scene_to_scale(rig):
    sc = scene(rig)
    assert isinstance(sc, Scene) and [b.name for b in sc.bodies] == ["car", "caravan"]
    car, van = sc.bodies
    assert car.length == rig.car_length and van.width == rig.caravan_width
    assert car.wheels[2][0] == rig.wheelbase and van.wheels[0][0] == -rig.caravan_length
    assert car.hitch == (-rig.hitch_offset, 0.0)
    x0, y0, x1, y1 = sc.bounds
    assert x0 < -abs(rig.speed) * rig.dt * 150 and x1 > 0 and y0 < 0 < y1
    assert math.isfinite(sum(sc.bounds))


@pytest.mark.parametrize("model", ["physics", "kinematic"])
def test_caravan__any_actions_stay_in_the_box(rig, model):
    from hypothesis import given, settings
    from hypothesis import strategies as st

    env = CaravanEnv(rig, model=model, max_steps=40)

    @settings(max_examples=25, deadline=None, derandomize=True)
    @given(st.floats(-15, 15), st.floats(-6.9, 6.9), st.lists(st.integers(0, 3), min_size=1, max_size=40))
    def rollout(phi, psi, actions):
        obs, _ = env.reset(options={"start": (phi, psi), "record": False})
        for a in actions:
            obs, reward, terminated, truncated, info = env.step(a)
            assert env.observation_space.contains(obs)
            assert abs(obs[0]) <= rig.lock + 1e-9
            assert reward == (-1.0 if terminated else 0.0)
            assert terminated == (abs(obs[1]) > rig.jackknife)
            if terminated or truncated:
                assert info["outcome"] in ("jack-knife", "truncated")
                break
    rollout()
