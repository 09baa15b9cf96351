"""The benchmark side of the envs (issue 30): ids, check_env, seeded starts, randomised physics, pickling."""

import json
import math
import os
import pickle
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sim.gym  # noqa: F401 - registers the envs
from learners.errors import InputError
from sim.gym.evaluate import _feasible
from sim.gym.lap import RaceLapEnv
from sim.gym.registration import VARIANTS

IDS = sorted(VARIANTS)
ROOT = Path(__file__).resolve().parents[3]


# A fresh interpreter: check_env opens the "human" window, which needs SDL's dummy driver chosen before
# pygame's display starts (another test may have started it without one).
CHECK_ALL = r"""
import json, warnings
import gymnasium as gym
from gymnasium.utils.env_checker import check_env
import sim.gym
out = {}
for env_id in sorted(sim.gym.ENV_IDS):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gym.make(env_id).unwrapped)
    out[env_id] = [str(w.message) for w in caught]
print(json.dumps(out))
"""


def test_variants__check_env_passes_without_warnings_on_every_id():
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "PYTHONPATH": str(ROOT)}
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    done = subprocess.run([sys.executable, "-c", CHECK_ALL], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    warned = json.loads(done.stdout.strip().splitlines()[-1])
    assert sorted(warned) == IDS and all(w == [] for w in warned.values()), warned


@pytest.mark.parametrize("env_id", IDS)
def test_variants__spec_limits_and_threshold_from_the_feasible_starts(env_id):
    env = gym.make(env_id)
    base = env.unwrapped
    assert env.spec.max_episode_steps == base.max_steps  # the TimeLimit and the env's own limit agree
    if hasattr(base, "yard"):  # the pitch: +1 is parking, the best return from any start
        assert env.spec.reward_threshold == 1.0
        return
    if isinstance(base, RaceLapEnv):  # the lap: a finished lap's progress is the centre line's length
        assert env.spec.reward_threshold == base.track.length
        return
    feasible = _feasible(base, list(base.starts.starts))
    n, k = len(feasible), sum(feasible)
    # race: feasible starts finish (+1), the others crash (−1); caravan: surviving is 0
    best = (2 * k - n) / n if hasattr(base, "track") else -(n - k) / n
    assert env.spec.reward_threshold == pytest.approx(best, abs=1e-12)


@pytest.mark.parametrize("env_id", IDS)
def test_variants__pickle_gives_the_same_episode(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    env.step(env.action_space.sample())
    copy = pickle.loads(pickle.dumps(env))
    with pytest.raises(gym.error.ResetNeeded):
        copy.step(env.action_space.sample())  # an unpickled env has no episode under way
    first, second = env.reset(seed=5)[0], copy.reset(seed=5)[0]
    np.testing.assert_array_equal(first, second)
    action = env.action_space.sample()
    np.testing.assert_array_equal(env.step(action)[0], copy.step(action)[0])


@pytest.mark.parametrize("env_id", ["steer/Race-v0", "steer/Caravan-v0", "steer/CaravanPitch-v0",
                                    "steer/RaceLap-v0"])
def test_variants__seeded_starts_vary_and_repeat(env_id):
    env = gym.make(env_id)
    starts = [env.reset(seed=s)[1]["start_index"] for s in range(20)]
    assert len(set(starts)) >= 10
    assert [env.reset(seed=s)[1]["start_index"] for s in range(20)] == starts
    obs, info = env.reset(options={"start": 7})
    assert info["start_index"] == 7 and info["start"] == dict(env.unwrapped.starts.starts[7])
    with pytest.raises(ValueError, match=r"start index must be an integer in \[0, \d+\]"):
        env.reset(options={"start": 99})


def test_variants__learning_start_is_the_thesis_one():
    env = gym.make("steer/Race-v0", starts="learning")
    seen = np.array([env.reset(seed=s)[0] for s in range(5)])
    np.testing.assert_allclose(seen, [[0.25, math.cos(math.radians(50))]] * 5, atol=1e-9)


def test_variants__start_ranges_are_drawn_inside_them():
    env = gym.make("steer/RaceKinematic-v0", starts={"d": (0.2, 0.3), "v": (-0.5, 0.5)})
    for s in range(30):
        start = env.reset(seed=s)[1]["start"]
        assert 0.2 <= start["d"] <= 0.3 and -0.5 <= start["v"] <= 0.5
    with pytest.raises(InputError, match="starts.d"):
        gym.make("steer/Race-v0", starts={"d": (0.2, 9.0), "v": 0.0})


def test_variants__randomised_grip_spans_its_range_and_repeats():
    env = gym.make("steer/RaceTyre-v0", randomise={"mu": (0.3, 0.9), "mass": (0.08, 0.12)})
    env.reset(seed=1)
    mus = [env.reset()[1]["physics"]["mu"] for _ in range(100)]
    assert 0.3 <= min(mus) < 0.33 and 0.87 < max(mus) <= 0.9
    env.reset(seed=1)
    assert [env.reset()[1]["physics"]["mu"] for _ in range(100)] == mus
    assert env.unwrapped.world.tyre.mu == mus[-1]  # the world runs the reported μ
    with pytest.raises(InputError, match="randomise: mu"):
        gym.make("steer/Race-v0", randomise={"mu": (0.3, 0.9)})  # no tyres on the point car
    with pytest.raises(InputError, match="randomise.speed"):
        gym.make("steer/Race-v0", randomise={"speed": (2.0, 1.0)})


def test_variants__grip_and_surface_keywords():
    assert gym.make("steer/Race-v0", grip=0.5).reset(seed=0)[1]["physics"]["mu"] == 0.5
    env = gym.make("steer/Race-v0", surface="ice")
    assert env.unwrapped.model == "tyre" and env.reset(seed=0)[1]["physics"]["mu"] == 0.1
    van = gym.make("steer/Caravan-v0", surface="snow").unwrapped
    assert van.model == "tyre" and van.rig.tyre.mu == 0.2  # the rig runs the surface's μ
    for bad, word in (({"grip": 0.5, "model": "physics"}, "model must be 'tyre'"),
                      ({"grip": 0.5, "surface": "ice"}, "not both"), ({"grip": -1.0}, "grip must be")):
        with pytest.raises(InputError, match=word):
            gym.make("steer/Race-v0", **bad)


@pytest.mark.parametrize("kwargs", [{"observation": "thesis"}, {"observation": "state"},
                                    {"observation": "lookahead", "track": "hairpin"},
                                    {"observation": "state", "model": "tyre"},
                                    {"observation": "lookahead", "model": "tyre", "continuous": True},
                                    {"observation": "state", "model": "kinematic"}], ids=repr)
def test_variants__observations_stay_in_the_box_over_random_rollouts(kwargs):
    env = gym.make("steer/Race-v0", **kwargs)
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    seen, running = [obs], [obs]  # every observation; those of steps that did not end on a kerb
    for _ in range(600):
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        seen.append(obs)
        if not terminated:
            running.append(obs)
        if terminated or truncated:
            obs, _ = env.reset()
            seen.append(obs)
            running.append(obs)
    assert all(env.observation_space.contains(o) for o in seen)
    values = np.array(running)
    # on the track d lies strictly inside (0, W): no running step sits on d's bound (only a kerb's last step)
    assert np.abs(values[:, 0]).max() < 1.0
    assert np.ptp(values[:, 0]) > 0.5  # d moved across the track
    # v is never clipped for long (the point car's |v| = V is its bound, attained when crossing square on)
    assert np.mean(np.abs(values[:, 1]) == 1.0) < 0.2


def test_variants__state_reads_the_car_along_the_track():
    env = gym.make("steer/Race-v0", observation="state", model="kinematic")
    width = env.unwrapped.track.width
    obs, _ = env.reset(options={"start": {"d": width / 2, "v": 0.0}})
    # along the straight at V: d in the middle (0), no v, u = V (0.5 of 2V), speed V (0.5), no yaw
    np.testing.assert_allclose(obs, [0.0, 0.0, 0.5, 0.0, 0.0, 0.5, 0.0, 0.0], atol=1e-9)
    obs, *_ = env.step(2)  # +20°: yaw rate 20°/Δt is the point car's bound, steering the largest nudge
    assert obs[3] == pytest.approx(1.0) and obs[4] == pytest.approx(1.0)


def test_variants__continuous_throttle_speeds_up_brake_slows_and_divergence_is_a_crash():
    env = gym.make("steer/GameCarKerb-v0").unwrapped
    width = env.track.width
    env.reset(options={"start": {"d": width / 2, "v": 0.0}})
    env.step(np.array([0.0, -1.0], dtype=np.float32))
    assert env.car_state()[0][5] < 0.5  # braking from V = 1 m/s
    env.reset(options={"start": {"d": width / 2, "v": 0.0}})
    rewards, outcome = [], ""
    for _ in range(20):
        _, reward, terminated, _, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        rewards.append(reward)
        if terminated:
            outcome = info["outcome"]
            break
    # full throttle on the straight passes the tunnelling guard: the physics diverges, rewarded as a crash
    assert outcome == "physics diverged" and rewards[-1] == -1.0
    assert info["reward_terms"]["diverged"] == -1.0
    env.reset(seed=0)
    for bad in ([0.0, 1.5], [np.nan, 0.0], [0.0], "up"):
        with pytest.raises(ValueError, match=r"^action must be 2 finite numbers in \[-1, 1\]"):
            env.step(bad)
    with pytest.raises(InputError, match="continuous actions drive the game car"):
        gym.make("steer/Race-v0", continuous=True)


def test_variants__record_is_off_by_default_and_survives_autoreset():
    from gymnasium.wrappers import Autoreset

    assert "snapshot" not in gym.make("steer/Race-v0").reset(seed=0)[1]
    env = Autoreset(gym.make("steer/Race-v0", record=True))
    env.reset(seed=0)
    ends = 0
    for _ in range(300):
        _, _, terminated, truncated, info = env.step(0)
        assert "snapshot" in info
        ends += terminated or truncated
    assert ends >= 2  # several autoresets happened, snapshots kept after each


def test_variants__aggregation_needs_the_raw_state():
    from sim.gym import AggregatedObservation

    with pytest.raises(InputError, match="observation='state'"):
        AggregatedObservation(gym.make("steer/Race-v0", observation="state"))


def test_variants__curvature_ahead_is_each_bends_one_over_radius():
    from sim.gym.observations import curvature

    track = gym.make("steer/Race-v0", track="hairpin").unwrapped.track
    bends = [(i, p) for i, p in enumerate(track.pieces) if hasattr(p, "radius")]
    assert bends
    for i, piece in bends:
        middle = track.offsets[i] + piece.length / 2
        assert curvature(track, middle) == pytest.approx(piece.sign / piece.radius)
        assert abs(curvature(track, middle)) * track.width / 2 <= 1.0  # the scale 2/W bounds it
    straight = next(i for i, p in enumerate(track.pieces) if not hasattr(p, "radius"))
    assert curvature(track, track.offsets[straight] + 1e-6) == 0.0
    assert curvature(track, track.length + 1.0) == 0.0  # past the finish of an open track


def test_variants__pitch_checks_its_caller_and_stays_in_its_box():
    env = gym.make("steer/CaravanPitch-v0").unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action must be an integer in \[0, 6\]"):
        env.step(7)
    env.action_space.seed(1)
    for episode in range(5):
        obs, _ = env.reset(seed=episode)
        terminated = truncated = False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            assert env.observation_space.contains(obs)
        assert reward in (-1.0, 0.0, 1.0) and info["outcome"]
    with pytest.raises(gym.error.ResetNeeded):
        env.step(0)


def _lap_driver(env, pace):
    """The assisted interface's constant pace: action ``pace`` (an index of the experiment's paces) always."""
    assert 0 <= pace < env.action_space.n

    def act(obs):
        return pace
    return act


def test_variants__lap_threshold_is_a_finished_lap_and_a_crash_falls_short():
    env = gym.make("steer/RaceLap-v0")
    lap = env.unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        lap.step(0)
    act = _lap_driver(lap, 0)  # the slowest pace, 0.6 of the grip
    obs, _ = env.reset(options={"start": 0})
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(act(obs))
        total, steps = total + reward, steps + 1
        assert lap.observation_space.contains(obs)
        if terminated or truncated:
            break
    # about 10.3 s round the 36.03 m circuit (the racing line's limit at 0.6·μ is 10.0 s): the lap's
    # progress reaches L, the threshold
    assert info["outcome"] == "finish" and 9.5 < info["lap_time"] < 11.5
    assert env.spec.reward_threshold <= total < env.spec.reward_threshold + 0.5
    with pytest.raises(gym.error.ResetNeeded):
        lap.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action must be an integer in \[0, 4\]"):
        env.step(5)
    obs, _ = env.reset(options={"start": {"s": 1.0, "offset": 0.2, "heading": 60.0, "speed": 2.0}})
    total = 0.0
    for _ in range(200):  # pointing 60° at the near kerb: a crash's −20 m leaves the return far below L
        obs, reward, terminated, truncated, info = env.step(4)
        total += reward
        assert lap.observation_space.contains(obs)
        if terminated:
            break
    assert info["outcome"] in ("off track", "physics diverged", "stalled") and total < -10.0


def test_variants__lap_evaluates_from_every_grid_start():
    from sim.gym.evaluate import evaluate

    env = gym.make("steer/RaceLap-v0")
    result = evaluate(_lap_driver(env.unwrapped, 0), "steer/RaceLap-v0", env=env)
    assert len(result.results) == 18 and result.n_feasible == 18  # no feasibility test on the lap
    assert all(r.success == (r.outcome == "finish") for r in result.results)
    assert all(r.episode_return >= env.spec.reward_threshold for r in result.results if r.success)
    assert result.successes == 18, [r.outcome for r in result.results]  # the driver laps from every start
