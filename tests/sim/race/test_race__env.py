import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sim.race.env import RaceEnv
from sim.race.physics import CarSettings
from sim.track.spec import load_track


@pytest.fixture(scope="module")
def track():
    return load_track("scenarios/tracks/thesis.toml").build()


def test_race__check_env_passes(track):
    check_env(RaceEnv(track), skip_render_check=True)


def test_race__start_options_give_d_and_v(track):
    env = RaceEnv(track)
    obs, info = env.reset(options={"start": {"s": 1.0, "d": 0.15, "v": -0.4}})
    assert obs == pytest.approx([0.15, -0.4], abs=1e-9)
    obs, _ = env.reset(options={"start": {"d": 0.25, "angle": 50.0}})
    assert obs == pytest.approx([0.25, math.cos(math.radians(50))], abs=1e-9)
    assert info["piece"] == 0 and info["snapshot"].step == 0
    with pytest.raises(ValueError):
        env.reset(options={"start": {"d": 0.2}})


def test_race__rewards_and_episode_ends(track):
    env = RaceEnv(track, max_steps=5)
    env.reset(options={"start": {"s": 1.0, "d": 0.03, "v": -1.0}})
    _, r, terminated, truncated, info = env.step(1)
    assert (r, terminated, truncated, info["outcome"]) == (-1.0, True, False, "off track")
    assert info["reward_terms"] == {"off_track": -1.0, "finish": 0.0, "diverged": 0.0}
    env.reset(options={"start": {"s": track.length - 0.05, "d": 0.25, "v": 0.0}})
    _, r, terminated, _, info = env.step(1)
    assert (r, terminated, info["outcome"]) == (1.0, True, "finish")
    env.reset(options={"start": {"s": 0.1, "d": 0.25, "v": 0.0}})
    for _ in range(5):
        _, r, terminated, truncated, info = env.step(1)
    assert (r, terminated, truncated, info["outcome"]) == (0.0, False, True, "truncated")


def test_race__move_then_turn(track):
    env = RaceEnv(track)
    env.reset(options={"start": {"s": 1.0, "d": 0.25, "v": 0.0}})
    obs, _, _, _, info = env.step(2)  # +20°: the move is straight up, then the heading turns
    x, y, heading = info["pose"]
    assert (x, y) == pytest.approx((6.25, 1.1), abs=1e-9)  # (5.2.1)
    assert heading == pytest.approx(math.radians(110))  # (5.2.2)
    assert obs[1] == pytest.approx(math.cos(math.radians(110)), abs=1e-9)  # v away from the left kerb


def test_race__same_seed_same_rollout(track):
    def rollout():
        env = RaceEnv(track)
        rng = np.random.default_rng(7)
        obs, info = env.reset(seed=3)
        snaps = [info["snapshot"]]
        for _ in range(60):
            obs, _, terminated, truncated, info = env.step(int(rng.integers(3)))
            snaps.append(info["snapshot"])
            if terminated or truncated:
                obs, info = env.reset()
        return snaps
    assert rollout() == rollout()


def test_race__scene_has_kerbs_lines_and_point_car(track):
    scene = RaceEnv(track, CarSettings(radius=0.001)).scene()
    assert len(scene.kerbs) == 2 and scene.kerbs[0][0] == pytest.approx((6.0, 0.0))
    assert [line.kind for line in scene.lines] == ["start", "finish"]
    assert scene.bodies[0].name == "car" and scene.bodies[0].radius > 0
    closed = RaceEnv(load_track("scenarios/tracks/oval.toml").build()).scene()
    assert [line.kind for line in closed.lines] == ["finish"]


def test_race__oval_lap_is_finished_once_round(track):
    oval = load_track("scenarios/tracks/oval.toml").build()
    env = RaceEnv(oval, max_steps=400)
    env.reset(options={"start": {"s": oval.length - 0.3, "d": 0.25, "v": 0.0}})
    outcomes = [env.step(1)[4]["outcome"] for _ in range(3)]
    assert outcomes[-1] == "finish"
    env.reset(options={"start": {"s": 0.05, "d": 0.25, "angle": 270.0}})  # backwards over the line
    assert env.step(1)[4]["outcome"] == "off track"


def test_race__unrecorded_episode_steps_the_same_without_snapshots(track):
    env = RaceEnv(track)
    actions = [0, 2, 1, 1, 0, 2, 2, 1]

    def run(record: bool) -> tuple[list, list]:
        obs, info = env.reset(options={"record": record})
        out, infos = [obs], [info]
        for a in actions:
            obs, _, terminated, truncated, info = env.step(a)
            out.append(obs)
            infos.append(info)
            if terminated or truncated:
                break
        return out, infos

    kept, kept_infos = run(True)
    bare, bare_infos = run(False)
    assert all(np.array_equal(a, b) for a, b in zip(kept, bare, strict=True))
    assert all("snapshot" in i for i in kept_infos)
    assert not any("snapshot" in i for i in bare_infos)
    assert [i["outcome"] for i in kept_infos] == [i["outcome"] for i in bare_infos]
