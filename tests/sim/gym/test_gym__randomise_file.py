"""Domain randomisation as data (issue 30, build 2): the experiment files' ``[randomise]`` tables."""

import gymnasium as gym
import pytest
from command_helpers import one_line_error_with, run

import sim.gym  # noqa: F401 - registers the envs
from learners.errors import InputError

RACE = """kind = "experiment"
track = "thesis"
model = "tyre"
[randomise]
mu = [0.3, 0.8]
"""
CARAVAN = """kind = "caravan-experiment"
model = "tyre"
[randomise]
mu = [0.3, 0.8]
speed = [-1.5, -0.5]
"""


def _mus(env, n=60):
    env.reset(seed=3)
    return [env.reset()[1]["physics"]["mu"] for _ in range(n)]


def test_randomise_file__race_episodes_span_the_files_mu_range(tmp_path):
    path = tmp_path / "race_mu.toml"
    path.write_text(RACE)
    mus = _mus(gym.make("steer/Race-v0", experiment=str(path)))
    assert 0.3 <= min(mus) < 0.35 and 0.75 < max(mus) <= 0.8
    assert _mus(gym.make("steer/Race-v0", experiment=str(path))) == mus  # seeded from the episode's stream
    over = _mus(gym.make("steer/Race-v0", experiment=str(path), randomise={"mu": (0.1, 0.2)}), 20)
    assert 0.1 <= min(over) and max(over) <= 0.2  # the keyword replaces the file's table
    assert len(set(_mus(gym.make("steer/Race-v0", experiment=str(path), randomise={}), 5))) == 1


def test_randomise_file__caravan_episodes_span_the_files_ranges(tmp_path):
    path = tmp_path / "caravan_mu.toml"
    path.write_text(CARAVAN)
    env = gym.make("steer/Caravan-v0", experiment=str(path))
    env.reset(seed=3)
    drawn = [env.reset()[1]["physics"] for _ in range(60)]
    mus, speeds = [d["mu"] for d in drawn], [d["speed"] for d in drawn]
    assert 0.3 <= min(mus) < 0.35 and 0.75 < max(mus) <= 0.8
    assert -1.5 <= min(speeds) < -1.4 and -0.6 < max(speeds) <= -0.5
    assert env.unwrapped.rig_spec.tyre.mu == mus[-1] and env.unwrapped.rig_spec.speed == speeds[-1]
    assert "physics" not in gym.make("steer/Caravan-v0").reset(seed=0)[1]  # absent by default
    with pytest.raises(InputError, match="randomise: mu act on the tyre model only"):
        gym.make("steer/Caravan-v0", experiment=str(path), model="physics")
    with pytest.raises(InputError, match="randomise.speed: at -40.*caravan_length"):
        gym.make("steer/Caravan-v0", experiment=str(path), randomise={"speed": (-40, -1)})


@pytest.mark.parametrize(("text", "key", "words"), [
    (RACE.replace("[0.3, 0.8]", "[0.8, 0.3]"), "randomise.mu", "lo ≤ hi"),
    (RACE.replace("mu = [0.3, 0.8]", "speed = [0.5, 200]"), "randomise.speed[1]", "[0.01, 100]"),
    (RACE.replace("mu = [0.3, 0.8]", "mass = [1]"), "randomise.mass", "2 items"),
    (CARAVAN.replace("[-1.5, -0.5]", "[-1, 1]"), "randomise.speed", "one sign"),
])
def test_randomise_file__a_bad_range_is_one_line_exit_2(tmp_path, capsys, text, key, words):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert run(["scenario", "check", str(path)]) == 2
    one_line_error_with(capsys, str(path), key, words)
    env_id = "steer/Race-v0" if 'kind = "experiment"' in text else "steer/Caravan-v0"
    with pytest.raises(InputError, match=key.replace("[", r"\[")):
        gym.make(env_id, experiment=str(path))
