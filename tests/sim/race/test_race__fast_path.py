"""The race worlds' C-function fast path (stepping, kerb query) against pymunk's public API, bit for bit."""

import gymnasium as gym
import numpy as np
import pytest

import sim.gym  # noqa: F401 - registers the envs
import sim.race.physics as race_physics


def _episodes(env_id: str, track: str, model: str, interface: str, steps: int = 400) -> list[tuple]:
    """Every step's (obs, reward, ends, kerb reading) over random actions from a few grid starts."""
    env = gym.make(env_id, track=track, model=model, car_actions={"interface": interface})
    world = env.unwrapped
    rng = np.random.default_rng(7)
    out: list[tuple] = []
    obs, _ = env.reset(seed=3)
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(int(rng.integers(env.action_space.n)))
        reading = world.world.left_kerb()
        out.append((obs.tobytes(), reward, terminated, truncated, reading.d, reading.normal, reading.point,
                    world.world.kerb_d_normal(), world.world.state()))
        if terminated or truncated:
            obs, _ = env.reset()
    return out


@pytest.mark.parametrize(("env_id", "track", "model", "interface"), [
    ("steer/Race-v0", "hairpin", "physics", "game"), ("steer/Race-v0", "thesis", "physics", "game"),
    ("steer/Race-v0", "hairpin", "tyre", "thesis"), ("steer/Race-v0", "hairpin", "tyre", "game")])
def test_fast_path__same_bits_as_the_public_api(monkeypatch, env_id, track, model, interface):
    assert race_physics._lib is not None  # the fast path is the one that runs here
    fast = _episodes(env_id, track, model, interface)
    monkeypatch.setattr(race_physics, "_lib", None)
    slow = _episodes(env_id, track, model, interface)
    assert any(row[2] for row in fast) and len({row[0] for row in fast}) > 100  # episodes end, states vary
    assert fast == slow
