"""gym.make of the Steer envs: registration, check_env, film-equal frames, vector envs, bad kwargs."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sim.gym  # noqa: F401 - registers the envs
from learners.errors import InputError
from sim.gym import AggregatedObservation

ROOT = Path(__file__).resolve().parents[3]

# Run in a fresh interpreter: no earlier import has registered anything. SDL_VIDEODRIVER=dummy lets
# check_env open the "human" window invisibly.
FRESH = r'''
import json, sys
import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env
env_id, kwargs, camera = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
assert env_id not in gym.registry
env = gym.make("sim.gym:" + env_id, render_mode="rgb_array", **kwargs)   # no explicit import
check_env(env.unwrapped)
env = gym.make(env_id, render_mode="rgb_array", record=True, **kwargs)   # snapshots kept
obs, info = env.reset(seed=0)
snaps, frames = [info["snapshot"]], [env.render()]
env.action_space.seed(0)
for _ in range(12):
    obs, r, terminated, truncated, info = env.step(env.action_space.sample())
    snaps.append(info["snapshot"]); frames.append(env.render())
    if terminated or truncated:
        break
from sim.render import validation_frames
scene = env.unwrapped.scene()
label = "episode 1" + (": " + snaps[-1].outcome if snaps[-1].outcome else "")
film = list(validation_frames(scene, [(label, snaps)], layout="sequence", camera=camera, title=scene.name))
same = [bool(np.array_equal(f, film[i])) for i, f in enumerate(frames)]
colours = len(np.unique(frames[-1].reshape(-1, 3), axis=0))
steps = {}
for mode in ("sync", "async"):
    vec = gym.make_vec(env_id, num_envs=4, vectorization_mode=mode, **kwargs)
    o, _ = vec.reset(seed=7)
    o2, rew, te, tr, _ = vec.step(np.zeros(4, dtype=np.int64))
    steps[mode] = [o.shape, o2.tolist(), rew.tolist()]
    vec.close()
print(json.dumps({"shape": frames[0].shape, "same": same, "colours": colours,
                  "sync": steps["sync"], "async": steps["async"]}))
'''


@pytest.mark.parametrize("env_id, kwargs, camera", [
    ("steer/Race-v0", {"track": "hairpin"}, "fit"),
    ("steer/Caravan-v0", {"rig": "thesis_caravan", "model": "physics"}, "follow"),
])
def test_gym__make_in_a_fresh_interpreter(env_id, kwargs, camera):
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "PYTHONPATH": str(ROOT)}
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    done = subprocess.run([sys.executable, "-c", FRESH, env_id, json.dumps(kwargs), camera], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["shape"] == [480, 640, 3]
    assert out["colours"] > 20  # not blank: scene, vehicle and panel text
    assert len(out["same"]) >= 2 and all(out["same"]), out["same"]  # every step: the film's pixels
    assert out["sync"][0] == [4, 2] and out["sync"] == out["async"]


def test_gym__reset_seed_reproduces():
    def rollout():
        env = gym.make("steer/Race-v0", track="thesis")
        obs, _ = env.reset(seed=11)
        env.action_space.seed(11)
        seen = [obs]
        for _ in range(30):
            obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
            seen.append(obs)
            if terminated or truncated:
                obs, _ = env.reset(seed=11)
        return np.array(seen)

    first, second = rollout(), rollout()
    np.testing.assert_array_equal(first, second)
    assert len({tuple(o) for o in first}) > 5  # it moved


@pytest.mark.parametrize("env_id, kwargs, words", [
    ("steer/Race-v0", {"track": "nowhere"}, ["nowhere", "hairpin", "thesis"]),
    ("steer/Race-v0", {"model": "hover"}, ["model", "physics", "hover"]),
    ("steer/Race-v0", {"speed": -1.0}, ["speed", "must be in [0.01, 100]", "-1"]),
    ("steer/Race-v0", {"sped": 1.0}, ["sped", "speed", "track"]),
    ("steer/Caravan-v0", {"rig": "nowhere"}, ["nowhere", "thesis_caravan"]),
    ("steer/Caravan-v0", {"model": "hover"}, ["model", "physics", "kinematic"]),
    ("steer/Caravan-v0", {"lock": -5.0}, ["lock", "in (0, 90)", "-5"]),
    ("steer/Caravan-v0", {"start_phi": 1.0}, ["start_phi", "lock", "max_steps"]),
    ("steer/Caravan-v0", {"render_mode": "ascii"}, ["render_mode", "rgb_array", "human"]),
])
def test_gym__bad_keyword_names_the_allowed_values(env_id, kwargs, words):
    with pytest.raises(InputError) as caught:
        gym.make(env_id, **kwargs)
    text = str(caught.value)
    assert "\n" not in text
    for word in words:
        assert word in text, text


def test_gym__keywords_override_the_experiment():
    env = gym.make("steer/Race-v0", track="oval", speed=0.5, actions=[-10, 0, 10], max_steps=40)
    race = env.unwrapped
    assert race.car.speed == 0.5 and race.actions == (-10.0, 0.0, 10.0) and race.max_steps == 40
    assert race.track.name == "oval"
    van = gym.make("steer/Caravan-v0", model="kinematic", lock=20.0, phi_edges=[-20, 0, 20]).unwrapped
    assert van.model == "kinematic" and van.rig_spec.lock == 20.0 and van.grid.shape == (2, 8)


def test_gym__aggregated_observation_is_the_thesis_cell():
    env = AggregatedObservation(gym.make("steer/Caravan-v0", model="kinematic"))
    assert env.observation_space == gym.spaces.Discrete(48)
    state, _ = env.reset(options={"start": {"phi": 3.0, "psi": 2.0}})
    # φ = 3° lies in [2°, 6°) (row 4 of 6), Ψ = 2° in [1°, 3°) (column 5 of 8, -∞ and +∞ ends)
    assert state == 4 * 8 + 5 and env.describe(state) == "φ ∈ [2°, 6°), Ψ ∈ [1°, 3°)"
    race = AggregatedObservation(gym.make("steer/Race-v0", track="thesis"))
    cell, _ = race.reset()
    grid = race.unwrapped.grid
    assert race.observation_space.n == 25 and cell == grid.index(race.unwrapped._obs())


def test_gym__human_without_a_display_is_one_line(monkeypatch):
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"):
        monkeypatch.delenv(name, raising=False)
    with pytest.raises(InputError, match=r"render_mode='human': no display") as caught:
        gym.make("steer/Caravan-v0", render_mode="human")
    assert "\n" not in str(caught.value)


def test_gym__record_video_writes_a_film(tmp_path):
    from gymnasium.wrappers import RecordVideo

    films = tmp_path / "films"
    env = RecordVideo(gym.make("steer/Race-v0", track="hairpin", render_mode="rgb_array"), str(films),
                      episode_trigger=lambda episode: True, disable_logger=True)
    env.reset(seed=0)
    for _ in range(15):
        _, _, terminated, truncated, _ = env.step(1)
        if terminated or truncated:
            break
    env.close()
    written = list(films.glob("*.mp4"))
    assert len(written) == 1 and written[0].stat().st_size > 1000


def test_gym__readme_snippet_runs_as_written():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    found = re.search(r"<!-- gym-snippet -->\n```python\n(.*?)```", text, re.S)
    assert found, "README: the Gymnasium snippet (after <!-- gym-snippet -->) is missing"
    code = found.group(1)
    assert 8 <= len(code.strip().splitlines()) <= 14
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0, done.stderr[-2000:]
    assert "(480, 640, 3)" in done.stdout and "φ ∈ [2°, 6°)" in done.stdout
