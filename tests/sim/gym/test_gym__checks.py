"""What the envs refuse from a caller: bad actions, steps after the end, bad reset options (issue 24.9)."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.error import ResetNeeded

import sim.gym  # noqa: F401 - registers the envs
from sim.gym.checks import action_index, start_value

ENVS = ["steer/Race-v0", "steer/Caravan-v0"]
BAD_ACTIONS = [-1, 1.5, "1", True, False, np.True_, 4, 99, 2**70, None, [1], np.array([1]), np.float64(1.0),
               1.0]


@pytest.fixture(scope="module", params=ENVS)
def env(request):
    """The raw env (no wrappers: the env itself must check)."""
    made = gym.make(request.param).unwrapped
    yield made
    made.close()


@pytest.mark.parametrize("action", BAD_ACTIONS, ids=repr)
def test_gym__bad_action_is_one_line_value_error(env, action):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action must be an integer in \[0, \d\]") as caught:
        env.step(action)
    assert "\n" not in str(caught.value)
    env.step(0)  # the refused action left the episode usable


@pytest.mark.parametrize("action", [0, np.int64(1), np.int8(1), np.uint16(2), np.array(1), np.intp(0)],
                         ids=repr)
def test_gym__integer_actions_in_range_are_taken(env, action):
    env.reset(seed=0)
    assert env.action_space.contains(action)
    obs, *_ = env.step(action)
    assert env.observation_space.contains(obs)


def test_gym__checked_action_is_the_plain_index():
    assert action_index(np.int64(2), 3) == 2 and type(action_index(np.int64(2), 3)) is int
    with pytest.raises(ValueError, match=r"got 3 \(int\)"):
        action_index(3, 3)
    with pytest.raises(ValueError, match=r"got '\\x1b\[2J' \(str\)"):  # no raw control byte in the message
        action_index("\x1b[2J", 3)


def test_gym__step_after_the_end_needs_a_reset(env):
    env.reset(seed=0)
    steps = 0
    while True:
        steps += 1
        *_, terminated, truncated, _ = env.step(0)
        if terminated or truncated:
            break
    with pytest.raises(ResetNeeded, match="call reset"):
        env.step(0)
    env.reset(seed=0)
    env.step(0)  # a reset opens the next episode
    assert steps >= 1


def test_gym__step_before_the_first_reset_needs_a_reset():
    for env_id in ENVS:
        env = gym.make(env_id).unwrapped
        with pytest.raises(ResetNeeded):
            env.step(0)


RACE_BAD_STARTS = [({"d": math.nan, "v": 0.5}, "start.d"), ({"d": 0.25, "v": math.inf}, "start.v"),
                   ({"d": 1e300, "v": 0.5}, "start.d"), ({"d": 0.25, "angle": -math.inf}, "start.angle"),
                   ({"s": 1e300, "d": 0.25, "v": 0.5}, "start.s"),
                   ({"s": -1.0, "d": 0.25, "v": 0.5}, "start.s"),
                   ({"d": "0.25", "v": 0.5}, "start.d"), ({"d": True, "v": 0.5}, "start.d"),
                   ({"d": 0.25, "v": 10**400}, "start.v"), ({"d": 0.25, "angle": 1e300}, "start.angle"),
                   ({"d": 0.25}, "start needs"), ("d=0.25", "start must be")]
CARAVAN_BAD_STARTS = [({"phi": math.nan, "psi": 0.0}, "start.phi"),
                      ({"phi": 0.0, "psi": math.inf}, "start.psi"),
                      ((1e300, 0.0), "start.phi"), ((0.0, -1e300), "start.psi"), ({"phi": "1"}, "start.phi"),
                      ({"phi": 1.0, "pis": 2.0}, "start takes"), ((1.0,), "start must be"),
                      ("12", "start must be"), (np.array([0.0, np.nan]), "start.psi")]


@pytest.mark.parametrize(("env_id", "start", "key"), [("steer/Race-v0", s, k) for s, k in RACE_BAD_STARTS]
                         + [("steer/Caravan-v0", s, k) for s, k in CARAVAN_BAD_STARTS], ids=repr)
def test_gym__bad_reset_options_are_one_line_naming_the_key(env_id, start, key):
    env = gym.make(env_id).unwrapped
    with pytest.raises(ValueError) as caught:
        env.reset(options={"start": start})
    assert key in str(caught.value) and "\n" not in str(caught.value)


def test_gym__good_reset_options_still_start_there():
    race = gym.make("steer/Race-v0").unwrapped
    obs, _ = race.reset(options={"start": {"s": 0.1, "d": np.float64(0.25), "v": 0}})
    assert obs[0] == pytest.approx(0.25, abs=1e-9) and obs[1] == pytest.approx(0.0, abs=1e-9)
    caravan = gym.make("steer/Caravan-v0").unwrapped
    obs, _ = caravan.reset(options={"start": np.array([2, -3])})
    assert tuple(obs) == pytest.approx((2.0, -3.0))


def test_gym__start_value_bounds_are_inclusive():
    assert start_value(np.int32(3), "k", -3, 3) == 3.0
    with pytest.raises(ValueError, match=r"^reset options: k must be a finite number in \[-3, 3\], got 3.5$"):
        start_value(3.5, "k", -3, 3)
